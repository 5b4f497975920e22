# output: the files of a run (frames.csv, matrices, run.json), of an evaluation, and the page of
# `seqsim view`.
target_sources(seqsim PRIVATE
  animation_export.cpp
  eval_outputs.cpp
  run_continuation.cpp
  run_features.cpp
  run_outputs.cpp
  view_page.cpp
)
