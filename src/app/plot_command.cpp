// `seqsim plot OUTDIR`: runs viz/plot.py (matplotlib) on a finished run.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>

#include "command_line.hpp"
#include "commands.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/io/run_directory.hpp"
#include "seqsim/output/run_features.hpp"

extern char** environ;
namespace po = boost::program_options;

namespace seqsim::app {
namespace {

/// Debian's interpreter first: python3-matplotlib installs into its dist-packages, which another
/// python3 earlier on PATH would not see.
std::string python_interpreter() {
  if (const char* python = std::getenv("SEQSIM_PYTHON")) return python;
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

/// For a --neighbors run whose frame \p frame exists: per chosen descriptor, the distances of
/// row \p frame to every row and of each row k to row k + 1 (NaN-padded), computed from the
/// feature tables, in a temporary NPY file in the run directory (2 x descriptors rows); its path,
/// or empty for a dense run (and for a frame out of range, which plot.py reports).
std::string neighbor_run_curves(const std::string& directory, int frame, const std::string& only) {
  namespace fs = std::filesystem;
  RunIndex run;
  try {
    run = read_run_index(directory);
  } catch (const InputError&) {
    return {};  // not a finished run: plot.py says what is wrong with it
  }
  if (run.descriptors.empty() || !run.descriptors.front().matrix.empty()) return {};
  const std::size_t n = run.rows();
  if (frame < 0 || static_cast<std::size_t>(frame) >= n) return {};
  std::vector<std::pair<std::size_t, std::size_t>> to_frame, steps;
  for (std::size_t j = 0; j < n; ++j) to_frame.emplace_back(static_cast<std::size_t>(frame), j);
  for (std::size_t k = 0; k + 1 < n; ++k) steps.emplace_back(k, k + 1);
  std::vector<std::pair<std::size_t, std::size_t>> pairs = to_frame;
  pairs.insert(pairs.end(), steps.begin(), steps.end());
  const auto distances = feature_pair_distances(directory);
  std::vector<std::size_t> chosen;
  for (std::size_t d = 0; d < run.descriptors.size(); ++d)
    if (only.empty() || run.descriptors[d].name == only) chosen.push_back(d);
  MatrixXfRowMajor curves =
      MatrixXfRowMajor::Constant(static_cast<Eigen::Index>(2 * chosen.size()), static_cast<Eigen::Index>(n),
                                 std::numeric_limits<float>::quiet_NaN());
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    // One call a descriptor, so its feature table is read once: the curve's pairs, then the steps'.
    const std::vector<double> all = distances(chosen[c], pairs);
    const double* curve = all.data();
    const double* step = all.data() + n;
    for (std::size_t j = 0; j < n; ++j) curves(static_cast<Eigen::Index>(2 * c), static_cast<Eigen::Index>(j)) =
        j == static_cast<std::size_t>(frame) && !std::isnan(curve[j]) ? 0.0f : static_cast<float>(curve[j]);
    for (std::size_t k = 0; k + 1 < n; ++k)
      curves(static_cast<Eigen::Index>(2 * c + 1), static_cast<Eigen::Index>(k)) = static_cast<float>(step[k]);
  }
  // The temporary name a killed run's leftovers are recognised by (.NAME.tmp.PID).
  const std::string path = (fs::path(directory) / (".plot-curves.npy.tmp." + std::to_string(::getpid()))).string();
  write_npy(path, curves);
  return path;
}

}  // namespace

int plot_command(const std::vector<std::string>& args) {
  std::string directory, descriptor;
  int frame = 0;
  po::options_description options("Options");
  options.add_options()
      ("help,h", "print this help and exit")
      ("frame", po::value(&frame)->default_value(0), "matrix row whose similarity curve is drawn")
      ("descriptor", po::value(&descriptor), "only this descriptor (default: all)");
  const auto vm = parse_with_directory(args, options, directory);
  if (vm.count("help")) {
    std::cout << "Usage: seqsim plot RUN_DIR [--frame K] [--descriptor NAME]\n\n"
                 "Draws PNG plots of a finished run into RUN_DIR/plots/ with matplotlib (Debian\n"
                 "python3-matplotlib): the similarity curve of frame K against all frames per\n"
                 "descriptor, each distance matrix with its transitions, and the ROC curves when\n"
                 "`seqsim eval` has run. For a --neighbors run the curves are computed from the\n"
                 "feature tables and each descriptor's lists are drawn instead of its matrix.\n"
                 "SEQSIM_PYTHON picks the interpreter.\n\n"
              << options;
    return 0;
  }
  if (directory.empty()) throw OptionError("no run directory given");
  const std::string python = python_interpreter();
  std::vector<std::string> argv_strings = {python, find_viz_file("plot.py"), directory, "--frame", std::to_string(frame)};
  if (!descriptor.empty()) argv_strings.insert(argv_strings.end(), {"--descriptor", descriptor});
  // A --neighbors run has no matrix rows to draw: the curves come from its feature tables.
  const std::string curves = neighbor_run_curves(directory, frame, descriptor);
  if (!curves.empty()) argv_strings.insert(argv_strings.end(), {"--curves", curves});
  struct RemoveAtExit {
    std::string path;
    ~RemoveAtExit() {
      if (!path.empty()) std::remove(path.c_str());
    }
  } remove_curves{curves};
  std::vector<char*> argv;
  for (auto& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t child = 0;
  if (::posix_spawnp(&child, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw Error("cannot run " + python + ": install python3 and python3-matplotlib (apt-get install python3-matplotlib)");
  int status = 0;
  ::waitpid(child, &status, 0);
  if (!WIFEXITED(status)) throw Error(python + " " + argv_strings[1] + " was killed");
  const int code = WEXITSTATUS(status);
  if (code == 127) throw Error("cannot run " + python + ": install python3 and python3-matplotlib");
  return code == 0 ? 0 : (code == 2 ? 2 : 1);
}

}  // namespace seqsim::app
