find_package(GTest REQUIRED)
include(GoogleTest)

add_library(metamorph_test_support STATIC support.cpp open_meshes.cpp loops_run.cpp)
target_link_libraries(metamorph_test_support PUBLIC metamorph_lib GTest::gtest PRIVATE metamorph_warnings)
# The tests' own code at -O1 (the library they call keeps the build type's -O3 / -O2): their
# compile time is GoogleTest's macro expansions, which -O3 does not speed up at run time, and
# -O1 takes about a fifth off the 30 test files' CPU, which CI's 20 minutes need.
set(test_optimization -O1)
target_compile_options(metamorph_test_support PRIVATE ${test_optimization})
target_compile_definitions(metamorph_test_support PUBLIC
  METAMORPH_SHARED_MODELS="${CMAKE_SOURCE_DIR}/../shared/models"
  METAMORPH_CLI="$<TARGET_FILE:metamorph>"
  METAMORPH_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")

set(test_sources
  test_mesh_io.cpp
  test_validation.cpp
  test_predicates_domain.cpp
  test_triangulation.cpp
  test_embedding_matching.cpp
  test_priority.cpp
  test_morph_properties.cpp
  test_real_models.cpp
  test_cli.cpp
  test_closed_meshes.cpp
  test_real_closed.cpp
  test_feature_warp.cpp
  test_feature_alignment.cpp
  test_geomorph.cpp
  test_embedding_overlay.cpp
  test_morph_file.cpp
  test_second_pass.cpp
  test_hostile_inputs.cpp
  test_mesh_repair.cpp
  test_soak.cpp
  test_gltf.cpp
  test_correspondence.cpp
  test_refined_choice.cpp
  test_start_screen.cpp
  test_correspondence_search.cpp
  test_seed_sets.cpp
  test_symmetry.cpp
  test_open_meshes.cpp
  test_open_loops.cpp
  test_genus.cpp
  test_layout.cpp
  test_matching.cpp
  test_shape_trajectories.cpp
  test_evaluation.cpp
  test_fold_relaxation.cpp
)
# Under the sanitizers (scripts/sanitize) the end-to-end suites are left out: they drive the CLI
# and the writers on the code paths the unit suites, the soak and the fuzzers already take under
# ASan, the plain suite runs them, and building and running them with ASan took ~4 of CI's 20
# minutes.
if(METAMORPH_SANITIZE)
  list(REMOVE_ITEM test_sources test_cli.cpp test_real_models.cpp test_real_closed.cpp
       test_gltf.cpp test_evaluation.cpp)
endif()
# One test program for all of them, compiled as a unity build (cmake/build_speed.cmake: the
# files share most of what they instantiate, and one link instead of 31). Names at file scope
# (helpers in anonymous namespaces, file-level structs) must therefore differ between the files.
add_executable(metamorph_tests ${test_sources})
target_link_libraries(metamorph_tests PRIVATE metamorph_test_support GTest::gtest_main
                                      metamorph_warnings)
target_compile_options(metamorph_tests PRIVATE ${test_optimization})
metamorph_unity_build(metamorph_tests)
add_dependencies(metamorph_tests metamorph)
gtest_discover_tests(metamorph_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# test_gltf.cpp reads the files back with tinygltf's parser and meshoptimizer's decoder.
target_link_libraries(metamorph_tests PRIVATE TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer)

# The independent checker from ../shared/tools on a real CLI run (exit 77 = skipped when the
# shared models or numpy are missing).
add_test(NAME VerifyMorph.RealPairsWithSharedTools
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify_with_shared_tools.sh $<TARGET_FILE:metamorph>
                 ${CMAKE_SOURCE_DIR}/../shared)
set_tests_properties(VerifyMorph.RealPairsWithSharedTools PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# Real open heads (Debian's libcgal-demo data) with ears and chords on their boundaries.
add_test(NAME VerifyMorph.RealOpenHeadsWithNoFlags
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify_open_meshes.sh $<TARGET_FILE:metamorph>
                 ${CMAKE_SOURCE_DIR}/../shared)
set_tests_properties(VerifyMorph.RealOpenHeadsWithNoFlags PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Heads with three loops (eyes, neck): the loop correspondence against the known answer.
add_test(NAME VerifyMorph.HeadsWithThreeLoops
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify_holed_heads.sh $<TARGET_FILE:metamorph>
                 ${CMAKE_SOURCE_DIR}/../shared)
set_tests_properties(VerifyMorph.HeadsWithThreeLoops PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

add_test(NAME Blender.ImportsFramesWithTheReportedCounts
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/blender_import.sh $<TARGET_FILE:metamorph>)
set_tests_properties(Blender.ImportsFramesWithTheReportedCounts PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# bench/paper_tables on the real pairs (few frames): finishes its own checks, prints the tables,
# writes the plots.
if(METAMORPH_BUILD_BENCH)
  add_test(NAME PaperTables.RunsOnTheRealPairs
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper_tables_smoke.sh $<TARGET_FILE:paper_tables>
                   ${CMAKE_SOURCE_DIR}/../shared/models)
  set_tests_properties(PaperTables.RunsOnTheRealPairs PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# The browser player and picker in Chromium (playwright-core): skipped (77) without them.
add_test(NAME Viewer.PlaysAndPicksInChromium
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viewer_browser.sh $<TARGET_FILE:metamorph>)
set_tests_properties(Viewer.PlaysAndPicksInChromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# view and pick serve only their user: other Hosts refused, the picker's save needs the token.
add_test(NAME Viewer.ServersRefuseOtherHostsAndTokenlessSaves
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/serve_test.sh $<TARGET_FILE:metamorph>)
set_tests_properties(Viewer.ServersRefuseOtherHostsAndTokenlessSaves
                     PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# metamorph render through Blender (Workbench) and ffmpeg: skipped (77) without them.
add_test(NAME Render.VideoGifAndContactSheet
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_test.sh $<TARGET_FILE:metamorph>)
set_tests_properties(Render.VideoGifAndContactSheet PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# SIGINT / SIGTERM while the frames are written: no partial output, non-zero exit.
add_test(NAME Cli.InterruptedRunsLeaveNoPartialOutput
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_test.sh $<TARGET_FILE:metamorph>)
set_tests_properties(Cli.InterruptedRunsLeaveNoPartialOutput PROPERTIES TIMEOUT 300)

# A full disk (tmpfs, file-size limit) and a read-only folder while writing: one line, exit 1,
# the previous output unchanged.
add_test(NAME Cli.OutputFaultsLeaveThePreviousOutput
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/output_faults_test.sh $<TARGET_FILE:metamorph>)
set_tests_properties(Cli.OutputFaultsLeaveThePreviousOutput PROPERTIES TIMEOUT 300)

# morph.glb in independent readers (tests/gltf_test.sh): the files are written once by the
# setup fixture; the Khronos validator, three.js in Chromium and Blender each skip (77) when
# their tools are missing.
set(gltf_work ${CMAKE_CURRENT_BINARY_DIR}/gltf-files)
add_test(NAME Gltf.WritesTheTestFiles
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gltf_test.sh setup $<TARGET_FILE:metamorph> ${gltf_work}
                 ${CMAKE_SOURCE_DIR}/../shared)
set_tests_properties(Gltf.WritesTheTestFiles PROPERTIES FIXTURES_SETUP gltf_files TIMEOUT 300)
foreach(mode validate three blender)
  set(name_validate Gltf.PassesTheKhronosValidator)
  set(name_three Gltf.ThreeJsPlaysExactlyTheFrames)
  set(name_blender Gltf.BlenderImportsOneObjectPerFrame)
  add_test(NAME ${name_${mode}}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gltf_test.sh ${mode} $<TARGET_FILE:metamorph> ${gltf_work})
  set_tests_properties(${name_${mode}} PROPERTIES FIXTURES_REQUIRED gltf_files SKIP_RETURN_CODE 77
                       TIMEOUT 300)
endforeach()

# Correspondence benchmark on ground-truth cases (bench/make_ground_truth + correspondence_eval.py,
# issue 14). ChecksItself must always pass; Thresholds asserts the issue's targets on the automatic
# stage and fails on today's stage: it carries the label `correspondence` (`ctest -LE
# correspondence` leaves it out) until the new stage lands.
if(METAMORPH_BUILD_BENCH)
  foreach(mode checks-itself thresholds)
    if(mode STREQUAL checks-itself)
      set(name CorrespondenceEval.ChecksItself)
    else()
      set(name Correspondence.GroundTruthThresholds)
    endif()
    add_test(NAME ${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/correspondence_eval.sh ${mode}
                     $<TARGET_FILE:metamorph> $<TARGET_FILE:make_ground_truth>
                     ${CMAKE_SOURCE_DIR}/bench/correspondence_eval.py ${CMAKE_SOURCE_DIR}/../shared)
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
  set_tests_properties(Correspondence.GroundTruthThresholds PROPERTIES LABELS correspondence)
  # The true landmark pairs of ground-truth cases (generated meshes, the cow) must lay out and
  # morph, verified by ../shared/tools/verify_morph.py (docs/layout.md).
  add_test(NAME Layout.TrueLandmarkPairsLayOut
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layout_landmarks.sh $<TARGET_FILE:metamorph>
                   $<TARGET_FILE:make_ground_truth> ${CMAKE_SOURCE_DIR}/../shared
                   ${CMAKE_SOURCE_DIR}/examples)
  set_tests_properties(Layout.TrueLandmarkPairsLayOut PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# The public API as installed: cmake --install into a temporary prefix, examples/cpp built with
# find_package(metamorph) and run; its frame(0.5) equals the CLI's.
# (Not in the sanitizer build: the example is built with the default compiler, unsanitized.)
if(NOT METAMORPH_SANITIZE)
  add_test(NAME Api.InstalledPackageBuildsTheExample
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/installed_example.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_SOURCE_DIR} $<TARGET_FILE:metamorph>)
  set_tests_properties(Api.InstalledPackageBuildsTheExample PROPERTIES TIMEOUT 300)
endif()

# The Python module (python/) against the CLI's frames, morph files and stats (pytest).
if(TARGET metamorph_python)
  add_test(NAME Python.FramesAndStatsMatchTheCli
           COMMAND ${METAMORPH_PYTHON} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.FramesAndStatsMatchTheCli PROPERTIES
    ENVIRONMENT "PYTHONPATH=${METAMORPH_PYTHON_DIR};METAMORPH_CLI=$<TARGET_FILE:metamorph>"
    TIMEOUT 120)
endif()

# Golden hashes (tests/golden/golden.py): frames, morph files, morph.glb and stats.json byte for
# byte on generated pairs and, when ../shared/models exists, shared pairs with their examples/
# pairs. A change meant to change the output regenerates them:
#   tests/golden/golden.py build/app/metamorph --update
add_test(NAME Golden.OutputsAreByteIdentical
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden.py $<TARGET_FILE:metamorph>)
set_tests_properties(Golden.OutputsAreByteIdentical PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The layer order of src/ (no file includes a header of a layer above its own) and the
# file-size rule (over 500 lines only with a reason at the top): scripts/check_layers.
add_test(NAME Layers.NoFileIncludesALayerAboveIt
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/check_layers ${CMAKE_SOURCE_DIR})

# The long tests first: `ctest -j` starts tests in descending COST, which it learns from earlier
# runs (Testing/Temporary/CTestCostData.txt); a fresh build folder (CI's) has none, ran these in
# file order, last, and left a core idle at the end (suite 276 s from scratch against 253 s with
# the costs known, same tree). Seconds from a quiet 2-core run; only their order matters.
set(metamorph_long_tests
    VerifyMorph.RealPairsWithSharedTools 60 Viewer.PlaysAndPicksInChromium 58
    PaperTables.RunsOnTheRealPairs 45 Render.VideoGifAndContactSheet 32
    Gltf.BlenderImportsOneObjectPerFrame 23 VerifyMorph.HeadsWithThreeLoops 22
    Blender.ImportsFramesWithTheReportedCounts 21 Layout.TrueLandmarkPairsLayOut 18
    VerifyMorph.RealOpenHeadsWithNoFlags 17 Cli.InterruptedRunsLeaveNoPartialOutput 15
    Gltf.ThreeJsPlaysExactlyTheFrames 12 Gltf.WritesTheTestFiles 8 Golden.OutputsAreByteIdentical 7)
while(metamorph_long_tests)
  list(POP_FRONT metamorph_long_tests name seconds)
  if(TEST ${name})
    set_tests_properties(${name} PROPERTIES COST ${seconds})
  endif()
endwhile()
