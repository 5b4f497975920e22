#include "seqsim/io/run_directory.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "seqsim/core/error.hpp"
#include "seqsim/io/csv_table.hpp"

namespace seqsim {
namespace {

namespace fs = std::filesystem;

template <class Integer>
Integer parse_integer(const std::string& text, const std::string& path, std::size_t line, const char* column) {
  Integer value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size())
    throw InputError(path, line, std::string(column) + " '" + text + "' is not an integer");
  return value;
}

nlohmann::json read_json_object(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open: not a finished seqsim run directory");
  const nlohmann::json document = nlohmann::json::parse(in, nullptr, false);
  if (document.is_discarded()) throw InputError(path, 0, "not valid JSON");
  if (!document.is_object()) throw InputError(path, 0, "not a JSON object");
  return document;
}

/// A parameter's value as --param takes it: numbers and booleans as JSON writes them, a list
/// joined by commas, a string as it is.
std::string parameter_text(const nlohmann::json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_array()) {
    std::string joined;
    for (const auto& item : value) joined += (joined.empty() ? "" : ",") + parameter_text(item);
    return joined;
  }
  return value.dump();
}

/// A file name inside the run directory: no absolute path, no way out of it.
bool is_plain_relative(const std::string& name) {
  if (name.empty()) return false;
  const fs::path p(name);
  if (p.is_absolute()) return false;
  for (const auto& part : p)
    if (part == "..") return false;
  return true;
}

void read_run_json(RunIndex& run) {
  const std::string& path = run.run_json_path;
  const nlohmann::json document = read_json_object(path);
  if (!document.contains("descriptors") || !document["descriptors"].is_array())
    throw InputError(path, 0, "no \"descriptors\" array");
  if (document.contains("up_axis")) {
    if (!document["up_axis"].is_string()) throw InputError(path, 0, "\"up_axis\" is not a string");
    try {
      run.up = parse_axis(document["up_axis"].get<std::string>());
    } catch (const OptionError&) {
      throw InputError(path, 0, "\"up_axis\" is not x, y or z");
    }
  }
  if (document.contains("working_directory")) {
    if (!document["working_directory"].is_string()) throw InputError(path, 0, "\"working_directory\" is not a string");
    run.working_directory = document["working_directory"].get<std::string>();
  }
  for (const auto& entry : document["descriptors"]) {
    if (!entry.is_object() || !entry.contains("name") || !entry["name"].is_string())
      throw InputError(path, 0, "a descriptor entry lacks a \"name\" string");
    RunDescriptorFiles files;
    files.name = entry["name"].get<std::string>();
    // A dense run names a matrix; a --neighbors run has "matrix": null and names its lists.
    const auto text = [&](const char* key) {
      if (!entry.contains(key) || entry[key].is_null()) return std::string();
      if (!entry[key].is_string()) throw InputError(path, 0, "descriptor " + files.name + ": \"" + key + "\" is not a string");
      return entry[key].get<std::string>();
    };
    files.matrix = text("matrix");
    files.neighbors = text("neighbors");
    files.neighbor_distances = text("neighbor_distances");
    if (files.matrix.empty() && (files.neighbors.empty() || files.neighbor_distances.empty()))
      throw InputError(path, 0, "descriptor " + files.name +
                                    " names neither a \"matrix\" nor \"neighbors\" and \"neighbor_distances\" files");
    if (entry.contains("features")) {
      if (!entry["features"].is_string()) throw InputError(path, 0, "descriptor " + files.name + ": \"features\" is not a string");
      files.features = entry["features"].get<std::string>();
    }
    if (entry.contains("metric") && entry["metric"].is_string()) files.metric = entry["metric"].get<std::string>();
    if (entry.contains("parameters") && entry["parameters"].is_object())
      for (const auto& [name, value] : entry["parameters"].items()) files.parameters.emplace_back(name, parameter_text(value));
    // The name becomes a file name (roc/<name>.csv, plots).
    if (files.name.empty() || files.name.find_first_of("/\\") != std::string::npos)
      throw InputError(path, 0, "descriptor name '" + files.name + "' is not a plain name");
    bool inside = true;
    for (const std::string* file : {&files.matrix, &files.features, &files.neighbors, &files.neighbor_distances})
      inside = inside && (file->empty() || is_plain_relative(*file));
    if (!inside)
      throw InputError(path, 0, "descriptor " + files.name + ": its files must lie inside the run directory");
    for (const auto& other : run.descriptors)
      if (other.name == files.name) throw InputError(path, 0, "descriptor " + files.name + " is listed twice");
    run.descriptors.push_back(std::move(files));
  }
}

void read_frames_csv(RunIndex& run) {
  const std::string& path = run.frames_csv_path;
  const CsvTable table = read_csv(path);
  const std::size_t path_column = table.required_column("path");
  const std::size_t status_column = table.required_column("status");
  const std::size_t row_column = table.required_column("matrix_row");
  const std::optional<std::size_t> clip_column = table.column("clip");
  const std::optional<std::size_t> frame_column = table.column("frame_in_clip");
  std::vector<long> rows;
  for (const CsvRecord& record : table.records) {
    RunFrame frame;
    frame.line = record.line;
    frame.path = record.fields[path_column];
    const auto status = parse_frame_status(record.fields[status_column]);
    if (!status)
      throw InputError(path, record.line, "status '" + record.fields[status_column] + "' is not ok or failed");
    frame.status = *status;
    frame.matrix_row = parse_integer<long>(record.fields[row_column], path, record.line, "matrix_row");
    frame.clip = clip_column ? record.fields[*clip_column] : std::string(".");
    if (frame_column) {
      frame.frame_in_clip = parse_integer<int>(record.fields[*frame_column], path, record.line, "frame_in_clip");
      if (frame.frame_in_clip < 0) throw InputError(path, record.line, "frame_in_clip is negative");
    } else {
      frame.frame_in_clip = static_cast<int>(run.frames.size());  // older runs: one clip in file order
    }
    if (frame.matrix_row < -1) throw InputError(path, record.line, "matrix_row is below -1");
    if (frame.matrix_row >= 0 && frame.status != FrameStatus::Ok)
      throw InputError(path, record.line, "a failed frame has a matrix row");
    if (frame.path.empty()) throw InputError(path, record.line, "empty path");
    run.frames.push_back(std::move(frame));
  }
  std::size_t with_row = 0;
  for (const RunFrame& frame : run.frames) with_row += frame.matrix_row >= 0;
  constexpr std::size_t none = static_cast<std::size_t>(-1);
  run.row_frames.assign(with_row, none);
  for (std::size_t k = 0; k < run.frames.size(); ++k) {
    const RunFrame& frame = run.frames[k];
    if (frame.matrix_row < 0) continue;
    const auto row = static_cast<std::size_t>(frame.matrix_row);
    if (row >= with_row)
      throw InputError(path, frame.line,
                       "matrix_row " + std::to_string(row) + " is beyond the " + std::to_string(with_row) +
                           " frames that have one (rows must be numbered 0..N-1)");
    if (run.row_frames[row] != none)
      throw InputError(path, frame.line, "matrix_row " + std::to_string(row) + " appears twice");
    run.row_frames[row] = k;
  }
}

}  // namespace

std::string RunIndex::frame_path(const RunFrame& frame) const {
  const fs::path p(frame.path);
  if (p.is_absolute() || working_directory.empty()) return frame.path;
  return (fs::path(working_directory) / p).lexically_normal().string();
}

RunIndex read_run_index(const std::string& directory) {
  RunIndex run;
  run.directory = directory;
  run.run_json_path = (fs::path(directory) / "run.json").string();
  run.frames_csv_path = (fs::path(directory) / "frames.csv").string();
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) throw InputError(directory, 0, "not a directory (a seqsim run directory expected)");
  read_run_json(run);
  read_frames_csv(run);
  return run;
}

MatrixXfRowMajor read_run_matrix(const RunIndex& run, std::size_t d) {
  const RunDescriptorFiles& files = run.descriptors.at(d);
  if (files.matrix.empty())
    throw InputError(run.run_json_path, 0,
                     "descriptor " + files.name +
                         " has nearest-neighbour lists (the run used --neighbors), not a dense distance matrix; "
                         "this needs the dense matrices: run seqsim again without --neighbors");
  const std::string path = (fs::path(run.directory) / run.descriptors.at(d).matrix).string();
  const auto n = static_cast<Eigen::Index>(run.rows());
  // The expected size is known before reading: a wrong one is refused before any allocation.
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (!ec && size > 4096 + static_cast<std::uintmax_t>(n) * static_cast<std::uintmax_t>(n) * 8)
    throw InputError(path, 0,
                     "is too large for a " + std::to_string(n) + " x " + std::to_string(n) + " matrix (" +
                         run.frames_csv_path + " lists " + std::to_string(n) + " matrix rows)");
  MatrixXfRowMajor matrix = read_npy(path);
  if (matrix.rows() != n || matrix.cols() != n)
    throw InputError(path, 0,
                     "is " + std::to_string(matrix.rows()) + " x " + std::to_string(matrix.cols()) + " but " +
                         run.frames_csv_path + " lists " + std::to_string(n) + " matrix rows");
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      const float value = matrix(i, j);
      if (std::isinf(value) || value < 0.0f)
        throw InputError(path, 0,
                         "entry (" + std::to_string(i) + ", " + std::to_string(j) + ") = " + std::to_string(value) +
                             " is not a distance (negative or infinite)");
    }
  return matrix;
}

RunNeighbors read_run_neighbors(const RunIndex& run, std::size_t d) {
  const RunDescriptorFiles& files = run.descriptors.at(d);
  if (files.neighbors.empty())
    throw InputError(run.run_json_path, 0, "descriptor " + files.name + " has a dense matrix, not neighbour lists");
  const std::string rows_path = (fs::path(run.directory) / files.neighbors).string();
  const std::string distances_path = (fs::path(run.directory) / files.neighbor_distances).string();
  RunNeighbors lists;
  lists.rows = read_npy_int32(rows_path);
  lists.distances = read_npy(distances_path);
  const auto n = static_cast<Eigen::Index>(run.rows());
  if (lists.rows.rows() != n)
    throw InputError(rows_path, 0,
                     "has " + std::to_string(lists.rows.rows()) + " rows but " + run.frames_csv_path + " lists " +
                         std::to_string(n) + " matrix rows");
  if (lists.distances.rows() != lists.rows.rows() || lists.distances.cols() != lists.rows.cols())
    throw InputError(distances_path, 0, "does not have the shape of " + rows_path);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index c = 0; c < lists.rows.cols(); ++c) {
      const std::int32_t j = lists.rows(i, c);
      const float value = lists.distances(i, c);
      const std::string where = "row " + std::to_string(i) + ", column " + std::to_string(c);
      if (j < -1 || j >= n || j == i)
        throw InputError(rows_path, 0, where + ": " + std::to_string(j) + " is not another row of the run");
      if (j == -1 ? !std::isnan(value) : !(value >= 0.0f && std::isfinite(value)))
        throw InputError(distances_path, 0,
                         where + ": " + std::to_string(value) +
                             (j == -1 ? " beside a padding -1 (NaN expected)" : " is not a distance"));
    }
  return lists;
}

}  // namespace seqsim
