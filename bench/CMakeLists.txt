# The bench programs and the ground truth as unity builds (cmake/build_speed.cmake, item 3).
add_executable(bench_morph bench_morph.cpp closed_run.cpp io_floor.cpp kernel_limit.cpp)
metamorph_unity_build(bench_morph)
target_link_libraries(bench_morph PRIVATE metamorph_lib CGAL::CGAL metamorph_warnings)
target_compile_definitions(bench_morph PRIVATE
  METAMORPH_SHARED_MODELS="${CMAKE_SOURCE_DIR}/../shared/models"
  METAMORPH_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")

add_executable(paper_tables paper_tables.cpp shape_table.cpp)
metamorph_unity_build(paper_tables)
target_link_libraries(paper_tables PRIVATE metamorph_lib metamorph_warnings)
target_compile_definitions(paper_tables PRIVATE
  METAMORPH_SHARED_MODELS="${CMAKE_SOURCE_DIR}/../shared/models"
  METAMORPH_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")

# Correspondence ground truth (issue 14): cases with a known true map, read by
# bench/correspondence_eval.py. CGAL (isotropic remeshing, AABB tree) only inside its .cpp files.
add_library(metamorph_ground_truth STATIC
  ground_truth/remesh.cpp
  ground_truth/surface_projection.cpp
  ground_truth/spatial_maps.cpp
  ground_truth/symmetrize.cpp
  ground_truth/ground_truth_case.cpp)
metamorph_unity_build(metamorph_ground_truth)
target_include_directories(metamorph_ground_truth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(metamorph_ground_truth PUBLIC metamorph_lib PRIVATE CGAL::CGAL metamorph_warnings)
add_executable(make_ground_truth make_ground_truth.cpp)
target_link_libraries(make_ground_truth PRIVATE metamorph_ground_truth CLI11::CLI11 metamorph_warnings)

add_executable(bench_correspondence bench_correspondence.cpp)
target_link_libraries(bench_correspondence PRIVATE metamorph_lib metamorph_warnings)
target_compile_definitions(bench_correspondence PRIVATE
  METAMORPH_SHARED_MODELS="${CMAKE_SOURCE_DIR}/../shared/models"
  METAMORPH_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")
