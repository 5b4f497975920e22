# app: the seqsim executable, a thin main over the library (command_line.hpp, commands.hpp and
# transition_options.hpp are its own).
add_executable(seqsim_cli
  animation_export.cpp
  eval_command.cpp
  export_command.cpp
  generate_command.cpp
  learn_fusion_command.cpp
  main.cpp
  perturb_command.cpp
  plot_command.cpp
  run_command.cpp
  transition_options.cpp
  static_server.cpp
  transitions_command.cpp
  view_command.cpp
)
target_compile_definitions(seqsim_cli PRIVATE SEQSIM_SOURCE_VIZ_DIR="${PROJECT_SOURCE_DIR}/viz")
set_target_properties(seqsim_cli PROPERTIES OUTPUT_NAME seqsim RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(seqsim_cli PRIVATE seqsim Boost::program_options)
seqsim_target_defaults(seqsim_cli)
