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

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/io/frame_list.hpp"
#include "seqsim/pipeline/progress.hpp"

namespace seqsim {
namespace {

using Clock = std::chrono::steady_clock;

double milliseconds_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// A frame travelling through the graph; the mesh is dropped as soon as its descriptors exist.
struct FrameWork {
  FrameRecord record;
  std::unique_ptr<TriangleSoup> mesh;
  std::shared_ptr<const RunContext> run;
  std::vector<Eigen::VectorXd> features;
  std::vector<Eigen::VectorXd> bound_keys;  ///< with --neighbors, for descriptors that have a bound
};
using FramePtr = std::shared_ptr<FrameWork>;

/// Serial reader state: where paths come from and the run's reference length.
class FrameSource {
 public:
  explicit FrameSource(const RunConfig& config) : config_(config) {
    if (!config.continuation) return;
    // A continued run goes on numbering each clip's frames, in the units its first frame fixed.
    const RunContinuation& earlier = *config.continuation;
    for (const FrameRecord& frame : earlier.frames) frames_in_clip_[frame.clip] = frame.frame_in_clip + 1;
    reference_frame_ = earlier.reference_frame;
    if (earlier.first_frame_path.empty()) return;  // no frame of it read
    LoadedMesh loaded =
        config.read_frame ? config.read_frame(earlier.first_frame_path) : read_mesh(earlier.first_frame_path);
    run_ = RunContext::from_first_frame(loaded.mesh, config.up_axis);
    const RunReference& now = run_->reference();
    if (now.length != earlier.reference.length || now.first_frame_extent != earlier.reference.first_frame_extent) {
      const auto extent = [](const Eigen::Vector3d& e) {
        std::ostringstream text;
        text << std::setprecision(17) << e.x() << " x " << e.y() << " x " << e.z();
        return text.str();
      };
      std::ostringstream message;
      message << std::setprecision(17) << "the frame that fixed the run's units has changed since " << earlier.source
              << " was run: its reference length is " << now.length << " and its extent " << extent(now.first_frame_extent)
              << ", the run recorded " << earlier.reference.length << " and " << extent(earlier.reference.first_frame_extent);
      throw InputError(earlier.first_frame_path, 0, message.str());
    }
  }

  /// The next path and its clip, or false at the end of the input.
  bool next_path(std::string& path, std::string& clip) {
    if (config_.path_stream) {
      while (std::getline(*config_.path_stream, path)) {
        if (!path.empty() && path.back() == '\r') path.pop_back();
        if (path.empty()) continue;
        clip = default_clip_name(path);
        if (config_.continuation && !config_.continuation->takes(path, clip)) {
          ++skipped_;  // a frame the continued run has
          continue;
        }
        return true;
      }
      return false;
    }
    if (next_ >= config_.frame_paths.size()) return false;
    path = config_.frame_paths[next_];
    clip = next_ < config_.frame_clips.size() ? config_.frame_clips[next_] : default_clip_name(path);
    ++next_;
    return true;
  }

  FramePtr read(std::size_t index, const std::string& path, const std::string& clip) {
    auto work = std::make_shared<FrameWork>();
    work->record.index = index;
    work->record.path = path;
    work->record.clip = clip;
    work->record.frame_in_clip = frames_in_clip_[clip]++;
    const auto start = Clock::now();
    try {
      LoadedMesh loaded = config_.read_frame ? config_.read_frame(path) : read_mesh(path);
      work->record.read_stats = loaded.stats;
      work->record.vertices = static_cast<std::size_t>(loaded.mesh.V.rows());
      work->record.faces = static_cast<std::size_t>(loaded.mesh.F.rows());
      if (!run_) {
        // The first frame that reads fixes the run's units and is what run-level products
        // learn from (see RunContext).
        if (!(face_areas(loaded.mesh).sum() > 0.0))
          throw InputError(path, 0, "the surface has zero area: no length unit for the run");
        run_ = RunContext::from_first_frame(loaded.mesh, config_.up_axis);
        reference_frame_ = static_cast<long>(index);
      }
      work->run = run_;
      work->mesh = std::make_unique<TriangleSoup>(std::move(loaded.mesh));
      work->record.status = FrameStatus::Ok;
    } catch (const Error& error) {
      work->record.status = FrameStatus::Failed;
      work->record.message = error.what();  // names the file (and line) already
    } catch (const std::bad_alloc&) {
      work->record.status = FrameStatus::Failed;
      work->record.message = path + ": out of memory while reading the frame";
    } catch (const std::exception& error) {
      // Anything else (a filesystem error, say) is still this frame's failure, not the run's.
      work->record.status = FrameStatus::Failed;
      work->record.message = path + ": " + error.what();
    }
    work->record.read_milliseconds = milliseconds_since(start);
    return work;
  }

  RunReference reference() const { return run_ ? run_->reference() : RunReference{}; }
  long reference_frame() const { return reference_frame_; }
  std::size_t skipped() const { return skipped_; }

 private:
  const RunConfig& config_;
  std::size_t next_ = 0;
  std::map<std::string, std::size_t> frames_in_clip_;
  std::shared_ptr<const RunContext> run_;
  long reference_frame_ = -1;
  std::size_t skipped_ = 0;
};

void compute_descriptors(FrameWork& work, const RunConfig& config) {
  const std::size_t count = config.descriptors.size();
  work.record.descriptor_milliseconds.assign(count, 0.0);
  if (work.record.status != FrameStatus::Ok) return;
  try {
    const FrameContext frame(*work.mesh, work.record.index,
                             derive_seed(config.seed, work.record.index, 0), work.run);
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
        feature = descriptor.compute(frame).cast<float>().cast<double>();
        if (feature.size() == 0) throw NumericalError(std::string(descriptor.name()) + " gave an empty vector");
        if (!feature.allFinite()) throw NumericalError(std::string(descriptor.name()) + " gave a non-finite value");
        if (config.neighbors > 0 && descriptor.has_distance_bound()) key = descriptor.distance_bound_key(feature);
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

/// The serial last stage: keeps descriptor vectors and the growing lower triangle of distances.
class SimilarityAccumulator {
 public:
  SimilarityAccumulator(const RunConfig& config, RunResult& result, ProgressLine& progress)
      : config_(config), result_(result), progress_(progress), features_(config.descriptors.size()),
        rows_(config.descriptors.size()) {
    result_.descriptor_failed_frames.assign(config.descriptors.size(), 0);
    result_.feature_dimensions.assign(config.descriptors.size(), 0);
    if (config.neighbors > 0)
      for (const auto& descriptor : config.descriptors) searches_.emplace_back(*descriptor, config.neighbors, true, config.neighbor_candidates);
    if (config.neighbors > 0 && config.transition_descriptor >= 0)
      // The transition candidates: each frame's nearest frames outside its playback band.
      searches_.at(static_cast<std::size_t>(config.transition_descriptor))
          .also_list_outside([this](std::size_t earlier, std::size_t row) {
            return row_clips_[earlier] == row_clips_[row] &&
                   row_frames_[row] - row_frames_[earlier] < static_cast<std::size_t>(config_.transition_min_gap_frames);
          });
    if (config.continuation) take_earlier(*config.continuation);
  }

  void append(FrameWork& work) {
    if (closed_) return;  // after a failure under on_error = fail, later frames are not taken
    if (work.record.status != FrameStatus::Ok) {
      ++result_.failed_frames;
      if (config_.on_error == OnError::Fail) {
        closed_ = true;
        result_.stopped_on_error = true;
      }
    } else if (config_.neighbors == 0 && config_.dense_memory_limit_bytes > 0.0 &&
               dense_matrix_bytes(next_row_ + 1, config_.descriptors.size()) > config_.dense_memory_limit_bytes) {
      // One more frame's matrices would not fit: keep what is there, take nothing more.
      closed_ = true;
      result_.stopped_on_memory = true;
      return;
    } else {
      const std::size_t k = next_row_++;
      work.record.matrix_row = static_cast<long>(k);
      if (config_.neighbors > 0 && config_.transition_descriptor >= 0) {  // for the playback band
        row_clips_.push_back(work.record.clip);
        row_frames_.push_back(work.record.frame_in_clip);
      }
      for (std::size_t d = 0; d < config_.descriptors.size(); ++d) {
        const Descriptor& descriptor = *config_.descriptors[d];
        const auto& previous = features_[d];
        const Eigen::VectorXd& current = work.features[d];
        if (current.size() == 0) ++result_.descriptor_failed_frames[d];
        else if (result_.feature_dimensions[d] == 0) result_.feature_dimensions[d] = current.size();
        if (config_.feature_rows) config_.feature_rows(d, current);
        if (!searches_.empty()) {
          // Neighbour lists: the search keeps the vectors (the feature table's too).
          searches_[d].append(std::move(work.features[d]), std::move(work.bound_keys[d]));
          continue;
        }
        // An empty vector is a frame this descriptor could not describe: NaN against every frame.
        std::vector<float> row(k, std::numeric_limits<float>::quiet_NaN());
        if (current.size() > 0) {
          tbb::parallel_for(std::size_t{0}, k, [&](std::size_t j) {
            if (previous[j].size() > 0) row[j] = static_cast<float>(descriptor.distance(current, previous[j]));
          });
        }
        rows_[d].push_back(std::move(row));
        features_[d].push_back(std::move(work.features[d]));
      }
    }
    result_.frames.push_back(std::move(work.record));
    progress_.update(result_.frames.size() - earlier_frames_, result_.failed_frames - earlier_failed_);
  }

  bool closed() const { return closed_; }

  /// The state after a finished run's frames, as if they had just been appended. Moves the
  /// vectors, matrices and lists out of \p earlier, so that they are held once.
  void take_earlier(RunContinuation& earlier) {
    const std::size_t count = config_.descriptors.size();
    if (earlier.vectors.size() != count || (searches_.empty() ? earlier.distances.size() : earlier.neighbors.size()) != count)
      throw std::logic_error("RunContinuation: one entry per descriptor");
    result_.frames = std::move(earlier.frames);
    earlier.frames.clear();
    result_.failed_frames = earlier.failed_frames;
    earlier_frames_ = result_.frames.size();
    earlier_failed_ = earlier.failed_frames;
    for (const FrameRecord& frame : result_.frames) {
      if (frame.matrix_row < 0) continue;
      ++next_row_;
      row_clips_.push_back(frame.clip);
      row_frames_.push_back(frame.frame_in_clip);
      for (const DescriptorFailure& failure : frame.descriptor_failures) ++result_.descriptor_failed_frames[failure.descriptor];
    }
    for (std::size_t d = 0; d < count; ++d) {
      std::vector<Eigen::VectorXd> vectors = std::move(earlier.vectors[d]);
      earlier.vectors[d].clear();
      if (vectors.size() != next_row_) throw std::logic_error("RunContinuation: one vector per matrix row");
      for (const Eigen::VectorXd& v : vectors)
        if (v.size() > 0) {
          result_.feature_dimensions[d] = v.size();
          break;
        }
      const Descriptor& descriptor = *config_.descriptors[d];
      if (!searches_.empty()) {
        std::vector<Eigen::VectorXd> keys;
        if (searches_[d].uses_bound())
          for (const Eigen::VectorXd& v : vectors)
            keys.push_back(v.size() > 0 ? descriptor.distance_bound_key(v) : Eigen::VectorXd());
        const bool outside = static_cast<int>(d) == config_.transition_descriptor;
        searches_[d].restore(std::move(vectors), std::move(keys), earlier.neighbors[d].rows,
                             outside ? &earlier.transition_candidates : nullptr, earlier.neighbors[d].pairs,
                             earlier.neighbors[d].exact_pairs, earlier.source);
        earlier.neighbors[d] = NeighborLists{};
        continue;
      }
      MatrixXfRowMajor matrix = std::move(earlier.distances[d]);
      earlier.distances[d] = MatrixXfRowMajor();
      if (static_cast<std::size_t>(matrix.rows()) != next_row_ || matrix.cols() != matrix.rows())
        throw std::logic_error("RunContinuation: an N x N matrix per descriptor");
      for (std::size_t i = 0; i < next_row_; ++i) {
        const auto row = static_cast<Eigen::Index>(i);
        rows_[d].emplace_back(matrix.row(row).data(), matrix.row(row).data() + i);
      }
      features_[d] = std::move(vectors);
    }
    earlier.transition_candidates = MatrixXiRowMajor();
  }

  /// Assembles the symmetric matrices and feature tables.
  void finish() {
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    for (std::size_t d = 0; d < config_.descriptors.size(); ++d) {
      const auto& features = searches_.empty() ? features_[d] : searches_[d].vectors();
      const auto n = static_cast<Eigen::Index>(features.size());
      if (!searches_.empty()) {
        result_.neighbors.push_back(searches_[d].lists());
      } else {
        MatrixXfRowMajor distances = MatrixXfRowMajor::Zero(n, n);
        for (Eigen::Index i = 0; i < n; ++i) {
          if (features[static_cast<std::size_t>(i)].size() == 0) distances(i, i) = nan;
          for (Eigen::Index j = 0; j < i; ++j)
            distances(i, j) = distances(j, i) = rows_[d][static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
        }
        result_.distances.push_back(std::move(distances));
      }
      if (!config_.feature_rows) {
        MatrixXfRowMajor table(n, result_.feature_dimensions[d]);
        for (Eigen::Index i = 0; i < n; ++i) {
          const Eigen::VectorXd& feature = features[static_cast<std::size_t>(i)];
          if (feature.size() == 0) table.row(i).setConstant(nan);
          else table.row(i) = feature.cast<float>().transpose();
        }
        result_.features.push_back(std::move(table));
      }
      if (!searches_.empty() && static_cast<int>(d) == config_.transition_descriptor) {
        result_.transition_candidates = searches_[d].outside_lists();
        result_.transition_vectors = searches_[d].take_vectors();  // after the table, which reads them
      }
    }
  }

 private:
  const RunConfig& config_;
  RunResult& result_;
  ProgressLine& progress_;
  std::vector<std::vector<Eigen::VectorXd>> features_;   // [descriptor][row]
  std::vector<std::vector<std::vector<float>>> rows_;    // [descriptor][row][column < row]
  std::vector<NearestNeighborSearch> searches_;          // [descriptor], with neighbors > 0
  std::size_t next_row_ = 0;
  std::size_t earlier_frames_ = 0, earlier_failed_ = 0;  // of a continued run (the progress line counts this run's)
  std::vector<std::string> row_clips_;                   // clip and frame of each row, when the
                                                         // transition candidates need them
  std::vector<std::size_t> row_frames_;
  bool closed_ = false;
};

}  // namespace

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

RunResult run_sequence(const RunConfig& config) {
  if (config.descriptors.empty()) throw OptionError("no descriptors selected");
  if (config.neighbors < 0) throw OptionError("neighbors must be 0 (dense matrices) or positive");
  if (!config.frame_clips.empty() && config.frame_clips.size() != config.frame_paths.size())
    throw OptionError("frame_clips must name one clip per frame path");
  const int threads = config.threads > 0 ? config.threads : tbb::info::default_concurrency();
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const std::size_t in_flight = config.max_frames_in_flight > 0 ? static_cast<std::size_t>(config.max_frames_in_flight)
                                                                 : static_cast<std::size_t>(2 * threads + 2);
  RunResult result;
  result.threads = threads;
  if (config.neighbors > 0) result.transition_descriptor = config.transition_descriptor;
  for (const auto& descriptor : config.descriptors) result.descriptor_names.emplace_back(descriptor->name());
  const auto start = Clock::now();
  ProgressLine progress(config.show_progress, config.path_stream ? 0 : config.frame_paths.size());
  const std::size_t earlier_frames = config.continuation ? config.continuation->frames.size() : 0;
  FrameSource source(config);
  SimilarityAccumulator accumulator(config, result, progress);  // takes the continuation's contents
  std::atomic<bool> closed{false};
  std::size_t next_index = earlier_frames;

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
    compute_descriptors(*work, config);
    return work;
  });
  // The sequencer counts from 0: a continued run's frames are numbered after the earlier ones.
  tbb::flow::sequencer_node<FramePtr> reorder(
      graph, [earlier_frames](const FramePtr& work) { return work->record.index - earlier_frames; });
  tbb::flow::function_node<FramePtr, tbb::flow::continue_msg> similarity(
      graph, tbb::flow::serial, [&](FramePtr work) {
        const auto stage_start = Clock::now();
        accumulator.append(*work);
        result.similarity_seconds += milliseconds_since(stage_start) / 1000.0;
        if (accumulator.closed()) closed.store(true);
        return tbb::flow::continue_msg();
      });
  tbb::flow::make_edge(reader, limiter);
  tbb::flow::make_edge(limiter, describe);
  tbb::flow::make_edge(describe, reorder);
  tbb::flow::make_edge(reorder, similarity);
  tbb::flow::make_edge(similarity, limiter.decrementer());
  reader.activate();
  graph.wait_for_all();

  accumulator.finish();
  progress.finish();
  result.reference = source.reference();
  result.reference_frame = source.reference_frame();
  result.frames_already_in_run = source.skipped();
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
    const Eigen::VectorXd& a = vectors.at(static_cast<std::size_t>(std::max(i, j)));
    const Eigen::VectorXd& b = vectors.at(static_cast<std::size_t>(std::min(i, j)));
    if (a.size() == 0 || b.size() == 0) return std::numeric_limits<double>::quiet_NaN();
    if (i == j) return 0.0;
    return static_cast<double>(static_cast<float>(descriptor.distance(a, b)));
  };
}

}  // namespace seqsim
