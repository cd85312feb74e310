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
option(METAMORPH_UNITY_BUILD "The tests and the app as unity builds (faster from scratch)" ON)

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

# 2. The fuzz build (METAMORPH_FUZZ; scripts/fuzz builds only the 7 harnesses): the library's
#    files that no harness links (the evaluation, the public API, the glb file, the
#    correspondence files: read off the harnesses' link maps) make a second library there, and
#    the harnesses link only the first, metamorph_fuzz_core, so scripts/fuzz does not compile
#    the rest under clang and the sanitizers (the evaluation's CGAL files alone took ~50 s of
#    CPU there). metamorph_lib links metamorph_fuzz_core, so everything else (scripts/sanitize's
#    tests) still links the whole library. A harness that comes to need one of these files
#    fails to link, which shows at once.
set(METAMORPH_FUZZ_UNLINKED_SOURCES
    "^(evaluation/.*|api/morph|frames/morph_glb|correspondence/correspondence_files)\\.cpp$")
# The fuzz core's slowest files to compile under clang + ASan (CGAL's repair and Delaunay
# templates: mesh_repair.cpp alone ~115 s of CPU), put last in its unity build (item 5).
set(METAMORPH_FUZZ_SLOW_SOURCES "^mesh/(generate|generate_genus|mesh_repair)\\.cpp$")

# metamorph_split_fuzz_core(): called in src/ after metamorph_lib is complete (the source file
# properties set there apply only to targets made in that folder).
function(metamorph_split_fuzz_core)
  if(NOT METAMORPH_FUZZ)
    return()
  endif()
  get_target_property(sources metamorph_lib SOURCES)
  set(core ${sources})
  list(FILTER core EXCLUDE REGEX "${METAMORPH_FUZZ_UNLINKED_SOURCES}")
  set(rest ${sources})
  list(FILTER rest INCLUDE REGEX "${METAMORPH_FUZZ_UNLINKED_SOURCES}")
  # Item 5: a unity build here, the slowest files last (make builds the units from the last
  # one down, so theirs start first rather than ending the build with one core idle).
  set(slow ${core})
  list(FILTER slow INCLUDE REGEX "${METAMORPH_FUZZ_SLOW_SOURCES}")
  list(FILTER core EXCLUDE REGEX "${METAMORPH_FUZZ_SLOW_SOURCES}")
  list(APPEND core ${slow})
  add_library(metamorph_fuzz_core STATIC ${core})
  metamorph_unity_build(metamorph_fuzz_core 8)
  # The same compile settings and dependencies as metamorph_lib, whatever they are.
  foreach(property INCLUDE_DIRECTORIES COMPILE_DEFINITIONS COMPILE_OPTIONS COMPILE_FEATURES
                   LINK_LIBRARIES POSITION_INDEPENDENT_CODE PRECOMPILE_HEADERS
                   INTERFACE_INCLUDE_DIRECTORIES INTERFACE_COMPILE_DEFINITIONS
                   INTERFACE_COMPILE_OPTIONS INTERFACE_COMPILE_FEATURES INTERFACE_LINK_LIBRARIES)
    get_target_property(value metamorph_lib ${property})
    if(value)
      set_property(TARGET metamorph_fuzz_core PROPERTY ${property} "${value}")
    endif()
  endforeach()
  set_property(TARGET metamorph_lib PROPERTY SOURCES ${rest})
  target_link_libraries(metamorph_lib PUBLIC metamorph_fuzz_core)
  get_target_property(pch metamorph_lib PRECOMPILE_HEADERS)
  if(pch)
    set_property(TARGET metamorph_lib PROPERTY PRECOMPILE_HEADERS)
    target_precompile_headers(metamorph_lib REUSE_FROM metamorph_fuzz_core)
  endif()
  install(TARGETS metamorph_fuzz_core EXPORT metamorphTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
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

# 5. The fuzz build's library (metamorph_fuzz_core, item 2) as a unity build, 8 files to a
#    unit: under clang + ASan + UBSan + coverage a library file's CPU time is mostly the
#    instrumentation and optimization of the same Eigen, CGAL and standard inline code its
#    neighbours instantiate again (the precompiled header only saves the parsing). Measured on
#    8 correspondence files, both ways with the precompiled header, same load: 193 s of CPU
#    apart, 135 s as one unit (-30 %). Not the plain gcc -O3 build: the same 8 files took
#    86.5 s apart and 82.0 s as one unit (-5 %), too little for what a unity build costs there
#    (its largest unit becomes the end of a 2-core build; a file added shifts the units).
#    8, not 16: the largest units are the critical path on 2 cores. The files that carry their
#    own compile settings (embedding.cpp's include folder, spectral_nearest.cpp's
#    -ffp-contract=off) are compiled alone. Its cost: names at file scope (anonymous
#    namespaces, statics) must differ between the library's files, since a unit's files share
#    one scope, and which files share a unit shifts as files are added, so a clash shows up in
#    the fuzz build (CI) when a file is added, as a compile error; -DMETAMORPH_UNITY_BUILD=OFF
#    compiles each file alone.
