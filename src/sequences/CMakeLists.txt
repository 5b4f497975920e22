# sequences: procedural humanoid sequences with known vertex correspondence.
target_sources(seqsim PRIVATE
  body_file.cpp
  definition_lines.cpp
  expression.cpp
  humanoid.cpp
  implicit_primitives.cpp
  level_set_mesher.cpp
  mesh_topology.cpp
  motion_file.cpp
  perturbation.cpp
  motions.cpp
  sequence_files.cpp
  skeleton.cpp
  skinning.cpp
  synthetic_sequence.cpp
)

# The built-in definitions of sequences/ (top level), built into the library so the program needs
# no data directory, from the build tree or installed. Listed, not globbed: the order here is the
# order `seqsim generate --list` shows.
include(${PROJECT_SOURCE_DIR}/cmake/SeqsimEmbedFiles.cmake)
seqsim_embed_files(seqsim ${PROJECT_SOURCE_DIR}/sequences ${PROJECT_BINARY_DIR}/generated/embedded_sequence_files.cpp
  motions/run-circle.motion
  motions/dance.motion
  motions/sprint.motion
  motions/walk.motion
  motions/jump.motion
  bodies/default.body
  bodies/stocky.body
  bodies/slender.body
)
