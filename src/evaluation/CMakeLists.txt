# evaluation: ground truth (rigid registration, Hausdorff), ROC and retrieval statistics.
target_sources(seqsim PRIVATE
  groundtruth.cpp
  hausdorff.cpp
  retrieval.cpp
  rigid_registration.cpp
  roc.cpp
  run_evaluation.cpp
)
