#pragma once
// Option parsing shared by the subcommands that take one run directory.

#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "seqsim/core/error.hpp"

namespace seqsim::app {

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
  po::options_description all;
  all.add(options).add(hidden);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(all).positional(positional).run(), vm);
    po::notify(vm);
  } catch (const po::error& error) {
    throw OptionError(error.what());
  }
  return vm;
}

}  // namespace seqsim::app
