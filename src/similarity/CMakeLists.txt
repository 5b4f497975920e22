# similarity: metrics between descriptor vectors, efficient manifold ranking, the fused distance.
target_sources(seqsim PRIVATE
  fusion.cpp
  manifold_ranking.cpp
  metrics.cpp
)

# The shipped fusion weights, built into the library (default_fusion_weights()).
include(${PROJECT_SOURCE_DIR}/cmake/SeqsimEmbedFiles.cmake)
seqsim_embed_text(seqsim ${CMAKE_CURRENT_SOURCE_DIR}/default_fusion_weights.json
  ${PROJECT_BINARY_DIR}/generated/default_fusion_weights.cpp default_fusion_weights)
