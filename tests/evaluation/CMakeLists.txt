seqsim_module_tests(evaluation
  rigid_registration_test.cpp
  hausdorff_test.cpp
  groundtruth_test.cpp
  roc_test.cpp
  retrieval_test.cpp
  eval_command_test.cpp
)
