#pragma once
/// \file
/// Reading a finished run back to continue it with more frames (`seqsim FRAMES -o RUN --append`):
/// the inverse of run_outputs.hpp for what the pipeline needs to go on (RunContinuation).

#include <memory>
#include <string>

#include "seqsim/pipeline/run.hpp"

namespace seqsim {

/// Reads the run in \p directory for \p config to continue: its frames (frames.csv and the
/// failures in run.json), its vectors (the feature tables, which hold them exactly), and its
/// matrices or, for a --neighbors run, its lists and transition candidates.
/// Relative frame paths are kept when the current directory is the run's working directory and
/// made absolute otherwise, so that the continued run's frames.csv still finds them.
/// \throw OptionError naming the first setting of \p config that differs from the run's: the
/// descriptors (names and order), a metric, a parameter, the seed, the up axis, --neighbors, or
/// the transition candidates a --neighbors run needs (descriptor and playback band).
/// \throw InputError naming the file (and line) when a part is missing or malformed.
std::shared_ptr<RunContinuation> read_run_continuation(const std::string& directory, const RunConfig& config);

}  // namespace seqsim
