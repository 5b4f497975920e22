# Spectral family (issue 7): the shared operator and eigen solver (geometry), the signatures, the
# GMM encodings, the descriptors and manifold ranking (similarity).
list(APPEND descriptor_test_files
  ../geometry/laplacian_test.cpp
  ../geometry/curvature_test.cpp
  ../geometry/eigen_solver_test.cpp
  spectral_signature_test.cpp
  gaussian_mixture_test.cpp
  spectral_descriptor_test.cpp
  ../similarity/manifold_ranking_test.cpp
)
