// `seqsim learn-fusion RUN_DIR... -o WEIGHTS`: options -> training runs -> learn_fusion -> weights file.

#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "command_line.hpp"
#include "commands.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/parameters.hpp"
#include "seqsim/evaluation/fusion_learning.hpp"

namespace po = boost::program_options;

namespace seqsim::app {
namespace {

std::string usage_text(const po::options_description& options) {
  std::ostringstream out;
  out << "Usage: seqsim learn-fusion RUN_DIR... -o WEIGHTS.json [options]\n\n"
         "Learns the weights of the fused distance (descriptor 'fused') from finished runs whose\n"
         "frames share one mesh with vertex correspondence: the ground truth of seqsim eval\n"
         "(registered Hausdorff distance below a fraction of the height) labels every pair, each\n"
         "descriptor's distances are divided by a fixed scale (the geometric mean over the runs of\n"
         "each run's median pair distance), and greedy forward selection among the descriptors best\n"
         "alone, with a coordinate refinement, picks the components and weights that maximise the\n"
         "worst margin over the runs of the fused average precision against each run's best single\n"
         "descriptor (robust across captures rather than best on average). Use the result with\n"
         "  seqsim FRAMES -d fused -p fused.weights=WEIGHTS.json\n\n"
      << options
      << "\nThe runs must share the candidate descriptors with the same metric and parameters.\n"
         "See docs/evaluation.md, \"Fused distance\".\n"
         "Exit status: 0 success, 1 a run without ground truth or unreadable, 2 bad options or runs\n"
         "that cannot be learned from (no truly similar pair, settings that differ between runs).\n";
  return out.str();
}

void print_score(const FusionRunScore& score) {
  std::printf("  %-24s fused AP %.4f   best single %s %.4f (%+.4f)", score.run.c_str(), score.fused_average_precision,
              score.best_single_descriptor.c_str(), score.best_single_average_precision,
              score.fused_average_precision - score.best_single_average_precision);
  if (!score.training_choice_descriptor.empty())
    std::printf("   single chosen on the others %s %.4f (%+.4f)", score.training_choice_descriptor.c_str(),
                score.training_choice_average_precision,
                score.fused_average_precision - score.training_choice_average_precision);
  std::printf("\n");
}

}  // namespace

int learn_fusion_command(const std::vector<std::string>& args) {
  po::options_description options("Options");
  std::string output, candidates;
  double threshold_ratio = default_similarity_ratio;
  FusionLearningOptions learning;
  std::vector<std::string> directories, references;
  // clang-format off
  options.add_options()
      ("help,h", "print this help and exit")
      ("output,o", po::value(&output), "the weights file to write (JSON)")
      ("candidates", po::value(&candidates),
       "comma-separated descriptors that may be components (default: every descriptor the runs share)")
      ("max-components", po::value(&learning.max_components)->default_value(learning.max_components),
       "at most this many components, in [1, 64]")
      ("top-candidates", po::value(&learning.top_candidates)->default_value(learning.top_candidates),
       "only this many descriptors, those that score best alone, may be components; 0 = every candidate")
      ("min-gain", po::value(&learning.min_gain)->default_value(learning.min_gain),
       "add a component only when the objective (the worst run's AP margin) rises by at least this much")
      ("threshold-ratio", po::value(&threshold_ratio)->default_value(default_similarity_ratio, "10/170"),
       "truly similar below this fraction of the first frame's height (as seqsim eval)")
      ("reference", po::value(&references)->composing()->value_name("RUN_DIR=SOURCE_DIR"),
       "take RUN_DIR's ground truth from the frames of SOURCE_DIR, as seqsim eval --reference (a run "
       "of a seqsim perturb copy, whose frames share no mesh); repeatable, one per run")
      ("leave-one-out", "also validate leave-one-run-out: learn on all runs but one, score that one, for each run")
      ("quiet,q", "print nothing but errors");
  // clang-format on
  po::options_description hidden;
  hidden.add_options()("directory", po::value(&directories)->composing());
  po::positional_options_description positional;
  positional.add("directory", -1);
  const po::variables_map vm = parse_command_line(args, options, hidden, positional, "learn-fusion: ");
  if (vm.count("help")) {
    std::cout << usage_text(options);
    return 0;
  }
  if (directories.empty()) throw OptionError("learn-fusion: no run directories given");
  if (output.empty()) throw OptionError("learn-fusion: -o WEIGHTS.json is required");
  if (learning.max_components < 1 || learning.max_components > 64)
    throw OptionError("learn-fusion: --max-components must be in [1, 64]");
  if (!(learning.min_gain >= 0.0 && learning.min_gain <= 1.0)) throw OptionError("learn-fusion: --min-gain must be in [0, 1]");
  if (!(threshold_ratio > 0.0 && threshold_ratio < 1.0)) throw OptionError("learn-fusion: --threshold-ratio must be in (0, 1)");
  if (vm.count("leave-one-out") && directories.size() < 2)
    throw OptionError("learn-fusion: --leave-one-out needs at least two run directories");
  if (!candidates.empty()) learning.candidates = option_list_items("candidates", {candidates});

  // RUN_DIR=SOURCE_DIR, RUN_DIR exactly as given among the run directories.
  std::vector<std::string> sources(directories.size());
  for (const std::string& reference : references) {
    const auto eq = reference.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == reference.size())
      throw OptionError("learn-fusion: --reference " + reference + ": expected RUN_DIR=SOURCE_DIR");
    const std::string run = reference.substr(0, eq);
    const auto it = std::find(directories.begin(), directories.end(), run);
    if (it == directories.end())
      throw OptionError("learn-fusion: --reference " + reference + ": " + run + " is not one of the run directories given");
    std::string& source = sources[static_cast<std::size_t>(it - directories.begin())];
    if (!source.empty()) throw OptionError("learn-fusion: --reference names " + run + " twice");
    source = reference.substr(eq + 1);
  }
  std::vector<FusionTrainingRun> runs;
  for (std::size_t r = 0; r < directories.size(); ++r) {
    const std::string& directory = directories[r];
    EvaluationOptions evaluation;
    evaluation.threshold_ratio = threshold_ratio;
    evaluation.reference_directory = sources[r];
    runs.push_back(read_fusion_training_run(directory, evaluation));
    for (std::size_t r = 0; r + 1 < runs.size(); ++r)
      if (runs[r].name == runs.back().name)
        throw OptionError("learn-fusion: two runs are named " + runs.back().name + " (" + directory +
                          "): the weights file tells runs apart by their directory names");
  }
  FusionWeights weights = learn_fusion(runs, learning);
  if (vm.count("leave-one-out")) weights.leave_one_run_out = leave_one_run_out(runs, learning);
  write_fusion_weights(output, weights);

  if (!vm.count("quiet")) {
    std::printf("fused distance, %zu components (mean AP %.4f over the %zu training runs):\n", weights.components.size(),
                weights.training_mean_average_precision, runs.size());
    for (const FusionComponent& c : weights.components)
      std::printf("  %-32s weight %.4f   scale %.6g\n", c.descriptor.c_str(), c.weight, c.scale);
    std::printf("training runs:\n");
    for (const FusionRunScore& score : weights.training_scores) print_score(score);
    if (!weights.leave_one_run_out.empty()) {
      std::printf("leave one run out (learned without the run, scored on it):\n");
      for (const FusionRunScore& score : weights.leave_one_run_out) print_score(score);
    }
    std::printf("-> %s\n", output.c_str());
  }
  return 0;
}

}  // namespace seqsim::app
