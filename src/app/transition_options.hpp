#pragma once
// Command-line options for transition search, shared by run, transitions and path.

#include <boost/program_options.hpp>
#include <memory>
#include <string>
#include <vector>

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/pipeline/run.hpp"

#include "seqsim/transitions/run_transitions.hpp"

namespace seqsim::app {

struct TransitionOptions {
  TransitionParameters parameters;
  std::string descriptors = "auto";
};

/// Adds --fps, --window, --min-gap, --transition-threshold, --transition-factor,
/// --transition-descriptor, bound to \p options.
boost::program_options::options_description transition_options_description(TransitionOptions& options);

/// The descriptors driving transitions, by the run's full names: the default choice for "auto",
/// else the list given, aliases resolved. \throw OptionError for a malformed list or a name the
/// run does not have.
std::vector<WeightedDescriptor> transition_descriptors(const TransitionOptions& options,
                                                       const std::vector<std::string>& names);

/// Checks the transition options against their ranges and the descriptors a run will compute,
/// before the run starts. \throw OptionError.
void check_transition_options(const TransitionOptions& options,
                              const std::vector<std::shared_ptr<Descriptor>>& descriptors);

/// Computes the transitions of a run and writes transitions.json/.csv and motion_graph.dot;
/// returns a one-line summary.
std::string find_and_write_transitions(const std::string& directory, const std::vector<std::string>& names,
                                       const std::vector<MatrixXfRowMajor>& matrices, const ClipLayout& layout,
                                       const TransitionOptions& options);

/// The same from a --neighbors run: the transition search on the candidate pairs of
/// result.transition_candidates, with distances evaluated on demand from \p descriptor and
/// result.transition_vectors (rounded to float32, as the dense matrices hold them).
std::string find_and_write_neighbor_transitions(const std::string& directory, const std::string& name,
                                                const Descriptor& descriptor, const RunResult& result,
                                                const ClipLayout& layout, const TransitionOptions& options);

/// The transitions of a finished run directory \p run (read by read_run_directory) under
/// \p options: from its matrices, or for a --neighbors run among the transition candidates it
/// kept, distances from its feature tables (the numbers the run itself used). \p driver gets the
/// descriptors' names for the summary line; \p among (with a --neighbors run) the candidates'
/// note. \throw OptionError when a --neighbors run kept no candidates for the chosen
/// descriptor, or for another playback band.
RunTransitions run_directory_transitions(const RunDirectory& run, const TransitionOptions& options, std::string* driver,
                                         std::string* among = nullptr);

/// run_directory_transitions, written; returns the summary line.
std::string find_and_write_run_directory_transitions(const RunDirectory& run, const TransitionOptions& options);

}  // namespace seqsim::app
