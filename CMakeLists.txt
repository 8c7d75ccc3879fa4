cmake_minimum_required(VERSION 3.25)
project(talus VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TALUS_BUILD_TESTS "Build the test suite" ON)
option(TALUS_BUILD_BENCH "Build the benchmarks" ON)
option(TALUS_FUZZ "Build the fuzz targets as libFuzzer programs (clang)" OFF)

find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(ZLIB REQUIRED)

# MPI, for one run split over ranks (core/comm.hpp): AUTO builds with it when CMake finds it
# (tools/install-deps.sh installs Debian's Open MPI), ON requires it, OFF leaves it out.
set(TALUS_MPI "AUTO" CACHE STRING "Build with MPI: AUTO, ON or OFF")
set(TALUS_WITH_MPI OFF)
if(TALUS_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS CXX)
  set(TALUS_WITH_MPI ON)
elseif(TALUS_MPI STREQUAL "AUTO")
  find_package(MPI COMPONENTS CXX)
  set(TALUS_WITH_MPI ${MPI_CXX_FOUND})
endif()
message(STATUS "Talus with MPI: ${TALUS_WITH_MPI}")

# Floating point, everywhere: no fused multiply-add contraction, so that the vector clones of
# the contact law (core/vector_clones.hpp) give the same bits as the baseline build and a run
# gives the same numbers on any x86-64; and no errno from sqrt, which nothing reads and which
# would keep the compiler from vectorising it.
add_compile_options(-ffp-contract=off -fno-math-errno)

# Warnings are errors in our own code only; third-party headers come in as SYSTEM.
# -Wno-restrict: GCC 12 reports false overlaps inside libstdc++'s string concatenation
# (GCC bug 105651). -Wno-psabi: the 256-bit lanes of core/vec3_quads.hpp pass between inline
# functions in one translation unit, never across a library's interface, whose ABI is what
# the warning is about.
set(TALUS_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wshadow -Wconversion -Wno-sign-conversion
                   -Wno-psabi)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND TALUS_WARNINGS -Wno-restrict)
endif()

add_subdirectory(src)
add_subdirectory(app)

if(TALUS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TALUS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(fuzz)
