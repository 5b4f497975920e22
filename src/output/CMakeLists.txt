# output: the files of a run (frames.csv, matrices, run.json) and of an evaluation.
target_sources(seqsim PRIVATE
  animation_export.cpp
  eval_outputs.cpp
  run_continuation.cpp
  run_features.cpp
  run_outputs.cpp
)
