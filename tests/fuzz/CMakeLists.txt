# libFuzzer harnesses (clang, -fsanitize=fuzzer,address,undefined): every reader of user files
# and the whole pipeline. scripts/fuzz runs each for a bounded time on its corpus in
# corpus/<harness>/ (seeds in the repository, findings in build-sanitize/fuzz-findings/).
function(metamorph_fuzzer name source)
  add_executable(${name} ${source})
  # metamorph_fuzz_core: the library without the files no harness links (cmake/build_speed.cmake).
  target_link_libraries(${name} PRIVATE metamorph_fuzz_core metamorph_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE ${ARGN})
endfunction()

foreach(format obj off ply stl)
  metamorph_fuzzer(fuzz_read_${format} fuzz_mesh_reader.cpp METAMORPH_FUZZ_FORMAT=${format})
endforeach()
metamorph_fuzzer(fuzz_index_files fuzz_index_files.cpp)
metamorph_fuzzer(fuzz_morph_file fuzz_morph_file.cpp)
metamorph_fuzzer(fuzz_pipeline fuzz_pipeline.cpp)
# The open test shapes of the suite (ears, strips: tests/open_meshes.h).
target_sources(fuzz_pipeline PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../open_meshes.cpp)
target_include_directories(fuzz_pipeline PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
