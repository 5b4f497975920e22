#include "transition_options.hpp"

#include <cstdio>

namespace po = boost::program_options;

namespace seqsim::app {

po::options_description transition_options_description(TransitionOptions& o) {
  po::options_description options("Transitions (motion graph)");
  auto& p = o.parameters;
  options.add_options()
      ("fps", po::value(&p.fps)->default_value(p.fps), "frame rate of the clips, frames per second")
      ("window", po::value(&p.window_seconds)->default_value(p.window_seconds, "0.333"),
       "seconds of frames compared around each frame (time-filtered distance)")
      ("min-gap", po::value(&p.min_gap_seconds)->default_value(p.min_gap_seconds, "1"),
       "seconds: frames of one clip closer than this are playback, not transitions")
      ("transition-threshold", po::value(&p.threshold)->default_value(p.threshold, "0"),
       "absolute threshold on the filtered distance; 0 = relative (--transition-factor)")
      ("transition-factor", po::value(&p.threshold_factor)->default_value(p.threshold_factor, "1.5"),
       "relative threshold: this multiple of the median distance between consecutive frames")
      ("transition-descriptor", po::value(&o.descriptors)->default_value(o.descriptors),
       "descriptor(s) driving transitions: auto (the paper's best present), NAME, or NAME:W,NAME:W");
  return options;
}

std::string find_and_write_transitions(const std::string& directory, const std::vector<std::string>& names,
                                       const std::vector<MatrixXfRowMajor>& matrices, const ClipLayout& layout,
                                       const TransitionOptions& options) {
  const auto descriptors = options.descriptors == "auto" ? default_transition_descriptors(names)
                                                         : parse_transition_descriptors(options.descriptors);
  const RunTransitions transitions = compute_run_transitions(names, matrices, layout, descriptors, options.parameters);
  write_transition_outputs(directory, transitions, layout);
  std::string driver;
  for (const auto& d : descriptors) driver += (driver.empty() ? "" : "+") + d.name;
  char line[256];
  std::snprintf(line, sizeof line, "%zu transitions by %s (threshold %.4g); motion graph %zu of %zu frames, %zu edges",
                transitions.search.transitions.size(), driver.c_str(), transitions.search.threshold,
                transitions.graph.node_count(), transitions.graph.nodes_before_pruning, transitions.graph.edges.size());
  return line;
}

}  // namespace seqsim::app
