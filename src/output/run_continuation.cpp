#include "seqsim/output/run_continuation.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "run_json.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/io/csv_table.hpp"
#include "seqsim/io/run_directory.hpp"

namespace seqsim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// "--append: RUN was run with WHAT; this run has NOW".
[[noreturn]] void differs(const std::string& directory, const std::string& what, const std::string& then,
                          const std::string& now) {
  throw OptionError("--append: " + directory + " was run with " + what + " " + then + ", this run has " + now +
                    "; a run is continued with its own settings");
}

json read_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open");
  json document = json::parse(in, nullptr, false);
  if (!document.is_object()) throw InputError(path, 0, "not a JSON object");
  return document;
}

template <typename Number>
Number number_field(const CsvTable& table, const CsvRecord& record, const char* column) {
  const std::string& text = record.fields[table.required_column(column)];
  Number value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    throw InputError(table.path, record.line, std::string(column) + " '" + text + "' is not a number");
  return value;
}

double real_field(const CsvTable& table, const CsvRecord& record, const std::string& column) {
  const std::string& text = record.fields[table.required_column(column)];
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value)) return value;
  } catch (const std::exception&) {
  }
  throw InputError(table.path, record.line, column + " '" + text + "' is not a number");
}

/// The settings that make a run's numbers what they are, compared one by one.
void check_settings(const std::string& directory, const json& run, const RunIndex& index, const RunConfig& config) {
  std::string then_names, now_names;
  for (const auto& d : index.descriptors) then_names += (then_names.empty() ? "" : ",") + d.name;
  for (const auto& d : config.descriptors) now_names += (now_names.empty() ? "" : ",") + std::string(d->name());
  if (then_names != now_names) differs(directory, "descriptors", then_names, now_names + " (-d)");
  for (std::size_t d = 0; d < config.descriptors.size(); ++d) {
    const Descriptor& descriptor = *config.descriptors[d];
    const json& entry = run["descriptors"][d];
    const std::string name(descriptor.name());
    const json metric = descriptor.uses_metric() ? json(metric_name(descriptor.metric())) : json(nullptr);
    if (!entry.contains("metric") || entry["metric"] != metric)
      differs(directory, name + " metric", entry.contains("metric") ? entry["metric"].dump() : "(none)", metric.dump());
    const json parameters = descriptor_parameters_json(descriptor);
    const json earlier = entry.contains("parameters") ? entry["parameters"] : json::object();
    for (const auto& [key, value] : parameters.items())
      if (!earlier.contains(key) || earlier[key] != value)
        differs(directory, name + "." + key + " =", earlier.contains(key) ? earlier[key].dump() : "(none)", value.dump());
  }
  const json sampling = run.value("sampling", json());
  if (sampling != json(sampling_scheme))
    differs(directory, "the draws of",
            sampling.is_null() ? "an earlier seqsim (a seed per frame, random CF sources)" : sampling.dump(),
            "\"" + std::string(sampling_scheme) + "\"");
  const json seed = run.value("seed", json());
  if (seed != json(config.seed)) differs(directory, "--seed", seed.dump(), std::to_string(config.seed));
  if (index.up && *index.up != config.up_axis)
    differs(directory, "--up", axis_name(*index.up), axis_name(config.up_axis));
  // Runs before the repairs existed repaired nothing.
  const json repair = run.value("repair", json::object());
  const int holes_then = repair.value("fill_holes_max_edges", 0), smoothing_then = repair.value("smoothing_iterations", 0);
  if (holes_then != config.repair.max_hole_edges)
    differs(directory, "--fill-holes", std::to_string(holes_then), std::to_string(config.repair.max_hole_edges));
  if (smoothing_then != config.repair.smoothing_iterations)
    differs(directory, "--smooth", std::to_string(smoothing_then), std::to_string(config.repair.smoothing_iterations));
  const json neighbors = run.value("neighbors", json());
  const json now = config.neighbors > 0 ? json(config.neighbors) : json(nullptr);
  if (neighbors != now)
    differs(directory, "--neighbors", neighbors.is_null() ? "0 (dense matrices)" : neighbors.dump(),
            config.neighbors > 0 ? std::to_string(config.neighbors) : "0 (dense matrices)");
  const json approximate = run.value("neighbors_approximate", json());
  const json approximate_now = config.neighbors > 0 && config.neighbor_candidates > 0 ? json(config.neighbor_candidates) : json(nullptr);
  if (approximate != approximate_now)
    differs(directory, "--neighbors-approximate", approximate.is_null() ? "0 (exact lists)" : approximate.dump(),
            approximate_now.is_null() ? "0 (exact lists)" : approximate_now.dump());
  if (config.neighbors > 0 && config.transition_descriptor >= 0) {
    const std::size_t d = static_cast<std::size_t>(config.transition_descriptor);
    const json& entry = run["descriptors"][d];
    const std::string name(config.descriptors[d]->name());
    if (!entry.contains("transition_candidates") || !entry["transition_candidates"].is_string())
      throw OptionError("--append: " + directory + " holds no transition candidates for " + name +
                        " (it ran with --no-transitions or another --transition-descriptor): continue it with the "
                        "same transition settings, or add --no-transitions");
    const json gap = entry.value("transition_min_gap_frames", json());
    if (gap != json(config.transition_min_gap_frames))
      differs(directory, "a playback band (--min-gap x --fps) of", gap.dump() + " frames",
              std::to_string(config.transition_min_gap_frames) + " frames");
  }
}

/// frames.csv and the failures of run.json back as the records the run wrote them from.
std::vector<FrameRecord> read_records(const RunIndex& index, const json& run, const RunConfig& config) {
  const CsvTable table = read_csv(index.frames_csv_path);
  const std::string& path = index.run_json_path;
  std::map<std::size_t, std::string> failures;  // frame index -> message
  std::map<std::size_t, std::vector<DescriptorFailure>> descriptor_failures;
  std::map<std::string, std::size_t> position;
  for (std::size_t d = 0; d < config.descriptors.size(); ++d) position[std::string(config.descriptors[d]->name())] = d;
  try {
    for (const json& f : run.at("failures")) failures[f.at("index").get<std::size_t>()] = f.at("message").get<std::string>();
    for (const json& f : run.at("descriptor_failures")) {
      const auto it = position.find(f.at("descriptor").get<std::string>());
      if (it == position.end()) throw InputError(path, 0, "a descriptor failure names an unknown descriptor");
      descriptor_failures[f.at("index").get<std::size_t>()].push_back({it->second, f.at("message").get<std::string>()});
    }
  } catch (const json::exception& error) {
    throw InputError(path, 0, std::string("malformed failures: ") + error.what());
  }
  std::vector<FrameRecord> records;
  for (std::size_t k = 0; k < table.records.size(); ++k) {
    const CsvRecord& row = table.records[k];
    const RunFrame& frame = index.frames[k];
    FrameRecord record;
    record.index = number_field<std::size_t>(table, row, "index");
    if (record.index != k) throw InputError(table.path, row.line, "index " + std::to_string(record.index) + " out of order");
    record.path = frame.path;
    if (!fs::path(frame.path).is_absolute()) {
      std::error_code ec;
      const fs::path here = fs::current_path(ec);
      if (ec || index.working_directory.empty() || here != fs::path(index.working_directory))
        record.path = fs::absolute(index.frame_path(frame), ec).lexically_normal().string();
    }
    record.clip = frame.clip;
    record.frame_in_clip = static_cast<std::size_t>(frame.frame_in_clip);
    record.status = frame.status;
    record.matrix_row = frame.matrix_row;
    record.vertices = number_field<std::size_t>(table, row, "vertices");
    record.faces = number_field<std::size_t>(table, row, "faces");
    record.area = real_field(table, row, "area");
    record.read_stats.degenerate_faces_dropped = number_field<std::size_t>(table, row, "degenerate_faces_dropped");
    record.read_stats.duplicate_faces_dropped = number_field<std::size_t>(table, row, "duplicate_faces_dropped");
    record.read_stats.unreferenced_vertices_dropped =
        number_field<std::size_t>(table, row, "unreferenced_vertices_dropped");
    if (table.column("holes_filled")) record.repair.holes_filled = number_field<std::size_t>(table, row, "holes_filled");
    record.read_milliseconds = real_field(table, row, "read_ms");
    for (const auto& descriptor : config.descriptors)
      record.descriptor_milliseconds.push_back(real_field(table, row, std::string(descriptor->name()) + "_ms"));
    if (auto it = descriptor_failures.find(k); it != descriptor_failures.end()) record.descriptor_failures = it->second;
    // frames.csv joins the frame's own message and its descriptors' with "; ".
    std::string message = row.fields[table.required_column("message")], joined;
    for (const DescriptorFailure& failure : record.descriptor_failures)
      joined += (joined.empty() ? "" : "; ") + failure.message;
    if (!joined.empty()) {
      if (message == joined) message.clear();
      else if (message.size() > joined.size() + 2 && message.compare(message.size() - joined.size(), joined.size(), joined) == 0)
        message.resize(message.size() - joined.size() - 2);
      else
        throw InputError(table.path, row.line, "the message does not end with the descriptor failures run.json lists");
    }
    if (auto it = failures.find(k); it != failures.end()) message = it->second;
    record.message = message;
    records.push_back(std::move(record));
  }
  return records;
}

}  // namespace

std::shared_ptr<RunContinuation> read_run_continuation(const std::string& directory, const RunConfig& config) {
  const std::string run_json_path = (fs::path(directory) / "run.json").string();
  std::error_code ec;
  if (!fs::is_regular_file(run_json_path, ec))
    throw OptionError("--append: " + directory + " holds no finished run (no run.json) to continue");
  const RunIndex index = read_run_index(directory);
  const json run = read_json(run_json_path);
  if (run.value("feature_tables_exact", false) != true)
    throw OptionError("--append: " + directory + " was written by an earlier seqsim, whose distances were not computed "
                      "from the float32 vectors its feature tables hold, so it cannot be continued exactly; run it again");
  if (run.value("stopped_on_error", false) == true)
    throw OptionError("--append: " + directory + " stopped at a frame that could not be read (--on-error fail; see its "
                      "run.json failures): one run over these frames stops there too. Replace the frame and run again, "
                      "or run with --on-error skip");
  if (run["descriptors"].size() != index.descriptors.size()) throw InputError(run_json_path, 0, "malformed descriptors");
  check_settings(directory, run, index, config);

  auto earlier = std::make_shared<RunContinuation>();
  earlier->source = directory;
  earlier->frames = read_records(index, run, config);
  earlier->index_frames();
  for (const FrameRecord& frame : earlier->frames)
    if (frame.status != FrameStatus::Ok) ++earlier->failed_frames;
  // The frame that fixed the run's units: the first that read (which a later failure of its
  // descriptor stage still leaves failed).
  const json reference_frame = run.value("reference_frame", json());
  if (reference_frame.is_null()) {  // no frame read: the first new frame that reads fixes the units
    if (earlier->failed_frames != earlier->frames.size())
      throw InputError(run_json_path, 0, "reference_frame is null, but frames read");
  } else {
    if (!reference_frame.is_number_integer() || reference_frame.get<long>() < 0 ||
        reference_frame.get<std::size_t>() >= earlier->frames.size())
      throw InputError(run_json_path, 0, "reference_frame is not the index of one of its frames");
    earlier->reference_frame = reference_frame.get<long>();
    earlier->first_frame_path = index.frame_path(index.frames[reference_frame.get<std::size_t>()]);
  }
  try {
    earlier->reference.length = run.at("reference_length").get<double>();
    const json& extent = run.at("first_frame_extent");
    for (int a = 0; a < 3; ++a) earlier->reference.first_frame_extent[a] = extent.at(static_cast<std::size_t>(a)).get<double>();
  } catch (const json::exception&) {
    throw InputError(run_json_path, 0, "no reference_length and first_frame_extent (written by seqsim 0.1 and later)");
  }
  earlier->reference.up_axis = config.up_axis;

  const std::size_t rows = index.rows();
  for (std::size_t d = 0; d < config.descriptors.size(); ++d) {
    const RunDescriptorFiles& files = index.descriptors[d];
    if (files.features.empty()) throw InputError(run_json_path, 0, "descriptor " + files.name + " names no feature table");
    const std::string table_path = (fs::path(directory) / files.features).string();
    const MatrixXfRowMajor table = read_npy(table_path);
    if (static_cast<std::size_t>(table.rows()) != rows)
      throw InputError(table_path, 0, std::to_string(table.rows()) + " rows, but frames.csv has " + std::to_string(rows) +
                                          " matrix rows");
    std::vector<Eigen::VectorXd> vectors(rows);
    for (std::size_t i = 0; i < rows; ++i) {
      const auto row = table.row(static_cast<Eigen::Index>(i));
      const Eigen::Index nan = row.array().isNaN().count();
      if (nan == row.size()) continue;  // a frame the descriptor could not describe
      if (nan > 0 || !row.allFinite())
        throw InputError(table_path, 0, "row " + std::to_string(i) + " mixes NaN or infinite values with numbers");
      vectors[i] = row.transpose().cast<double>();
    }
    earlier->vectors.push_back(std::move(vectors));
    if (config.neighbors > 0) {
      RunNeighbors lists = read_run_neighbors(index, d);
      NeighborLists restored;
      restored.rows = std::move(lists.rows);
      restored.distances = std::move(lists.distances);
      const json& search = run["descriptors"][d].value("neighbor_search", json::object());
      restored.pairs = search.value("pairs", std::uint64_t{0});
      restored.exact_pairs = search.value("exact_pairs", std::uint64_t{0});
      earlier->neighbors.push_back(std::move(restored));
      if (static_cast<int>(d) == config.transition_descriptor) {
        const std::string name = run["descriptors"][d]["transition_candidates"].get<std::string>();
        if (name.find('/') != std::string::npos || name.empty() || name[0] == '.')
          throw InputError(run_json_path, 0, "transition_candidates must name a file inside the run directory");
        earlier->transition_candidates = read_npy_int32((fs::path(directory) / name).string());
      }
    } else {
      earlier->distances.push_back(read_run_matrix(index, d));
    }
  }
  return earlier;
}

}  // namespace seqsim
