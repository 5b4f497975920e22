# pipeline: the flow graph (run_sequence), the nearest-neighbour search and the progress line.
target_sources(seqsim PRIVATE
  nearest_neighbors.cpp
  progress.cpp
  run.cpp
)
