# Every find_package of the project, in this one file. All are Debian 12 packages (quickstart.sh
# lists them).
#   public, in libseqsim's interface (seqsimConfig.cmake finds them again): Eigen3, TBB
#   private to libseqsim (never in an installed header): OpenVDB, embree, OpenMesh, nlohmann_json,
#     nanoflann, hnswlib, Spectra, FFTW, CHOLMOD (optional), OpenMPI (optional)
#   the command line: Boost.Program_options
#   tests (SEQSIM_BUILD_TESTS): Catch2; benchmarks (SEQSIM_BUILD_BENCH): Google Benchmark and
#     CGAL, both optional
# The targets are linked in the top-level CMakeLists.txt (the library), src/app/ (the command
# line), tests/ and bench/.

# TBB first: OpenVDB's module directory carries its own FindTBB.
find_package(TBB CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)

# OpenVDB installs a find module (FindOpenVDB.cmake) in <libdir>/cmake/OpenVDB, not a config file;
# <libdir> is lib/<multiarch> on Debian (CMAKE_LIBRARY_ARCHITECTURE), lib or lib64 elsewhere.
set(seqsim_openvdb_module_dirs)
foreach(prefix IN LISTS CMAKE_PREFIX_PATH CMAKE_SYSTEM_PREFIX_PATH)
  if(CMAKE_LIBRARY_ARCHITECTURE)
    list(APPEND seqsim_openvdb_module_dirs ${prefix}/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB)
  endif()
  list(APPEND seqsim_openvdb_module_dirs ${prefix}/lib64/cmake/OpenVDB ${prefix}/lib/cmake/OpenVDB)
endforeach()
find_path(SEQSIM_OPENVDB_MODULE_DIR FindOpenVDB.cmake PATHS ${seqsim_openvdb_module_dirs} NO_DEFAULT_PATH
  DOC "Directory holding OpenVDB's FindOpenVDB.cmake")
if(NOT SEQSIM_OPENVDB_MODULE_DIR)
  message(FATAL_ERROR "FindOpenVDB.cmake not found under lib/cmake/OpenVDB of ${CMAKE_PREFIX_PATH} "
    "${CMAKE_SYSTEM_PREFIX_PATH} (Debian: libopenvdb-dev); set SEQSIM_OPENVDB_MODULE_DIR to the directory "
    "that holds it")
endif()
list(APPEND CMAKE_MODULE_PATH ${SEQSIM_OPENVDB_MODULE_DIR})
find_package(OpenVDB REQUIRED)

find_package(embree 3 REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)   # no version file: ask for none
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(Spectra 1.0 CONFIG REQUIRED)  # header-only
find_package(nanoflann CONFIG QUIET)
if(NOT TARGET nanoflann::nanoflann)
  # Debian's libnanoflann-dev ships only the header.
  find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
  add_library(nanoflann::nanoflann INTERFACE IMPORTED)
  target_include_directories(nanoflann::nanoflann INTERFACE ${NANOFLANN_INCLUDE_DIR})
endif()
# hnswlib (the approximate neighbour search): Debian's libhnswlib-dev, headers only.
find_path(HNSWLIB_INCLUDE_DIR hnswlib/hnswlib.h REQUIRED)
add_library(seqsim_hnswlib INTERFACE IMPORTED)
target_include_directories(seqsim_hnswlib SYSTEM INTERFACE ${HNSWLIB_INCLUDE_DIR})

# FFTW (the azimuthal rotation search) has pkg-config files only on Debian.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

# MPI (libopenmpi-dev) is optional: when found, `mpirun -np P seqsim ...` shares one run among P
# processes (run_sequence_distributed, docs/scaling.md); without it everything else is the same.
# Found, it is the target MPI::MPI_CXX.
if(SEQSIM_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    message(STATUS "MPI found: ${MPI_CXX_LIBRARIES} (mpirun -np P seqsim ...)")
  else()
    message(STATUS "MPI not found: seqsim runs as one process")
  endif()
endif()

# CHOLMOD (libsuitesparse-dev) is optional: when found, the eigen solver can factorise with
# CHOLMOD's supernodal LLT (Factorization::Cholmod). The default stays Eigen's SimplicialLDLT:
# the factorisation is under 2% of a solve and CHOLMOD measured no faster (see
# docs/descriptors-spectral.md). Found, it is the target seqsim::cholmod.
if(SEQSIM_WITH_CHOLMOD)
  find_path(SEQSIM_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(SEQSIM_CHOLMOD_LIBRARY cholmod)
  if(SEQSIM_CHOLMOD_INCLUDE_DIR AND SEQSIM_CHOLMOD_LIBRARY)
    message(STATUS "CHOLMOD found: ${SEQSIM_CHOLMOD_LIBRARY} (spectral eigen solves)")
    add_library(seqsim::cholmod INTERFACE IMPORTED)
    target_include_directories(seqsim::cholmod INTERFACE ${SEQSIM_CHOLMOD_INCLUDE_DIR})
    target_link_libraries(seqsim::cholmod INTERFACE ${SEQSIM_CHOLMOD_LIBRARY})
  else()
    message(STATUS "CHOLMOD not found: spectral eigen solves use Eigen's SimplicialLDLT")
  endif()
endif()

if(SEQSIM_BUILD_TESTS)
  find_package(Catch2 2 CONFIG REQUIRED)
endif()

if(SEQSIM_BUILD_BENCH)
  # Optional: without Google Benchmark seqsim_bench is not built, without CGAL (libcgal-dev,
  # header-only) the comparison with CGAL's shape diameter is not (bench/CMakeLists.txt).
  find_package(benchmark CONFIG QUIET)
  find_package(CGAL CONFIG QUIET)
endif()
