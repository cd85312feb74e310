add_executable(metamorph
  main.cpp
  commands/subcommand.cpp
  commands/morph_command.cpp
  commands/extract_command.cpp
  commands/view_command.cpp
  commands/pick_command.cpp
  commands/render_command.cpp
  commands/generate_command.cpp
  commands/nearest_command.cpp
  commands/match_command.cpp
  commands/eval_command.cpp
  serve.cpp
  browser_pages.cpp
  render.cpp
  contact_sheet.cpp)
target_include_directories(metamorph PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(metamorph PRIVATE metamorph_lib CLI11::CLI11 metamorph_warnings)
# The app's files at -O1: they parse options (CLI11's templates, most of their compile time) and
# call the library, which keeps -O3; -O1 takes about a third off their CPU in the build.
target_compile_options(metamorph PRIVATE -O1)
# One unity translation unit for the app's files (cmake/build_speed.cmake: 94 s of CPU as 15
# files, 17 s as one).
metamorph_unity_build(metamorph)
target_compile_definitions(metamorph PRIVATE METAMORPH_VERSION="${PROJECT_VERSION}"
                                            METAMORPH_SOURCE_TOOLS="${CMAKE_SOURCE_DIR}/tools")

# The browser player/picker page: three.js from viewer/node_modules (npm, installed by
# scripts/setup) bundled with the app into one self-contained HTML file beside the build.
find_program(NODE_EXECUTABLE node)
set(viewer_dir ${CMAKE_SOURCE_DIR}/viewer)
if(NODE_EXECUTABLE AND EXISTS ${viewer_dir}/node_modules/three/build/three.min.js)
  set(viewer_page ${CMAKE_BINARY_DIR}/viewer/metamorph-viewer.html)
  add_custom_command(
    OUTPUT ${viewer_page}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/viewer
    COMMAND ${NODE_EXECUTABLE} ${viewer_dir}/build.mjs ${viewer_page}
    DEPENDS ${viewer_dir}/build.mjs ${viewer_dir}/src/page.html ${viewer_dir}/src/app.js
            ${viewer_dir}/src/exact.js ${viewer_dir}/src/libm.js ${viewer_dir}/src/triangulation.js
            ${viewer_dir}/src/motion.js
            ${viewer_dir}/src/geomorph.js ${viewer_dir}/src/morph_file.js ${viewer_dir}/src/morph.js
            ${viewer_dir}/src/frame_worker.js
            ${viewer_dir}/node_modules/three/build/three.min.js
            ${viewer_dir}/node_modules/fzstd/esm/index.mjs
    COMMENT "Bundling the viewer page")
  add_custom_target(viewer_page ALL DEPENDS ${viewer_page})
else()
  message(STATUS "viewer page not built: needs node and npm packages in viewer/ (scripts/setup)")
endif()
