seqsim_module_tests(similarity
  fusion_test.cpp
  manifold_ranking_test.cpp
)
