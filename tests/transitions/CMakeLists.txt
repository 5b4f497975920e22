seqsim_module_tests(transitions
  transition_search_test.cpp
  motion_graph_test.cpp
  floor_alignment_test.cpp
)
