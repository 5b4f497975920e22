seqsim_module_tests(io
  mesh_reader_test.cpp
)
