#include "seqsim/pipeline/run.hpp"

#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/io/frame_list.hpp"
#include "seqsim/pipeline/progress.hpp"

#include "pipeline/run_stages.hpp"

namespace seqsim {
namespace run_stages {

void prepare_run(const RunConfig& config, const RunContext& run) {
  tbb::parallel_for(std::size_t{0}, config.descriptors.size(), [&](std::size_t d) {
    try {
      config.descriptors[d]->prepare_run(run.first_frame());
    } catch (const std::exception&) {
      // The descriptor meets the same error when it describes a frame, and reports it there.
    }
  });
}

void compute_descriptors(FrameWork& work, const RunConfig& config, bool bound_keys) {
  const std::size_t count = config.descriptors.size();
  work.record.descriptor_milliseconds.assign(count, 0.0);
  if (work.record.status != FrameStatus::Ok) return;
  try {
    // Every frame draws from the same seed (common random numbers): a mesh gives the same vector
    // wherever it stands in the input, and frames that share their connectivity keep their
    // samples, cones and cells on the same places of the surface, so that their distances measure
    // the shapes, not the draws (docs/architecture.md, "Determinism").
    const FrameContext frame(*work.mesh, work.record.index, frame_seed(config.seed), work.run);
    work.record.area = frame.total_area();
    for (std::size_t d = 0; d < count; ++d) {
      const Descriptor& descriptor = *config.descriptors[d];
      const auto start = Clock::now();
      // One descriptor that cannot describe a legal frame (a curvature scale that does not
      // exist, a frame its grid cannot hold) leaves an empty vector; the others go on.
      Eigen::VectorXd feature, key;
      try {
        // Rounded to float32, as features.npy stores it: the table then holds exactly the vectors
        // the distances are computed from, so a run can be continued from its files (--append).
        feature = frame_descriptor_vector(frame, descriptor).cast<float>().cast<double>();
        if (feature.size() == 0) throw NumericalError(std::string(descriptor.name()) + " gave an empty vector");
        if (!feature.allFinite()) throw NumericalError(std::string(descriptor.name()) + " gave a non-finite value");
        if (bound_keys && descriptor.has_distance_bound()) key = descriptor.distance_bound_key(feature);
      } catch (const std::exception& error) {
        const std::string name(descriptor.name());
        std::string message = error.what();
        if (message.rfind(name + ":", 0) != 0 && message.rfind(name + " ", 0) != 0) message = name + ": " + message;
        work.record.descriptor_failures.push_back({d, std::move(message)});
        feature.resize(0);
        key.resize(0);
      }
      work.record.descriptor_milliseconds[d] = milliseconds_since(start);
      work.features.push_back(std::move(feature));
      work.bound_keys.push_back(std::move(key));
    }
    if (config.frame_hook) config.frame_hook(frame);
  } catch (const std::exception& error) {
    work.record.status = FrameStatus::Failed;
    work.record.message = work.record.path + ": " + error.what();
    work.record.descriptor_failures.clear();
    work.features.clear();
    work.bound_keys.clear();
  }
  work.mesh.reset();
}

}  // namespace run_stages

using namespace run_stages;

namespace {
std::string absolute_path(const std::string& path) {
  std::error_code ec;
  return std::filesystem::absolute(path, ec).lexically_normal().string();
}
}  // namespace

void RunContinuation::index_frames() {
  for (const FrameRecord& frame : frames) {
    frame_files_.insert(absolute_path(frame.path));
    directory_clips_.emplace(std::filesystem::path(absolute_path(frame.path)).parent_path().string(), frame.clip);
  }
}

bool RunContinuation::takes(const std::string& path, std::string& clip) const {
  const std::string file = absolute_path(path);
  if (frame_files_.count(file)) return false;
  if (clip == default_clip_name(path))
    if (const auto it = directory_clips_.find(std::filesystem::path(file).parent_path().string());
        it != directory_clips_.end())
      clip = it->second;
  return true;
}

namespace run_stages {

void check_config(const RunConfig& config) {
  if (config.descriptors.empty()) throw OptionError("no descriptors selected");
  if (config.neighbors < 0) throw OptionError("neighbors must be 0 (dense matrices) or positive");
  validate(config.repair, "repair.max_hole_edges", "repair.smoothing_iterations");
  if (!config.frame_clips.empty() && config.frame_clips.size() != config.frame_paths.size())
    throw OptionError("frame_clips must name one clip per frame path");
}

int thread_count(const RunConfig& config) {
  return config.threads > 0 ? config.threads : tbb::info::default_concurrency();
}

void run_frame_graph(const RunConfig& config, FrameSource& source, std::size_t first_index, bool bound_keys,
                     const std::function<bool(FrameWork&)>& take) {
  const int threads = thread_count(config);
  const std::size_t in_flight = config.max_frames_in_flight > 0 ? static_cast<std::size_t>(config.max_frames_in_flight)
                                                                 : static_cast<std::size_t>(2 * threads + 2);
  std::atomic<bool> closed{false};
  std::size_t next_index = first_index;

  tbb::flow::graph graph;
  tbb::flow::input_node<FramePtr> reader(graph, [&](tbb::flow_control& control) -> FramePtr {
    std::string path, clip;
    const bool stop = closed.load() || (config.stop_requested && config.stop_requested->load());
    if (stop || !source.next_path(path, clip)) {
      control.stop();
      return nullptr;
    }
    return source.read(next_index++, path, clip);
  });
  tbb::flow::limiter_node<FramePtr> limiter(graph, in_flight);
  tbb::flow::function_node<FramePtr, FramePtr> describe(graph, tbb::flow::unlimited, [&](FramePtr work) {
    compute_descriptors(*work, config, bound_keys);
    return work;
  });
  // The sequencer counts from 0: frames are numbered from first_index.
  tbb::flow::sequencer_node<FramePtr> reorder(
      graph, [first_index](const FramePtr& work) { return work->record.index - first_index; });
  tbb::flow::function_node<FramePtr, tbb::flow::continue_msg> last(graph, tbb::flow::serial, [&](FramePtr work) {
    if (!closed.load() && !take(*work)) closed.store(true);
    return tbb::flow::continue_msg();
  });
  tbb::flow::make_edge(reader, limiter);
  tbb::flow::make_edge(limiter, describe);
  tbb::flow::make_edge(describe, reorder);
  tbb::flow::make_edge(reorder, last);
  tbb::flow::make_edge(last, limiter.decrementer());
  reader.activate();
  graph.wait_for_all();
}

}  // namespace run_stages

RunResult run_sequence(const RunConfig& config) {
  check_config(config);
  const int threads = thread_count(config);
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  RunResult result;
  result.threads = threads;
  if (config.neighbors > 0) result.transition_descriptor = config.transition_descriptor;
  for (const auto& descriptor : config.descriptors) result.descriptor_names.emplace_back(descriptor->name());
  const auto start = Clock::now();
  ProgressLine progress(config.show_progress, config.path_stream ? 0 : config.frame_paths.size());
  const std::size_t earlier_frames = config.continuation ? config.continuation->frames.size() : 0;
  FrameSource source(config);
  SimilarityAccumulator accumulator(config, result, progress);  // takes the continuation's contents
  run_frame_graph(config, source, earlier_frames, wants_bound_keys(config), [&](FrameWork& work) {
    const auto stage_start = Clock::now();
    accumulator.append(work);
    result.similarity_seconds += milliseconds_since(stage_start) / 1000.0;
    return !accumulator.closed();
  });

  accumulator.finish();
  progress.finish();
  result.reference = source.reference();
  result.reference_frame = source.reference_frame();
  result.frames_already_in_run = source.skipped();
  result.preparation_seconds = source.preparation_seconds();
  result.interrupted = config.stop_requested && config.stop_requested->load();
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

double dense_matrix_bytes(std::size_t frames, std::size_t descriptors) {
  const double n2 = static_cast<double>(frames) * static_cast<double>(frames);
  return 6.0 * n2 * static_cast<double>(descriptors) + 24.0 * n2;
}

std::vector<std::pair<int, int>> transition_candidate_pairs(const RunResult& result) {
  const MatrixXiRowMajor& rows = result.transition_candidates.rows;
  std::vector<std::pair<int, int>> pairs;
  for (Eigen::Index i = 0; i < rows.rows(); ++i)
    for (Eigen::Index c = 0; c < rows.cols(); ++c)
      if (rows(i, c) >= 0) pairs.emplace_back(static_cast<int>(i), rows(i, c));
  return pairs;
}

std::function<double(int, int)> transition_pair_distance(const Descriptor& descriptor, const RunResult& result) {
  return [&descriptor, &vectors = result.transition_vectors](int i, int j) {
    const auto later = static_cast<std::size_t>(std::max(i, j)), earlier = static_cast<std::size_t>(std::min(i, j));
    if (later >= vectors.size()) throw std::out_of_range("transition_pair_distance: no such row");
    if (!vectors.described(later) || !vectors.described(earlier)) return std::numeric_limits<double>::quiet_NaN();
    if (i == j) return 0.0;
    Eigen::VectorXd read_a, read_b;  // the vectors read back, when they are not in memory (no read above)
    return static_cast<double>(static_cast<float>(descriptor.distance(vectors.row(later, read_a), vectors.row(earlier, read_b))));
  };
}

}  // namespace seqsim
