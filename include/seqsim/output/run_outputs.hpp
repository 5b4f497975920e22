#pragma once
/// \file
/// Writing a run's results into its output directory, every file atomically.
///
/// frames.csv, <descriptor>.npy (N x N float32 distances), <descriptor>.features.npy
/// (N x D float32), run.json. See docs/output-formats.md.

#include <memory>
#include <string>
#include <vector>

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
/// With \p keep_earlier_run (a run continued with --append), only the temporaries are removed.
/// \return how many files and folders of an earlier run were removed.
/// \throw OutputError naming the path when it is a file, cannot be created, or cannot be written.
std::size_t prepare_output_directory(const std::string& directory, bool keep_earlier_run = false);

/// Before a continued run replaces its files: removes run.json first (until the new one is
/// written the directory is not a finished run), then what eval, transitions and plot derived
/// from the earlier frames (transitions, eval.json, groundtruth.npy, NAME.emr.npy, roc/,
/// plots/) and the transition candidates (NAME.transition_candidates.npy, which a continued run
/// without transitions would not replace). \return how many files and folders were removed.
std::size_t remove_derived_outputs(const std::string& directory);

/// The feature tables <descriptor>.features.npy of a run, written a row at a time while it goes
/// (RunConfig::feature_rows), so that memory does not hold N x D per descriptor. Each file
/// appears, complete, at commit(); until then its rows are in a temporary file beside it, which a
/// killed run leaves for the next run to remove (prepare_output_directory).
class FeatureTableFiles {
 public:
  FeatureTableFiles(std::string directory, std::vector<std::string> descriptor_names);
  ~FeatureTableFiles();
  /// The next row of descriptor \p d: \p vector, or NaN where it is empty (a frame the
  /// descriptor could not describe). \throw OutputError when the file cannot be created.
  void add_row(std::size_t d, const Eigen::VectorXd& vector);
  /// Reads back row \p row of descriptor \p d's table into \p values (its width of floats): a
  /// row add_row() gave a vector. Safe from several threads at once, not during add_row().
  /// \throw OutputError when the file cannot be read.
  void read_row(std::size_t d, std::size_t row, float* values) const;
  /// Completes every table in its temporary file, renaming none (the tables of descriptors that
  /// described no frame, N x 0, are written to their temporaries too). \throw OutputError.
  void finish();
  /// finish(), then renames every table into place. \throw OutputError.
  void commit();

 private:
  struct Table;
  std::string directory_;
  std::vector<std::string> names_;
  std::vector<std::unique_ptr<Table>> tables_;
};

/// A fresh folder ".staging.tmp.PID" in \p directory, where a run's files are written before any
/// replaces a file of the directory (and which a killed run leaves for the next run to remove);
/// removed with what is left in it when destroyed.
class StagingDirectory {
 public:
  /// \throw OutputError when it cannot be created.
  explicit StagingDirectory(const std::string& directory);
  ~StagingDirectory();
  StagingDirectory(const StagingDirectory&) = delete;
  StagingDirectory& operator=(const StagingDirectory&) = delete;
  const std::string& path() const { return path_; }
  /// Renames every file in it into the directory, replacing files of the same name.
  /// \throw OutputError naming the file that could not be moved.
  void move_into_place();

 private:
  std::string directory_, path_;
};

/// Creates \p directory if needed and writes all outputs: write_run_tables, then write_run_json.
/// \throw OutputError.
void write_run_outputs(const std::string& directory, const RunConfig& config, const RunResult& result,
                       const RunProvenance& provenance);

/// The matrices, feature tables (unless RunConfig::feature_rows took them: result.features is
/// empty) and frames.csv. Creates \p directory. \throw OutputError.
void write_run_tables(const std::string& directory, const RunResult& result);

/// run.json; written last, after anything else a command adds, as the mark of a complete run.
void write_run_json(const std::string& directory, const RunConfig& config, const RunResult& result,
                    const RunProvenance& provenance);

}  // namespace seqsim
