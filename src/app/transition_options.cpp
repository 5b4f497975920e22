#include "transition_options.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/io/run_directory.hpp"
#include "seqsim/output/run_features.hpp"

namespace po = boost::program_options;

namespace seqsim::app {

po::options_description transition_options_description(TransitionOptions& o) {
  po::options_description options("Transitions (motion graph)");
  auto& p = o.parameters;
  options.add_options()
      ("fps", po::value(&p.fps)->default_value(p.fps), "frame rate of the clips, frames per second, in (0, 1000]")
      ("window", po::value(&p.window_seconds)->default_value(p.window_seconds, "0.333"),
       "seconds of frames compared around each frame (time-filtered distance), in [0, 3600]")
      ("min-gap", po::value(&p.min_gap_seconds)->default_value(p.min_gap_seconds, "1"),
       "seconds, in [0, 3600]: frames of one clip closer than this are playback, not transitions")
      ("transition-threshold", po::value(&p.threshold)->default_value(p.threshold, "0"),
       "absolute threshold on the filtered distance, >= 0; 0 = relative (--transition-factor)")
      ("transition-factor", po::value(&p.threshold_factor)->default_value(p.threshold_factor, "1.5"),
       "relative threshold: this multiple, in (0, 1e6], of the median distance between consecutive frames")
      ("refine-frames", po::value(&p.refine_frames)->default_value(p.refine_frames),
       "move each transition to the pair of most alike single frames within this many frames of it, "
       "in [0, 100]; 0 = the windowed minima as found")
      ("transition-descriptor", po::value(&o.descriptors)->default_value(o.descriptors),
       "descriptor(s) driving transitions: auto (the paper's best present), NAME, or NAME:W,NAME:W (weights > 0)");
  return options;
}

std::vector<WeightedDescriptor> transition_descriptors(const TransitionOptions& options,
                                                       const std::vector<std::string>& names) {
  if (options.descriptors == "auto") return default_transition_descriptors(names);
  std::vector<WeightedDescriptor> chosen = parse_transition_descriptors(options.descriptors);
  for (WeightedDescriptor& d : chosen) {
    // Registry aliases (shell) name the run's descriptors by their full names (surface-shell).
    try {
      d.name = std::string(make_descriptor(d.name)->name());
    } catch (const OptionError&) {
      // not (or no longer) registered: match the run's own names as written
    }
    if (std::find(names.begin(), names.end(), d.name) == names.end())
      throw OptionError("--transition-descriptor " + d.name + ": not among the descriptors of this run");
  }
  return chosen;
}

void check_transition_options(const TransitionOptions& options,
                              const std::vector<std::shared_ptr<Descriptor>>& descriptors) {
  validate(options.parameters);
  std::vector<std::string> names;
  for (const auto& descriptor : descriptors) names.emplace_back(descriptor->name());
  transition_descriptors(options, names);
}

namespace {

std::string transition_summary(const RunTransitions& transitions, const std::string& driver) {
  char line[256];
  std::snprintf(line, sizeof line, "%zu transitions by %s (threshold %.4g); motion graph %zu of %zu frames, %zu edges",
                transitions.search.transitions.size(), driver.c_str(), transitions.search.threshold,
                transitions.graph.node_count(), transitions.graph.nodes_before_pruning, transitions.graph.edges.size());
  std::string summary = line;
  if (transitions.search.missing_pairs > 0)
    summary += "; " + std::to_string(transitions.search.missing_pairs) +
               " pairs left out (NaN: a descriptor could not describe a frame)";
  return summary;
}

}  // namespace

std::string find_and_write_transitions(const std::string& directory, const std::vector<std::string>& names,
                                       const std::vector<MatrixXfRowMajor>& matrices, const ClipLayout& layout,
                                       const TransitionOptions& options) {
  const auto descriptors = transition_descriptors(options, names);
  const RunTransitions transitions = compute_run_transitions(names, matrices, layout, descriptors, options.parameters);
  write_transition_outputs(directory, transitions, layout);
  std::string driver;
  for (const auto& d : descriptors) driver += (driver.empty() ? "" : "+") + d.name;
  return transition_summary(transitions, driver);
}

std::string find_and_write_neighbor_transitions(const std::string& directory, const std::string& name,
                                                const Descriptor& descriptor, const RunResult& result,
                                                const ClipLayout& layout, const TransitionOptions& options) {
  const RunTransitions transitions =
      compute_run_transitions_among(name, transition_candidate_pairs(result), transition_pair_distance(descriptor, result),
                                    layout, options.parameters);
  write_transition_outputs(directory, transitions, layout);
  return transition_summary(transitions, name) + " (among each frame's " +
         std::to_string(result.transition_candidates.rows.cols()) +
         " nearest frames outside its playback band)";
}

RunTransitions run_directory_transitions(const RunDirectory& run, const TransitionOptions& options, std::string* driver,
                                         std::string* among) {
  const auto descriptors = transition_descriptors(options, run.descriptor_names);
  driver->clear();
  for (const auto& d : descriptors) *driver += (driver->empty() ? "" : "+") + d.name;
  if (!run.neighbor_lists)
    return compute_run_transitions(run.descriptor_names, run.matrices, run.layout, descriptors, options.parameters);
  // A --neighbors run: the candidates it collected for one descriptor, in its playback band.
  if (descriptors.size() != 1)
    throw OptionError(run.directory + " has neighbour lists: transitions are searched with one descriptor, and "
                      "--transition-descriptor names " + std::to_string(descriptors.size()));
  const std::string& name = descriptors.front().name;
  const std::size_t d = static_cast<std::size_t>(
      std::find(run.descriptor_names.begin(), run.descriptor_names.end(), name) - run.descriptor_names.begin());
  const RunIndex index = read_run_index(run.directory);
  std::ifstream in(index.run_json_path, std::ios::binary);
  const nlohmann::json document = nlohmann::json::parse(in, nullptr, false);
  const nlohmann::json entry =
      document.is_object() && document.contains("descriptors") && document["descriptors"].is_array() &&
              d < document["descriptors"].size()
          ? document["descriptors"][d]
          : nlohmann::json();
  if (!entry.is_object() || !entry.contains("transition_candidates") || !entry["transition_candidates"].is_string())
    throw OptionError(run.directory + " has neighbour lists and kept no transition candidates for " + name +
                      " (run with --no-transitions or another --transition-descriptor): rerun it with " +
                      "--transition-descriptor " + name);
  const int band = options.parameters.min_gap_frames();
  if (entry.value("transition_min_gap_frames", -1) != band)
    throw OptionError(run.directory + " kept its transition candidates outside a playback band of " +
                      std::to_string(entry.value("transition_min_gap_frames", -1)) + " frames; --min-gap x --fps gives " +
                      std::to_string(band) + ": keep the run's band, or rerun it with this one");
  const std::string file = entry["transition_candidates"].get<std::string>();
  if (file.empty() || file.find('/') != std::string::npos || file[0] == '.')
    throw InputError(index.run_json_path, 0, "transition_candidates must name a file inside the run directory");
  const MatrixXiRowMajor rows = read_npy_int32((std::filesystem::path(run.directory) / file).string());
  if (static_cast<std::size_t>(rows.rows()) != index.rows())
    throw InputError(file, 0, std::to_string(rows.rows()) + " rows, but the run has " + std::to_string(index.rows()));
  std::vector<std::pair<int, int>> candidates;
  for (Eigen::Index i = 0; i < rows.rows(); ++i)
    for (Eigen::Index c = 0; c < rows.cols(); ++c) {
      const std::int32_t j = rows(i, c);
      if (j == -1) continue;
      if (j < 0 || j >= rows.rows() || j == i)
        throw InputError(file, 0, "row " + std::to_string(i) + " lists row " + std::to_string(j));
      candidates.emplace_back(static_cast<int>(i), j);
    }
  if (among)
    *among = " (among each frame's " + std::to_string(rows.cols()) + " nearest frames outside its playback band)";
  return compute_run_transitions_among(name, candidates, feature_pair_distance(run.directory, d), run.layout,
                                       options.parameters);
}

std::string find_and_write_run_directory_transitions(const RunDirectory& run, const TransitionOptions& options) {
  std::string driver, among;
  const RunTransitions transitions = run_directory_transitions(run, options, &driver, &among);
  write_transition_outputs(run.directory, transitions, run.layout);
  return transition_summary(transitions, driver) + among;
}

}  // namespace seqsim::app
