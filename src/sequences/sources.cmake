# The sequences module: procedural humanoid sequences with known vertex correspondence.
target_sources(seqsim PRIVATE
  sequences/implicit_primitives.cpp
  sequences/level_set_mesher.cpp
  sequences/mesh_topology.cpp
  sequences/skeleton.cpp
  sequences/humanoid.cpp
  sequences/skinning.cpp
  sequences/motions.cpp
  sequences/synthetic_sequence.cpp
)
