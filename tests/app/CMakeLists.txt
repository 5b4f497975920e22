seqsim_module_tests(app
  cli_test.cpp
  transitions_cli_test.cpp
  plot_test.cpp
  dictionary_cli_test.cpp
  template_cli_test.cpp
  bad_options_cli_test.cpp
)
