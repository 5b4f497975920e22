// `seqsim eval OUTDIR`: options -> EvaluationOptions -> evaluate_run -> outputs and a table.

#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "command_line.hpp"
#include "commands.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/evaluation/run_evaluation.hpp"
#include "seqsim/output/eval_outputs.hpp"
#include "seqsim/output/run_features.hpp"

namespace po = boost::program_options;

namespace seqsim::app {
namespace {

std::string usage_text(const po::options_description& options) {
  std::ostringstream out;
  out << "Usage: seqsim eval OUTDIR [options]\n\n"
         "Evaluates a finished run directory against ground truth. When the frames are one mesh\n"
         "with per-vertex correspondence, each pair is rigidly registered through it and the\n"
         "symmetric Hausdorff distance of the vertex sets is the true distance; a pair is truly\n"
         "similar below a threshold (default 10/170 of the first frame's height along the up axis:\n"
         "10 cm for a 170 cm person). Every descriptor's distance matrix is scored by its ROC curve\n"
         "over all frame pairs: AUC, average precision, TPR at FPR 5% and 10%, equal-error rate.\n"
         "With --classes, retrieval statistics (NN, first/second tier, E-measure, DCG, mAP) too.\n\n"
      << options
      << "\nA --neighbors run has no matrices: it is evaluated on a seeded uniform sample of pairs\n"
         "(--sample-pairs), with 95% bootstrap intervals for AUC and AP, and its lists by the\n"
         "fraction of listed neighbours that are truly similar; no groundtruth.npy is written.\n"
         "\nWrites into OUTDIR: groundtruth.npy (N x N float32 Hausdorff distances), roc/<descriptor>.csv\n"
         "(threshold,tpr,fpr), eval.json, and with --rerank emr <descriptor>.emr.npy (N x N float32).\n"
         "See docs/evaluation.md.\n"
         "Exit status: 0 success, 1 ground truth impossible (and no --classes), or bad run or\n"
         "class files, 2 bad options.\n";
  return out.str();
}

}  // namespace

int eval_command(const std::vector<std::string>& args) {
  po::options_description options("Options");
  EvaluationOptions config;
  long long sample_pairs = 0;
  std::string up, classes, rerank, reference;
  double threshold = 0.0, threshold_ratio = default_similarity_ratio;
  ManifoldRankingOptions emr;
  std::vector<std::string> directories;
  // clang-format off
  options.add_options()
      ("help,h", "print this help and exit")
      ("up", po::value(&up), "up axis, x, y or z: the height is measured along it (default: the run's --up, else y)")
      ("threshold", po::value(&threshold),
       "truly similar below this Hausdorff distance, in mesh units (overrides the ratio)")
      ("threshold-ratio", po::value(&threshold_ratio)->default_value(default_similarity_ratio, "10/170"),
       "truly similar below this fraction of the first frame's height")
      ("classes", po::value(&classes), "PSB .cla class file (model ids = matrix rows): adds retrieval statistics")
      ("reference", po::value(&reference)->value_name("SRC_DIR"),
       "ground truth from these frames instead of the run's (the source of a seqsim perturb copy): each frame "
       "from the one of the same name without extension; the counts must agree")
      ("rerank", po::value(&rerank),
       "emr: also evaluate every descriptor re-ranked by efficient manifold ranking (Xu et al. 2011, as the "
       "KLBO-IWKS paper), as NAME+emr, its matrix written as NAME.emr.npy")
      ("emr-anchors", po::value(&emr.anchors)->default_value(emr.anchors), "EMR: anchor frames (k-medoids++), at most the frames")
      ("emr-nearest", po::value(&emr.nearest_anchors)->default_value(emr.nearest_anchors), "EMR: nearest anchors per frame")
      ("emr-alpha", po::value(&emr.alpha)->default_value(emr.alpha), "EMR: ranking propagation alpha in (0, 1)")
      ("sample-pairs", po::value(&sample_pairs)->default_value(static_cast<long long>(config.sample_pairs))->value_name("S"),
       "a --neighbors run: ground truth of S distinct pairs drawn uniformly (all pairs when there are no more), "
       "on which the ROC numbers are estimated with bootstrap intervals, and of every listed pair, on which the "
       "lists are scored")
      ("sample-seed", po::value(&config.sample_seed)->default_value(config.sample_seed), "seed of that sample")
      ("bootstrap", po::value(&config.bootstrap_resamples)->default_value(config.bootstrap_resamples)->value_name("R"),
       "bootstrap resamples of the sampled pairs for the 95% intervals")
      ("quiet,q", "print no table");
  // clang-format on
  po::options_description hidden;
  hidden.add_options()("directory", po::value(&directories)->composing());
  po::positional_options_description positional;
  positional.add("directory", -1);
  const po::variables_map vm = parse_command_line(args, options, hidden, positional, "eval: ");
  if (vm.count("help")) {
    std::cout << usage_text(options);
    return 0;
  }
  if (directories.size() != 1)
    throw OptionError("eval: expected one run directory, got " + std::to_string(directories.size()));
  if (vm.count("threshold") && !vm["threshold-ratio"].defaulted())
    throw OptionError("eval: give --threshold or --threshold-ratio, not both");

  if (sample_pairs < 1 || sample_pairs > 1'000'000'000'000LL)
    throw OptionError("eval: --sample-pairs must be in [1, 1e12], not " + std::to_string(sample_pairs));
  config.sample_pairs = static_cast<std::size_t>(sample_pairs);
  if (config.bootstrap_resamples < 1 || config.bootstrap_resamples > 100000)
    throw OptionError("eval: --bootstrap must be in [1, 100000], not " + std::to_string(config.bootstrap_resamples));
  if (vm.count("up")) config.up = parse_axis(up);
  if (vm.count("threshold")) config.threshold = threshold;
  config.threshold_ratio = threshold_ratio;
  config.classes_path = classes;
  config.reference_directory = reference;
  if (!rerank.empty()) {
    if (rerank != "emr") throw OptionError("eval: --rerank must be emr, not '" + rerank + "'");
    if (emr.anchors < 1 || emr.anchors > 100000) throw OptionError("eval: --emr-anchors must be in [1, 100000]");
    if (emr.nearest_anchors < 1 || emr.nearest_anchors > emr.anchors)
      throw OptionError("eval: --emr-nearest must be in [1, --emr-anchors]");
    if (!(emr.alpha > 0.0 && emr.alpha < 1.0)) throw OptionError("eval: --emr-alpha must be in (0, 1)");
    config.rerank = emr;
  } else if (!vm["emr-anchors"].defaulted() || !vm["emr-nearest"].defaulted() || !vm["emr-alpha"].defaulted()) {
    throw OptionError("eval: the --emr-* options need --rerank emr");
  }

  config.pair_distances = feature_pair_distances(directories.front());
  const RunEvaluation evaluation = evaluate_run(directories.front(), config);
  write_evaluation_outputs(evaluation);
  if (!evaluation.groundtruth.available)
    std::fprintf(stderr, "seqsim eval: no ground truth (%s); retrieval statistics only\n",
                 evaluation.groundtruth.unavailable_reason.c_str());
  if (!vm.count("quiet")) std::cout << evaluation_table(evaluation);
  return 0;
}

}  // namespace seqsim::app
