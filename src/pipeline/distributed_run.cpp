#include "seqsim/pipeline/distributed_run.hpp"

#include <cstdio>
#include <cstdlib>

#include "seqsim/core/error.hpp"

#ifdef SEQSIM_HAVE_MPI
#include <mpi.h>
#include <tbb/global_control.h>

#include <array>
#include <cmath>
#include <cstring>
#include <deque>
#include <type_traits>

#include "pipeline/run_stages.hpp"
#include "seqsim/descriptors/gaussian_mixture.hpp"
#include "seqsim/descriptors/template_descriptors.hpp"
#endif

namespace seqsim {

bool ProcessGroup::launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

#ifndef SEQSIM_HAVE_MPI

bool ProcessGroup::available() { return false; }

ProcessGroup::ProcessGroup(int&, char**&) {
  throw Error("this seqsim was built without MPI (-DSEQSIM_WITH_MPI=OFF, or libopenmpi-dev not found when it was "
              "configured); rebuild with it, or run seqsim without mpirun");
}
ProcessGroup::~ProcessGroup() = default;

void ProcessGroup::abort(int code, const std::string& message) const {
  if (!message.empty()) std::fprintf(stderr, "seqsim: %s\n", message.c_str());
  std::_Exit(code);
}

std::string ProcessGroup::broadcast(std::string text) const { return text; }

RunResult run_sequence_distributed(const RunConfig& config, const ProcessGroup&) { return run_sequence(config); }

#else

bool ProcessGroup::available() { return true; }

ProcessGroup::ProcessGroup(int& argc, char**& argv) {
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  threads_may_call_ = provided >= MPI_THREAD_SERIALIZED;
}

ProcessGroup::~ProcessGroup() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

void ProcessGroup::abort(int code, const std::string& message) const {
  if (!message.empty()) std::fprintf(stderr, "seqsim: rank %d of %d: %s\n", rank_, size_, message.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

namespace {

using namespace run_stages;
using Clock = std::chrono::steady_clock;

/// Messages of the progress of the describing ranks, to rank 0.
constexpr int tag_progress = 1, tag_described = 2, tag_results = 3;
/// MPI counts are ints: large buffers travel in pieces of this many bytes.
constexpr std::size_t piece_bytes = std::size_t{1} << 30;

/// A flat byte buffer of trivially copyable values, strings and float32 vectors.
class Bytes {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&value);
    data.insert(data.end(), p, p + sizeof(T));
  }
  void put(const std::string& text) {
    put<std::uint64_t>(text.size());
    data.insert(data.end(), text.begin(), text.end());
  }
  template <class T>
  void put_array(const T* values, std::size_t count) {
    put<std::uint64_t>(count);
    const auto* p = reinterpret_cast<const char*>(values);
    data.insert(data.end(), p, p + count * sizeof(T));
  }
  /// A descriptor vector, whose values are float32 already (compute_descriptors rounds them):
  /// sent as float32, received exactly.
  void put_vector(const Eigen::VectorXd& vector) {
    const Eigen::VectorXf values = vector.cast<float>();
    put_array(values.data(), static_cast<std::size_t>(values.size()));
  }
  std::vector<char> data;
};

class ByteReader {
 public:
  explicit ByteReader(const std::vector<char>& data) : at_(data.data()), end_(data.data() + data.size()) {}
  template <class T>
  T get() {
    T value;
    take(&value, sizeof(T));
    return value;
  }
  std::string get_string() {
    std::string text(get<std::uint64_t>(), '\0');
    take(text.data(), text.size());
    return text;
  }
  template <class T>
  std::vector<T> get_array() {
    std::vector<T> values(get<std::uint64_t>());
    take(values.data(), values.size() * sizeof(T));
    return values;
  }
  Eigen::VectorXd get_vector() {
    const std::vector<float> values = get_array<float>();
    return Eigen::Map<const Eigen::VectorXf>(values.data(), static_cast<Eigen::Index>(values.size())).cast<double>();
  }

 private:
  void take(void* to, std::size_t bytes) {
    if (static_cast<std::size_t>(end_ - at_) < bytes) throw std::logic_error("distributed run: a message ends early");
    if (bytes > 0) std::memcpy(to, at_, bytes);
    at_ += bytes;
  }
  const char* at_;
  const char* end_;
};

/// Rank \p root's \p data on every rank. \return its size in bytes.
std::size_t broadcast_bytes(std::vector<char>& data, int root) {
  std::uint64_t size = data.size();
  MPI_Bcast(&size, 1, MPI_UINT64_T, root, MPI_COMM_WORLD);
  data.resize(size);
  for (std::size_t at = 0; at < size; at += piece_bytes)
    MPI_Bcast(data.data() + at, static_cast<int>(std::min(piece_bytes, size - at)), MPI_BYTE, root, MPI_COMM_WORLD);
  return size;
}

void send_bytes(const std::vector<char>& data, int to, int tag) {
  const std::uint64_t size = data.size();
  MPI_Send(&size, 1, MPI_UINT64_T, to, tag, MPI_COMM_WORLD);
  for (std::size_t at = 0; at < size; at += piece_bytes)
    MPI_Send(data.data() + at, static_cast<int>(std::min(piece_bytes, size - at)), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

std::vector<char> receive_bytes(int from, int tag) {
  std::uint64_t size = 0;
  MPI_Recv(&size, 1, MPI_UINT64_T, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  std::vector<char> data(size);
  for (std::size_t at = 0; at < size; at += piece_bytes)
    MPI_Recv(data.data() + at, static_cast<int>(std::min(piece_bytes, size - at)), MPI_BYTE, from, tag, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
  return data;
}

void put_record(Bytes& out, const FrameRecord& record) {
  out.put<std::uint64_t>(record.index);
  out.put(record.path);
  out.put(record.clip);
  out.put<std::uint64_t>(record.frame_in_clip);
  out.put<std::int32_t>(record.status == FrameStatus::Ok ? 1 : 0);
  out.put(record.message);
  out.put<std::uint64_t>(record.vertices);
  out.put<std::uint64_t>(record.faces);
  out.put(record.area);
  out.put(record.read_stats);
  out.put(record.repair);
  out.put(record.read_milliseconds);
  out.put_array(record.descriptor_milliseconds.data(), record.descriptor_milliseconds.size());
  out.put<std::uint64_t>(record.descriptor_failures.size());
  for (const DescriptorFailure& failure : record.descriptor_failures) {
    out.put<std::uint64_t>(failure.descriptor);
    out.put(failure.message);
  }
}

FrameRecord get_record(ByteReader& in) {
  FrameRecord record;
  record.index = in.get<std::uint64_t>();
  record.path = in.get_string();
  record.clip = in.get_string();
  record.frame_in_clip = in.get<std::uint64_t>();
  record.status = in.get<std::int32_t>() == 1 ? FrameStatus::Ok : FrameStatus::Failed;
  record.message = in.get_string();
  record.vertices = in.get<std::uint64_t>();
  record.faces = in.get<std::uint64_t>();
  record.area = in.get<double>();
  record.read_stats = in.get<MeshReadStats>();
  record.repair = in.get<MeshRepairReport>();
  record.read_milliseconds = in.get<double>();
  record.descriptor_milliseconds = in.get_array<double>();
  const auto failures = in.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < failures; ++k) {
    DescriptorFailure failure;
    failure.descriptor = in.get<std::uint64_t>();
    failure.message = in.get_string();
    record.descriptor_failures.push_back(std::move(failure));
  }
  return record;
}

void put_lists(Bytes& out, const NeighborLists& lists) {
  out.put_array(lists.rows.data(), static_cast<std::size_t>(lists.rows.size()));
  out.put_array(lists.distances.data(), static_cast<std::size_t>(lists.distances.size()));
  out.put(lists.pairs);
  out.put(lists.exact_pairs);
}

/// Appends the lists in \p in (rows x k, from rank \p from) to \p lists at row \p first.
void get_lists(ByteReader& in, NeighborLists& lists, Eigen::Index first, Eigen::Index rows, int from) {
  const std::vector<std::int32_t> listed = in.get_array<std::int32_t>();
  const std::vector<float> distances = in.get_array<float>();
  const Eigen::Index k = lists.rows.cols();
  if (static_cast<Eigen::Index>(listed.size()) != rows * k || static_cast<Eigen::Index>(distances.size()) != rows * k)
    throw std::logic_error("distributed run: neighbour lists of the wrong size from rank " + std::to_string(from));
  if (rows > 0) {
    lists.rows.middleRows(first, rows) = Eigen::Map<const MatrixXiRowMajor>(listed.data(), rows, k);
    lists.distances.middleRows(first, rows) = Eigen::Map<const MatrixXfRowMajor>(distances.data(), rows, k);
  }
  lists.pairs += in.get<std::uint64_t>();
  lists.exact_pairs += in.get<std::uint64_t>();
}

template <class Matrix>
void put_matrix(Bytes& out, const Matrix& m) {
  out.put<std::int64_t>(m.rows());
  out.put<std::int64_t>(m.cols());
  out.put_array(m.data(), static_cast<std::size_t>(m.size()));
}

template <class Matrix>
Matrix get_matrix(ByteReader& in) {
  const auto rows = in.get<std::int64_t>(), cols = in.get<std::int64_t>();
  const auto values = in.get_array<typename Matrix::Scalar>();
  if (static_cast<std::int64_t>(values.size()) != rows * cols) throw std::logic_error("distributed run: a matrix of the wrong size");
  Matrix m(rows, cols);
  std::copy(values.begin(), values.end(), m.data());  // the same storage order on both sides
  return m;
}

/// The run-level products the families make (RunContext::product): the spectral family's GMM
/// dictionaries and the template family's prepared templates, with their keys. A product of
/// another type would be prepared by each process itself, deterministically, to the same value.
using PreparedTemplates = std::shared_ptr<const std::vector<PreparedTemplate>>;

void put_run_products(Bytes& out, const RunContext& run) {
  const auto dictionaries = run.made_products<GaussianMixture>();
  out.put<std::uint64_t>(dictionaries.size());
  for (const auto& [key, mixture] : dictionaries) {
    out.put(key);
    put_matrix(out, mixture->weights);
    put_matrix(out, mixture->means);
    put_matrix(out, mixture->variances);
  }
  const auto templates = run.made_products<PreparedTemplates>();
  out.put<std::uint64_t>(templates.size());
  for (const auto& [key, prepared] : templates) {
    out.put(key);
    out.put<std::uint64_t>((*prepared)->size());
    for (const PreparedTemplate& t : **prepared) {
      out.put(t.label);
      put_matrix(out, t.mesh.V);
      put_matrix(out, t.mesh.F);
      put_matrix(out, t.own_feature);
      put_matrix(out, t.basis.vectors);
      put_matrix(out, t.basis.B);
      put_matrix(out, t.basis.values);
      put_matrix(out, t.basis.mean);
      out.put(t.basis.unit);
    }
  }
}

void take_run_products(ByteReader& in, const RunContext& run) {
  const auto dictionaries = in.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < dictionaries; ++k) {
    const std::string key = in.get_string();
    GaussianMixture mixture;
    mixture.weights = get_matrix<Eigen::VectorXd>(in);
    mixture.means = get_matrix<Eigen::MatrixXd>(in);
    mixture.variances = get_matrix<Eigen::MatrixXd>(in);
    run.provide_product<GaussianMixture>(key, std::move(mixture));
  }
  const auto template_sets = in.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < template_sets; ++k) {
    const std::string key = in.get_string();
    auto prepared = std::make_shared<std::vector<PreparedTemplate>>(in.get<std::uint64_t>());
    for (PreparedTemplate& t : *prepared) {
      t.label = in.get_string();
      t.mesh.V = get_matrix<Vertices>(in);
      t.mesh.F = get_matrix<Faces>(in);
      t.own_feature = get_matrix<Eigen::VectorXd>(in);
      t.basis.vectors = get_matrix<Eigen::MatrixXd>(in);
      t.basis.B = get_matrix<Eigen::VectorXd>(in);
      t.basis.values = get_matrix<Eigen::VectorXd>(in);
      t.basis.mean = get_matrix<Eigen::VectorXd>(in);
      t.basis.unit = in.get<double>();
    }
    run.provide_product<PreparedTemplates>(key, PreparedTemplates(std::move(prepared)));
  }
}

/// Rank \p r's share [first, last) of \p count items, in order.
std::pair<std::size_t, std::size_t> block_of(std::size_t count, int r, int ranks) {
  const auto at = [&](int k) { return static_cast<std::size_t>(static_cast<unsigned long long>(count) * k / ranks); };
  return {at(r), at(r + 1)};
}

/// Rank \p r's band of the lower triangle's rows [first, last) of \p rows rows, row i having i
/// pairs: near-equal pair counts.
std::pair<std::size_t, std::size_t> band_of(std::size_t rows, int r, int ranks) {
  const auto at = [&](int k) {
    if (k >= ranks) return rows;
    return static_cast<std::size_t>(std::llround(static_cast<double>(rows) * std::sqrt(static_cast<double>(k) / ranks)));
  };
  return {at(r), at(r + 1)};
}

/// The progress of the describing stage of the whole job, drawn on rank 0 from the counts the
/// other ranks send it now and then (only while rank 0 draws a line at all).
class JobProgress {
 public:
  JobProgress(const ProcessGroup& group, bool enabled, std::size_t total)
      : group_(group), enabled_(enabled), line_(enabled && group.rank() == 0, total),
        counts_(static_cast<std::size_t>(group.size()), {0, 0}) {}

  /// A frame of this rank was taken (on the serial stage).
  void taken(bool failed) {
    auto& mine = counts_[static_cast<std::size_t>(group_.rank())];
    ++mine[0];
    mine[1] += failed ? 1 : 0;
    if (!enabled_) return;
    if (group_.rank() == 0) {
      int waiting = 0;
      MPI_Status status;
      while (MPI_Iprobe(MPI_ANY_SOURCE, tag_progress, MPI_COMM_WORLD, &waiting, &status), waiting) receive(status);
      draw();
    } else if (Clock::now() - last_sent_ > std::chrono::milliseconds(250)) {
      last_sent_ = Clock::now();
      sent_.push_back(mine);
      requests_.emplace_back();
      MPI_Isend(sent_.back().data(), 2, MPI_UINT64_T, 0, tag_progress, MPI_COMM_WORLD, &requests_.back());
    }
  }

  /// This rank has described its frames: rank 0 waits for the others' last counts.
  void finish() {
    if (!enabled_) return;
    if (group_.rank() != 0) {
      if (!requests_.empty()) MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
      MPI_Send(counts_[static_cast<std::size_t>(group_.rank())].data(), 2, MPI_UINT64_T, 0, tag_described, MPI_COMM_WORLD);
      return;
    }
    for (int done = 1; done < group_.size();) {
      MPI_Status status;
      MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
      if (status.MPI_TAG != tag_progress && status.MPI_TAG != tag_described)
        throw std::logic_error("distributed run: an unexpected message");
      done += status.MPI_TAG == tag_described ? 1 : 0;
      receive(status);
      draw();
    }
    line_.finish();
  }

 private:
  void receive(const MPI_Status& status) {
    std::array<std::uint64_t, 2> counts{};
    MPI_Recv(counts.data(), 2, MPI_UINT64_T, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    counts_[static_cast<std::size_t>(status.MPI_SOURCE)] = counts;
  }
  void draw() {
    std::uint64_t done = 0, failed = 0;
    for (const auto& c : counts_) done += c[0], failed += c[1];
    line_.update(done, failed);
  }

  const ProcessGroup& group_;
  bool enabled_;
  ProgressLine line_;
  std::vector<std::array<std::uint64_t, 2>> counts_;  // [rank]: frames taken, failed
  Clock::time_point last_sent_{};
  std::deque<std::array<std::uint64_t, 2>> sent_;     // buffers of the sends in flight
  std::vector<MPI_Request> requests_;
};

RunResult distributed(const RunConfig& config, const ProcessGroup& group) {
  const auto start = Clock::now();
  const int ranks = group.size(), me = group.rank();
  const int threads = thread_count(config);
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));

  // 1. The frame list, and the run's first frame that reads, from rank 0.
  std::vector<std::string> paths, clips;
  Bytes header;
  if (me == 0) {
    // The paths and clips as one process's reader takes them, then its rule for the first
    // frame: the first that reads, with an area (the frames before it fail, here and later).
    FrameSource scan(config);
    for (std::string path, clip; scan.next_path(path, clip);) paths.push_back(path), clips.push_back(clip);
    long reference = -1;
    TriangleSoup first;
    for (std::size_t k = 0; k < paths.size() && reference < 0; ++k) {
      FramePtr work = scan.read(k, paths[k], clips[k]);
      if (work->record.status != FrameStatus::Ok) continue;  // met again, and reported, by its rank
      reference = static_cast<long>(k);
      first = std::move(*work->mesh);
    }
    header.put<std::uint64_t>(paths.size());
    for (std::size_t k = 0; k < paths.size(); ++k) header.put(paths[k]), header.put(clips[k]);
    header.put<std::int64_t>(reference);
    header.put_array(first.V.data(), static_cast<std::size_t>(first.V.size()));
    header.put_array(first.F.data(), static_cast<std::size_t>(first.F.size()));
    header.put<std::int32_t>(config.show_progress && group.threads_may_call() ? 1 : 0);
  }
  RunResult::Communication sent;
  sent.frame_list_bytes = broadcast_bytes(header.data, 0);
  ByteReader in(header.data);
  const auto n = static_cast<std::size_t>(in.get<std::uint64_t>());
  if (me != 0) {
    for (std::size_t k = 0; k < n; ++k) {
      paths.push_back(in.get_string());
      clips.push_back(in.get_string());
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) in.get_string(), in.get_string();
  }
  const long reference_frame = static_cast<long>(in.get<std::int64_t>());
  TriangleSoup first;
  const std::vector<double> vertices = in.get_array<double>();
  const std::vector<int> faces = in.get_array<int>();
  first.V = Eigen::Map<const Vertices>(vertices.data(), static_cast<Eigen::Index>(vertices.size() / 3), 3);
  first.F = Eigen::Map<const Faces>(faces.data(), static_cast<Eigen::Index>(faces.size() / 3), 3);
  const bool show_progress = in.get<std::int32_t>() == 1;
  const std::shared_ptr<const RunContext> run =
      reference_frame >= 0 ? RunContext::from_first_frame(first, config.up_axis) : nullptr;

  // The serial stage that takes the frames in input order, made before any frame is described
  // (its searches check their options). The approximate search is rank 0's alone; the other
  // searches are shared out below. feature_rows is rank 0's.
  const bool approximate = config.neighbors > 0 && config.neighbor_candidates > 0;
  RunConfig taking = config;
  if (me != 0) taking.feature_rows = nullptr;
  RunResult result;
  for (const auto& descriptor : config.descriptors) result.descriptor_names.emplace_back(descriptor->name());
  if (config.neighbors > 0) result.transition_descriptor = config.transition_descriptor;
  ProgressLine quiet(false, 0);
  const bool takes_frames = me == 0 || !approximate;
  SimilarityAccumulator accumulator(taking, result, quiet,
                                    approximate ? Similarity::as_frames_arrive : Similarity::supplied_later);

  // 2. This rank's block, described by the flow graph.
  const auto [block_first, block_last] = block_of(n, me, ranks);
  RunConfig share = config;
  share.path_stream = nullptr;
  share.frame_paths.assign(paths.begin() + static_cast<std::ptrdiff_t>(block_first),
                           paths.begin() + static_cast<std::ptrdiff_t>(block_last));
  share.frame_clips.assign(clips.begin() + static_cast<std::ptrdiff_t>(block_first),
                           clips.begin() + static_cast<std::ptrdiff_t>(block_last));
  std::map<std::string, std::size_t> frames_in_clip;  // of the blocks before
  for (std::size_t k = 0; k < block_first; ++k) ++frames_in_clip[clips[k]];
  FrameSource source(share, run, reference_frame, std::move(frames_in_clip));
  JobProgress progress(group, show_progress, n);
  std::vector<FramePtr> described;
  const auto take = [&](FrameWork& work) {
    const bool failed = work.record.status != FrameStatus::Ok;
    progress.taken(failed);
    described.push_back(std::make_shared<FrameWork>(std::move(work)));
    return !(failed && config.on_error == OnError::Fail);  // the frames after it are not taken
  };

  // The run-level preparation, once: rank 0 describes the run's first frame, which makes what the
  // families prepare from it (dictionaries, templates), and sends those products to the others
  // before they describe anything. When that frame is the first of rank 0's block (the input's
  // first frame read), it is that description, taken as the block's first frame.
  std::size_t graph_first = block_first;
  bool go_on = true;
  Bytes state;
  if (me == 0 && run) {
    if (static_cast<std::size_t>(reference_frame) == block_first && block_first < block_last) {
      std::string path, clip;
      source.next_path(path, clip);
      FramePtr work = source.read(block_first, path, clip);
      compute_descriptors(*work, share, wants_bound_keys(config));
      go_on = take(*work);
      ++graph_first;
    } else {
      RunConfig preparing = share;
      preparing.frame_hook = nullptr;  // not a frame of this block: nothing of it is written
      FrameWork work;
      work.record.index = static_cast<std::size_t>(reference_frame);
      work.record.status = FrameStatus::Ok;
      work.mesh = std::make_unique<TriangleSoup>(first);
      work.run = run;
      compute_descriptors(work, preparing, wants_bound_keys(config));
    }
    put_run_products(state, *run);
  }
  sent.run_state_bytes = broadcast_bytes(state.data, 0);
  if (me != 0 && run) {
    ByteReader products(state.data);
    take_run_products(products, *run);
  }
    // Bound keys as one process computes them, so that a key that cannot be made fails that
  // descriptor's frame the same way; they are not sent (the exact search makes them again).
  if (go_on) run_frame_graph(share, source, graph_first, wants_bound_keys(config), take);
  progress.finish();
  const auto describe_end = Clock::now();

  // 3. Every rank's frames on every rank, taken in input order as one process would take them.
  const bool interrupted_here = config.stop_requested && config.stop_requested->load();
  Bytes mine;
  mine.put<std::int32_t>(interrupted_here ? 1 : 0);
  mine.put<std::uint64_t>(described.size());
  for (const FramePtr& work : described) {
    put_record(mine, work->record);
    mine.put<std::uint64_t>(work->features.size());
    for (const Eigen::VectorXd& vector : work->features) mine.put_vector(vector);
  }
  described.clear();
  bool interrupted = false, gap = false;
  for (int r = 0; r < ranks; ++r) {
    std::vector<char> data = r == me ? std::move(mine.data) : std::vector<char>();
    sent.frame_bytes += broadcast_bytes(data, r);
    ByteReader frames(data);
    interrupted = frames.get<std::int32_t>() == 1 || interrupted;
    const auto count = static_cast<std::size_t>(frames.get<std::uint64_t>());
    for (std::size_t k = 0; k < count; ++k) {
      FrameWork work;
      work.record = get_record(frames);
      const auto vectors = frames.get<std::uint64_t>();
      for (std::uint64_t d = 0; d < vectors; ++d) work.features.push_back(frames.get_vector());
      work.bound_keys.assign(work.features.size(), Eigen::VectorXd());
      if (takes_frames && !gap && !accumulator.closed()) accumulator.append(work);
    }
    // An interrupted rank's block ends early: the frames after it are not the run's.
    const auto [first_of_r, last_of_r] = block_of(n, r, ranks);
    if (count < last_of_r - first_of_r) gap = true;
  }

  // 4. The distances, each rank its share, to rank 0.
  const std::size_t rows = accumulator.rows();
  const std::size_t descriptors = config.descriptors.size();
  if (config.neighbors == 0) {
    const auto [band_first, band_last] = band_of(rows, me, ranks);
    std::vector<std::vector<std::vector<float>>> band(descriptors);  // [descriptor][row - band_first]
    for (std::size_t d = 0; d < descriptors; ++d) {
      const Descriptor& descriptor = *config.descriptors[d];
      const std::vector<Eigen::VectorXd>& vectors = accumulator.vectors(d);
      band[d].resize(band_last - band_first);
      tbb::parallel_for(band_first, band_last, [&, first_row = band_first](std::size_t i) {
        band[d][i - first_row] = distance_row(descriptor, vectors[i], vectors, i, false);  // as one process's
      });
    }
    if (me != 0) {
      Bytes out;
      for (const auto& rows_of_descriptor : band)
        for (const auto& row : rows_of_descriptor)
          out.data.insert(out.data.end(), reinterpret_cast<const char*>(row.data()),
                          reinterpret_cast<const char*>(row.data() + row.size()));
      band.clear();
      send_bytes(out.data, 0, tag_results);
    } else {
      std::vector<std::vector<std::vector<float>>> all(descriptors, std::vector<std::vector<float>>(rows));
      for (std::size_t d = 0; d < descriptors; ++d)
        for (std::size_t i = band_first; i < band_last; ++i) all[d][i] = std::move(band[d][i - band_first]);
      for (int r = 1; r < ranks; ++r) {
        const std::vector<char> data = receive_bytes(r, tag_results);
        sent.result_bytes += data.size();
        const auto [first_row, last_row] = band_of(rows, r, ranks);
        const char* at = data.data();
        for (std::size_t d = 0; d < descriptors; ++d)
          for (std::size_t i = first_row; i < last_row; ++i) {
            if (static_cast<std::size_t>(data.data() + data.size() - at) < i * sizeof(float))
              throw std::logic_error("distributed run: distance rows of the wrong size from rank " + std::to_string(r));
            all[d][i].resize(i);
            std::memcpy(all[d][i].data(), at, i * sizeof(float));
            at += i * sizeof(float);
          }
        if (at != data.data() + data.size())
          throw std::logic_error("distributed run: distance rows of the wrong size from rank " + std::to_string(r));
      }
      for (std::size_t d = 0; d < descriptors; ++d) accumulator.set_dense_rows(d, std::move(all[d]));
    }
  } else if (!approximate) {
    const auto [share_first, share_last] = block_of(rows, me, ranks);
    Bytes out;
    for (std::size_t d = 0; d < descriptors; ++d) {
      const Descriptor& descriptor = *config.descriptors[d];
      const std::vector<Eigen::VectorXd>& vectors = accumulator.vectors(d);
      std::vector<Eigen::VectorXd> keys;
      if (descriptor.has_distance_bound()) {
        keys.resize(vectors.size());
        tbb::parallel_for(std::size_t{0}, vectors.size(), [&](std::size_t j) {
          if (vectors[j].size() > 0) keys[j] = descriptor.distance_bound_key(vectors[j]);
        });
      }
      const bool with_outside = static_cast<int>(d) == config.transition_descriptor;
      NeighborLists outside;
      const NeighborLists lists = exact_neighbor_rows(
          descriptor, config.neighbors, vectors, keys, share_first, share_last,
          with_outside ? std::function<bool(std::size_t, std::size_t)>(
                             [&](std::size_t earlier, std::size_t row) { return accumulator.inside_band(earlier, row); })
                       : std::function<bool(std::size_t, std::size_t)>(),
          with_outside ? &outside : nullptr);
      put_lists(out, lists);
      if (with_outside) put_lists(out, outside);
    }
    if (me != 0) {
      send_bytes(out.data, 0, tag_results);
    } else {
      const auto empty = [&] {
        NeighborLists lists;
        lists.rows = MatrixXiRowMajor::Constant(static_cast<Eigen::Index>(rows), config.neighbors, -1);
        lists.distances = MatrixXfRowMajor::Constant(static_cast<Eigen::Index>(rows), config.neighbors,
                                                     std::numeric_limits<float>::quiet_NaN());
        return lists;
      };
      std::vector<NeighborLists> all(descriptors);
      for (auto& lists : all) lists = empty();
      NeighborLists outside = config.transition_descriptor >= 0 ? empty() : NeighborLists{};
      for (int r = 0; r < ranks; ++r) {
        const std::vector<char> data = r == 0 ? std::move(out.data) : receive_bytes(r, tag_results);
        if (r != 0) sent.result_bytes += data.size();
        ByteReader lists(data);
        const auto [first_row, last_row] = block_of(rows, r, ranks);
        const auto at = static_cast<Eigen::Index>(first_row), count = static_cast<Eigen::Index>(last_row - first_row);
        for (std::size_t d = 0; d < descriptors; ++d) {
          get_lists(lists, all[d], at, count, r);
          if (static_cast<int>(d) == config.transition_descriptor) get_lists(lists, outside, at, count, r);
        }
      }
      accumulator.set_neighbor_lists(std::move(all), std::move(outside));
    }
  }
  if (me != 0) {
    RunResult other;
    other.processes = ranks;
    other.threads = threads;
    return other;
  }
  accumulator.finish();
  result.threads = threads;
  result.processes = ranks;
  result.communication = sent;
  if (run) result.reference = run->reference();
  result.reference_frame = reference_frame;
  result.interrupted = interrupted;
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  result.similarity_seconds = std::chrono::duration<double>(Clock::now() - describe_end).count();
  return result;
}

}  // namespace

std::string ProcessGroup::broadcast(std::string text) const {
  std::vector<char> data(text.begin(), text.end());
  broadcast_bytes(data, 0);
  return std::string(data.begin(), data.end());
}

RunResult run_sequence_distributed(const RunConfig& config, const ProcessGroup& group) {
  check_config(config);
  if (config.continuation) throw OptionError("--append is not available under MPI: continue the run with one process");
  try {
    return distributed(config, group);
  } catch (const std::exception& error) {
    group.abort(1, error.what());
  }
}

#endif

}  // namespace seqsim
