seqsim_module_tests(io
  mesh_reader_test.cpp
  ply_reader_test.cpp
  malformed_input_test.cpp
  frame_list_test.cpp
  npy_test.cpp
  csv_table_test.cpp
)
