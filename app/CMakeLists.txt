add_executable(metamorph main.cpp)
target_link_libraries(metamorph PRIVATE metamorph_lib CLI11::CLI11 metamorph_warnings)
target_compile_definitions(metamorph PRIVATE METAMORPH_VERSION="${PROJECT_VERSION}")
