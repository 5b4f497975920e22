// `seqsim plot OUTDIR`: runs viz/plot.py (matplotlib) on a finished run.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/program_options.hpp>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "command_line.hpp"
#include "commands.hpp"
#include "seqsim/core/error.hpp"

extern char** environ;
namespace po = boost::program_options;

namespace seqsim::app {
namespace {

/// viz/plot.py: $SEQSIM_VIZ_DIR, else installed beside the executable, else the source tree.
std::string plot_script() {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  if (const char* dir = std::getenv("SEQSIM_VIZ_DIR")) candidates.emplace_back(fs::path(dir) / "plot.py");
  std::error_code ec;
  const fs::path executable = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(executable.parent_path() / ".." / "share" / "seqsim" / "viz" / "plot.py");
  candidates.emplace_back(fs::path(SEQSIM_SOURCE_VIZ_DIR) / "plot.py");
  for (const auto& candidate : candidates)
    if (fs::exists(candidate)) return candidate.string();
  throw Error("cannot find viz/plot.py (set SEQSIM_VIZ_DIR to the folder that holds it)");
}

/// Debian's interpreter first: python3-matplotlib installs into its dist-packages, which another
/// python3 earlier on PATH would not see.
std::string python_interpreter() {
  if (const char* python = std::getenv("SEQSIM_PYTHON")) return python;
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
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
                 "`seqsim eval` has run. SEQSIM_PYTHON picks the interpreter.\n\n"
              << options;
    return 0;
  }
  if (directory.empty()) throw OptionError("no run directory given");
  const std::string python = python_interpreter();
  std::vector<std::string> argv_strings = {python, plot_script(), directory, "--frame", std::to_string(frame)};
  if (!descriptor.empty()) argv_strings.insert(argv_strings.end(), {"--descriptor", descriptor});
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
