#pragma once
// The seqsim subcommands; each returns the process exit code.

#include <string>
#include <vector>

namespace seqsim {
class ProcessGroup;
}

namespace seqsim::app {

/// `seqsim [run] FRAMES... [options]`: descriptors and distance matrices of a sequence.
/// \p group: the processes of an MPI job that share the run (null: this process alone).
int run_command(const std::vector<std::string>& args, int argc, char** argv, const ProcessGroup* group = nullptr);

/// `seqsim generate --motion NAME -o DIR`: writes a synthetic sequence, one OBJ per frame.
int generate_command(const std::vector<std::string>& args);

/// `seqsim eval OUTDIR`: ground truth, ROC curves and retrieval statistics for a finished run.
int eval_command(const std::vector<std::string>& args);

/// `seqsim transitions OUTDIR`: transitions and motion graph again, with other settings.
int transitions_command(const std::vector<std::string>& args);

/// `seqsim path OUTDIR`: a playlist through the motion graph (cheapest path or random walk).
int path_command(const std::vector<std::string>& args);

/// `seqsim export OUTDIR -o FILE`: a run's frames as a point cache, glTF or OBJ sequence.
int export_command(const std::vector<std::string>& args);
/// `seqsim learn-fusion RUN_DIR... -o WEIGHTS`: weights of the fused distance from runs with ground truth.
int learn_fusion_command(const std::vector<std::string>& args);

/// `seqsim perturb SRC DST`: a 3D-video-like copy of a sequence (own topology, holes, noise per frame).
int perturb_command(const std::vector<std::string>& args);

/// `seqsim plot OUTDIR`: similarity curves, matrices and ROC curves as PNG files (viz/plot.py).
int plot_command(const std::vector<std::string>& args);

/// `seqsim view OUTDIR`: an interactive page of the run in OUTDIR/view (docs/viewer.md).
int view_command(const std::vector<std::string>& args);

}  // namespace seqsim::app
