# libFuzzer harnesses (clang, -fsanitize=fuzzer,address,undefined): every reader of user files
# and the whole pipeline. scripts/fuzz runs each for a bounded time on its corpus in
# corpus/<harness>/ (seeds in the repository, findings in build-sanitize/fuzz-findings/).
# metamorph_fuzzer(NAME SOURCE LIBRARY [DEFINITIONS...]): LIBRARY is the part of the library the
# harness links (cmake/build_speed.cmake, item 2).
function(metamorph_fuzzer name source library)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${library} metamorph_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE ${ARGN})
endfunction()

# The readers of user files (what CI fuzzes: scripts/fuzz --readers).
set(reader_harnesses)
foreach(format obj off ply stl)
  metamorph_fuzzer(fuzz_read_${format} fuzz_mesh_reader.cpp metamorph_fuzz_readers
                   METAMORPH_FUZZ_FORMAT=${format})
  list(APPEND reader_harnesses fuzz_read_${format})
endforeach()
metamorph_fuzzer(fuzz_index_files fuzz_index_files.cpp metamorph_fuzz_readers)
metamorph_fuzzer(fuzz_morph_file fuzz_morph_file.cpp metamorph_fuzz_readers)
list(APPEND reader_harnesses fuzz_index_files fuzz_morph_file)
# One target per group, so that make builds a group's harnesses in parallel (several
# --target names are built one after the other).
add_custom_target(fuzz_reader_harnesses)
add_dependencies(fuzz_reader_harnesses ${reader_harnesses})
# The whole pipeline on generated and mutated shapes (the whole library but its unlinked files).
metamorph_fuzzer(fuzz_pipeline fuzz_pipeline.cpp metamorph_fuzz_core)
add_custom_target(fuzz_harnesses)
add_dependencies(fuzz_harnesses fuzz_reader_harnesses fuzz_pipeline)
# The open test shapes of the suite (ears, strips: tests/open_meshes.h).
target_sources(fuzz_pipeline PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../open_meshes.cpp)
target_include_directories(fuzz_pipeline PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
