# All dependencies are Debian 12 packages (see .ci/install-deps).
# TBB first: OpenVDB's module directory carries its own FindTBB.
find_package(TBB CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)   # no version file: ask for none
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(nanoflann CONFIG QUIET)
if(NOT TARGET nanoflann::nanoflann)
  # Debian's libnanoflann-dev ships only the header.
  find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
  add_library(nanoflann::nanoflann INTERFACE IMPORTED)
  target_include_directories(nanoflann::nanoflann INTERFACE ${NANOFLANN_INCLUDE_DIR})
endif()
