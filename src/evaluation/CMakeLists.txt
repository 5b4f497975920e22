# evaluation: ground truth (rigid registration, Hausdorff), ROC and retrieval statistics, learning
# the fused distance's weights.
target_sources(seqsim PRIVATE
  fusion_learning.cpp
  groundtruth.cpp
  hausdorff.cpp
  retrieval.cpp
  rigid_registration.cpp
  roc.cpp
  run_evaluation.cpp
)
