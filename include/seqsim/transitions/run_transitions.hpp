#pragma once
/// \file
/// Transitions of a whole run: which descriptor drives them, the search, the motion graph, and
/// the files transitions.json, transitions.csv and motion_graph.dot (docs/output-formats.md).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "seqsim/core/axis.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/transitions/motion_graph.hpp"
#include "seqsim/transitions/transition_search.hpp"

namespace seqsim {

struct WeightedDescriptor {
  std::string name;
  double weight = 1.0;
};

/// "d2" or "volume-spherical-rotation:0.7,d2:0.3"; names may be registry aliases.
/// \throw OptionError for a malformed list or weight.
std::vector<WeightedDescriptor> parse_transition_descriptors(const std::string& spec);

/// The descriptor transitions use by default: the temporal-sequence paper's best that the run
/// has (volume spherical histogram with rotation search), else the next best by that paper
/// and the reference results. \throw OptionError when the run has none of them.
std::vector<WeightedDescriptor> default_transition_descriptors(const std::vector<std::string>& available);

struct RunTransitions {
  std::vector<WeightedDescriptor> descriptors;
  TransitionParameters parameters;
  TransitionSearchResult search;
  MotionGraph graph;
};

/// \p names and \p matrices: the run's descriptors and their N x N matrices; \p layout: clips of
/// the N rows. \throw OptionError when a requested descriptor is not in the run.
RunTransitions compute_run_transitions(const std::vector<std::string>& names,
                                       const std::vector<MatrixXfRowMajor>& matrices, const ClipLayout& layout,
                                       const std::vector<WeightedDescriptor>& descriptors,
                                       const TransitionParameters& parameters);

/// The same for a run with neighbour lists: one descriptor, \p name, whose distances come on
/// demand through \p distance, searched among \p candidates (find_transitions_among).
RunTransitions compute_run_transitions_among(const std::string& name, const std::vector<std::pair<int, int>>& candidates,
                                             const PairDistance& distance, const ClipLayout& layout,
                                             const TransitionParameters& parameters);

/// Writes transitions.json, transitions.csv and motion_graph.dot into \p directory, atomically.
void write_transition_outputs(const std::string& directory, const RunTransitions& transitions,
                              const ClipLayout& layout);

/// What later commands need of a finished run directory.
struct RunDirectory {
  std::string directory;
  std::vector<std::string> descriptor_names;
  std::vector<MatrixXfRowMajor> matrices;
  ClipLayout layout;                     ///< of the matrix rows
  std::vector<std::string> row_paths;    ///< frame file of each row
  std::optional<Axis> up;                ///< the run's up axis, when run.json records it
  bool neighbor_lists = false;           ///< a --neighbors run: no matrices
};

/// Reads frames.csv, run.json and (unless \p with_matrices is false, or it is a --neighbors
/// run) the matrices it lists.
/// \throw InputError naming the file.
RunDirectory read_run_directory(const std::string& directory, bool with_matrices = true);

/// "CLIP:FRAME" (or "FRAME" when the run has one clip) to a matrix row. \throw OptionError.
int parse_frame_reference(const std::string& text, const ClipLayout& layout);

}  // namespace seqsim
