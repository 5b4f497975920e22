#pragma once
/// \file
/// Writing a run's results into its output directory, every file atomically.
///
/// frames.csv, <descriptor>.npy (N x N float32 distances), <descriptor>.features.npy
/// (N x D float32), run.json. See docs/output-formats.md.

#include <string>

#include "seqsim/pipeline/run.hpp"

namespace seqsim {

/// Everything about the invocation that run.json records beyond the result itself.
struct RunProvenance {
  std::string command_line;
  std::string frame_source;  ///< "arguments" or "stdin"
  bool keep_order = false;
};

/// Checks, before any work, that \p directory can hold a run's outputs: creates it if needed and
/// writes and removes a probe file. Then removes an earlier run's outputs there (its run.json
/// first; frames.csv, the files its run.json names, transitions, eval and plot outputs; nothing
/// else), so that a run that fails part way never leaves a directory that mixes two runs; and
/// the temporary files of killed runs (".NAME.tmp.PID" of a process that no longer runs) and,
/// when no run.json or frames.csv is left, files under a descriptor's output names.
/// \return how many files and folders of an earlier run were removed.
/// \throw OutputError naming the path when it is a file, cannot be created, or cannot be written.
std::size_t prepare_output_directory(const std::string& directory);

/// Creates \p directory if needed and writes all outputs: write_run_tables, then write_run_json.
/// \throw OutputError.
void write_run_outputs(const std::string& directory, const RunConfig& config, const RunResult& result,
                       const RunProvenance& provenance);

/// The matrices, feature tables and frames.csv. Creates \p directory. \throw OutputError.
void write_run_tables(const std::string& directory, const RunResult& result);

/// run.json; written last, after anything else a command adds, as the mark of a complete run.
void write_run_json(const std::string& directory, const RunConfig& config, const RunResult& result,
                    const RunProvenance& provenance);

}  // namespace seqsim
