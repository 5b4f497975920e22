# similarity: metrics between descriptor vectors, efficient manifold ranking.
target_sources(seqsim PRIVATE
  manifold_ranking.cpp
  metrics.cpp
)
