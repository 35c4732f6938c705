cmake_minimum_required(VERSION 3.25)
project(zerog VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ZEROG_WERROR "Treat compiler warnings as errors" OFF)
option(ZEROG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ZEROG_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(ZEROG_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
# libFuzzer targets over the scene, sweep and --set parsers (tests/fuzz/, scripts/fuzz.sh);
# clang only. Every library is instrumented for the fuzzer, AddressSanitizer and UBSan.
option(ZEROG_FUZZ "Build the libFuzzer targets (clang)" OFF)
# The Python module `zerog` (python/, docs/python.md), built when pybind11 and the Python
# headers are found; without them the rest builds as before.
option(ZEROG_PYTHON "Build the Python module when pybind11 is found" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ZerogWarnings)
include(ZerogBullet)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)
# OpenMPI for batches across machines (zerog batch under mpirun); optional.
option(ZEROG_MPI "Build the MPI batch engine when MPI is found" ON)
if(ZEROG_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

# Eigen turns its plain-malloc path off under AddressSanitizer and pads every block by hand; KDL,
# built without the sanitizer, frees with plain free() what it allocates through the program's own
# copy of Eigen's aligned_malloc (the program's definition takes the library's place), and
# AddressSanitizer reports a bad free. glibc's and AddressSanitizer's malloc both align to 16
# bytes on x86-64, which is all Eigen needs here, so the instrumented builds keep the plain path.
if(ZEROG_SANITIZE OR ZEROG_FUZZ)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(ZEROG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ZEROG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ZEROG_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Bit-identical results across builds of the same source: no fused multiply-add contraction.
add_compile_options(-ffp-contract=off)

# Not in the sanitizer and fuzz builds: an instrumented module does not load into Debian's python3.
if(ZEROG_PYTHON AND NOT ZEROG_FUZZ AND NOT ZEROG_SANITIZE)
  # Debian's python3 unless one is named (-DPython3_EXECUTABLE=...): numpy and pytest come
  # from Debian packages (python3-numpy, python3-pytest), which only its python3 sees.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(pybind11_FOUND)
    # The module is a shared object that links the project's static libraries: they are
    # compiled position-independent (the executables already are, as PIE).
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "zerog: pybind11 or the Python 3 headers not found (Debian: pybind11-dev "
                   "python3-dev); the Python module is not built")
  endif()
endif()

add_subdirectory(core)
add_subdirectory(robot)
add_subdirectory(arm)
add_subdirectory(sim)
if(pybind11_FOUND)
  add_subdirectory(python)
endif()

if(ZEROG_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(ZEROG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ZEROG_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
