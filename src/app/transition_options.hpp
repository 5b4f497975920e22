#pragma once
// Command-line options for transition search, shared by run, transitions and path.

#include <boost/program_options.hpp>
#include <string>

#include "seqsim/transitions/run_transitions.hpp"

namespace seqsim::app {

struct TransitionOptions {
  TransitionParameters parameters;
  std::string descriptors = "auto";
};

/// Adds --fps, --window, --min-gap, --transition-threshold, --transition-factor,
/// --transition-descriptor, bound to \p options.
boost::program_options::options_description transition_options_description(TransitionOptions& options);

/// Computes the transitions of a run and writes transitions.json/.csv and motion_graph.dot;
/// returns a one-line summary.
std::string find_and_write_transitions(const std::string& directory, const std::vector<std::string>& names,
                                       const std::vector<MatrixXfRowMajor>& matrices, const ClipLayout& layout,
                                       const TransitionOptions& options);

}  // namespace seqsim::app
