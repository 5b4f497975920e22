# output: the files of a run (frames.csv, matrices, run.json) and of an evaluation.
target_sources(seqsim PRIVATE
  eval_outputs.cpp
  run_outputs.cpp
)
