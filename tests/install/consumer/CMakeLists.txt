# A separate project that uses an installed seqsim through find_package.
cmake_minimum_required(VERSION 3.22)
project(seqsim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(seqsim 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE seqsim::seqsim)
# Sources that include every installed header, one per module (written by install_test.sh): each
# must compile with what find_package(seqsim) provides.
if(SEQSIM_HEADER_SOURCES)
  add_library(installed_headers OBJECT ${SEQSIM_HEADER_SOURCES})
  target_link_libraries(installed_headers PRIVATE seqsim::seqsim)
  add_dependencies(consumer installed_headers)
endif()
