#pragma once
// Option parsing shared by the subcommands that take one run directory.

#include <unistd.h>

#include <boost/program_options.hpp>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "seqsim/core/error.hpp"

namespace seqsim::app {

/// Parses \p args against the \p shown options (--help lists them) and the \p hidden ones that
/// take the positional arguments as \p positional says.
/// \throw OptionError with Boost's message, after \p prefix, for anything it rejects.
inline boost::program_options::variables_map parse_command_line(
    const std::vector<std::string>& args, const boost::program_options::options_description& shown,
    const boost::program_options::options_description& hidden,
    const boost::program_options::positional_options_description& positional, const std::string& prefix = "") {
  namespace po = boost::program_options;
  po::options_description all;
  all.add(shown).add(hidden);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(all).positional(positional).run(), vm);
    po::notify(vm);
  } catch (const po::error& error) {
    throw OptionError(prefix + error.what());
  }
  return vm;
}

/// Parses \p args against \p options plus one positional argument stored in \p directory.
/// \throw OptionError with Boost's message for anything it rejects.
inline boost::program_options::variables_map parse_with_directory(
    const std::vector<std::string>& args, const boost::program_options::options_description& options,
    std::string& directory) {
  namespace po = boost::program_options;
  po::options_description hidden;
  hidden.add_options()("directory", po::value(&directory));
  po::positional_options_description positional;
  positional.add("directory", 1);
  return parse_command_line(args, options, hidden, positional);
}

/// Whether long work draws a progress line: on a terminal, not in CI, not with --quiet.
inline bool show_progress(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) && std::getenv("CI") == nullptr; }

/// A file of the viz folder (plot.py, viewer/index.html): under $SEQSIM_VIZ_DIR, else installed
/// beside the executable (share/seqsim/viz), else in the source tree.
/// \throw Error naming the file and the variable that points at it.
inline std::string find_viz_file(const std::string& relative) {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  if (const char* dir = std::getenv("SEQSIM_VIZ_DIR")) candidates.emplace_back(fs::path(dir) / relative);
  std::error_code ec;
  const fs::path executable = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(executable.parent_path() / ".." / "share" / "seqsim" / "viz" / relative);
  candidates.emplace_back(fs::path(SEQSIM_SOURCE_VIZ_DIR) / relative);
  for (const auto& candidate : candidates)
    if (fs::exists(candidate)) return candidate.string();
  throw Error("cannot find viz/" + relative + " (set SEQSIM_VIZ_DIR to the folder that holds it)");
}

}  // namespace seqsim::app
