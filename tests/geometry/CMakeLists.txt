seqsim_module_tests(geometry
  primitives_test.cpp
  surface_sampler_test.cpp
)
