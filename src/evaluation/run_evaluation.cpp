#include "seqsim/evaluation/run_evaluation.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iterator>
#include <map>
#include <numeric>
#include <unordered_set>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/io/frame_list.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/io/run_directory.hpp"

namespace seqsim {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }


/// Reads every mesh in parallel; the first failure in frame order is the one reported.
std::vector<TriangleSoup> read_meshes(const std::vector<std::string>& paths) {
  std::vector<TriangleSoup> meshes(paths.size());
  std::vector<std::exception_ptr> failures(paths.size());
  tbb::parallel_for(std::size_t{0}, paths.size(), [&](std::size_t k) {
    try {
      meshes[k] = read_mesh(paths[k]).mesh;
    } catch (...) {
      failures[k] = std::current_exception();
    }
  });
  for (const auto& failure : failures)
    if (failure) std::rethrow_exception(failure);
  return meshes;
}

std::size_t count_pairs_below(const Eigen::MatrixXd& distances, double threshold) {
  std::size_t count = 0;
  for (Eigen::Index j = 1; j < distances.cols(); ++j)
    for (Eigen::Index i = 0; i < j; ++i) count += distances(i, j) < threshold;
  return count;
}

using FramePairs = std::vector<std::pair<std::size_t, std::size_t>>;

/// The ground truth of every pair (the matrix), or with \p pairs of those pairs only, into
/// \p pair_hausdorff.
void compute_groundtruth(const std::string& frames_csv_path, const EvaluatedFrames& frames,
                         const EvaluationOptions& options, RunEvaluation& evaluation, const FramePairs* pairs = nullptr,
                         std::vector<double>* pair_hausdorff = nullptr) {
  if (frames.paths.size() < 2)
    throw InputError(
        frames_csv_path, 0,
        "only one frame (" + frames.paths.front() + ") has a matrix row: ground truth needs pairs of frames");
  const auto read_start = Clock::now();
  const std::vector<std::string>& paths = frames.groundtruth_paths;
  std::vector<TriangleSoup> meshes = read_meshes(paths);
  evaluation.timings.read_seconds += seconds_since(read_start);
  require_shared_topology(meshes, paths);

  GroundTruthResult& truth = evaluation.groundtruth;
  truth.height = height_along(meshes.front().V, *options.up);
  truth.largest_extent = bounding_box_extent(meshes.front()).maxCoeff();
  truth.threshold_absolute = options.threshold.has_value();
  if (truth.threshold_absolute) {
    truth.threshold = *options.threshold;
  } else {
    if (!(truth.height > 0.0))
      throw NumericalError("the first frame (" + paths.front() + ") has no extent along " +
                           axis_name(*options.up) + ": choose another --up or give --threshold");
    truth.threshold = options.threshold_ratio * truth.height;
  }

  std::vector<Vertices> vertices;
  vertices.reserve(meshes.size());
  for (TriangleSoup& mesh : meshes) vertices.push_back(std::move(mesh.V));
  meshes.clear();
  const auto start = Clock::now();
  if (pairs) {  // a --neighbors run: the sampled and listed pairs only
    *pair_hausdorff = registered_hausdorff_pairs(vertices, *pairs);
    evaluation.timings.groundtruth_seconds = seconds_since(start);
    truth.available = true;
    return;
  }
  truth.hausdorff = registered_hausdorff_matrix(vertices);
  evaluation.timings.groundtruth_seconds = seconds_since(start);

  truth.truly_similar = truly_similar(truth.hausdorff, truth.threshold);
  const std::size_t n = frames.paths.size();
  truth.pairs = n * (n - 1) / 2;
  truth.truly_similar_pairs = count_pairs_below(truth.hausdorff, truth.threshold);
  truth.truly_similar_fraction_largest_extent =
      static_cast<double>(count_pairs_below(truth.hausdorff, options.threshold_ratio * truth.largest_extent)) /
      static_cast<double>(truth.pairs);
  truth.available = true;
}

/// Matrix rows of each clip, clips in order of first appearance.
std::vector<std::pair<std::string, std::vector<Eigen::Index>>> rows_by_clip(const EvaluatedFrames& frames) {
  std::vector<std::pair<std::string, std::vector<Eigen::Index>>> clips;
  for (std::size_t row = 0; row < frames.clips.size(); ++row) {
    auto it = std::find_if(clips.begin(), clips.end(), [&](const auto& c) { return c.first == frames.clips[row]; });
    if (it == clips.end()) it = clips.insert(clips.end(), {frames.clips[row], {}});
    it->second.push_back(static_cast<Eigen::Index>(row));
  }
  return clips;
}

/// The ROC numbers of one group of labelled pairs (its curve into \p curve_out when defined).
GroupRoc group_roc(const LabelledPairs& pairs, std::optional<std::string> clip, std::optional<RocCurve>* curve_out) {
  GroupRoc group;
  group.clip = std::move(clip);
  group.pairs = pairs.distances.size();
  group.missing_pairs = pairs.missing;
  for (char similar : pairs.truly_similar) group.truly_similar_pairs += similar ? 1 : 0;
  if (group.truly_similar_pairs > 0 && group.truly_similar_pairs < group.pairs) {
    RocCurve curve = roc_curve(pairs);
    group.summary = summarize(curve);
    if (curve_out) *curve_out = std::move(curve);
  }
  return group;
}

GroupRoc group_roc(const Eigen::MatrixXd& distances, const SimilarityMask& truth, const std::vector<Eigen::Index>& rows,
                   std::optional<std::string> clip, std::optional<RocCurve>* curve_out) {
  return group_roc(upper_triangle_pairs(distances, truth, rows), std::move(clip), curve_out);
}

/// Pair (i, j), i < j, of the index k = j (j - 1) / 2 + i, and back.
std::uint64_t pair_key(std::size_t i, std::size_t j) {
  if (i > j) std::swap(i, j);
  return static_cast<std::uint64_t>(j) * (j - 1) / 2 + i;
}
std::pair<std::size_t, std::size_t> pair_of_key(std::uint64_t k) {
  auto j = static_cast<std::uint64_t>(std::floor((1.0 + std::sqrt(1.0 + 8.0 * static_cast<double>(k))) / 2.0));
  while (j * (j - 1) / 2 > k) --j;
  while ((j + 1) * j / 2 <= k) ++j;
  return {static_cast<std::size_t>(k - j * (j - 1) / 2), static_cast<std::size_t>(j)};
}

/// A --neighbors run: ground truth on a uniform sample of pairs and on the listed pairs.
void evaluate_neighbor_run(const RunIndex& run, RunEvaluation& evaluation) {
  const EvaluationOptions& options = evaluation.options;
  if (!options.classes_path.empty() || options.rerank)
    throw OptionError("eval: --classes and --rerank need the dense N x N matrices, and " + run.directory +
                      " is a --neighbors run");
  if (!options.pair_distances)
    throw OptionError("eval: " + run.directory + " is a --neighbors run; its sampled pairs' distances come from its "
                      "feature tables (seqsim eval computes them)");
  if (options.sample_pairs < 1) throw OptionError("eval: --sample-pairs must be at least 1");
  if (options.bootstrap_resamples < 1) throw OptionError("eval: --bootstrap must be at least 1");
  const std::size_t n = evaluation.frames.paths.size();
  if (n < 2)
    throw InputError(run.frames_csv_path, 0, "only one frame has a matrix row: ground truth needs pairs of frames");
  const auto start = Clock::now();
  std::vector<RunNeighbors> lists;
  for (std::size_t d = 0; d < run.descriptors.size(); ++d) {
    lists.push_back(read_run_neighbors(run, d));
    DescriptorEvaluation entry;
    entry.name = run.descriptors[d].name;
    entry.matrix_file = run.descriptors[d].neighbors;
    evaluation.descriptors.push_back(std::move(entry));
  }

  // The uniform sample: distinct pair indices, drawn from the seed; every pair when no more.
  const std::uint64_t total = static_cast<std::uint64_t>(n) * (n - 1) / 2;
  std::vector<std::uint64_t> sample;
  GroundTruthResult& truth = evaluation.groundtruth;
  truth.exhaustive = options.sample_pairs >= total;
  if (truth.exhaustive) {
    sample.resize(total);
    std::iota(sample.begin(), sample.end(), std::uint64_t{0});
  } else {
    Rng rng(options.sample_seed);
    std::unordered_set<std::uint64_t> chosen;
    while (chosen.size() < options.sample_pairs) chosen.insert(rng.next() % total);
    sample.assign(chosen.begin(), chosen.end());
    std::sort(sample.begin(), sample.end());
  }
  std::vector<std::uint64_t> listed;
  for (const RunNeighbors& l : lists)
    for (Eigen::Index i = 0; i < l.rows.rows(); ++i)
      for (Eigen::Index c = 0; c < l.rows.cols(); ++c)
        if (l.rows(i, c) >= 0) listed.push_back(pair_key(static_cast<std::size_t>(i), static_cast<std::size_t>(l.rows(i, c))));
  std::sort(listed.begin(), listed.end());
  listed.erase(std::unique(listed.begin(), listed.end()), listed.end());
  std::vector<std::uint64_t> evaluated;
  std::set_union(sample.begin(), sample.end(), listed.begin(), listed.end(), std::back_inserter(evaluated));
  FramePairs pairs;
  pairs.reserve(evaluated.size());
  for (std::uint64_t k : evaluated) pairs.push_back(pair_of_key(k));
  evaluation.timings.read_seconds = seconds_since(start);

  std::vector<double> hausdorff;
  compute_groundtruth(run.frames_csv_path, evaluation.frames, options, evaluation, &pairs, &hausdorff);
  const auto truth_of = [&](std::uint64_t key) {
    const auto at = std::lower_bound(evaluated.begin(), evaluated.end(), key) - evaluated.begin();
    return hausdorff[static_cast<std::size_t>(at)];
  };
  truth.sampled = true;
  truth.pairs = total;
  truth.sampled_pairs = sample.size();
  truth.listed_pairs = listed.size();
  truth.evaluated_pairs = evaluated.size();
  std::size_t below_extent = 0;
  for (std::uint64_t k : sample) {
    const double h = truth_of(k);
    truth.truly_similar_pairs += h < truth.threshold;
    below_extent += h < options.threshold_ratio * truth.largest_extent;
  }
  truth.truly_similar_fraction_largest_extent = static_cast<double>(below_extent) / static_cast<double>(sample.size());

  const auto roc_start = Clock::now();
  FramePairs sample_pairs;
  sample_pairs.reserve(sample.size());
  for (std::uint64_t k : sample) sample_pairs.push_back(pair_of_key(k));
  const auto clips = rows_by_clip(evaluation.frames);
  for (std::size_t d = 0; d < lists.size(); ++d) {
    DescriptorEvaluation& entry = evaluation.descriptors[d];
    const std::vector<double> distances = options.pair_distances(d, sample_pairs);
    if (distances.size() != sample_pairs.size()) throw std::logic_error("pair_distances: one distance per pair");
    // All pairs first, then the pairs within each clip, as for a dense run.
    const auto group = [&](std::optional<std::string> clip, bool keep_curve) {
      LabelledPairs labelled;
      for (std::size_t p = 0; p < sample.size(); ++p) {
        const auto [i, j] = sample_pairs[p];
        if (clip && (evaluation.frames.clips[i] != *clip || evaluation.frames.clips[j] != *clip)) continue;
        if (std::isnan(distances[p])) {
          ++labelled.missing;
          continue;
        }
        labelled.distances.push_back(distances[p]);
        labelled.truly_similar.push_back(truth_of(sample[p]) < truth.threshold ? 1 : 0);
      }
      GroupRoc roc = group_roc(labelled, clip, keep_curve ? &entry.curve : nullptr);
      if (keep_curve && roc.summary && !truth.exhaustive)
        entry.confidence =
            bootstrap_confidence(labelled, options.bootstrap_resamples, derive_seed(options.sample_seed, d, 1));
      entry.groups.push_back(std::move(roc));
    };
    group(std::nullopt, true);
    if (clips.size() > 1)
      for (const auto& clip : clips) group(clip.first, false);
    NeighborListScore score;
    score.k = static_cast<int>(lists[d].rows.cols());
    for (Eigen::Index i = 0; i < lists[d].rows.rows(); ++i)
      for (Eigen::Index c = 0; c < lists[d].rows.cols(); ++c) {
        const std::int32_t j = lists[d].rows(i, c);
        if (j < 0) continue;
        ++score.listed;
        score.truly_similar += truth_of(pair_key(static_cast<std::size_t>(i), static_cast<std::size_t>(j))) < truth.threshold;
      }
    score.precision = score.listed > 0 ? static_cast<double>(score.truly_similar) / static_cast<double>(score.listed) : 0.0;
    std::vector<std::uint64_t> mine;  // this descriptor's listed pairs
    for (Eigen::Index i = 0; i < lists[d].rows.rows(); ++i)
      for (Eigen::Index c = 0; c < lists[d].rows.cols(); ++c)
        if (lists[d].rows(i, c) >= 0)
          mine.push_back(pair_key(static_cast<std::size_t>(i), static_cast<std::size_t>(lists[d].rows(i, c))));
    std::sort(mine.begin(), mine.end());
    std::size_t similar = 0, kept = 0;
    for (std::uint64_t k : sample)
      if (truth_of(k) < truth.threshold) {
        ++similar;
        kept += std::binary_search(mine.begin(), mine.end(), k);
      }
    score.recall = similar > 0 ? static_cast<double>(kept) / static_cast<double>(similar) : 0.0;
    entry.neighbor_lists = score;
  }
  evaluation.timings.roc_seconds = seconds_since(roc_start);
  evaluation.timings.total_seconds = seconds_since(start);
}

}  // namespace

EvaluatedFrames evaluated_frames(const RunIndex& run) {
  EvaluatedFrames frames;
  for (std::size_t row = 0; row < run.rows(); ++row) {
    const RunFrame& frame = run.frame_of_row(row);
    frames.paths.push_back(run.frame_path(frame));
    frames.clips.push_back(frame.clip);
  }
  frames.groundtruth_paths = frames.paths;
  return frames;
}

RunEvaluation evaluate_run(const std::string& directory, const EvaluationOptions& options) {
  if (options.threshold && !(std::isfinite(*options.threshold) && *options.threshold > 0.0))
    throw OptionError("--threshold must be a positive distance");
  if (!(std::isfinite(options.threshold_ratio) && options.threshold_ratio > 0.0))
    throw OptionError("--threshold-ratio must be positive");
  const auto start = Clock::now();
  RunEvaluation evaluation;
  evaluation.directory = directory;
  evaluation.options = options;

  const RunIndex run = read_run_index(directory);
  const std::string& frames_csv_path = run.frames_csv_path;
  evaluation.frames = evaluated_frames(run);
  if (!options.reference_directory.empty()) {
    const std::string& directory_ref = options.reference_directory;
    if (!std::filesystem::is_directory(directory_ref))
      throw InputError(directory_ref, 0, "the reference is not a directory of frames");
    const std::vector<std::string> reference = collect_frame_paths({directory_ref}, false);
    if (reference.size() != run.frames.size())
      throw InputError(directory_ref, 0,
                       "the reference has " + std::to_string(reference.size()) + " frames, the run " +
                           std::to_string(run.frames.size()) + " (" + frames_csv_path +
                           "): a reference must hold the source of every frame of the run");
    // Frames pair by file name without extension (seqsim perturb keeps them), so a run in
    // another order (--keep-order, --clip) still gets each frame's own source.
    std::map<std::string, std::string> by_stem;
    for (const std::string& path : reference)
      if (!by_stem.emplace(std::filesystem::path(path).stem().string(), path).second)
        throw InputError(path, 0, "two reference frames share the name " + std::filesystem::path(path).stem().string());
    for (std::size_t row = 0; row < run.rows(); ++row) {
      const std::string& frame = run.frame_of_row(row).path;
      const auto it = by_stem.find(std::filesystem::path(frame).stem().string());
      if (it == by_stem.end())
        throw InputError(directory_ref, 0, "no reference frame is named like " + frame + " (frames pair by file name)");
      evaluation.frames.groundtruth_paths[row] = it->second;
    }
  }
  const std::size_t n = evaluation.frames.paths.size();
  if (n == 0) throw InputError(frames_csv_path, 0, "no frame has status ok and a matrix row");
  if (!evaluation.options.up) evaluation.options.up = run.up.value_or(Axis::Y);
  if (!run.descriptors.empty() && run.descriptors.front().matrix.empty()) {
    evaluate_neighbor_run(run, evaluation);
    evaluation.timings.total_seconds = seconds_since(start);
    return evaluation;
  }
  std::vector<Eigen::MatrixXd> matrices;
  for (std::size_t d = 0; d < run.descriptors.size(); ++d) {
    matrices.push_back(read_run_matrix(run, d).cast<double>());
    DescriptorEvaluation entry;
    entry.name = run.descriptors[d].name;
    entry.matrix_file = run.descriptors[d].matrix;
    evaluation.descriptors.push_back(std::move(entry));
  }
  if (!options.classes_path.empty()) evaluation.classification = read_cla(options.classes_path);
  evaluation.timings.read_seconds = seconds_since(start);

  if (options.rerank) {
    // Each descriptor's EMR dissimilarity, evaluated beside it. EMR ranks every frame against
    // all others, so a matrix with NaN (a frame the descriptor could not describe) has none.
    const auto rerank_start = Clock::now();
    const std::size_t descriptors = matrices.size();
    for (std::size_t d = 0; d < descriptors; ++d) {
      DescriptorEvaluation entry;
      entry.name = evaluation.descriptors[d].name + "+emr";
      entry.matrix_file = evaluation.descriptors[d].name + ".emr.npy";
      if (!matrices[d].allFinite()) {
        entry.note = "not re-ranked: the matrix has NaN (frames the descriptor could not describe)";
      } else if (n < 2) {
        entry.note = "not re-ranked: fewer than two frames";
      } else {
        entry.derived_matrix = ranking_dissimilarity(manifold_ranking_scores_from_distances(matrices[d], *options.rerank));
        matrices.push_back(entry.derived_matrix);
        evaluation.descriptors.push_back(std::move(entry));
        continue;
      }
      matrices.emplace_back();  // nothing to evaluate: the entry carries its note
      evaluation.descriptors.push_back(std::move(entry));
    }
    evaluation.timings.rerank_seconds = seconds_since(rerank_start);
  }

  try {
    compute_groundtruth(frames_csv_path, evaluation.frames, evaluation.options, evaluation);
  } catch (const Error& error) {
    if (!evaluation.classification) throw;
    evaluation.groundtruth = GroundTruthResult{};
    evaluation.groundtruth.unavailable_reason = error.what();
  }

  if (evaluation.groundtruth.available) {
    const auto roc_start = Clock::now();
    const auto clips = rows_by_clip(evaluation.frames);
    const SimilarityMask& truth = evaluation.groundtruth.truly_similar;
    for (std::size_t d = 0; d < matrices.size(); ++d) {
      if (matrices[d].size() == 0) continue;
      DescriptorEvaluation& entry = evaluation.descriptors[d];
      entry.groups.push_back(group_roc(matrices[d], truth, {}, std::nullopt, &entry.curve));
      if (clips.size() > 1)
        for (const auto& [clip, rows] : clips)
          entry.groups.push_back(group_roc(matrices[d], truth, rows, clip, nullptr));
    }
    evaluation.timings.roc_seconds = seconds_since(roc_start);
  }

  if (evaluation.classification) {
    const auto retrieval_start = Clock::now();
    for (std::size_t d = 0; d < matrices.size(); ++d)
      if (matrices[d].size() != 0)
        evaluation.descriptors[d].retrieval = retrieval_statistics(matrices[d], *evaluation.classification);
    evaluation.timings.retrieval_seconds = seconds_since(retrieval_start);
  }
  evaluation.timings.total_seconds = seconds_since(start);
  return evaluation;
}

}  // namespace seqsim
