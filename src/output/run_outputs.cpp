#include "seqsim/output/run_outputs.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include <vector>
#include <sstream>

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/io/atomic_file.hpp"
#include "seqsim/io/csv_table.hpp"
#include "seqsim/version.hpp"
#include "run_json.hpp"

namespace seqsim {

namespace {

std::string frames_csv(const RunResult& result) {
  std::ostringstream out;
  out << std::setprecision(9);
  out << "index,path,clip,frame_in_clip,vertices,faces,area,status,message,failed_descriptors,matrix_row,"
         "degenerate_faces_dropped,duplicate_faces_dropped,unreferenced_vertices_dropped,holes_filled,read_ms";
  for (const auto& name : result.descriptor_names) out << "," << name << "_ms";
  out << "\n";
  for (const FrameRecord& frame : result.frames) {
    // A frame that read but that some descriptors could not describe: their names, and their
    // messages after the frame's own.
    std::string message = frame.message, failed;
    for (const DescriptorFailure& failure : frame.descriptor_failures) {
      message += (message.empty() ? "" : "; ") + failure.message;
      failed += (failed.empty() ? "" : ";") + result.descriptor_names[failure.descriptor];
    }
    out << frame.index << "," << csv_field(frame.path) << "," << csv_field(frame.clip) << ","
        << frame.frame_in_clip << "," << frame.vertices << "," << frame.faces << "," << frame.area << ","
        << frame_status_name(frame.status) << "," << csv_field(message) << "," << csv_field(failed) << ","
        << frame.matrix_row << ","
        << frame.read_stats.degenerate_faces_dropped << "," << frame.read_stats.duplicate_faces_dropped << ","
        << frame.read_stats.unreferenced_vertices_dropped << "," << frame.repair.holes_filled << ","
        << std::fixed << std::setprecision(3) << frame.read_milliseconds;
    for (std::size_t d = 0; d < result.descriptor_names.size(); ++d)
      out << "," << (d < frame.descriptor_milliseconds.size() ? frame.descriptor_milliseconds[d] : 0.0);
    out << std::defaultfloat << std::setprecision(9) << "\n";
  }
  return out.str();
}

/// Where relative frame paths in frames.csv start; later commands resolve them against it.
std::string working_directory() {
  std::error_code ec;
  const std::filesystem::path here = std::filesystem::current_path(ec);
  return ec ? std::string() : here.string();
}

}  // namespace

nlohmann::json descriptor_parameters_json(const Descriptor& descriptor) {
  using nlohmann::json;
  json parameters = json::object();
  for (const ParameterValue& p : descriptor.parameters()) {
    switch (p.kind) {
      case ParameterKind::integer:
      case ParameterKind::real: parameters[p.name] = json::parse(p.value); break;
      case ParameterKind::boolean: parameters[p.name] = p.value == "true"; break;
      case ParameterKind::list: parameters[p.name] = p.value.empty() ? json::array() : json(split_commas(p.value)); break;
      case ParameterKind::choice:
      case ParameterKind::text: parameters[p.name] = p.value; break;
    }
  }
  return parameters;
}

namespace {

nlohmann::json run_json(const RunConfig& config, const RunResult& result, const RunProvenance& provenance) {
  using nlohmann::json;
  json descriptors = json::array();
  for (std::size_t d = 0; d < config.descriptors.size(); ++d) {
    const Descriptor& descriptor = *config.descriptors[d];
    const json parameters = descriptor_parameters_json(descriptor);
    double total_ms = 0.0;
    for (const FrameRecord& frame : result.frames)
      if (d < frame.descriptor_milliseconds.size()) total_ms += frame.descriptor_milliseconds[d];
    const bool sparse = !result.neighbors.empty();
    json entry = {{"name", descriptor.name()},
                  {"metric", descriptor.uses_metric() ? json(metric_name(descriptor.metric())) : json(nullptr)},
                  {"parameters", parameters},
                  {"citation", descriptor.citation()},
                  {"matrix", sparse ? json(nullptr) : json(std::string(descriptor.name()) + ".npy")},
                  {"features", std::string(descriptor.name()) + ".features.npy"},
                  {"feature_dimension", d < result.feature_dimensions.size() ? result.feature_dimensions[d] : 0},
                  {"failed_frames", d < result.descriptor_failed_frames.size() ? result.descriptor_failed_frames[d] : 0},
                  {"total_cpu_ms", total_ms}};
    if (!sparse && d < result.rows_read_back.size()) entry["rows_read_back"] = result.rows_read_back[d];
    if (sparse && d < result.neighbors.size()) {
      const NeighborLists& lists = result.neighbors[d];
      entry["neighbors"] = std::string(descriptor.name()) + ".neighbors.npy";
      entry["neighbor_distances"] = std::string(descriptor.name()) + ".neighbor_distances.npy";
      entry["neighbor_search"] = {{"pairs", lists.pairs},
                                  {"exact_pairs", lists.exact_pairs},
                                  {"bound", descriptor.has_distance_bound()},
                                  {"rows_read_back", lists.rows_read_back}};
    }
    if (sparse && static_cast<int>(d) == result.transition_descriptor) {
      entry["transition_candidates"] = std::string(descriptor.name()) + ".transition_candidates.npy";
      entry["transition_min_gap_frames"] = config.transition_min_gap_frames;
    }
    descriptors.push_back(std::move(entry));
  }
  json failures = json::array();
  json descriptor_failures = json::array();
  std::size_t ok = 0;
  double read_ms = 0.0;
  for (const FrameRecord& frame : result.frames) {
    read_ms += frame.read_milliseconds;
    if (frame.status == FrameStatus::Ok) ++ok;
    else failures.push_back({{"index", frame.index}, {"path", frame.path}, {"message", frame.message}});
    for (const DescriptorFailure& failure : frame.descriptor_failures)
      descriptor_failures.push_back({{"descriptor", result.descriptor_names[failure.descriptor]},
                                     {"index", frame.index},
                                     {"path", frame.path},
                                     {"message", failure.message}});
  }
  // Clips in order of first appearance, with their frame counts.
  std::vector<std::pair<std::string, std::size_t>> clip_counts;
  for (const FrameRecord& frame : result.frames) {
    auto it = std::find_if(clip_counts.begin(), clip_counts.end(), [&](const auto& c) { return c.first == frame.clip; });
    if (it == clip_counts.end()) clip_counts.emplace_back(frame.clip, 1);
    else ++it->second;
  }
  json clips = json::array();
  for (const auto& [name, frames] : clip_counts) clips.push_back({{"name", name}, {"frames", frames}});
  return {{"seqsim_version", version_string},
          {"command_line", provenance.command_line},
          {"frame_source", provenance.frame_source},
          {"working_directory", working_directory()},
          {"keep_order", provenance.keep_order},
          {"seed", config.seed},
          {"sampling", sampling_scheme},
          {"neighbors", config.neighbors > 0 ? json(config.neighbors) : json(nullptr)},
          {"neighbors_approximate",
           config.neighbors > 0 && config.neighbor_candidates > 0 ? json(config.neighbor_candidates) : json(nullptr)},
          {"threads", result.threads},
          {"processes", result.processes},
          {"communication",
           result.processes > 1 ? json{{"frame_list_bytes", result.communication.frame_list_bytes},
                                       {"run_state_bytes", result.communication.run_state_bytes},
                                       {"frame_bytes", result.communication.frame_bytes},
                                       {"result_bytes", result.communication.result_bytes}}
                                : json(nullptr)},
          {"on_error", config.on_error == OnError::Fail ? "fail" : "skip"},
          {"reference_length", result.reference.length},
          {"reference_frame", result.reference_frame >= 0 ? json(result.reference_frame) : json(nullptr)},
          // The feature tables hold exactly the vectors the distances were computed from (the
          // run rounds them to float32 first): what --append and eval of a --neighbors run need.
          {"feature_tables_exact", true},
          {"first_frame_extent",
           {result.reference.first_frame_extent.x(), result.reference.first_frame_extent.y(),
            result.reference.first_frame_extent.z()}},
          {"up_axis", axis_name(config.up_axis)},
          {"repair",
           {{"fill_holes_max_edges", config.repair.max_hole_edges},
            {"smoothing_iterations", config.repair.smoothing_iterations}}},
          {"frames_total", result.frames.size()},
          {"frames_ok", ok},
          {"frames_failed", result.failed_frames},
          {"stopped_on_error", result.stopped_on_error},
          {"stopped_on_memory", result.stopped_on_memory},
          {"interrupted", result.interrupted},
          {"timings",
           {{"wall_seconds", result.wall_seconds},
            {"similarity_seconds", result.similarity_seconds},
            {"preparation_seconds", result.preparation_seconds},
            {"read_ms_total", read_ms}}},
          {"clips", clips},
          {"descriptors", descriptors},
          {"failures", failures},
          {"descriptor_failures", descriptor_failures}};
}

}  // namespace

namespace {

/// The temporary files (".NAME.tmp.PID", AtomicFile's and the write probe's) of processes that
/// no longer run: what a killed run leaves. A live process's are its own, in use.
std::size_t remove_dead_temporaries(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> dead;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto mark = name.rfind(".tmp.");
    if (name.empty() || name[0] != '.' || mark == std::string::npos || mark + 5 >= name.size()) continue;
    const std::string digits = name.substr(mark + 5);
    if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); }))
      continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    // A file, or a killed run's staging folder (StagingDirectory).
    if (pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH &&
        (it->is_regular_file(ec) || (name.rfind(".staging.tmp.", 0) == 0 && it->is_directory(ec))))
      dead.push_back(it->path());
  }
  std::size_t removed = 0;
  for (const fs::path& path : dead) removed += fs::remove_all(path, ec) > 0 ? 1 : 0;
  return removed;
}

/// Removes what an earlier run (and eval, transitions, plot) wrote into \p directory: its
/// run.json first, so the directory never looks like a finished run while it mixes two, then
/// frames.csv, the matrices and feature tables run.json names, and the known derived outputs.
/// Other files are left alone, except that when neither run.json nor frames.csv is there, files
/// under a descriptor's output names (NAME.npy, NAME.features.npy) are removed: what a run
/// killed part way through this removal leaves. \return the number of files and folders removed.
std::size_t remove_earlier_run(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(dir / "run.json", ec) && !fs::exists(dir / "frames.csv", ec)) {
    // A run killed while it removed an earlier run's outputs (run.json and frames.csv go first)
    // leaves matrices no run.json names: files under a descriptor's output names are seqsim's.
    std::size_t removed = 0;
    for (const std::string& name : descriptor_names())
      for (const char* suffix : {".npy", ".features.npy", ".neighbors.npy", ".neighbor_distances.npy", ".transition_candidates.npy"}) removed += fs::remove(dir / (name + suffix), ec) ? 1 : 0;
    return removed;
  }
  std::vector<std::string> names = {"run.json", "frames.csv", "transitions.json", "transitions.csv",
                                    "motion_graph.dot", "eval.json", "groundtruth.npy"};
  std::ifstream in(dir / "run.json", std::ios::binary);
  const nlohmann::json earlier = in ? nlohmann::json::parse(in, nullptr, false) : nlohmann::json();
  if (earlier.is_object() && earlier.contains("descriptors") && earlier["descriptors"].is_array())
    for (const auto& d : earlier["descriptors"])
      for (const char* key : {"matrix", "features", "neighbors", "neighbor_distances", "transition_candidates"})
        if (d.is_object() && d.contains(key) && d[key].is_string()) {
          const std::string name = d[key].get<std::string>();
          if (name.find('/') == std::string::npos && !name.empty() && name[0] != '.') names.push_back(name);
        }
  // seqsim eval --rerank: NAME.emr.npy beside each descriptor's matrix.
  if (earlier.is_object() && earlier.contains("descriptors") && earlier["descriptors"].is_array())
    for (const auto& d : earlier["descriptors"])
      if (d.is_object() && d.contains("name") && d["name"].is_string()) {
        const std::string name = d["name"].get<std::string>();
        if (name.find('/') == std::string::npos && !name.empty() && name[0] != '.') names.push_back(name + ".emr.npy");
      }
  std::size_t removed = 0;
  for (const std::string& name : names) removed += fs::remove(dir / name, ec) ? 1 : 0;
  for (const char* folder : {"roc", "plots", "per_vertex"}) {
    const auto count = fs::remove_all(dir / folder, ec);
    if (!ec && count != static_cast<std::uintmax_t>(-1)) removed += static_cast<std::size_t>(count);
  }
  return removed;
}

}  // namespace

std::size_t remove_derived_outputs(const std::string& directory) {
  namespace fs = std::filesystem;
  const fs::path dir(directory);
  std::error_code ec;
  std::size_t removed = fs::remove(dir / "run.json", ec) ? 1 : 0;  // first: no longer a finished run
  for (const char* name : {"transitions.json", "transitions.csv", "motion_graph.dot", "eval.json", "groundtruth.npy"})
    removed += fs::remove(dir / name, ec) ? 1 : 0;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto ends_with = [&](const std::string& suffix) {
      return name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    // The candidates too: a continued run without transitions has none, and would leave them.
    if ((ends_with(".emr.npy") || ends_with(".transition_candidates.npy")) && name[0] != '.')
      removed += fs::remove(it->path(), ec) ? 1 : 0;
  }
  for (const char* folder : {"roc", "plots"}) {
    const auto count = fs::remove_all(dir / folder, ec);
    if (!ec && count != static_cast<std::uintmax_t>(-1)) removed += static_cast<std::size_t>(count);
  }
  return removed;
}

std::size_t prepare_output_directory(const std::string& directory, bool keep_earlier_run) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(directory, ec) && !fs::is_directory(directory, ec))
    throw OutputError("output directory " + directory + " is an existing file, not a directory");
  fs::create_directories(directory, ec);
  if (ec) throw OutputError("cannot create output directory " + directory + ": " + ec.message());
  // The same kind of temporary name AtomicFile uses, so a leftover is recognisable.
  const fs::path probe = fs::path(directory) / (".seqsim-write-probe.tmp." + std::to_string(::getpid()));
  {
    std::ofstream out(probe, std::ios::binary | std::ios::trunc);
    out << "probe\n";
    out.flush();
    if (!out) {
      const int code = errno;
      out.close();
      fs::remove(probe, ec);
      throw OutputError("cannot write into output directory " + directory +
                        (code != 0 ? std::string(": ") + std::strerror(code) : std::string()));
    }
  }
  fs::remove(probe, ec);
  const std::size_t temporaries = remove_dead_temporaries(directory);
  return keep_earlier_run ? temporaries : temporaries + remove_earlier_run(directory);
}

void write_run_tables(const std::string& directory, const RunResult& result) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) throw OutputError("cannot create output directory " + directory + ": " + ec.message());
  const std::filesystem::path dir(directory);
  for (std::size_t d = 0; d < result.descriptor_names.size(); ++d) {
    const std::string& name = result.descriptor_names[d];
    if (!result.neighbors.empty()) {
      write_npy_int32((dir / (name + ".neighbors.npy")).string(), result.neighbors[d].rows);
      write_npy((dir / (name + ".neighbor_distances.npy")).string(), result.neighbors[d].distances);
      if (static_cast<int>(d) == result.transition_descriptor)
        write_npy_int32((dir / (name + ".transition_candidates.npy")).string(), result.transition_candidates.rows);
    } else {
      write_npy((dir / (name + ".npy")).string(), result.distances[d]);
    }
    if (d < result.features.size()) write_npy((dir / (name + ".features.npy")).string(), result.features[d]);
  }
  write_file_atomically((dir / "frames.csv").string(), frames_csv(result));
}

/// One table: its writer once the first vector gives the width, and the NaN rows before it.
struct FeatureTableFiles::Table {
  std::unique_ptr<NpyRowWriter> writer;
  Eigen::Index rows_before = 0;
};

FeatureTableFiles::FeatureTableFiles(std::string directory, std::vector<std::string> descriptor_names)
    : directory_(std::move(directory)), names_(std::move(descriptor_names)) {
  for (std::size_t d = 0; d < names_.size(); ++d) tables_.push_back(std::make_unique<Table>());
}

FeatureTableFiles::~FeatureTableFiles() = default;

void FeatureTableFiles::add_row(std::size_t d, const Eigen::VectorXd& vector) {
  Table& table = *tables_.at(d);
  if (!table.writer && vector.size() == 0) {
    ++table.rows_before;
    return;
  }
  const std::string path = (std::filesystem::path(directory_) / (names_[d] + ".features.npy")).string();
  if (!table.writer) {
    table.writer = std::make_unique<NpyRowWriter>(path, vector.size());
    const std::vector<float> nan_row(static_cast<std::size_t>(vector.size()), std::numeric_limits<float>::quiet_NaN());
    for (; table.rows_before > 0; --table.rows_before) table.writer->append(nan_row.data());
  }
  const Eigen::Index cols = table.writer->cols();
  if (vector.size() != 0 && vector.size() != cols)
    throw std::logic_error(names_[d] + ": a descriptor vector of " + std::to_string(vector.size()) +
                           " values after vectors of " + std::to_string(cols));
  Eigen::VectorXf row = vector.size() == 0 ? Eigen::VectorXf::Constant(cols, std::numeric_limits<float>::quiet_NaN())
                                           : Eigen::VectorXf(vector.cast<float>());
  table.writer->append(row.data());
}

void FeatureTableFiles::read_row(std::size_t d, std::size_t row, float* values) const {
  const Table& table = *tables_.at(d);
  if (!table.writer) throw std::logic_error(names_[d] + ": no feature row to read back");
  table.writer->read_row(static_cast<Eigen::Index>(row), values);
}

void FeatureTableFiles::finish() {
  for (std::size_t d = 0; d < names_.size(); ++d) {
    Table& table = *tables_[d];
    const std::string path = (std::filesystem::path(directory_) / (names_[d] + ".features.npy")).string();
    if (!table.writer) {  // no frame described: N x 0
      table.writer = std::make_unique<NpyRowWriter>(path, 0);
      for (; table.rows_before > 0; --table.rows_before) table.writer->append(nullptr);
    }
    table.writer->finish();
  }
}

void FeatureTableFiles::commit() {
  finish();
  for (const auto& table : tables_) table->writer->commit();
}

StagingDirectory::StagingDirectory(const std::string& directory)
    : directory_(directory),
      path_((std::filesystem::path(directory) / (".staging.tmp." + std::to_string(::getpid()))).string()) {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
  if (!std::filesystem::create_directory(path_, ec) || ec)
    throw OutputError("cannot create " + path_ + (ec ? ": " + ec.message() : std::string()));
}

StagingDirectory::~StagingDirectory() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void StagingDirectory::move_into_place() {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> files;
  for (fs::directory_iterator it(path_, ec), end; !ec && it != end; it.increment(ec)) files.push_back(it->path());
  if (ec) throw OutputError("cannot list " + path_ + ": " + ec.message());
  for (const fs::path& file : files) {
    const fs::path target = fs::path(directory_) / file.filename();
    fs::rename(file, target, ec);
    if (ec) throw OutputError("cannot move " + file.string() + " to " + target.string() + ": " + ec.message());
  }
}

void write_run_json(const std::string& directory, const RunConfig& config, const RunResult& result,
                    const RunProvenance& provenance) {
  const std::filesystem::path dir(directory);
  write_file_atomically((dir / "run.json").string(), run_json(config, result, provenance).dump(2) + "\n");
}

void write_run_outputs(const std::string& directory, const RunConfig& config, const RunResult& result,
                       const RunProvenance& provenance) {
  write_run_tables(directory, result);
  write_run_json(directory, config, result, provenance);
}

}  // namespace seqsim
