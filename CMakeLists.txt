cmake_minimum_required(VERSION 3.25)
project(metamorph VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(METAMORPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(METAMORPH_BUILD_BENCH "Build the benchmark program" ON)
option(METAMORPH_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(METAMORPH_BUILD_PYTHON "Build the Python module (pybind11, python/)" ON)
option(METAMORPH_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang; implies METAMORPH_SANITIZE)"
       OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Linker choice and precompiled headers: CI's build time (the file says why).
include(cmake/build_speed.cmake)

# Warnings and language level are set per target through this interface library, never globally.
add_library(metamorph_warnings INTERFACE)
# GCC 12 also warns about designated initializers that leave fields out; options structs are
# meant to be written that way ({.pairs = ..., .threads = 2}), the rest keeping its defaults.
target_compile_options(metamorph_warnings INTERFACE -Wall -Wextra -Wshadow -Wpedantic
                                                    -Wno-missing-field-initializers)
target_compile_features(metamorph_warnings INTERFACE cxx_std_20)

# Sanitizers and fuzzing instrumentation, also per target through the same interface library
# (every metamorph target links it; a static library passes its link options on).
if(METAMORPH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "METAMORPH_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(METAMORPH_SANITIZE ON)
  # Coverage feedback for the fuzzer in every target; the harnesses add -fsanitize=fuzzer.
  target_compile_options(metamorph_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()
if(METAMORPH_SANITIZE)
  # Without UBSan's vptr check (dynamic-type checks of polymorphic objects: metamorph has almost
  # none, and it is the most expensive UBSan check to compile, ~20 % of the CGAL-heavy files'
  # build time under the sanitizers, which CI's 20 minutes cannot spare).
  set(sanitizers -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined
                 -fno-omit-frame-pointer)
  target_compile_options(metamorph_warnings INTERFACE ${sanitizers})
  target_link_options(metamorph_warnings INTERFACE ${sanitizers})
endif()

include(GNUInstallDirs)
add_subdirectory(src)
add_subdirectory(app)
# Not with the sanitizers: a Python interpreter does not load the ASan runtime.
if(METAMORPH_BUILD_PYTHON AND NOT METAMORPH_SANITIZE)
  add_subdirectory(python)
endif()

# cmake --install: the public headers (include/metamorph/), the library and a CMake package,
# so that find_package(metamorph) gives metamorph::metamorph (examples/cpp builds against it).
include(CMakePackageConfigHelpers)
install(DIRECTORY include/metamorph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS metamorph_lib metamorph_warnings EXPORT metamorphTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS metamorph RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(metamorph_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/metamorph)
install(EXPORT metamorphTargets NAMESPACE metamorph:: DESTINATION ${metamorph_cmake_dir})
configure_package_config_file(cmake/metamorphConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/metamorphConfig.cmake
                              INSTALL_DESTINATION ${metamorph_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/metamorphConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/metamorphConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/metamorphConfigVersion.cmake
        DESTINATION ${metamorph_cmake_dir})

if(METAMORPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(METAMORPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(METAMORPH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
