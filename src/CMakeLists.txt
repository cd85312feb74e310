add_library(metamorph_lib
  core/predicates.cpp
  io/index_file.cpp
  io/pairs_file.cpp
  core/interrupt_cleanup.cpp
  core/output_files.cpp
  core/number_format.cpp
  io/mesh_parsing.cpp
  io/obj_format.cpp
  io/off_format.cpp
  io/ply_format.cpp
  io/stl_format.cpp
  io/mesh_io.cpp
  io/point_map_file.cpp
  mesh/polygon_triangulation.cpp
  mesh/mesh_topology.cpp
  mesh/vertex_normals.cpp
  mesh/edge_rings.cpp
  mesh/mesh_repair.cpp
  mesh/generate.cpp
  mesh/generate_genus.cpp
  mesh/punch_holes.cpp
  mesh/point_index.cpp
  embedding/boundary_layout.cpp
  embedding/disk_corners.cpp
  embedding/dividing_edges.cpp
  embedding/disk_refinement.cpp
  embedding/disk_domain.cpp
  embedding/embedding.cpp
  embedding/feature_warp.cpp
  embedding/map_relaxation.cpp
  embedding/principal_frame.cpp
  embedding/side_parameterization.cpp
  embedding/surface_map.cpp
  embedding/patch_extraction.cpp
  matching/point_grid.cpp
  matching/vertex_matching.cpp
  matching/side_matching.cpp
  priority/priority_calculation.cpp
  priority/priority_control.cpp
  priority/operation_stamps.cpp
  layout/mesh_paths.cpp
  layout/layout_side.cpp
  layout/patch_layout.cpp
  layout/feature_selection.cpp
  io/layout_files.cpp
  layout/patch_split.cpp
  layout/arc_homology.cpp
  layout/cut_mesh.cpp
  layout/system_of_loops.cpp
  layout/genus_layout.cpp
  layout/hole_arcs.cpp
  transform/triangulation.cpp
  transform/operation_log.cpp
  transform/transform_context.cpp
  transform/edge_swap.cpp
  transform/vertex_split.cpp
  transform/vertex_removal.cpp
  transform/first_pass_edge_swap.cpp
  transform/progressive_transformation.cpp
  transform/multi_patch_transformation.cpp
  transform/motion_plan.cpp
  frames/second_pass_edge_swap.cpp
  frames/overlay_swap.cpp
  frames/frame_builder.cpp
  frames/fold_relaxation.cpp
  frames/frame_sequence.cpp
  frames/trajectory_ends.cpp
  frames/edit_groups.cpp
  frames/geomorph.cpp
  frames/overlay_glide.cpp
  frames/overlay_glide_limit.cpp
  frames/shape_trajectories.cpp
  frames/arap_carrier.cpp
  frames/morph_file.cpp
  frames/morph_replay_check.cpp
  frames/popping.cpp
  frames/triangle_quality.cpp
  frames/gltf_writer.cpp
  frames/glb_meshopt.cpp
  frames/morph_glb.cpp
  overlay/embedding_overlay.cpp
  correspondence/mesh_proxy.cpp
  correspondence/map_distortion.cpp
  correspondence/start_screen.cpp
  correspondence/spectral_nearest.cpp
  correspondence/laplace_beltrami.cpp
  correspondence/spectral_descriptors.cpp
  correspondence/orientation_operator.cpp
  correspondence/functional_map.cpp
  correspondence/zoomout.cpp
  correspondence/nonrigid_refinement.cpp
  correspondence/geodesic_extremities.cpp
  correspondence/map_orientation.cpp
  correspondence/tip_matching.cpp
  correspondence/spectral_shape.cpp
  correspondence/symmetry_plane.cpp
  correspondence/symmetric_alignment.cpp
  correspondence/bilateral_cues.cpp
  correspondence/affine_alignment.cpp
  correspondence/candidate_maps.cpp
  correspondence/refinement_score.cpp
  correspondence/refined_choice.cpp
  correspondence/correspondence.cpp
  correspondence/seed_checks.cpp
  correspondence/seed_reflection.cpp
  correspondence/correspondence_files.cpp
  pipeline/input_mesh.cpp
  pipeline/patch_pipeline.cpp
  pipeline/conformal_sides.cpp
  pipeline/closed_layout.cpp
  pipeline/disk_pair.cpp
  pipeline/surface_kind.cpp
  pipeline/closed_preparation.cpp
  pipeline/open_surface.cpp
  pipeline/loop_correspondence.cpp
  pipeline/genus_disk.cpp
  pipeline/genus_pipeline.cpp
  pipeline/feature_alignment.cpp
  pipeline/morph_preparation.cpp
  pipeline/morph_report.cpp
  pipeline/morph_job.cpp
  evaluation/frame_folder.cpp
  evaluation/rest_shapes.cpp
  evaluation/shape_measures.cpp
  evaluation/angle_statistics.cpp
  evaluation/conformal_distortion.cpp
  evaluation/cgal_surface.cpp
  evaluation/self_intersections.cpp
  evaluation/intersection_census.cpp
  evaluation/surface_step.cpp
  evaluation/svg_plot.cpp
  evaluation/morph_evaluation.cpp
  evaluation/evaluation_report.cpp
  api/morph.cpp
)
# PIC: the Python module (python/) links this static library into a shared object.
set_target_properties(metamorph_lib PROPERTIES OUTPUT_NAME metamorph EXPORT_NAME metamorph
                                               POSITION_INDEPENDENT_CODE ON)
# src/ is private (the library's own code, the CLI, the tests, the benchmarks); include/ is the
# public API, installed.
target_include_directories(metamorph_lib
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
# --format glb: Debian's tinygltf is a shared library (its stb and JSON inside); --glb-compress:
# meshoptimizer's codecs (docs/gltf.md says why these two).
find_package(TinyGLTF REQUIRED GLOBAL)  # GLOBAL: tests/test_gltf reads the files back with them
find_package(meshoptimizer REQUIRED GLOBAL)
# The morph file's version 2 (frames/morph_file.cpp): zstd, Debian's libzstd-dev.
find_package(zstd REQUIRED)
# The embedding's direct solve of large patches (embedding/embedding.cpp): UMFPACK's sparse LU
# from Debian's libsuitesparse-dev (no CMake package there, hence the plain find).
find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
# (For the whole library rather than embedding.cpp alone, so that it joins a unity build unit:
# SuiteSparse's header names, umfpack.h, cholmod.h, ..., are not ours.)
target_include_directories(metamorph_lib SYSTEM PRIVATE ${UMFPACK_INCLUDE_DIR})
target_link_libraries(metamorph_lib
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE CGAL::CGAL TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer zstd::libzstd_shared
          ${UMFPACK_LIBRARY} metamorph_warnings)
target_compile_features(metamorph_lib PUBLIC cxx_std_20)
metamorph_pch(metamorph_lib ${METAMORPH_PCH_HEADERS})  # cmake/build_speed.cmake

# The two processor clones of the spectral nearest-neighbour kernel must compute the same bits
# (correspondence/spectral_nearest.cpp): no fused multiply-adds in the AVX2 clone.
set_source_files_properties(correspondence/spectral_nearest.cpp PROPERTIES COMPILE_OPTIONS
                            -ffp-contract=off SKIP_UNITY_BUILD_INCLUSION ON)
# A unity build, 8 files to a unit, the slowest last (cmake/build_speed.cmake, item 5).
metamorph_library_unity_build(metamorph_lib)
# The fuzz build compiles only what its harnesses link (cmake/build_speed.cmake).
metamorph_split_fuzz_libraries()
