# Benchmarks: Google Benchmark fixtures for the hot pieces, and a whole-run script.
find_package(benchmark CONFIG QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: bench/ is not built")
  return()
endif()
add_executable(seqsim_bench obj_parse_bench.cpp descriptor_bench.cpp pose_oblivious_bench.cpp spectral_bench.cpp
                            volume_bench.cpp template_bench.cpp)
target_link_libraries(seqsim_bench PRIVATE seqsim benchmark::benchmark_main)
seqsim_target_defaults(seqsim_bench)
