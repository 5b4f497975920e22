# pipeline: the flow graph (run_sequence) and the progress line.
target_sources(seqsim PRIVATE
  progress.cpp
  run.cpp
)
