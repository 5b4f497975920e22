#pragma once
/// \file
/// The stages of run_sequence's flow graph, private to the pipeline module: the frame source
/// (serial reader), the per-frame descriptor stage and the serial similarity stage, and the graph
/// that joins them. The distributed run (distributed_run.cpp) runs the same stages on each
/// process's share of the frames.

#include <tbb/parallel_for.h>

#include <algorithm>

#include <chrono>
#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/io/frame_list.hpp"
#include "seqsim/pipeline/progress.hpp"
#include "seqsim/pipeline/run.hpp"
#include "seqsim/pipeline/vector_rows.hpp"

namespace seqsim::run_stages {

using Clock = std::chrono::steady_clock;

inline double milliseconds_since(Clock::time_point start) {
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

/// Every descriptor's Descriptor::prepare_run on \p run's first frame, in parallel (their errors
/// ignored: compute() reports them for the frame).
void prepare_run(const RunConfig& config, const RunContext& run);

/// RunConfig::repair on a frame as read. Smoothing can fold a sliver onto itself, so what the
/// repairs leave goes through the reader's last check again: faces of exactly zero area are
/// dropped (counted in the read statistics; their vertices stay, unused).
/// \throw InputError naming \p path when no face is left.
inline MeshRepairReport repair_frame(LoadedMesh& loaded, const MeshRepairOptions& options, const std::string& path) {
  if (!options.any()) return {};
  const MeshRepairReport report = repair_mesh(loaded.mesh, options);
  drop_degenerate_and_duplicate_faces(loaded.mesh, loaded.stats);
  if (loaded.mesh.F.rows() == 0) throw InputError(path, 0, "every face is degenerate (zero area) after --smooth");
  return report;
}

/// Serial reader state: where paths come from and the run's reference length.
class FrameSource {
 public:
  /// One process's share of a distributed run: config.frame_paths are its frames, whose units
  /// and run-level state are \p run's (fixed by frame \p reference_frame of the whole input), and
  /// whose clips' earlier frames (in the shares before) number \p frames_in_clip.
  FrameSource(const RunConfig& config, std::shared_ptr<const RunContext> run, long reference_frame,
              std::map<std::string, std::size_t> frames_in_clip)
      : config_(config), frames_in_clip_(std::move(frames_in_clip)), run_(std::move(run)),
        reference_frame_(reference_frame) {}

  explicit FrameSource(const RunConfig& config) : config_(config) {
    if (!config.continuation) return;
    // A continued run goes on numbering each clip's frames, in the units its first frame fixed.
    const RunContinuation& earlier = *config.continuation;
    for (const FrameRecord& frame : earlier.frames) frames_in_clip_[frame.clip] = frame.frame_in_clip + 1;
    reference_frame_ = earlier.reference_frame;
    if (earlier.first_frame_path.empty()) return;  // no frame of it read
    LoadedMesh loaded = config.read_frame ? config.read_frame(earlier.first_frame_path) : read_mesh(earlier.first_frame_path);
    repair_frame(loaded, config.repair, earlier.first_frame_path);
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
      work->record.repair = repair_frame(loaded, config_.repair, path);
      work->record.read_stats = loaded.stats;
      work->record.vertices = static_cast<std::size_t>(loaded.mesh.V.rows());
      work->record.faces = static_cast<std::size_t>(loaded.mesh.F.rows());
      // The first frame that reads fixes the run's units and is what run-level products learn
      // from (see RunContext). A share of a distributed run knows that frame already, and the
      // frames before it fail as they would have here.
      if (!run_ || static_cast<long>(index) < reference_frame_) {
        if (!(face_areas(loaded.mesh).sum() > 0.0))
          throw InputError(path, 0, "the surface has zero area: no length unit for the run");
        if (!run_) {
          run_ = RunContext::from_first_frame(loaded.mesh, config_.up_axis);
          reference_frame_ = static_cast<long>(index);
          unprepared_ = true;
        }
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
    if (unprepared_) {
      // Before any frame is described (this is the first to read), so that every thread makes
      // the run-level products at once instead of one thread while the others wait for them.
      unprepared_ = false;
      const auto prepare_start = Clock::now();
      prepare_run(config_, *run_);
      preparation_seconds_ = milliseconds_since(prepare_start) / 1000.0;
    }
    return work;
  }

  RunReference reference() const { return run_ ? run_->reference() : RunReference{}; }
  /// Wall time of the run-level preparation from the first frame (prepare_run), 0 when this
  /// source did not make the run (a share of a distributed run).
  double preparation_seconds() const { return preparation_seconds_; }
  long reference_frame() const { return reference_frame_; }
  std::size_t skipped() const { return skipped_; }

 private:
  const RunConfig& config_;
  std::size_t next_ = 0;
  std::map<std::string, std::size_t> frames_in_clip_;
  std::shared_ptr<const RunContext> run_;
  long reference_frame_ = -1;
  std::size_t skipped_ = 0;
  bool unprepared_ = false;  // this source made the run, whose preparation is still to do
  double preparation_seconds_ = 0.0;
};

/// Whether the describing stage computes bound keys: for the exact neighbour search, which
/// prunes by them (the approximate search finds its candidates by proxies instead).
inline bool wants_bound_keys(const RunConfig& config) { return config.neighbors > 0 && config.neighbor_candidates == 0; }

/// The parallel stage: \p work's descriptor vectors (and, when \p bound_keys, the bound keys of
/// those with a distance bound), its failures recorded; the mesh is dropped after.
void compute_descriptors(FrameWork& work, const RunConfig& config, bool bound_keys);

/// Checks what run_sequence checks of a config. \throw OptionError.
void check_config(const RunConfig& config);
/// The worker threads of a run (config.threads, or all cores).
int thread_count(const RunConfig& config);

/// The flow graph: frames from \p source (numbered from \p first_index) are read serially,
/// described in parallel (compute_descriptors), and handed to \p take serially in input order;
/// reading stops when take returns false or config.stop_requested is set. Returns when every
/// frame read has been taken (or refused: after a false, later frames are not taken).
void run_frame_graph(const RunConfig& config, FrameSource& source, std::size_t first_index, bool bound_keys,
                     const std::function<bool(FrameWork&)>& take);

/// Row \p k of a dense matrix: the distances of \p current (the frame of row k) to the first
/// \p k \p previous vectors, float32, measured as distance(current, earlier). An empty vector is
/// a frame the descriptor could not describe: NaN against every frame. \p parallel: over the
/// earlier frames (else serial, for a caller that runs rows in parallel); the values are the same.
inline std::vector<float> distance_row(const Descriptor& descriptor, const Eigen::VectorXd& current,
                                       const std::vector<Eigen::VectorXd>& previous, std::size_t k, bool parallel) {
  std::vector<float> row(k, std::numeric_limits<float>::quiet_NaN());
  if (current.size() == 0) return row;
  const auto measure = [&](std::size_t j) {
    if (previous[j].size() > 0) row[j] = static_cast<float>(descriptor.distance(current, previous[j]));
  };
  if (parallel) tbb::parallel_for(std::size_t{0}, k, measure);
  else for (std::size_t j = 0; j < k; ++j) measure(j);
  return row;
}

/// When the serial stage measures the distances.
enum class Similarity {
  as_frames_arrive,  ///< each frame against the earlier ones, as it is taken (run_sequence)
  supplied_later     ///< only the vectors are kept; set_dense_rows / set_neighbor_lists supply them
};

/// The serial last stage: keeps descriptor vectors and the growing lower triangle of distances
/// (or the neighbour searches), and decides which frames the run takes.
class SimilarityAccumulator {
 public:
  SimilarityAccumulator(const RunConfig& config, RunResult& result, ProgressLine& progress,
                        Similarity when = Similarity::as_frames_arrive)
      : config_(config), result_(result), progress_(progress), features_(config.descriptors.size()),
        rows_(config.descriptors.size()), supplied_(when == Similarity::supplied_later) {
    result_.descriptor_failed_frames.assign(config.descriptors.size(), 0);
    result_.feature_dimensions.assign(config.descriptors.size(), 0);
    if (supplied_ && config.continuation) throw OptionError("a run that continues another measures its own distances");
    if (config.neighbors > 0 && !supplied_)
      for (std::size_t d = 0; d < config.descriptors.size(); ++d) {
        searches_.emplace_back(*config.descriptors[d], config.neighbors, true, config.neighbor_candidates);
        if (config.feature_rows && config.read_feature_row)
          searches_.back().keep_vectors(
              config.neighbor_vector_memory_bytes / static_cast<double>(config.descriptors.size()),
              [read = config.read_feature_row, d](std::size_t row, float* values) { read(d, row, values); });
      }
    if (!searches_.empty() && config.transition_descriptor >= 0)
      // The transition candidates: each frame's nearest frames outside its playback band.
      searches_.at(static_cast<std::size_t>(config.transition_descriptor))
          .also_list_outside([this](std::size_t earlier, std::size_t row) { return inside_band(earlier, row); },
                             [this](std::size_t row) { return rows_inside_band(row); });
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
        rows_of_clip_[work.record.clip].push_back(k);
      }
      for (std::size_t d = 0; d < config_.descriptors.size(); ++d) {
        const Eigen::VectorXd& current = work.features[d];
        if (current.size() == 0) ++result_.descriptor_failed_frames[d];
        else if (result_.feature_dimensions[d] == 0) result_.feature_dimensions[d] = current.size();
        if (config_.feature_rows) config_.feature_rows(d, current);
        if (!searches_.empty()) {
          // Neighbour lists: the search keeps the vectors (the feature table's too).
          searches_[d].append(std::move(work.features[d]), std::move(work.bound_keys[d]));
          continue;
        }
        if (supplied_) features_[d].push_back(std::move(work.features[d]));
      }
      if (searches_.empty() && !supplied_) {
        // Dense: the row waits with its vectors until a block of rows is measured (flush).
        for (const Eigen::VectorXd& vector : work.features) pending_bytes_ += static_cast<double>(vector.size()) * sizeof(double);
        pending_.push_back(std::move(work.features));
        if (!reads_back() || pending_bytes_ >= pending_budget() || pending_.size() >= max_pending_rows) flush();
      }
    }
    result_.frames.push_back(std::move(work.record));
    progress_.update(result_.frames.size() - earlier_frames_, result_.failed_frames - earlier_failed_);
  }

  bool closed() const { return closed_; }

  /// The matrix rows taken so far, and the vectors of descriptor \p d by row (Similarity::supplied_later).
  std::size_t rows() const { return next_row_; }
  const std::vector<Eigen::VectorXd>& vectors(std::size_t d) const { return features_.at(d); }
  /// Whether the pair (earlier row, row) lies in one clip's playback band (within
  /// transition_min_gap_frames); for a run whose transition candidates are listed.
  bool inside_band(std::size_t earlier, std::size_t row) const {
    return row_clips_[earlier] == row_clips_[row] &&
           row_frames_[row] - row_frames_[earlier] < static_cast<std::size_t>(config_.transition_min_gap_frames);
  }
  /// The earlier rows j < row with inside_band(j, row): the last rows of row's clip, whose
  /// frames count up with their rows.
  std::vector<std::size_t> rows_inside_band(std::size_t row) const {
    std::vector<std::size_t> rows;
    const std::vector<std::size_t>& same_clip = rows_of_clip_.at(row_clips_[row]);
    for (auto it = same_clip.rbegin(); it != same_clip.rend(); ++it) {
      if (*it >= row) continue;
      if (!inside_band(*it, row)) break;
      rows.push_back(*it);
    }
    return rows;
  }
  /// Similarity::supplied_later, dense: descriptor \p d's rows, row i its i distances to the earlier rows.
  void set_dense_rows(std::size_t d, std::vector<std::vector<float>> rows) { rows_.at(d) = std::move(rows); }
  /// Similarity::supplied_later, --neighbors: every descriptor's lists, and the transition
  /// descriptor's candidates outside the playback band.
  void set_neighbor_lists(std::vector<NeighborLists> lists, NeighborLists outside) {
    lists_ = std::move(lists);
    outside_lists_ = std::move(outside);
  }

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
      rows_of_clip_[frame.clip].push_back(next_row_);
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
    if (searches_.empty()) {
      // The earlier vectors join the measured rows, within the budget like this run's own.
      make_measured_rows();
      std::vector<Eigen::VectorXd> row(count);
      for (std::size_t i = 0; i < next_row_; ++i) {
        for (std::size_t d = 0; d < count; ++d) row[d] = std::move(features_[d][i]);
        const bool hold = hold_next(row);
        for (std::size_t d = 0; d < count; ++d) measured_[d].push_back(std::move(row[d]), hold);
      }
      for (auto& vectors : features_) vectors = {};
    }
    earlier.transition_candidates = MatrixXiRowMajor();
  }

  /// Assembles the symmetric matrices and feature tables.
  void finish() {
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    const auto flush_start = Clock::now();
    flush();
    result_.similarity_seconds += milliseconds_since(flush_start) / 1000.0;
    const bool measured = searches_.empty() && !supplied_;
    result_.rows_read_back.assign(config_.descriptors.size(), 0);
    for (std::size_t d = 0; d < config_.descriptors.size(); ++d) {
      const auto n = static_cast<Eigen::Index>(!searches_.empty() ? searches_[d].rows()
                                               : measured      ? measured_rows(d)
                                                               : features_[d].size());
      if (measured && d < measured_.size()) result_.rows_read_back[d] = measured_[d].described_rows_not_held();
      // Row i's vector, from wherever it is kept.
      Eigen::VectorXd read_back;
      const auto feature = [&](Eigen::Index i) -> const Eigen::VectorXd& {
        const auto row = static_cast<std::size_t>(i);
        if (!searches_.empty()) return searches_[d].vectors().row(row, read_back);
        return measured ? measured_[d].row(row, read_back) : features_[d][row];
      };
      if (!searches_.empty()) {
        result_.neighbors.push_back(searches_[d].lists());
      } else if (config_.neighbors > 0) {
        result_.neighbors.push_back(std::move(lists_.at(d)));
      } else {
        MatrixXfRowMajor distances = MatrixXfRowMajor::Zero(n, n);
        for (Eigen::Index i = 0; i < n; ++i) {
          if (!described(d, static_cast<std::size_t>(i))) distances(i, i) = nan;
          for (Eigen::Index j = 0; j < i; ++j)
            distances(i, j) = distances(j, i) = rows_[d][static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
        }
        result_.distances.push_back(std::move(distances));
        rows_[d] = {};  // held once: the triangle goes as its matrix comes
      }
      if (!config_.feature_rows) {
        MatrixXfRowMajor table(n, result_.feature_dimensions[d]);
        for (Eigen::Index i = 0; i < n; ++i) {
          const Eigen::VectorXd& vector = feature(i);
          if (vector.size() == 0) table.row(i).setConstant(nan);
          else table.row(i) = vector.cast<float>().transpose();
        }
        result_.features.push_back(std::move(table));
      }
      if (measured && d < measured_.size()) measured_[d] = VectorRows();
      if (!searches_.empty() && static_cast<int>(d) == config_.transition_descriptor) {
        result_.transition_candidates = searches_[d].outside_lists();
        result_.transition_vectors = searches_[d].take_vectors();  // after the table, which reads them
      } else if (config_.neighbors > 0 && static_cast<int>(d) == config_.transition_descriptor) {
        result_.transition_candidates = std::move(outside_lists_);
        result_.transition_vectors = VectorRows(std::move(features_[d]));
      }
    }
  }

 private:
  /// Rows measured together at most, and the share of the vector budget their vectors may take.
  static constexpr std::size_t max_pending_rows = 64;
  /// Pairs measured by one Descriptor::distances call: later rows x earlier rows.
  static constexpr std::size_t tile_rows = 8, tile_columns = 16;
  double pending_budget() const { return config_.dense_vector_memory_bytes / 8.0; }
  /// Whether measured rows past the budget are read back from the feature tables (else all are held).
  bool reads_back() const {
    return config_.feature_rows && config_.read_feature_row && std::isfinite(config_.dense_vector_memory_bytes);
  }

  /// The store of measured rows' vectors, one per descriptor: with reads_back(), the first rows
  /// in memory while all their vectors take at most RunConfig::dense_vector_memory_bytes, the
  /// rest read back from the feature tables (every descriptor holds the same rows).
  void make_measured_rows() {
    if (!measured_.empty()) return;
    for (std::size_t d = 0; d < config_.descriptors.size(); ++d) {
      if (!reads_back()) {
        measured_.emplace_back();  // everything in memory
        continue;
      }
      measured_.emplace_back([read = config_.read_feature_row, d](std::size_t row, float* values) { read(d, row, values); });
    }
  }
  /// Whether the next measured row, whose vectors are \p vectors, is held in memory.
  bool hold_next(const std::vector<Eigen::VectorXd>& vectors) {
    double bytes = 0.0;
    for (const Eigen::VectorXd& vector : vectors) bytes += static_cast<double>(vector.size()) * sizeof(double);
    holding_ = holding_ && held_bytes_ + bytes <= config_.dense_vector_memory_bytes;
    if (holding_) held_bytes_ += bytes;
    return holding_;
  }
  std::size_t measured_rows(std::size_t d) const { return measured_.empty() ? 0 : measured_[d].size(); }
  bool described(std::size_t d, std::size_t row) const {
    return searches_.empty() && !supplied_ ? measured_[d].described(row) : features_[d][row].size() > 0;
  }

  /// Measures the pending rows: each against every measured row and the pending rows before
  /// it, as distance(later, earlier); then they join the measured rows. The measured rows that
  /// are not held are read back once per block, a chunk at a time, not once per pair.
  void flush() {
    if (pending_.empty()) return;
    make_measured_rows();
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    const std::size_t count = config_.descriptors.size();
    const std::size_t pending = pending_.size();
    for (std::size_t d = 0; d < count; ++d) {
      const Descriptor& descriptor = *config_.descriptors[d];
      VectorRows& earlier = measured_[d];
      const std::size_t first = earlier.size();  // the first pending row
      std::vector<std::vector<float>> rows(pending);
      for (std::size_t p = 0; p < pending; ++p) rows[p].assign(first + p, nan);
      // Pending rows [p_begin, p_end) against earlier rows [j_begin, j_end), whose vectors
      // `vector` gives: one Descriptor::distances call for the described ones.
      const auto measure_tile = [&](std::size_t p_begin, std::size_t p_end, std::size_t j_begin, std::size_t j_end,
                                    const auto& vector) {
        std::vector<ConstVectorRef> a, b;
        std::vector<std::size_t> a_rows, b_rows;
        for (std::size_t p = p_begin; p < p_end; ++p)
          if (pending_[p][d].size() > 0) a.emplace_back(pending_[p][d]), a_rows.push_back(p);
        for (std::size_t j = j_begin; j < j_end; ++j)
          if (const Eigen::VectorXd& other = vector(j); other.size() > 0) b.emplace_back(other), b_rows.push_back(j);
        if (a.empty() || b.empty()) return;
        std::vector<double> out(a.size() * b.size());
        descriptor.distances(a, b, out.data());
        for (std::size_t i = 0; i < a.size(); ++i)
          for (std::size_t k = 0; k < b.size(); ++k) rows[a_rows[i]][b_rows[k]] = static_cast<float>(out[i * b.size() + k]);
      };
      // Pairs (pending p, earlier rows [begin, end)) in tiles of tile_rows x tile_columns.
      const auto measure = [&](std::size_t begin, std::size_t end, const auto& vector) {
        const std::size_t tiles_p = (pending + tile_rows - 1) / tile_rows;
        const std::size_t tiles_j = (end - begin + tile_columns - 1) / tile_columns;
        tbb::parallel_for(std::size_t{0}, tiles_p * tiles_j, [&](std::size_t tile) {
          const std::size_t p = tile / tiles_j * tile_rows, j = begin + tile % tiles_j * tile_columns;
          measure_tile(p, std::min(pending, p + tile_rows), j, std::min(end, j + tile_columns), vector);
        });
      };
      // The rows held in memory, then the rest read back a chunk at a time.
      const std::size_t held = std::min(first, earlier.rows_in_memory());
      Eigen::VectorXd unused;
      measure(0, held, [&](std::size_t j) -> const Eigen::VectorXd& { return earlier.row(j, unused); });
      const double row_bytes = std::max<double>(1.0, static_cast<double>(result_.feature_dimensions[d]) * sizeof(double));
      const auto chunk = static_cast<std::size_t>(std::clamp(pending_budget() / row_bytes, 1.0, 4096.0));
      std::vector<Eigen::VectorXd> read(std::min(chunk, first - held));
      for (std::size_t begin = held; begin < first; begin += chunk) {
        const std::size_t end = std::min(first, begin + chunk);
        tbb::parallel_for(begin, end, [&](std::size_t j) {
          Eigen::VectorXd& slot = read[j - begin];
          const Eigen::VectorXd& row = earlier.row(j, slot);
          if (&row != &slot) slot = row;
        });
        measure(begin, end, [&](std::size_t j) -> const Eigen::VectorXd& { return read[j - begin]; });
      }
      read = {};
      // Among the pending rows: p against the pending rows before it.
      tbb::parallel_for(std::size_t{1}, pending, [&](std::size_t p) {
        measure_tile(p, p + 1, first, first + p, [&](std::size_t j) -> const Eigen::VectorXd& { return pending_[j - first][d]; });
      });
      for (std::size_t p = 0; p < pending; ++p) rows_[d].push_back(std::move(rows[p]));
    }
    for (std::vector<Eigen::VectorXd>& vectors : pending_) {
      const bool hold = hold_next(vectors);
      for (std::size_t d = 0; d < count; ++d) measured_[d].push_back(std::move(vectors[d]), hold);
    }
    pending_.clear();
    pending_bytes_ = 0.0;
  }

  const RunConfig& config_;
  RunResult& result_;
  ProgressLine& progress_;
  std::vector<VectorRows> measured_;                      // dense, as frames arrive: [descriptor], by row
  std::vector<std::vector<Eigen::VectorXd>> pending_;    // [pending row][descriptor], not yet measured
  double pending_bytes_ = 0.0;
  double held_bytes_ = 0.0;                              // of the measured rows held
  bool holding_ = true;                                  // every measured row so far is held
  std::vector<std::vector<Eigen::VectorXd>> features_;   // [descriptor][row]: supplied_later, continuations
  std::vector<std::vector<std::vector<float>>> rows_;    // [descriptor][row][column < row]
  std::vector<NearestNeighborSearch> searches_;          // [descriptor], with neighbors > 0
  std::size_t next_row_ = 0;
  std::size_t earlier_frames_ = 0, earlier_failed_ = 0;  // of a continued run (the progress line counts this run's)
  std::vector<std::string> row_clips_;                   // clip and frame of each row, when the
                                                         // transition candidates need them
  std::vector<std::size_t> row_frames_;
  std::map<std::string, std::vector<std::size_t>> rows_of_clip_;  // the rows of each clip, in order
  bool closed_ = false;
  bool supplied_ = false;                                // Similarity::supplied_later
  std::vector<NeighborLists> lists_;                     // supplied: [descriptor]
  NeighborLists outside_lists_;
};


}  // namespace seqsim::run_stages
