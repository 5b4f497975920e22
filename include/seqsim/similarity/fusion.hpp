#pragma once
/// \file
/// A fused distance: a weighted sum of other descriptors' distances, each divided by a fixed
/// scale, d(i, j) = sum_k w_k d_k(i, j) / s_k, with weights and scales learned from ground truth
/// (evaluation/fusion_learning.hpp) and kept in a weights file (docs/evaluation.md, "Fused
/// distance"). The scales are fixed numbers from the training runs, not statistics of the run
/// being measured, so a pair's fused distance depends on its two frames alone (as every other
/// descriptor's does) and nothing of a scored run, its ground truth least of all, leaks into it.

#include <string>
#include <utility>
#include <vector>

#include "seqsim/similarity/metrics.hpp"

namespace seqsim {

/// One descriptor of the fused distance, as it was computed in the training runs.
struct FusionComponent {
  std::string descriptor;  ///< registered descriptor name
  Metric metric = Metric::L2;
  /// Parameter values in their command-line text form (Descriptor::set_parameter); the ones not
  /// listed keep their defaults.
  std::vector<std::pair<std::string, std::string>> parameters;
  double scale = 1.0;   ///< s_k > 0: the geometric mean over the training runs of each run's median pair distance
  double weight = 0.0;  ///< w_k >= 0; the weights of a file sum to 1
};

/// How one run scored in training or in leave-one-run-out validation.
struct FusionRunScore {
  std::string run;  ///< the run's name (its directory's name)
  double fused_average_precision = 0.0;
  std::string best_single_descriptor;  ///< the best component candidate on this run alone
  double best_single_average_precision = 0.0;
  /// Leave-one-run-out only: the components learned without this run, and the single candidate
  /// one would pick without this run's ground truth (best mean AP on the others) with its AP here.
  std::vector<std::pair<std::string, double>> weights;
  std::string training_choice_descriptor;
  double training_choice_average_precision = 0.0;
};

/// The contents of a weights file.
struct FusionWeights {
  std::vector<FusionComponent> components;
  /// Where the weights came from, for the record.
  std::vector<std::string> training_runs;
  double training_mean_average_precision = 0.0;
  std::vector<FusionRunScore> training_scores;       ///< per training run, with the learned weights
  std::vector<FusionRunScore> leave_one_run_out;     ///< when validated so; empty otherwise
};

/// sum_k w_k d_k / s_k of one pair's component distances (in component order). \pre same size.
double fused_distance(const FusionWeights& weights, const std::vector<double>& component_distances);

/// Checks the rules of a weights file: at least one component, none listed twice or named
/// fused, positive finite scales, non-negative finite weights summing to 1 (within 1e-6).
/// \throw InputError naming \p source.
void validate_fusion_weights(const FusionWeights& weights, const std::string& source);

/// Reads a weights file (`seqsim learn-fusion` writes them; evaluation/fusion_learning.hpp).
/// \throw InputError naming the file and what is wrong.
FusionWeights read_fusion_weights(const std::string& path);
/// Parses the text of a weights file; \p source names it in errors. \throw InputError.
FusionWeights parse_fusion_weights(const std::string& text, const std::string& source);

/// The JSON text of a weights file (components, then the training record).
std::string fusion_weights_json(const FusionWeights& weights);

/// The weights seqsim ships (learned on the shared captures; see docs/evaluation.md).
const FusionWeights& default_fusion_weights();

}  // namespace seqsim
