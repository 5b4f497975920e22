seqsim_module_tests(similarity
  manifold_ranking_test.cpp
)
