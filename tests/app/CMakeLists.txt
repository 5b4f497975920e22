seqsim_module_tests(app
  cli_test.cpp
)
