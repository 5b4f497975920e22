# A separate project that uses an installed seqsim through find_package.
cmake_minimum_required(VERSION 3.22)
project(seqsim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(seqsim 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE seqsim::seqsim)
# One source including every installed header (written by install_test.sh): each must compile
# with what find_package(seqsim) provides, and all of them together.
if(SEQSIM_ALL_HEADERS)
  add_library(all_headers OBJECT ${SEQSIM_ALL_HEADERS})
  target_link_libraries(all_headers PRIVATE seqsim::seqsim)
  add_dependencies(consumer all_headers)
endif()
