add_executable(bench_morph bench_morph.cpp)
target_link_libraries(bench_morph PRIVATE metamorph_lib metamorph_warnings)
target_compile_definitions(bench_morph PRIVATE
  METAMORPH_SHARED_MODELS="${CMAKE_SOURCE_DIR}/../shared/models"
  METAMORPH_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")
