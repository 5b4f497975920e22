#include "transition_options.hpp"

#include <algorithm>
#include <cstdio>

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/registry.hpp"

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

}  // namespace seqsim::app
