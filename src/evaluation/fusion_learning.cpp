#include "seqsim/evaluation/fusion_learning.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>

#include "seqsim/core/error.hpp"
#include "seqsim/evaluation/roc.hpp"
#include "seqsim/io/atomic_file.hpp"
#include "seqsim/io/run_directory.hpp"

namespace seqsim {
namespace {

/// Relative weights tried for a new component, times the mean of the current weights.
std::vector<double> weight_grid() {
  std::vector<double> grid;
  for (int e = -8; e <= 8; ++e) grid.push_back(std::pow(2.0, 0.5 * e));
  return grid;
}

double median_of_finite(const std::vector<double>& values) {
  std::vector<double> finite;
  for (double v : values)
    if (std::isfinite(v)) finite.push_back(v);
  if (finite.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto middle = finite.begin() + static_cast<std::ptrdiff_t>(finite.size() / 2);
  std::nth_element(finite.begin(), middle, finite.end());
  return *middle;
}

/// The candidates every run shares, with their scales and every run's scaled pair distances.
struct Problem {
  std::vector<FusionComponent> candidates;                // scale set, weight unused
  std::vector<std::vector<std::vector<double>>> scaled;   // [candidate][run][pair]
  std::vector<const std::vector<char>*> labels;           // [run]
  std::vector<std::string> run_names;
};

Problem make_problem(const std::vector<const FusionTrainingRun*>& runs, const FusionLearningOptions& options) {
  if (runs.empty()) throw OptionError("learn-fusion: no training runs");
  for (const FusionTrainingRun* run : runs) {
    for (const auto& distances : run->pair_distances)
      if (distances.size() != run->truly_similar.size())
        throw OptionError("learn-fusion: run " + run->name + " has distances and ground truth of different lengths");
    const auto similar = std::count(run->truly_similar.begin(), run->truly_similar.end(), 1);
    if (similar == 0 || similar == static_cast<std::ptrdiff_t>(run->truly_similar.size()))
      throw OptionError("learn-fusion: run " + run->name +
                        " has no truly similar or no dissimilar pair: it cannot score a distance");
  }
  for (const std::string& name : options.candidates) {
    const auto& first = runs.front()->candidates;
    if (std::none_of(first.begin(), first.end(), [&](const FusionComponent& c) { return c.descriptor == name; }))
      throw OptionError("learn-fusion: candidate " + name + " is not a descriptor of run " + runs.front()->name);
  }
  Problem problem;
  for (const FusionTrainingRun* run : runs) {
    problem.labels.push_back(&run->truly_similar);
    problem.run_names.push_back(run->name);
  }
  const FusionTrainingRun& first = *runs.front();
  for (std::size_t c = 0; c < first.candidates.size(); ++c) {
    const FusionComponent& candidate = first.candidates[c];
    if (candidate.descriptor == "fused") continue;
    if (!options.candidates.empty() &&
        std::find(options.candidates.begin(), options.candidates.end(), candidate.descriptor) == options.candidates.end())
      continue;
    std::vector<const std::vector<double>*> per_run;
    for (const FusionTrainingRun* run : runs) {
      const auto it = std::find_if(run->candidates.begin(), run->candidates.end(),
                                   [&](const FusionComponent& other) { return other.descriptor == candidate.descriptor; });
      if (it == run->candidates.end()) break;
      if (it->metric != candidate.metric || it->parameters != candidate.parameters)
        throw OptionError("learn-fusion: descriptor " + candidate.descriptor + " has other metric or parameters in run " +
                          run->name + " than in run " + first.name + ": train on runs made with the same settings");
      per_run.push_back(&run->pair_distances[static_cast<std::size_t>(it - run->candidates.begin())]);
    }
    if (per_run.size() != runs.size()) {
      if (!options.candidates.empty())
        throw OptionError("learn-fusion: candidate " + candidate.descriptor + " is missing from some training runs");
      continue;
    }
    // The scale: geometric mean over the runs of each run's median pair distance.
    double log_sum = 0.0;
    bool usable = true;
    for (const auto* distances : per_run) {
      const double median = median_of_finite(*distances);
      if (!(median > 0.0 && std::isfinite(median))) usable = false;
      else log_sum += std::log(median);
    }
    if (!usable) continue;  // a descriptor that measures no pair, or calls half of them identical
    FusionComponent component = candidate;
    component.scale = std::exp(log_sum / static_cast<double>(per_run.size()));
    component.weight = 0.0;
    std::vector<std::vector<double>> scaled;
    for (const auto* distances : per_run) {
      std::vector<double> s(distances->size());
      std::transform(distances->begin(), distances->end(), s.begin(), [&](double d) { return d / component.scale; });
      scaled.push_back(std::move(s));
    }
    problem.candidates.push_back(std::move(component));
    problem.scaled.push_back(std::move(scaled));
  }
  if (problem.candidates.empty())
    throw OptionError("learn-fusion: the training runs share no descriptor that measures their pairs");
  return problem;
}

/// A combination: candidate index -> weight (not normalised).
using Combination = std::vector<std::pair<std::size_t, double>>;

/// AP of a fused distance over all pairs of a run. A pair some component could not measure (NaN)
/// counts as maximally distant, so that every combination and every single candidate is scored
/// on the same pairs and a component cannot gain by failing on the hard frames.
double scored_average_precision(std::vector<double> fused, const std::vector<char>& truly_similar) {
  for (double& d : fused)
    if (std::isnan(d)) d = std::numeric_limits<double>::infinity();
  return pair_average_precision(fused, truly_similar);
}

std::vector<double> run_scores(const Problem& problem, const Combination& combination) {
  std::vector<double> scores;
  for (std::size_t r = 0; r < problem.labels.size(); ++r) {
    std::vector<double> fused(problem.labels[r]->size(), 0.0);
    for (const auto& [c, weight] : combination) {
      const std::vector<double>& x = problem.scaled[c][r];
      for (std::size_t p = 0; p < fused.size(); ++p) fused[p] += weight * x[p];
    }
    scores.push_back(scored_average_precision(std::move(fused), *problem.labels[r]));
  }
  return scores;
}

double mean(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

/// What a combination's per-run scores are worth: the worst margin over the runs against each
/// run's best single candidate, plus a small share of the mean AP to break ties.
class Objective {
 public:
  explicit Objective(std::vector<double> best_single) : best_single_(std::move(best_single)) {}
  double operator()(const std::vector<double>& scores) const {
    double worst = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < scores.size(); ++r) worst = std::min(worst, scores[r] - best_single_[r]);
    return worst + mean_share * mean(scores);
  }
  static constexpr double mean_share = 1e-3;

 private:
  std::vector<double> best_single_;
};

struct Learned {
  Combination combination;
  std::vector<double> scores;
  double value = -std::numeric_limits<double>::infinity();
  /// The candidate of best mean AP alone: the single descriptor one would pick from these runs.
  std::size_t best_mean_single = 0;
};

Learned learn(const Problem& problem, const FusionLearningOptions& options) {
  const std::size_t n = problem.candidates.size();
  std::vector<std::vector<double>> single(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t c) { single[c] = run_scores(problem, {{c, 1.0}}); });
  std::vector<double> best_single(problem.labels.size(), 0.0);
  for (std::size_t c = 0; c < n; ++c)
    for (std::size_t r = 0; r < best_single.size(); ++r) best_single[r] = std::max(best_single[r], single[c][r]);
  const Objective objective(best_single);
  // The candidates by the objective alone, best first (ties: the earlier); only the first
  // top_candidates may join.
  std::vector<double> single_value(n);
  for (std::size_t c = 0; c < n; ++c) single_value[c] = objective(single[c]);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return single_value[x] > single_value[y]; });
  std::vector<char> allowed(n, 0);
  const std::size_t kept = options.top_candidates == 0 ? n : std::min(n, options.top_candidates);
  for (std::size_t k = 0; k < kept; ++k) allowed[order[k]] = 1;
  const std::size_t best = order.front();
  Learned current{{{best, 1.0}}, single[best], single_value[best]};
  std::size_t best_mean_single = 0;
  for (std::size_t c = 1; c < n; ++c)
    if (mean(single[c]) > mean(single[best_mean_single])) best_mean_single = c;
  const std::vector<double> grid = weight_grid();
  while (current.combination.size() < std::max<std::size_t>(1, options.max_components)) {
    double mean_weight = 0.0;
    for (const auto& [c, weight] : current.combination) mean_weight += weight;
    mean_weight /= static_cast<double>(current.combination.size());
    // Per candidate: its best weight (ties: the smaller weight, tried first).
    std::vector<Learned> offers(n);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t c) {
      if (!allowed[c]) return;
      for (const auto& [used, weight] : current.combination)
        if (used == c) return;
      for (double g : grid) {
        Learned offer{current.combination, {}};
        offer.combination.emplace_back(c, g * mean_weight);
        offer.scores = run_scores(problem, offer.combination);
        offer.value = objective(offer.scores);
        if (offer.value > offers[c].value) offers[c] = std::move(offer);
      }
    });
    const Learned* top = nullptr;
    for (const Learned& offer : offers)
      if (!offer.scores.empty() && (!top || offer.value > top->value)) top = &offer;
    if (!top || top->value < current.value + options.min_gain) break;
    current = *top;
  }
  // Coordinate refinement of the weights.
  const double factors[] = {std::pow(2.0, -0.5), std::pow(2.0, -0.25), std::pow(2.0, 0.25), std::pow(2.0, 0.5)};
  for (int sweep = 0; sweep < 4 && current.combination.size() > 1; ++sweep) {
    bool improved = false;
    for (std::size_t k = 0; k < current.combination.size(); ++k)
      for (double f : factors) {
        Learned trial = current;
        trial.combination[k].second *= f;
        trial.scores = run_scores(problem, trial.combination);
        trial.value = objective(trial.scores);
        if (trial.value > current.value + 1e-6) {
          current = std::move(trial);
          improved = true;
        }
      }
    if (!improved) break;
  }
  current.best_mean_single = best_mean_single;
  return current;
}

FusionWeights weights_of(const Problem& problem, const Learned& learned) {
  double total = 0.0;
  for (const auto& [c, weight] : learned.combination) total += weight;
  FusionWeights weights;
  for (const auto& [c, weight] : learned.combination) {
    FusionComponent component = problem.candidates[c];
    component.weight = weight / total;
    weights.components.push_back(std::move(component));
  }
  // Rounding can leave the sum a few ulps off 1; the last weight takes the difference.
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < weights.components.size(); ++k) sum += weights.components[k].weight;
  weights.components.back().weight = 1.0 - sum;
  weights.training_runs = problem.run_names;
  return weights;
}

/// The fused and the best single AP of \p run under \p weights (its scales, its components).
FusionRunScore score_run(const FusionTrainingRun& run, const FusionWeights& weights, const FusionLearningOptions& options) {
  FusionRunScore score;
  score.run = run.name;
  std::vector<double> fused(run.truly_similar.size(), 0.0);
  for (const FusionComponent& component : weights.components) {
    const auto it = std::find_if(run.candidates.begin(), run.candidates.end(),
                                 [&](const FusionComponent& c) { return c.descriptor == component.descriptor; });
    if (it == run.candidates.end())
      throw OptionError("learn-fusion: run " + run.name + " lacks component " + component.descriptor);
    const std::vector<double>& d = run.pair_distances[static_cast<std::size_t>(it - run.candidates.begin())];
    for (std::size_t p = 0; p < fused.size(); ++p) fused[p] += component.weight * d[p] / component.scale;
  }
  score.fused_average_precision = scored_average_precision(std::move(fused), run.truly_similar);
  score.best_single_average_precision = -1.0;
  for (std::size_t c = 0; c < run.candidates.size(); ++c) {
    const std::string& name = run.candidates[c].descriptor;
    if (name == "fused") continue;
    if (!options.candidates.empty() && std::find(options.candidates.begin(), options.candidates.end(), name) == options.candidates.end())
      continue;
    const double ap = scored_average_precision(run.pair_distances[c], run.truly_similar);
    if (ap > score.best_single_average_precision) {
      score.best_single_average_precision = ap;
      score.best_single_descriptor = name;
    }
  }
  return score;
}

}  // namespace

void write_fusion_weights(const std::string& path, const FusionWeights& weights) {
  write_file_atomically(path, fusion_weights_json(weights));
}

double pair_average_precision(const std::vector<double>& distances, const std::vector<char>& truly_similar) {
  if (distances.size() != truly_similar.size())
    throw NumericalError("average precision: " + std::to_string(distances.size()) + " distances and " +
                         std::to_string(truly_similar.size()) + " labels");
  LabelledPairs pairs;
  for (std::size_t p = 0; p < distances.size(); ++p) {
    if (std::isnan(distances[p])) {
      ++pairs.missing;
      continue;
    }
    pairs.distances.push_back(distances[p]);
    pairs.truly_similar.push_back(truly_similar[p]);
  }
  return average_precision(roc_curve(pairs));
}

FusionTrainingRun read_fusion_training_run(const std::string& directory, const EvaluationOptions& options) {
  const RunEvaluation evaluation = evaluate_run(directory, options);
  if (!evaluation.groundtruth.available)
    throw InputError(directory, 0, "no ground truth: " + evaluation.groundtruth.unavailable_reason);
  const RunIndex run = read_run_index(directory);
  FusionTrainingRun training;
  const std::filesystem::path path = std::filesystem::absolute(directory).lexically_normal();
  training.name = (path.has_filename() ? path : path.parent_path()).filename().string();
  const auto n = static_cast<Eigen::Index>(run.rows());
  const SimilarityMask& similar = evaluation.groundtruth.truly_similar;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) training.truly_similar.push_back(similar(i, j) ? 1 : 0);
  for (std::size_t d = 0; d < run.descriptors.size(); ++d) {
    const RunDescriptorFiles& files = run.descriptors[d];
    if (files.name == "fused") continue;
    FusionComponent candidate;
    candidate.descriptor = files.name;
    try {
      candidate.metric = parse_metric(files.metric.empty() ? "l2" : files.metric);
    } catch (const OptionError&) {
      throw InputError(run.run_json_path, 0, "descriptor " + files.name + ": unknown metric '" + files.metric + "'");
    }
    candidate.parameters = files.parameters;
    const MatrixXfRowMajor matrix = read_run_matrix(run, d);
    std::vector<double> pairs;
    pairs.reserve(training.truly_similar.size());
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = i + 1; j < n; ++j) pairs.push_back(static_cast<double>(matrix(i, j)));
    training.candidates.push_back(std::move(candidate));
    training.pair_distances.push_back(std::move(pairs));
  }
  return training;
}

FusionWeights learn_fusion(const std::vector<FusionTrainingRun>& runs, const FusionLearningOptions& options) {
  std::vector<const FusionTrainingRun*> all;
  for (const FusionTrainingRun& run : runs) all.push_back(&run);
  const Problem problem = make_problem(all, options);
  const Learned learned = learn(problem, options);
  FusionWeights weights = weights_of(problem, learned);
  weights.training_mean_average_precision = mean(learned.scores);
  for (const FusionTrainingRun& run : runs) weights.training_scores.push_back(score_run(run, weights, options));
  return weights;
}

std::vector<FusionRunScore> leave_one_run_out(const std::vector<FusionTrainingRun>& runs,
                                             const FusionLearningOptions& options) {
  if (runs.size() < 2) throw OptionError("learn-fusion: leave-one-run-out needs at least two runs");
  // Every fold chooses among the candidates all runs share, so that the held-out run has them.
  FusionLearningOptions fold_options = options;
  if (fold_options.candidates.empty()) {
    for (const FusionComponent& candidate : runs.front().candidates) {
      if (candidate.descriptor == "fused") continue;
      bool everywhere = true;
      for (const FusionTrainingRun& run : runs)
        everywhere = everywhere && std::any_of(run.candidates.begin(), run.candidates.end(), [&](const FusionComponent& c) {
                       return c.descriptor == candidate.descriptor;
                     });
      if (everywhere) fold_options.candidates.push_back(candidate.descriptor);
    }
    if (fold_options.candidates.empty()) throw OptionError("learn-fusion: the runs share no descriptor");
  }
  std::vector<FusionRunScore> scores;
  for (std::size_t held = 0; held < runs.size(); ++held) {
    std::vector<const FusionTrainingRun*> training;
    for (std::size_t r = 0; r < runs.size(); ++r)
      if (r != held) training.push_back(&runs[r]);
    const Problem problem = make_problem(training, fold_options);
    const Learned learned = learn(problem, fold_options);
    const FusionWeights weights = weights_of(problem, learned);
    FusionRunScore score = score_run(runs[held], weights, fold_options);
    for (const FusionComponent& component : weights.components) score.weights.emplace_back(component.descriptor, component.weight);
    // The single candidate of best mean AP on the training runs, scored on the held-out run.
    const FusionTrainingRun& run = runs[held];
    score.training_choice_descriptor = problem.candidates[learned.best_mean_single].descriptor;
    const auto it = std::find_if(run.candidates.begin(), run.candidates.end(), [&](const FusionComponent& c) {
      return c.descriptor == score.training_choice_descriptor;
    });
    score.training_choice_average_precision =
        scored_average_precision(run.pair_distances[static_cast<std::size_t>(it - run.candidates.begin())], run.truly_similar);
    scores.push_back(std::move(score));
  }
  return scores;
}

}  // namespace seqsim
