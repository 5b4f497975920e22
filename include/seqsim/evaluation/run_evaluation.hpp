#pragma once
/// \file
/// Evaluating a finished run directory (`seqsim eval`): ground truth from the frames' vertex
/// correspondence, ROC analysis of every descriptor's distance matrix against it, and, given a
/// class file, retrieval statistics. See docs/evaluation.md.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "seqsim/evaluation/groundtruth.hpp"
#include "seqsim/evaluation/retrieval.hpp"
#include "seqsim/evaluation/roc.hpp"
#include "seqsim/io/run_directory.hpp"
#include "seqsim/similarity/manifold_ranking.hpp"

namespace seqsim {

struct EvaluationOptions {
  /// Axis along which the character's height is measured on the first frame; unset: the run's
  /// own up axis (run.json "up_axis"), or y when the run does not record one.
  std::optional<Axis> up;
  /// Truly similar below this Hausdorff distance, in the meshes' units; overrides the ratio.
  std::optional<double> threshold;
  /// Otherwise the threshold is this fraction of the height (paper: 10 cm of 170 cm).
  double threshold_ratio = default_similarity_ratio;
  /// The source frames of a perturbed copy (`seqsim perturb SRC DST`): the ground truth comes
  /// from them instead of the run's own frames, each frame from the reference frame of the same
  /// file name without extension; the reference must hold as many frames as frames.csv lists.
  /// Empty: the run's frames.
  std::string reference_directory;
  /// A PSB .cla file whose model ids are matrix rows: adds retrieval statistics when set.
  std::string classes_path;
  /// When set, every descriptor is also evaluated on its efficient-manifold-ranking dissimilarity
  /// (similarity/manifold_ranking.hpp, computed from its distance matrix): entries "NAME+emr",
  /// their matrices written as NAME.emr.npy.
  std::optional<ManifoldRankingOptions> rerank;
  /// A --neighbors run (lists, no matrices) is evaluated on pairs: the ground truth of a seeded
  /// uniform sample of this many distinct pairs (all pairs when there are no more), on which
  /// every descriptor's ROC numbers are estimated with bootstrap confidence intervals, and of
  /// every listed pair, on which each descriptor's lists are scored (the fraction of listed
  /// neighbours that are truly similar).
  std::size_t sample_pairs = 100000;
  std::uint64_t sample_seed = 1;
  int bootstrap_resamples = 200;
  /// For a --neighbors run: descriptor d's distance of each pair of matrix rows, as its dense
  /// matrix would hold it (NaN where it could not describe a frame). The evaluation layer does
  /// not know the descriptors; the command line computes them from the feature tables.
  std::function<std::vector<double>(std::size_t d, const std::vector<std::pair<std::size_t, std::size_t>>& pairs)>
      pair_distances;
};

/// The run's frames that have a matrix row, in row order.
struct EvaluatedFrames {
  std::vector<std::string> paths;
  /// The meshes the ground truth is computed from, per row: the frames themselves (= paths), or
  /// with a reference directory its frames.
  std::vector<std::string> groundtruth_paths;
  std::vector<std::string> clips;  ///< per row; empty when frames.csv has no clip column
};

struct GroundTruthResult {
  bool available = false;
  std::string unavailable_reason;  ///< why not, when not available
  Eigen::MatrixXd hausdorff;       ///< N x N registered Hausdorff distances
  SimilarityMask truly_similar;    ///< hausdorff < threshold
  double height = 0.0;             ///< first frame's extent along the up axis
  double largest_extent = 0.0;     ///< first frame's largest bounding-box side
  double threshold = 0.0;
  bool threshold_absolute = false;  ///< given as --threshold rather than as a ratio
  std::size_t pairs = 0;            ///< i < j
  std::size_t truly_similar_pairs = 0;
  /// Fraction of truly similar pairs with the threshold ratio applied to the largest extent
  /// instead of the height (the protocol of the reference results); equal ratio, other length.
  double truly_similar_fraction_largest_extent = 0.0;
  /// A --neighbors run: the ground truth of sampled pairs and listed pairs only (hausdorff and
  /// truly_similar are then empty; truly_similar_pairs and the fractions are the sample's).
  bool sampled = false;
  bool exhaustive = false;          ///< the sample is every pair: the numbers are exact
  std::size_t sampled_pairs = 0;    ///< distinct pairs of the uniform sample
  std::size_t listed_pairs = 0;     ///< distinct pairs in some descriptor's lists
  std::size_t evaluated_pairs = 0;  ///< their union: the pairs whose ground truth was computed
};

/// How well a --neighbors run's lists find truly similar frames.
struct NeighborListScore {
  int k = 0;
  std::size_t listed = 0;         ///< (row, neighbour) entries, padding not counted
  std::size_t truly_similar = 0;  ///< of them, truly similar pairs
  double precision = 0.0;         ///< truly_similar / listed
  /// Of the truly similar pairs of the sample (all of them when it is exhaustive), the fraction
  /// that one of the two frames lists: how many of the transitions-to-be the lists keep.
  double recall = 0.0;
};

/// ROC numbers of one set of pairs: all frames, or the pairs within one clip.
struct GroupRoc {
  std::optional<std::string> clip;    ///< none for all pairs of the run
  std::optional<RocSummary> summary;  ///< none when the pairs lack similar or dissimilar ones
  std::size_t pairs = 0;  ///< pairs with a distance (missing ones not counted)
  std::size_t truly_similar_pairs = 0;
  std::size_t missing_pairs = 0;  ///< pairs left out: NaN, a frame the descriptor could not describe
};

struct DescriptorEvaluation {
  std::string name;
  std::string matrix_file;        ///< relative to the run directory
  /// A matrix the evaluation made (a re-ranked one) and writes as matrix_file; empty otherwise.
  Eigen::MatrixXd derived_matrix;
  /// Why the descriptor has no numbers (e.g. a re-ranking that cannot be computed); empty otherwise.
  std::string note;
  std::optional<RocCurve> curve;  ///< over all pairs, when defined
  std::vector<GroupRoc> groups;   ///< all pairs first, then one per clip when there are several
  std::optional<RetrievalStatistics> retrieval;
  /// A sampled evaluation (not exhaustive): intervals of the AUC and AP of groups.front().
  std::optional<RocConfidence> confidence;
  std::optional<NeighborListScore> neighbor_lists;  ///< a --neighbors run
};

struct EvaluationTimings {
  double read_seconds = 0.0;         ///< run files and meshes
  double groundtruth_seconds = 0.0;  ///< the registered Hausdorff matrix alone
  double roc_seconds = 0.0;
  double retrieval_seconds = 0.0;
  double rerank_seconds = 0.0;       ///< the EMR re-ranking of every matrix
  double total_seconds = 0.0;
};

struct RunEvaluation {
  std::string directory;
  EvaluationOptions options;  ///< as used: up always set
  EvaluatedFrames frames;
  GroundTruthResult groundtruth;
  std::optional<Classification> classification;
  std::vector<DescriptorEvaluation> descriptors;
  EvaluationTimings timings;
};

/// The frames of a run's matrix rows, in row order, with paths that work from any directory.
EvaluatedFrames evaluated_frames(const RunIndex& run);

/// Evaluates the run in \p directory. Ground truth that cannot be computed (frames without a
/// shared mesh, a single frame, unreadable meshes) throws, unless a class file is given: then
/// the reason is recorded and only retrieval statistics are computed.
/// \throw InputError for missing or malformed run files and meshes, OptionError for bad
/// options, NumericalError when the ground truth is degenerate (zero height).
RunEvaluation evaluate_run(const std::string& directory, const EvaluationOptions& options);

/// (Its files and table are written by output/eval_outputs.hpp.)

}  // namespace seqsim
