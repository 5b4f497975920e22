# The evaluation module: ground truth, ROC and retrieval statistics (seqsim eval).
target_sources(seqsim PRIVATE
  evaluation/rigid_registration.cpp
  evaluation/hausdorff.cpp
  evaluation/groundtruth.cpp
  evaluation/roc.cpp
  evaluation/retrieval.cpp
  evaluation/run_evaluation.cpp
)
