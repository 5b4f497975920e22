#pragma once
/// \file
/// One run over a mesh sequence: the streaming TBB flow graph and what it produces.

#include <atomic>
#include <cstdint>
#include <functional>
#include <istream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "seqsim/core/axis.hpp"
#include "seqsim/core/frame_status.hpp"
#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/geometry/mesh_repair.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/pipeline/nearest_neighbors.hpp"

namespace seqsim {

enum class OnError {
  Fail,  ///< stop at the first failed frame; outputs keep the frames before it
  Skip,  ///< record the failure and leave the frame out of the matrices
};

struct RunContinuation;

struct RunConfig {
  /// Frame files in the order to use (see collect_frame_paths).
  std::vector<std::string> frame_paths;
  /// The clip of each frame_paths entry; when empty (and for streamed paths) each frame's clip
  /// is default_clip_name(path), its directory.
  std::vector<std::string> frame_clips;
  /// When set, frame paths are read from this stream one per line instead, in arrival order,
  /// while the run is going (paths may arrive slowly: streaming).
  std::istream* path_stream = nullptr;
  /// The descriptors to compute, each with its parameters and metric already set.
  std::vector<std::shared_ptr<Descriptor>> descriptors;
  /// 0: dense N x N distance matrices. K > 0: per descriptor only each frame's K nearest
  /// frames (exact; see nearest_neighbors.hpp), in O(N K) memory.
  int neighbors = 0;
  /// With neighbors > 0: 0 = exact lists; C > 0 = approximate, each frame compared exactly with
  /// its C nearest earlier frames by a proxy in an HNSW graph (nearest_neighbors.hpp).
  int neighbor_candidates = 0;
  /// With neighbors > 0: the descriptor (position in descriptors) whose transition candidates
  /// the run collects, each frame's `neighbors` nearest frames outside its playback band
  /// (frames of its clip fewer than transition_min_gap_frames apart); -1 = none.
  int transition_descriptor = -1;
  /// Dense runs: when the matrices of one more frame would need more than this many bytes
  /// (dense_matrix_bytes), the run stops taking frames, as under on_error = fail, and keeps
  /// those it has (RunResult::stopped_on_memory); 0 = no limit. For streamed input, whose
  /// length is not known before the run.
  double dense_memory_limit_bytes = 0.0;
  int transition_min_gap_frames = 1;
  /// Worker threads; 0 = all cores. Results do not depend on it.
  int threads = 0;
  /// Run seed: every random choice derives its seed from it, with the same seed for every frame.
  std::uint64_t seed = 1;
  OnError on_error = OnError::Fail;
  /// Up axis for descriptors that need one.
  Axis up_axis = Axis::Y;
  /// Repairs made to every frame as it is read, before the first frame fixes the run's units and
  /// before any descriptor (`--fill-holes`, `--smooth`; geometry/mesh_repair.hpp).
  MeshRepairOptions repair;
  /// Frames read but not yet through the last stage; bounds memory. 0 = 2 x threads + 2.
  int max_frames_in_flight = 0;
  /// A progress line on stderr (the CLI enables it only on a terminal).
  bool show_progress = false;
  /// Checked between frames: when it becomes true the run stops reading and finishes cleanly.
  const std::atomic<bool>* stop_requested = nullptr;
  /// How a frame path is read; empty = read_mesh. A caller whose frames are already in memory
  /// (the Python bindings) names them and hands them over here; an exception is that frame's
  /// failure, as a reader's would be.
  std::function<LoadedMesh(const std::string& path)> read_frame;
  /// Called on the worker thread of each frame whose descriptors all succeeded, while the frame's
  /// context and its shared intermediates are alive (e.g. --per-vertex writes per-vertex values).
  /// An exception fails the frame as a descriptor's would.
  std::function<void(const FrameContext&)> frame_hook;
  /// When set, each matrix row's descriptor vectors are handed here as the row is taken, in row
  /// order, on the serial last stage (\p vector empty where the descriptor could not describe
  /// the frame), and RunResult::features stays empty: the feature tables are written while the
  /// run goes (see FeatureTableFiles) instead of held until the end.
  std::function<void(std::size_t descriptor, const Eigen::VectorXd& vector)> feature_rows;
  /// With feature_rows: reads back row \p row of descriptor \p d's vectors as feature_rows
  /// wrote them (float32), for several threads at once. The neighbour searches then keep the
  /// vectors in memory only up to neighbor_vector_memory_bytes (shared equally among the
  /// descriptors), a dense run up to dense_vector_memory_bytes, and read the later rows back
  /// (VectorRows); the results do not change.
  /// It must serve rows until the RunResult is gone (RunResult::transition_vectors reads through
  /// it), and with a continuation the earlier run's rows must be readable before the run starts.
  std::function<void(std::size_t descriptor, std::size_t row, float* values)> read_feature_row;
  double neighbor_vector_memory_bytes = std::numeric_limits<double>::infinity();
  /// Dense runs with feature_rows and read_feature_row: the earlier rows' vectors held in memory
  /// for the distances of later rows, at most this many bytes (as doubles, split among the
  /// descriptors by vector length); later rows are read back. The rows are then measured in
  /// blocks (up to 64, their vectors at most an eighth of this), so that a row not held is read
  /// once per block rather than once per pair. Infinite: every vector held, each row measured
  /// as its frame is taken.
  double dense_vector_memory_bytes = std::numeric_limits<double>::infinity();
  /// When set, the run continues this finished one (`seqsim --append`): frames_paths are its
  /// further frames, numbered after its frames, and the result covers both, as one run over all
  /// of them in that order would (the same seeds, units, matrices and lists). The caller checks
  /// that the settings are the ones it ran with. run_sequence takes its frames, vectors,
  /// matrices and lists (moves them out), so that they are held once.
  std::shared_ptr<RunContinuation> continuation;
};

/// A descriptor that could not describe a frame that read well: its matrices hold NaN in the
/// frame's row and column, its feature row is NaN; every other descriptor goes on.
struct DescriptorFailure {
  std::size_t descriptor = 0;  ///< position in RunConfig::descriptors
  std::string message;         ///< why, starting with the descriptor's name
};

/// What became of one input frame.
struct FrameRecord {
  std::size_t index = 0;  ///< position in the input
  std::string path;
  std::string clip;                ///< clip name (a directory, or a --clip name)
  std::size_t frame_in_clip = 0;  ///< position among the clip's input frames
  FrameStatus status = FrameStatus::Failed;
  std::string message;  ///< why it failed, naming the file and line; repairs made otherwise
  long matrix_row = -1;  ///< row in the distance matrices, -1 when left out
  std::size_t vertices = 0;
  std::size_t faces = 0;
  double area = 0.0;
  MeshReadStats read_stats;
  MeshRepairReport repair;  ///< what RunConfig::repair did to the frame
  double read_milliseconds = 0.0;  ///< reading and repairing
  std::vector<double> descriptor_milliseconds;  ///< one per descriptor, in config order
  std::vector<DescriptorFailure> descriptor_failures;  ///< of a frame with status ok
};

/// A finished run to continue (RunConfig::continuation), as read back from its directory.
struct RunContinuation {
  std::vector<FrameRecord> frames;  ///< every frame it took, in order
  /// The frame that fixed the run's units (its first frame that read), to be read again, and the
  /// units it gave, to check that it is unchanged.
  std::string first_frame_path;
  RunReference reference;
  long reference_frame = -1;
  /// Per descriptor, in RunConfig::descriptors order: the vectors of its matrix rows (empty
  /// where the descriptor could not describe the frame).
  std::vector<std::vector<Eigen::VectorXd>> vectors;
  /// A dense run: per descriptor, its N x N matrix.
  std::vector<MatrixXfRowMajor> distances;
  /// A --neighbors run: per descriptor, its lists (the pair counts included).
  std::vector<NeighborLists> neighbors;
  /// With RunConfig::transition_descriptor: the rows of its transition candidates.
  MatrixXiRowMajor transition_candidates;
  std::size_t failed_frames = 0;
  std::string source;  ///< the run directory, for messages

  /// Indexes the frames' files and clips for takes(); call once frames is filled.
  void index_frames();
  /// Whether a further frame \p path is new to the run (false for a file it has, however the path
  /// is written). When \p clip is the clip of the path's directory (default_clip_name), it
  /// becomes the clip of the run's frames from that directory, if any, so a clip goes on
  /// whatever the current directory.
  bool takes(const std::string& path, std::string& clip) const;

 private:
  std::set<std::string> frame_files_;                   // absolute, normalised
  std::map<std::string, std::string> directory_clips_;  // absolute directory -> clip
};

struct RunResult {
  std::vector<std::string> descriptor_names;
  std::vector<FrameRecord> frames;
  /// Per descriptor: N x N symmetric distances between the N frames that succeeded; NaN in the
  /// row and column of a frame the descriptor could not describe (FrameRecord::descriptor_failures).
  std::vector<MatrixXfRowMajor> distances;
  /// With RunConfig::neighbors = K > 0, instead of distances (which is then empty): per
  /// descriptor, every frame's K nearest frames.
  std::vector<NeighborLists> neighbors;
  /// With RunConfig::transition_descriptor set: its transition candidates, and its vectors by
  /// row (empty where it could not describe the frame), to evaluate the transition search's
  /// distances on demand.
  NeighborLists transition_candidates;
  int transition_descriptor = -1;  ///< RunConfig::transition_descriptor
  VectorRows transition_vectors;
  /// Per descriptor: N x D descriptor vectors; a NaN row where the descriptor failed. Empty
  /// when RunConfig::feature_rows took them.
  std::vector<MatrixXfRowMajor> features;
  /// Per descriptor: D, the length of its vectors (0 when it described no frame).
  std::vector<Eigen::Index> feature_dimensions;
  /// Per descriptor: how many frames it could not describe.
  std::vector<std::size_t> descriptor_failed_frames;
  /// Dense runs, per descriptor: the described rows whose vectors were not held but read back
  /// from the feature tables for later rows' distances (RunConfig::dense_vector_memory_bytes).
  std::vector<std::size_t> rows_read_back;
  RunReference reference;  ///< the run's units, from its first frame that read
  long reference_frame = -1;  ///< that frame's index; -1 when no frame read
  /// A continued run's streamed paths that the earlier run had, skipped.
  std::size_t frames_already_in_run = 0;
  double wall_seconds = 0.0;
  /// Wall time in the serial last stage: the distances to earlier frames, or the neighbour
  /// searches (which run parallel loops inside it).
  double similarity_seconds = 0.0;
  /// Wall time of making the run-level products (dictionaries) from the first frame, in
  /// parallel, before the frames are described (Descriptor::prepare_run).
  double preparation_seconds = 0.0;
  int threads = 0;
  /// Processes that shared the run (run_sequence_distributed); threads are each one's.
  int processes = 1;
  /// What a distributed run's processes sent each other, in bytes (0 for one process): rank
  /// 0's frame list and first frame, broadcast; the run-level products it prepared, broadcast;
  /// every rank's frame records and vectors, broadcast to every other; the distances or lists
  /// sent to rank 0.
  struct Communication {
    std::uint64_t frame_list_bytes = 0, run_state_bytes = 0, frame_bytes = 0, result_bytes = 0;
  } communication;
  bool stopped_on_error = false;  ///< on_error = fail and a frame failed
  bool stopped_on_memory = false;  ///< RunConfig::dense_memory_limit_bytes was reached
  bool interrupted = false;       ///< stop_requested was set
  std::size_t failed_frames = 0;
};

/// What a dense run of \p frames frames and \p descriptors descriptors needs for its matrices: the
/// growing lower triangles and the assembled matrices (1.5 x 4 N^2 bytes per descriptor) and
/// the transition search's double matrices (3 x 8 N^2).
double dense_matrix_bytes(std::size_t frames, std::size_t descriptors);

/// The transition candidates of a run with a transition descriptor, as pairs (row, listed row).
std::vector<std::pair<int, int>> transition_candidate_pairs(const RunResult& result);

/// D(i, j) of two matrix rows of such a run, from its transition vectors: what its dense matrix
/// would hold (the later row first, rounded to float32), NaN where the descriptor could not
/// describe a frame. The function refers to \p descriptor and \p result, which must outlive it.
std::function<double(int, int)> transition_pair_distance(const Descriptor& descriptor, const RunResult& result);

/// Runs the flow graph: serial reader -> limiter -> parallel descriptors -> sequencer ->
/// serial similarity stage that appends each frame's distances to all earlier frames (or, with
/// neighbors > 0, updates the nearest-neighbour lists).
/// Frame failures are recorded, never thrown; only a broken configuration throws (OptionError).
RunResult run_sequence(const RunConfig& config);

}  // namespace seqsim
