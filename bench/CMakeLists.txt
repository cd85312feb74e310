add_executable(bench_morph bench_morph.cpp kernel_limit.cpp)
target_link_libraries(bench_morph PRIVATE metamorph_lib CGAL::CGAL metamorph_warnings)
target_compile_definitions(bench_morph PRIVATE
  METAMORPH_SHARED_MODELS="${CMAKE_SOURCE_DIR}/../shared/models"
  METAMORPH_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")

add_executable(paper_tables paper_tables.cpp)
target_link_libraries(paper_tables PRIVATE metamorph_lib metamorph_warnings)
target_compile_definitions(paper_tables PRIVATE
  METAMORPH_SHARED_MODELS="${CMAKE_SOURCE_DIR}/../shared/models"
  METAMORPH_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")

add_executable(bench_correspondence bench_correspondence.cpp)
target_link_libraries(bench_correspondence PRIVATE metamorph_lib metamorph_warnings)
target_compile_definitions(bench_correspondence PRIVATE
  METAMORPH_SHARED_MODELS="${CMAKE_SOURCE_DIR}/../shared/models"
  METAMORPH_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")
