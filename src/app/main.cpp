// seqsim: the command line. Parses options into the library's config structs, calls the
// library, and turns any error into one clear line on stderr and a non-zero exit.

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "commands.hpp"
#include "seqsim/core/error.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (!args.empty() && args.front() == "generate") {
      args.erase(args.begin());
      return seqsim::app::generate_command(args);
    }
    if (!args.empty() && args.front() == "eval") {
      args.erase(args.begin());
      return seqsim::app::eval_command(args);
    }
    if (!args.empty() && args.front() == "transitions") {
      args.erase(args.begin());
      return seqsim::app::transitions_command(args);
    }
    if (!args.empty() && args.front() == "plot") {
      args.erase(args.begin());
      return seqsim::app::plot_command(args);
    }
    if (!args.empty() && args.front() == "view") {
      args.erase(args.begin());
      return seqsim::app::view_command(args);
    }
    if (!args.empty() && args.front() == "path") {
      args.erase(args.begin());
      return seqsim::app::path_command(args);
    }
    if (!args.empty() && args.front() == "export") {
      args.erase(args.begin());
      return seqsim::app::export_command(args);
    }
    if (!args.empty() && args.front() == "perturb") {
      args.erase(args.begin());
      return seqsim::app::perturb_command(args);
    }
    if (!args.empty() && args.front() == "learn-fusion") {
      args.erase(args.begin());
      return seqsim::app::learn_fusion_command(args);
    }
    if (!args.empty() && args.front() == "run") args.erase(args.begin());
    return seqsim::app::run_command(args, argc, argv);
  } catch (const seqsim::OptionError& error) {
    std::fprintf(stderr, "seqsim: %s\nTry 'seqsim --help'.\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "seqsim: %s\n", error.what());
    return 1;
  }
}
