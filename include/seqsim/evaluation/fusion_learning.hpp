#pragma once
/// \file
/// Learning the weights of the fused distance (similarity/fusion.hpp) from runs with ground truth
/// (`seqsim learn-fusion`), and validating them leave-one-run-out. See docs/evaluation.md, "Fused
/// distance", for the method and the measured numbers.
///
/// The objective is robustness across runs: the worst margin, over the training runs, of the
/// fused AP against that run's best single candidate (AP as `seqsim eval` computes it, all pairs
/// i < j), plus 1e-3 of the mean AP to break ties. Candidates are the top_candidates descriptors
/// that score best alone under the same objective (a regulariser: a free choice among all 49
/// overfits a few training runs; docs/evaluation.md has the measurements). The search is greedy
/// forward selection: start from the best single candidate, add the candidate and relative
/// weight (2^(-4) .. 2^4 in steps of 2^(1/2), times the mean current weight) that raise the
/// objective most, while it rises by at least min_gain; then coordinate refinement of each
/// weight by factors 2^(+-1/2), 2^(+-1/4). Deterministic: ties go to the earlier candidate.

#include <string>
#include <vector>

#include "seqsim/evaluation/run_evaluation.hpp"
#include "seqsim/similarity/fusion.hpp"

namespace seqsim {

/// One run's candidate distances and ground truth, over its pairs i < j (row-major upper triangle).
struct FusionTrainingRun {
  std::string name;
  /// Each candidate's descriptor, metric and parameters (scale and weight unused here).
  std::vector<FusionComponent> candidates;
  /// Per candidate: one distance per pair; NaN where the descriptor could not measure the pair.
  std::vector<std::vector<double>> pair_distances;
  std::vector<char> truly_similar;  ///< per pair
};

struct FusionLearningOptions {
  std::size_t max_components = 4;
  /// Only the descriptors that score best alone under the objective may be components, this
  /// many; 0 = all candidates.
  std::size_t top_candidates = 5;
  double min_gain = 1e-3;  ///< stop adding when the objective rises by less
  /// Descriptors that may be components; empty = every descriptor all training runs share.
  std::vector<std::string> candidates;
};

/// The pairs i < j of a run directory's matrices with the ground truth `seqsim eval` computes
/// (registered Hausdorff distance below options' threshold), for every descriptor of the run
/// except `fused` itself. \throw InputError, NumericalError as evaluate_run does.
FusionTrainingRun read_fusion_training_run(const std::string& directory, const EvaluationOptions& options);

/// Weights and scales learned on \p runs; the scores of each run are recorded in the result.
/// \throw OptionError when the runs share no usable candidate, a candidate's metric or parameters
/// differ between runs, or a run has no truly similar or no dissimilar pair.
FusionWeights learn_fusion(const std::vector<FusionTrainingRun>& runs, const FusionLearningOptions& options);

/// For each run: learn on all the others, score it. \pre at least two runs.
std::vector<FusionRunScore> leave_one_run_out(const std::vector<FusionTrainingRun>& runs,
                                             const FusionLearningOptions& options);

/// Writes \p weights as a weights file (fusion_weights_json), atomically. \throw OutputError.
void write_fusion_weights(const std::string& path, const FusionWeights& weights);

/// Average precision of \p distances against \p truly_similar, leaving out NaN distances (the
/// learner itself counts a NaN as maximally distant instead: every candidate on the same pairs).
/// \throw NumericalError when no similar or no dissimilar pair remains.
double pair_average_precision(const std::vector<double>& distances, const std::vector<char>& truly_similar);

}  // namespace seqsim
