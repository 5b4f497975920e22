#include "seqsim/transitions/run_transitions.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <tuple>
#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/io/atomic_file.hpp"
#include "seqsim/io/csv_table.hpp"
#include "seqsim/output/run_outputs.hpp"

namespace seqsim {
namespace {

std::string canonical_name(const std::string& name) {
  try {
    return std::string(make_descriptor(name)->name());
  } catch (const OptionError&) {
    return name;  // not (or no longer) registered: match the run's own names as written
  }
}

}  // namespace

std::vector<WeightedDescriptor> parse_transition_descriptors(const std::string& spec) {
  std::vector<WeightedDescriptor> list;
  std::istringstream parts(spec);
  std::string part;
  while (std::getline(parts, part, ',')) {
    if (part.empty()) continue;
    WeightedDescriptor entry;
    const auto colon = part.find(':');
    entry.name = canonical_name(part.substr(0, colon));
    if (colon != std::string::npos) {
      const std::string weight = part.substr(colon + 1);
      const auto [ptr, ec] = std::from_chars(weight.data(), weight.data() + weight.size(), entry.weight);
      if (weight.empty() || ec != std::errc() || ptr != weight.data() + weight.size() || !(entry.weight > 0.0))
        throw OptionError("--transition-descriptor " + part + ": the weight must be a positive number");
    }
    list.push_back(entry);
  }
  if (list.empty()) throw OptionError("--transition-descriptor: no descriptor named");
  return list;
}

std::vector<WeightedDescriptor> default_transition_descriptors(const std::vector<std::string>& available) {
  // The temporal-sequence paper's ranking (section 5.2), then the reference results' AP for the
  // descriptors it did not compare.
  static const std::vector<std::string> preference = {
      "volume-spherical-rotation", "surface-spherical-rotation", "volume-spherical-pca", "surface-spherical-pca",
      "d2", "volume-shell", "surface-shell", "spin-image", "d1"};
  for (const std::string& name : preference)
    if (std::find(available.begin(), available.end(), name) != available.end()) return {{name, 1.0}};
  if (!available.empty()) return {{available.front(), 1.0}};
  throw OptionError("the run has no descriptor to find transitions with");
}

RunTransitions compute_run_transitions(const std::vector<std::string>& names,
                                       const std::vector<MatrixXfRowMajor>& matrices, const ClipLayout& layout,
                                       const std::vector<WeightedDescriptor>& descriptors,
                                       const TransitionParameters& parameters) {
  std::vector<std::pair<Eigen::MatrixXd, double>> weighted;
  for (const WeightedDescriptor& d : descriptors) {
    const auto it = std::find(names.begin(), names.end(), d.name);
    if (it == names.end()) throw OptionError("transition descriptor " + d.name + " was not computed in this run");
    weighted.emplace_back(matrices[static_cast<std::size_t>(it - names.begin())].cast<double>(), d.weight);
  }
  RunTransitions result;
  result.descriptors = descriptors;
  result.parameters = parameters;
  // One descriptor is used as it is; several are put on a common scale first.
  const Eigen::MatrixXd distance = weighted.size() == 1 ? weighted.front().first : combine_normalised(weighted);
  result.search = find_transitions(distance, layout, parameters);
  result.graph = build_motion_graph(layout, result.search.transitions);
  return result;
}

void write_transition_outputs(const std::string& directory, const RunTransitions& t, const ClipLayout& layout) {
  using nlohmann::json;
  const std::filesystem::path dir(directory);
  const int window = 2 * t.search.half_window + 1;
  std::ostringstream csv;
  csv << std::setprecision(9) << "from_clip,from_frame,to_clip,to_frame,cost,window,blend_frames,in_graph\n";
  json list = json::array();
  for (const Transition& tr : t.search.transitions) {
    const auto from_clip = layout.clip_names[static_cast<std::size_t>(layout.clip_of_row[static_cast<std::size_t>(tr.from)])];
    const auto to_clip = layout.clip_names[static_cast<std::size_t>(layout.clip_of_row[static_cast<std::size_t>(tr.to)])];
    const int from_frame = layout.frame_of_row[static_cast<std::size_t>(tr.from)];
    const int to_frame = layout.frame_of_row[static_cast<std::size_t>(tr.to)];
    const bool in_graph = std::any_of(t.graph.transitions.begin(), t.graph.transitions.end(),
                                      [&](const Transition& k) { return k.from == tr.from && k.to == tr.to; });
    csv << csv_field(from_clip) << "," << from_frame << "," << csv_field(to_clip) << "," << to_frame << "," << tr.cost
        << "," << window << "," << tr.blend_frames << "," << (in_graph ? 1 : 0) << "\n";
    list.push_back({{"from_clip", from_clip}, {"from_frame", from_frame}, {"from_row", tr.from},
                    {"to_clip", to_clip},     {"to_frame", to_frame},     {"to_row", tr.to},
                    {"cost", tr.cost},        {"window", window},         {"blend_frames", tr.blend_frames},
                    {"in_graph", in_graph}});
  }
  json descriptors = json::array();
  for (const auto& d : t.descriptors) descriptors.push_back({{"name", d.name}, {"weight", d.weight}});
  const json document = {
      {"descriptors", descriptors},
      {"parameters",
       {{"fps", t.parameters.fps},
        {"window_seconds", t.parameters.window_seconds},
        {"min_gap_seconds", t.parameters.min_gap_seconds},
        {"threshold", t.parameters.threshold},
        {"threshold_factor", t.parameters.threshold_factor},
        {"neighbourhood_frames", t.parameters.neighbourhood_frames}}},
      {"half_window_frames", t.search.half_window},
      {"min_gap_frames", t.search.min_gap_frames},
      {"threshold_used", t.search.threshold},
      {"transitions", list},
      {"motion_graph",
       {{"nodes", t.graph.node_count()},
        {"edges", t.graph.edges.size()},
        {"transitions", t.graph.transitions.size()},
        {"nodes_before_pruning", t.graph.nodes_before_pruning},
        {"edges_before_pruning", t.graph.edges_before_pruning},
        {"transitions_before_pruning", t.graph.transitions_before_pruning},
        {"strongly_connected_components_before_pruning", t.graph.components_before_pruning},
        {"nodes_removed", t.graph.nodes_before_pruning - t.graph.node_count()}}}};
  write_file_atomically((dir / "transitions.csv").string(), csv.str());
  write_file_atomically((dir / "motion_graph.dot").string(), motion_graph_dot(t.graph, layout));
  write_file_atomically((dir / "transitions.json").string(), document.dump(2) + "\n");
}

RunDirectory read_run_directory(const std::string& directory) {
  const std::filesystem::path dir(directory);
  RunDirectory run;
  run.directory = directory;
  const std::string run_json_path = (dir / "run.json").string();
  std::ifstream in(run_json_path);
  if (!in) throw InputError(run_json_path, 0, "cannot open (is this a finished seqsim run directory?)");
  nlohmann::json document;
  try {
    in >> document;
  } catch (const nlohmann::json::exception& error) {
    throw InputError(run_json_path, 0, std::string("not valid JSON: ") + error.what());
  }
  for (const auto& d : document.at("descriptors")) {
    run.descriptor_names.push_back(d.at("name").get<std::string>());
    run.matrices.push_back(read_npy((dir / d.at("matrix").get<std::string>()).string()));
  }
  const CsvTable frames = read_csv((dir / "frames.csv").string());
  const std::size_t row_column = frames.required_column("matrix_row");
  const std::size_t path_column = frames.required_column("path");
  const auto clip_column = frames.column("clip");
  const auto frame_column = frames.column("frame_in_clip");
  std::vector<std::tuple<long, std::string, std::string, int>> rows;  // row, path, clip, frame
  for (const CsvRecord& record : frames.records) {
    const long row = std::stol(record.fields[row_column]);
    if (row < 0) continue;
    const std::string clip = clip_column ? record.fields[*clip_column] : std::string(".");
    const int frame = frame_column ? std::stoi(record.fields[*frame_column]) : static_cast<int>(row);
    rows.emplace_back(row, record.fields[path_column], clip, frame);
  }
  std::sort(rows.begin(), rows.end());
  std::vector<std::string> clips;
  std::vector<int> frame_numbers;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (std::get<0>(rows[k]) != static_cast<long>(k))
      throw InputError(frames.path, 0, "matrix rows are not numbered 0..N-1");
    run.row_paths.push_back(std::get<1>(rows[k]));
    clips.push_back(std::get<2>(rows[k]));
    frame_numbers.push_back(std::get<3>(rows[k]));
  }
  for (std::size_t d = 0; d < run.matrices.size(); ++d)
    if (run.matrices[d].rows() != static_cast<Eigen::Index>(rows.size()))
      throw InputError((dir / (run.descriptor_names[d] + ".npy")).string(), 0,
                       "has " + std::to_string(run.matrices[d].rows()) + " rows but frames.csv lists " +
                           std::to_string(rows.size()) + " matrix rows");
  run.layout = ClipLayout::from_rows(clips, frame_numbers);
  return run;
}

int parse_frame_reference(const std::string& text, const ClipLayout& layout) {
  const auto colon = text.rfind(':');
  std::string clip = colon == std::string::npos ? std::string() : text.substr(0, colon);
  const std::string number = colon == std::string::npos ? text : text.substr(colon + 1);
  int frame = 0;
  const auto [ptr, ec] = std::from_chars(number.data(), number.data() + number.size(), frame);
  if (number.empty() || ec != std::errc() || ptr != number.data() + number.size())
    throw OptionError("frame reference '" + text + "': expected CLIP:FRAME or FRAME");
  if (clip.empty()) {
    if (layout.clip_names.size() != 1)
      throw OptionError("frame reference '" + text + "': the run has several clips, write CLIP:FRAME");
    clip = layout.clip_names.front();
  }
  for (int row = 0; row < layout.rows(); ++row)
    if (layout.clip_names[static_cast<std::size_t>(layout.clip_of_row[static_cast<std::size_t>(row)])] == clip &&
        layout.frame_of_row[static_cast<std::size_t>(row)] == frame)
      return row;
  throw OptionError("frame reference '" + text + "': no such frame with a matrix row in this run");
}

}  // namespace seqsim
