#include "seqsim/evaluation/run_evaluation.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <map>

#include "seqsim/core/error.hpp"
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

void compute_groundtruth(const std::string& frames_csv_path, const EvaluatedFrames& frames,
                         const EvaluationOptions& options, RunEvaluation& evaluation) {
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

GroupRoc group_roc(const Eigen::MatrixXd& distances, const SimilarityMask& truth, const std::vector<Eigen::Index>& rows,
                   std::optional<std::string> clip, std::optional<RocCurve>* curve_out) {
  GroupRoc group;
  group.clip = std::move(clip);
  const LabelledPairs pairs = upper_triangle_pairs(distances, truth, rows);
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
