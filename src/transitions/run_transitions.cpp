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
#include "seqsim/io/atomic_file.hpp"
#include "seqsim/io/csv_table.hpp"
#include "seqsim/io/run_directory.hpp"

namespace seqsim {
std::vector<WeightedDescriptor> parse_transition_descriptors(const std::string& spec) {
  std::vector<WeightedDescriptor> list;
  std::istringstream parts(spec);
  std::string part;
  while (std::getline(parts, part, ',')) {
    if (part.empty()) continue;
    WeightedDescriptor entry;
    const auto colon = part.find(':');
    entry.name = part.substr(0, colon);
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

RunTransitions compute_run_transitions_among(const std::string& name, const std::vector<std::pair<int, int>>& candidates,
                                             const PairDistance& distance, const ClipLayout& layout,
                                             const TransitionParameters& parameters) {
  RunTransitions result;
  result.descriptors = {{name, 1.0}};
  result.parameters = parameters;
  result.search = find_transitions_among(candidates, distance, layout, parameters);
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
    json entry = {{"from_clip", from_clip}, {"from_frame", from_frame}, {"from_row", tr.from},
                  {"to_clip", to_clip},     {"to_frame", to_frame},     {"to_row", tr.to},
                  {"cost", tr.cost},        {"window", window},         {"blend_frames", tr.blend_frames},
                  {"in_graph", in_graph}};
    if (tr.search_from >= 0) {
      // Refined: the windowed minimum it came from (cost is D_w there) and D of the pair itself.
      entry["search_from_row"] = tr.search_from;
      entry["search_to_row"] = tr.search_to;
      entry["frame_cost"] = tr.frame_cost;
    }
    list.push_back(std::move(entry));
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
        {"neighbourhood_frames", t.parameters.neighbourhood_frames},
        {"refine_frames", t.parameters.refine_frames}}},
      {"half_window_frames", t.search.half_window},
      {"min_gap_frames", t.search.min_gap_frames},
      {"threshold_used", t.search.threshold},
      {"missing_pairs", t.search.missing_pairs},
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

RunDirectory read_run_directory(const std::string& directory, bool with_matrices) {
  const RunIndex index = read_run_index(directory);
  RunDirectory run;
  run.directory = directory;
  run.up = index.up;
  run.neighbor_lists = !index.descriptors.empty() && index.descriptors.front().matrix.empty();
  for (std::size_t d = 0; d < index.descriptors.size(); ++d) {
    run.descriptor_names.push_back(index.descriptors[d].name);
    if (with_matrices && !run.neighbor_lists) run.matrices.push_back(read_run_matrix(index, d));
  }
  std::vector<std::string> clips;
  std::vector<int> frame_numbers;
  for (std::size_t row = 0; row < index.rows(); ++row) {
    const RunFrame& frame = index.frame_of_row(row);
    run.row_paths.push_back(index.frame_path(frame));
    clips.push_back(frame.clip);
    frame_numbers.push_back(frame.frame_in_clip);
  }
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
