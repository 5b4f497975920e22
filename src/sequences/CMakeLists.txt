# sequences: procedural humanoid sequences with known vertex correspondence.
target_sources(seqsim PRIVATE
  humanoid.cpp
  implicit_primitives.cpp
  level_set_mesher.cpp
  mesh_topology.cpp
  motions.cpp
  skeleton.cpp
  skinning.cpp
  synthetic_sequence.cpp
)
