cmake_minimum_required(VERSION 3.22)
project(seqsim VERSION 0.1.0 DESCRIPTION "Shape similarity in 3D mesh sequences" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build libseqsim as a shared library" ON)
option(SEQSIM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SEQSIM_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(SEQSIM_WITH_MPI "Share a run among the processes of an MPI job when MPI is installed" ON)
option(SEQSIM_WITH_CHOLMOD "Use CHOLMOD for the spectral eigen solves when it is installed" ON)
set(SEQSIM_SANITIZE "" CACHE STRING "Sanitizers for our targets, e.g. address,undefined")
# The build machine's vector units by default (AVX2/AVX-512 and FMA speed up Eigen's
# products, which the spectral and GMM steps are made of): such a binary may not run on an older
# CPU, and its results can differ from a portable build's in the last bits (fused multiply-add).
set(SEQSIM_ARCH "native" CACHE STRING
  "Instruction set our targets are compiled for (-march=VALUE), e.g. native or x86-64-v3; empty = the compiler's portable default")

include(GNUInstallDirs)
include(cmake/SeqsimDependencies.cmake)

# The library: every module's sources (src/<module>/CMakeLists.txt). Public headers are in
# include/ and installed; private ones are next to their sources in src/<module>/, included as
# "<module>/x.hpp". Eigen and TBB appear in public headers; every other dependency is private and
# stays out of the installed headers and config.
add_library(seqsim)
add_library(seqsim::seqsim ALIAS seqsim)
target_include_directories(seqsim
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(seqsim
  PUBLIC Eigen3::Eigen TBB::tbb
  PRIVATE OpenVDB::openvdb embree OpenMeshCore OpenMeshTools nlohmann_json::nlohmann_json nanoflann::nanoflann seqsim_hnswlib
          Spectra::Spectra PkgConfig::FFTW3)
if(MPI_CXX_FOUND)
  target_link_libraries(seqsim PRIVATE MPI::MPI_CXX)
  target_compile_definitions(seqsim PRIVATE SEQSIM_HAVE_MPI)
endif()
if(TARGET seqsim::cholmod)
  target_link_libraries(seqsim PRIVATE seqsim::cholmod)
  target_compile_definitions(seqsim PRIVATE SEQSIM_HAVE_CHOLMOD)
endif()
set_target_properties(seqsim PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  INSTALL_RPATH "$ORIGIN")
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/seqsim/version.hpp @ONLY)
include(cmake/SeqsimWarnings.cmake)
seqsim_target_defaults(seqsim)

add_subdirectory(src)

# The Python package (python/, docs/python.md), on by default where pybind11 is found. The
# interpreter is Debian's /usr/bin/python3 when there is one (python3-numpy serves it; another
# python3 may come first on PATH); -DPython_EXECUTABLE=... picks another.
if(EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the bindings are built for")
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
option(SEQSIM_BUILD_PYTHON "Build the Python package seqsim (pybind11)" ${pybind11_FOUND})
if(SEQSIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(SEQSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SEQSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/SeqsimInstall.cmake)
