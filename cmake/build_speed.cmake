# Build-time levers: CI (scripts/test: the Release build, the suite, the sanitized fuzz build)
# has 20 minutes on 2 cores and most of them were compile and link time (docs/reliability.md,
# "CI budget", has the measurements). None of these changes what the code computes: the golden
# hashes (ctest -R Golden) pin the outputs byte for byte.
#
# 1. A precompiled header for the library (target_precompile_headers): Eigen and the standard
#    headers nearly every file includes. Parsing them was about a third of a small library
#    file's compile time (-O3). The sources still include what they use: the headers are only
#    force-included first, and -DMETAMORPH_PCH=OFF builds without them. Its cost: with the
#    Makefile generator every library file's flags name the header, so adding or removing a
#    library file recompiles the whole library (not only the new file); a build folder for
#    day-to-day work on src/ may want -DMETAMORPH_PCH=OFF. Not for the tests and
#    the app: as unity builds (3. below) they parse the headers a few times only, and the header
#    (GoogleTest, Eigen, nlohmann-json: 10 s of CPU to compile) saved less than it cost.
#    Not taken: a faster linker (mold, lld). Links took 0.1-0.2 s of CPU each with GNU ld
#    (the static library's members are pulled in as needed; the Python module's LTO link, 8 s,
#    is pybind11's own), about 8 s in all of CI.
option(METAMORPH_PCH "A precompiled header for the library (faster builds)" ON)
option(METAMORPH_UNITY_BUILD "The library, the tests, the app and the bench programs as unity builds (faster from scratch; OFF for day-to-day work on one file)" ON)

# The headers of the library's precompiled header: those most of its files include (counted
# over src/), and Eigen's Core, which metamorph/triangle_mesh.h brings into nearly every file.
set(METAMORPH_PCH_HEADERS
    <algorithm> <array> <cmath> <cstdint> <filesystem> <functional> <limits> <map> <memory>
    <numeric> <optional> <string> <unordered_map> <vector> <Eigen/Core> <Eigen/Geometry>)

# metamorph_pch(TARGET HEADERS...): TARGET's precompiled header (nothing with METAMORPH_PCH off).
function(metamorph_pch target)
  if(METAMORPH_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# 2. The fuzz build (METAMORPH_FUZZ; scripts/fuzz builds only the harnesses) splits the library
#    by what its harnesses link (read off their link maps), so scripts/fuzz compiles under clang
#    and the sanitizers only what it runs:
#    - metamorph_fuzz_readers: the files the six harnesses of the readers of user files link
#      (mesh files, pairs/layout/priority files, the morph file and its replay): core/, io/,
#      transform/, the frame path, input_mesh and its repair. 42 of the library's 134 files,
#      a quarter of its compile time; what CI's fuzz stage builds (scripts/fuzz --readers).
#    - metamorph_fuzz_core: the rest of what the pipeline harness links (layout, embedding,
#      correspondence, ...); it links metamorph_fuzz_readers.
#    - metamorph_lib: the files no harness links (the evaluation, the public API, the glb file,
#      the correspondence files: the evaluation's CGAL files alone took ~50 s of CPU there); it
#      links metamorph_fuzz_core, so everything else (scripts/sanitize's tests) still links the
#      whole library.
#    A harness that comes to need a file of a library it does not link fails to link, which
#    shows at once (CI builds the readers' harnesses).
set(METAMORPH_FUZZ_READER_SOURCES
    "^(core/.*|io/.*|transform/.*|mesh/(mesh_repair|mesh_topology|polygon_triangulation)|pipeline/input_mesh|priority/priority_control|frames/(arap_carrier|edit_groups|fold_relaxation|frame_builder|geomorph|morph_file|morph_replay_check|overlay_glide|overlay_glide_limit|overlay_swap|second_pass_edge_swap|shape_trajectories|trajectory_ends))\\.cpp$")
set(METAMORPH_FUZZ_UNLINKED_SOURCES
    "^(evaluation/.*|api/morph|frames/morph_glb|correspondence/correspondence_files)\\.cpp$")

# metamorph_fuzz_library(NAME SOURCES...): a static library of SOURCES with metamorph_lib's
# compile settings and dependencies, whatever they are, as a unity build like metamorph_lib's
# (item 5).
function(metamorph_fuzz_library name)
  add_library(${name} STATIC ${ARGN})
  metamorph_library_unity_build(${name})
  foreach(property INCLUDE_DIRECTORIES COMPILE_DEFINITIONS COMPILE_OPTIONS COMPILE_FEATURES
                   LINK_LIBRARIES POSITION_INDEPENDENT_CODE
                   INTERFACE_INCLUDE_DIRECTORIES INTERFACE_COMPILE_DEFINITIONS
                   INTERFACE_COMPILE_OPTIONS INTERFACE_COMPILE_FEATURES INTERFACE_LINK_LIBRARIES)
    get_target_property(value metamorph_lib ${property})
    if(value)
      set_property(TARGET ${name} PROPERTY ${property} "${value}")
    endif()
  endforeach()
  install(TARGETS ${name} EXPORT metamorphTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# metamorph_split_fuzz_libraries(): called in src/ after metamorph_lib is complete (the source
# file properties set there apply only to targets made in that folder).
function(metamorph_split_fuzz_libraries)
  if(NOT METAMORPH_FUZZ)
    return()
  endif()
  get_target_property(sources metamorph_lib SOURCES)
  set(readers ${sources})
  list(FILTER readers INCLUDE REGEX "${METAMORPH_FUZZ_READER_SOURCES}")
  set(core ${sources})
  list(FILTER core EXCLUDE REGEX "${METAMORPH_FUZZ_READER_SOURCES}")
  list(FILTER core EXCLUDE REGEX "${METAMORPH_FUZZ_UNLINKED_SOURCES}")
  set(rest ${sources})
  list(FILTER rest INCLUDE REGEX "${METAMORPH_FUZZ_UNLINKED_SOURCES}")
  metamorph_fuzz_library(metamorph_fuzz_readers ${readers})
  metamorph_fuzz_library(metamorph_fuzz_core ${core})
  target_link_libraries(metamorph_fuzz_core PUBLIC metamorph_fuzz_readers)
  set_property(TARGET metamorph_lib PROPERTY SOURCES ${rest})
  target_link_libraries(metamorph_lib PUBLIC metamorph_fuzz_core)
  # One precompiled header for the three (the readers' library is built first).
  get_target_property(pch metamorph_lib PRECOMPILE_HEADERS)
  if(pch)
    set_property(TARGET metamorph_fuzz_readers PROPERTY PRECOMPILE_HEADERS "${pch}")
    set_property(TARGET metamorph_lib PROPERTY PRECOMPILE_HEADERS)
    target_precompile_headers(metamorph_fuzz_core REUSE_FROM metamorph_fuzz_readers)
    target_precompile_headers(metamorph_lib REUSE_FROM metamorph_fuzz_readers)
  endif()
endfunction()

# 3. The tests: one program (tests/metamorph_tests) compiled as a unity build, the test files
#    included 16 to a translation unit. Separately, each of the 31 files spent most of its
#    compile time instantiating and emitting the same GoogleTest, Eigen and metamorph inline code
#    and was then linked with the whole library; 31 files in one unit took 48 s of CPU, in two
#    units of 16 and 15 files 55 s (both cores busy), against ~200 s as 31 programs. Working on
#    one test file: -DMETAMORPH_UNITY_BUILD=OFF compiles each file alone (same program).
#    The app's 15 files likewise (-O1 like the tests; 94 s of CPU apart, 17 s as one unit).
#    The fuzz build's library likewise, 8 files to a unit (5. below).
# metamorph_unity_build(TARGET [BATCH_SIZE]): TARGET as a unity build (default 16 files a unit).
function(metamorph_unity_build target)
  set(batch_size 16)
  if(ARGC GREATER 1)
    set(batch_size ${ARGV1})
  endif()
  if(METAMORPH_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch_size})
  endif()
endfunction()

# 4. ccache, where it is installed (scripts/setup installs it): a rebuild, or a second checkout
#    of the same sources (a git worktree beside this one), compiles only what changed. The
#    compiler's output is the same; CCACHE_BASEDIR (the folder above the checkout) makes the
#    paths on the command line relative, so two checkouts share the cache's entries, and the
#    sloppiness lets the precompiled header (1.) be cached. -DMETAMORPH_CCACHE=OFF turns it off.
#    Measured: a second worktree's build took ~1 minute of CPU instead of ~11 with the PCH off;
#    with the PCH on, a reconfigure that regenerates the .gch (a library file added) made every
#    library file miss (a .gch is not byte-reproducible), so worktrees and day-to-day builds
#    want -DMETAMORPH_PCH=OFF. CI builds once from scratch and gains nothing from either.
option(METAMORPH_CCACHE "Compile through ccache where it is installed" ON)
find_program(METAMORPH_CCACHE_PROGRAM ccache)
if(METAMORPH_CCACHE AND METAMORPH_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  get_filename_component(metamorph_checkout_parent "${CMAKE_SOURCE_DIR}" DIRECTORY)
  set(CMAKE_CXX_COMPILER_LAUNCHER
      ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${metamorph_checkout_parent}
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      ${METAMORPH_CCACHE_PROGRAM})
endif()

# 5. The library as a unity build, 8 files to a unit (metamorph_lib, and the fuzz build's three
#    libraries, item 2): a library file's CPU time is mostly the instantiation and optimization
#    (and under clang + ASan + UBSan + coverage the instrumentation) of the same Eigen, CGAL and
#    standard inline code its neighbours instantiate again; the precompiled header only saves
#    the parsing. Measured on 8 correspondence files, both ways with the precompiled header,
#    same load: clang + sanitizers 193 s of CPU apart, 135 s as one unit (-30 %); gcc -O3 86.5
#    s apart, 82.0 s as one unit (-5 %), but the whole library with gcc -O3 897 s apart and 614 s
#    in units (-32 %; its CGAL and Eigen files gain most: docs/reliability.md, "Under 20 minutes
#    again"). 8, not 16: the largest units are the critical path on 2 cores. The
#    slowest files (METAMORPH_SLOW_SOURCES) go last: make builds the units from the last one
#    down, so theirs start first rather than ending the build with one core idle.
#    spectral_nearest.cpp (its own -ffp-contract=off) is compiled alone. Its cost: names at file
#    scope (anonymous namespaces, statics) must differ between the library's files, since a
#    unit's files share one scope, and which files share a unit shifts as files are added, so a
#    clash shows up when a file is added, as a compile error; -DMETAMORPH_UNITY_BUILD=OFF
#    compiles each file alone.
# The slowest files to compile (CGAL's repair and Delaunay templates: mesh_repair.cpp alone 75 s
# of CPU with gcc -O3, ~115 s under clang + ASan).
set(METAMORPH_SLOW_SOURCES "^mesh/(generate|generate_genus|mesh_repair)\\.cpp$")
# metamorph_library_unity_build(TARGET): TARGET's sources, the slowest last, as a unity build.
function(metamorph_library_unity_build target)
  get_target_property(sources ${target} SOURCES)
  set(slow ${sources})
  list(FILTER slow INCLUDE REGEX "${METAMORPH_SLOW_SOURCES}")
  list(FILTER sources EXCLUDE REGEX "${METAMORPH_SLOW_SOURCES}")
  set_property(TARGET ${target} PROPERTY SOURCES ${sources} ${slow})
  metamorph_unity_build(${target} 8)
endfunction()
