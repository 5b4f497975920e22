# Spectral family (issue 7): cotangent Laplacian, curvature tensor, generalised eigen solver
# (shared with the template family), HKS / SIHKS / WKS / IWKS on the LBO and the KLBO, GMM
# Fisher and Super vectors, manifold ranking. Paths relative to src/; included by src/CMakeLists.txt.
target_sources(seqsim PRIVATE
  geometry/laplacian.cpp
  geometry/curvature.cpp
  geometry/eigen_solver.cpp
  descriptors/spectral_signatures.cpp
  descriptors/gaussian_mixture.cpp
  descriptors/spectral_descriptors.cpp
  similarity/manifold_ranking.cpp
)

find_package(Spectra 1.0 CONFIG REQUIRED)  # Debian libspectra-dev, header-only
target_link_libraries(seqsim PRIVATE Spectra::Spectra)

# CHOLMOD (Debian libsuitesparse-dev) is optional: when found, the eigen solver can factorise with
# CHOLMOD's supernodal LLT (Factorization::Cholmod). The default stays Eigen's SimplicialLDLT:
# the factorisation is under 2% of a solve and CHOLMOD measured no faster (see
# docs/descriptors-spectral.md).
option(SEQSIM_WITH_CHOLMOD "Use CHOLMOD for the spectral eigen solves when it is installed" ON)
if(SEQSIM_WITH_CHOLMOD)
  find_path(SEQSIM_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(SEQSIM_CHOLMOD_LIBRARY cholmod)
  if(SEQSIM_CHOLMOD_INCLUDE_DIR AND SEQSIM_CHOLMOD_LIBRARY)
    message(STATUS "CHOLMOD found: ${SEQSIM_CHOLMOD_LIBRARY} (spectral eigen solves)")
    target_include_directories(seqsim PRIVATE ${SEQSIM_CHOLMOD_INCLUDE_DIR})
    target_link_libraries(seqsim PRIVATE ${SEQSIM_CHOLMOD_LIBRARY})
    target_compile_definitions(seqsim PRIVATE SEQSIM_HAVE_CHOLMOD)
  else()
    message(STATUS "CHOLMOD not found: spectral eigen solves use Eigen's SimplicialLDLT")
  endif()
endif()
