# A separate project that uses an installed seqsim through find_package.
cmake_minimum_required(VERSION 3.22)
project(seqsim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(seqsim 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE seqsim::seqsim)
