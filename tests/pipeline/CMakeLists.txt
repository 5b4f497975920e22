seqsim_module_tests(pipeline
  nearest_neighbors_test.cpp
  run_test.cpp
)
