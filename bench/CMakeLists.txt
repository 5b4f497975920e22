# Benchmarks: Google Benchmark fixtures for the hot pieces, a whole-run script (whole_run.sh), and
# a comparison of the shape diameter with CGAL's. Both packages are optional and looked for in
# cmake/SeqsimDependencies.cmake.
if(benchmark_FOUND)
  add_executable(seqsim_bench
    descriptor_bench.cpp
    obj_parse_bench.cpp
    pose_oblivious_bench.cpp
    spectral_bench.cpp
    template_bench.cpp
    volume_bench.cpp
  )
  target_link_libraries(seqsim_bench PRIVATE seqsim benchmark::benchmark_main)
  seqsim_target_defaults(seqsim_bench)
else()
  message(STATUS "Google Benchmark not found: seqsim_bench is not built")
endif()

# The nearest-neighbour search against all pairs, on the features of finished runs.
add_executable(seqsim_neighbors_bench neighbors_bench.cpp)
target_link_libraries(seqsim_neighbors_bench PRIVATE seqsim TBB::tbb)
seqsim_target_defaults(seqsim_neighbors_bench)

# Recall of a finished approximate --neighbors run, estimated on sampled rows (any size of table).
add_executable(seqsim_sampled_recall sampled_recall.cpp)
target_link_libraries(seqsim_sampled_recall PRIVATE seqsim TBB::tbb)
seqsim_target_defaults(seqsim_sampled_recall)

# Shape diameter against CGAL's (Surface_mesh_segmentation sdf_values; Debian libcgal-dev,
# header-only): built only when CGAL is found, never required.
if(CGAL_FOUND)
  add_executable(seqsim_cgal_sdf_compare pose_oblivious_cgal_compare.cpp)
  target_link_libraries(seqsim_cgal_sdf_compare PRIVATE seqsim CGAL::CGAL TBB::tbb)
  seqsim_target_defaults(seqsim_cgal_sdf_compare)
  message(STATUS "CGAL ${CGAL_VERSION} found: building seqsim_cgal_sdf_compare")
else()
  message(STATUS "CGAL not found: seqsim_cgal_sdf_compare (shape diameter vs CGAL) is not built")
endif()
