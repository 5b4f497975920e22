#include "seqsim/output/eval_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "seqsim/core/error.hpp"
#include "seqsim/io/atomic_file.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/version.hpp"

namespace seqsim {
namespace {

namespace fs = std::filesystem;

std::string in_directory(const std::string& directory, const std::string& name) {
  return (fs::path(directory) / name).string();
}

nlohmann::json number_or_null(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

std::string roc_csv(const RocCurve& curve) {
  std::ostringstream out;
  out << std::setprecision(10) << "threshold,tpr,fpr\n";
  for (const RocPoint& point : curve.points) {
    if (std::isinf(point.threshold))
      out << (point.threshold < 0 ? "-inf" : "inf");
    else
      out << point.threshold;
    out << "," << point.tpr << "," << point.fpr << "\n";
  }
  return out.str();
}

/// printf into a string of the needed length.
template <class... Args>
std::string formatted(const char* format, Args... args) {
  const int size = std::snprintf(nullptr, 0, format, args...);
  std::string text(static_cast<std::size_t>(std::max(size, 0)), '\0');
  std::snprintf(text.data(), text.size() + 1, format, args...);
  return text;
}

std::string roc_file(const DescriptorEvaluation& descriptor) { return "roc/" + descriptor.name + ".csv"; }

nlohmann::json eval_json(const RunEvaluation& evaluation) {
  using nlohmann::json;
  const EvaluationOptions& options = evaluation.options;
  const GroundTruthResult& truth = evaluation.groundtruth;
  json groundtruth = {{"available", truth.available}};
  if (!truth.available) {
    groundtruth["reason"] = truth.unavailable_reason;
  } else {
    const double sampled = static_cast<double>(truth.sampled ? truth.sampled_pairs : truth.pairs);
    groundtruth.update({
        {"matrix", truth.sampled ? json(nullptr) : json("groundtruth.npy")},
        {"method",
         "rigid registration through the vertex correspondence (Kabsch, proper rotation), then the "
         "symmetric Hausdorff distance of the vertex sets"},
        {"reference", options.reference_directory.empty() ? json(nullptr) : json(options.reference_directory)},
        {"up", axis_name(*options.up)},
        {"height", truth.height},
        {"largest_extent", truth.largest_extent},
        {"threshold", truth.threshold},
        {"threshold_source", truth.threshold_absolute ? "absolute" : "ratio of height"},
        {"pairs", truth.pairs},
        {"truly_similar_pairs", truth.truly_similar_pairs},
        {"truly_similar_fraction", static_cast<double>(truth.truly_similar_pairs) / sampled},
        {"truly_similar_fraction_largest_extent", truth.truly_similar_fraction_largest_extent},
    });
    if (truth.sampled)
      // A --neighbors run: the pairs and fractions above are the sample's (all pairs when exhaustive).
      groundtruth["sample"] = {{"pairs_in_run", truth.pairs},
                               {"sampled_pairs", truth.sampled_pairs},
                               {"exhaustive", truth.exhaustive},
                               {"seed", options.sample_seed},
                               {"listed_pairs", truth.listed_pairs},
                               {"evaluated_pairs", truth.evaluated_pairs},
                               {"bootstrap_resamples", options.bootstrap_resamples},
                               {"method", truth.exhaustive ? "every pair" : "uniform sample of distinct pairs"}};
    if (truth.sampled) groundtruth["pairs"] = truth.sampled_pairs;
  }
  json descriptors = json::array();
  for (const DescriptorEvaluation& descriptor : evaluation.descriptors) {
    json groups = json::array();
    for (const GroupRoc& group : descriptor.groups) {
      const auto& s = group.summary;
      groups.push_back({{"clip", group.clip ? json(*group.clip) : json(nullptr)},
                        {"pairs", group.pairs},
                        {"truly_similar_pairs", group.truly_similar_pairs},
                        {"missing_pairs", group.missing_pairs},
                        {"auc", number_or_null(s ? std::optional(s->auc) : std::nullopt)},
                        {"average_precision", number_or_null(s ? std::optional(s->average_precision) : std::nullopt)},
                        {"tpr_at_fpr_5", number_or_null(s ? std::optional(s->tpr_at_fpr_5) : std::nullopt)},
                        {"tpr_at_fpr_10", number_or_null(s ? std::optional(s->tpr_at_fpr_10) : std::nullopt)},
                        {"equal_error_rate", number_or_null(s ? std::optional(s->equal_error_rate) : std::nullopt)}});
    }
    json retrieval = nullptr;
    if (const auto& r = descriptor.retrieval)
      retrieval = {{"queries", r->queries},
                   {"nearest_neighbor", r->nearest_neighbor},
                   {"first_tier", r->first_tier},
                   {"second_tier", r->second_tier},
                   {"e_measure", r->e_measure},
                   {"dcg", r->dcg},
                   {"mean_average_precision", r->mean_average_precision}};
    json entry = {{"name", descriptor.name},
                  {"matrix", descriptor.matrix_file},
                  {"note", descriptor.note.empty() ? json(nullptr) : json(descriptor.note)},
                  {"roc_curve", descriptor.curve ? json(roc_file(descriptor)) : json(nullptr)},
                  {"roc", groups},
                  {"retrieval", retrieval}};
    if (truth.sampled) {
      const auto& c = descriptor.confidence;
      entry["confidence"] = c ? json{{"level", c->level},
                                     {"method", "percentile bootstrap over the sampled pairs"},
                                     {"resamples", c->resamples},
                                     {"auc", {c->auc_low, c->auc_high}},
                                     {"average_precision", {c->average_precision_low, c->average_precision_high}}}
                              : json(nullptr);
      if (const auto& l = descriptor.neighbor_lists)
        entry["neighbor_lists"] = {{"k", l->k},
                                   {"listed", l->listed},
                                   {"truly_similar", l->truly_similar},
                                   {"precision", l->precision},
                                   {"recall", l->recall}};
    }
    descriptors.push_back(std::move(entry));
  }
  json classification = nullptr;
  if (const auto& c = evaluation.classification)
    classification = {{"path", c->path}, {"classes", c->classes.size()}, {"models", c->model_count}};
  const EvaluationTimings& t = evaluation.timings;
  return {{"seqsim_version", version_string},
          {"run_directory", evaluation.directory},
          {"frames", evaluation.frames.paths.size()},
          {"options",
           {{"up", axis_name(*options.up)},
            {"threshold", number_or_null(options.threshold)},
            {"threshold_ratio", options.threshold_ratio},
            {"classes", options.classes_path.empty() ? json(nullptr) : json(options.classes_path)},
            {"reference", options.reference_directory.empty() ? json(nullptr) : json(options.reference_directory)},
            {"rerank", options.rerank ? json{{"method", "emr"},
                                             {"anchors", options.rerank->anchors},
                                             {"nearest_anchors", options.rerank->nearest_anchors},
                                             {"alpha", options.rerank->alpha},
                                             {"seed", options.rerank->seed}}
                                      : json(nullptr)}}},
          {"groundtruth", groundtruth},
          {"classification", classification},
          {"descriptors", descriptors},
          {"timings",
           {{"read_seconds", t.read_seconds},
            {"groundtruth_seconds", t.groundtruth_seconds},
            {"roc_seconds", t.roc_seconds},
            {"retrieval_seconds", t.retrieval_seconds},
            {"rerank_seconds", t.rerank_seconds},
            {"total_seconds", t.total_seconds}}}};
}

}  // namespace

void write_evaluation_outputs(const RunEvaluation& evaluation) {
  const std::string& directory = evaluation.directory;
  if (evaluation.groundtruth.available && !evaluation.groundtruth.sampled)
    write_npy(in_directory(directory, "groundtruth.npy"), evaluation.groundtruth.hausdorff.cast<float>());
  for (const DescriptorEvaluation& descriptor : evaluation.descriptors)
    if (descriptor.derived_matrix.size() > 0)
      write_npy(in_directory(directory, descriptor.matrix_file), descriptor.derived_matrix.cast<float>());
  for (const DescriptorEvaluation& descriptor : evaluation.descriptors) {
    if (!descriptor.curve) continue;
    std::error_code ec;
    fs::create_directories(fs::path(directory) / "roc", ec);
    if (ec) throw OutputError("cannot create " + in_directory(directory, "roc") + ": " + ec.message());
    write_file_atomically(in_directory(directory, roc_file(descriptor)), roc_csv(*descriptor.curve));
  }
  // eval.json last: its presence says the other evaluation files are complete.
  write_file_atomically(in_directory(directory, "eval.json"), eval_json(evaluation).dump(2) + "\n");
}

std::string evaluation_table(const RunEvaluation& evaluation) {
  std::ostringstream out;
  const GroundTruthResult& truth = evaluation.groundtruth;
  int name_width = 10, clip_width = 4;
  for (const DescriptorEvaluation& descriptor : evaluation.descriptors) {
    name_width = std::max(name_width, static_cast<int>(descriptor.name.size()));
    for (const GroupRoc& group : descriptor.groups)
      if (group.clip) clip_width = std::max(clip_width, static_cast<int>(group.clip->size()));
  }
  if (truth.available) {
    const std::size_t pairs = truth.sampled ? truth.sampled_pairs : truth.pairs;
    if (truth.sampled && !truth.exhaustive)
      out << formatted("ground truth: %zu frames, %zu of the %zu pairs sampled (seed %llu) and %zu listed; in the sample "
                       "%zu truly similar (%.2f%%): Hausdorff < %.6g",
                       evaluation.frames.paths.size(), truth.sampled_pairs, truth.pairs,
                       static_cast<unsigned long long>(evaluation.options.sample_seed), truth.listed_pairs,
                       truth.truly_similar_pairs,
                       100.0 * static_cast<double>(truth.truly_similar_pairs) / static_cast<double>(pairs),
                       truth.threshold);
    else
      out << formatted("ground truth: %zu frames, %zu pairs, %zu truly similar (%.2f%%): Hausdorff < %.6g",
                       evaluation.frames.paths.size(), pairs, truth.truly_similar_pairs,
                       100.0 * static_cast<double>(truth.truly_similar_pairs) / static_cast<double>(pairs),
                       truth.threshold);
    if (truth.threshold_absolute)
      out << " (absolute)";
    else
      out << formatted(" = %.4g x height %.6g along %s", evaluation.options.threshold_ratio, truth.height,
                       axis_name(*evaluation.options.up).c_str());
    out << formatted("; %.2f s\n", evaluation.timings.groundtruth_seconds);
    out << formatted("%-*s %-*s %8s %8s %7s %7s %7s %7s %7s\n", name_width, "descriptor", clip_width, "clip", "pairs",
                     "similar", "AUC", "AP", "TPR@5%", "TPR@10%", "EER");
    for (const DescriptorEvaluation& descriptor : evaluation.descriptors) {
      if (!descriptor.note.empty())
        out << formatted("%-*s %-*s  (%s)\n", name_width, descriptor.name.c_str(), clip_width, "all", descriptor.note.c_str());
      for (const GroupRoc& group : descriptor.groups) {
        const std::string clip = group.clip ? *group.clip : "all";
        out << formatted("%-*s %-*s %8zu %8zu", name_width, descriptor.name.c_str(), clip_width, clip.c_str(),
                         group.pairs, group.truly_similar_pairs);
        if (const auto& s = group.summary)
          out << formatted(" %7.4f %7.4f %7.4f %7.4f %7.4f", s->auc, s->average_precision, s->tpr_at_fpr_5,
                           s->tpr_at_fpr_10, s->equal_error_rate);
        else
          out << "  (no ROC: needs similar and dissimilar pairs)";
        if (group.missing_pairs > 0) out << formatted("  (%zu pairs left out: NaN)", group.missing_pairs);
        if (const auto& c = descriptor.confidence; c && !group.clip)
          out << formatted("  [%.0f%%: AUC %.4f-%.4f, AP %.4f-%.4f]", 100.0 * c->level, c->auc_low, c->auc_high,
                           c->average_precision_low, c->average_precision_high);
        out << "\n";
      }
      if (const auto& l = descriptor.neighbor_lists)
        out << formatted("%-*s %-*s lists: %zu of %zu listed neighbours truly similar (precision@%d %.4f); "
                         "they hold %.1f%% of the truly similar pairs%s\n",
                         name_width, descriptor.name.c_str(), clip_width, "", l->truly_similar, l->listed, l->k,
                         l->precision, 100.0 * l->recall, truth.exhaustive ? "" : " of the sample");
    }
  } else {
    out << "ground truth: not available: " << truth.unavailable_reason << "\n";
  }
  if (const auto& c = evaluation.classification) {
    std::size_t queries = 0;
    for (const DescriptorEvaluation& descriptor : evaluation.descriptors)
      if (descriptor.retrieval) queries = descriptor.retrieval->queries;
    out << "retrieval: " << c->path << ", " << c->classes.size() << " classes, " << c->model_count << " models, "
        << queries << " queries\n";
    out << formatted("%-*s %7s %7s %7s %7s %7s %7s\n", name_width, "descriptor", "NN", "FT", "ST", "E", "DCG", "mAP");
    for (const DescriptorEvaluation& descriptor : evaluation.descriptors) {
      const RetrievalStatistics& r = *descriptor.retrieval;
      out << formatted("%-*s %7.4f %7.4f %7.4f %7.4f %7.4f %7.4f\n", name_width, descriptor.name.c_str(),
                       r.nearest_neighbor, r.first_tier, r.second_tier, r.e_measure, r.dcg, r.mean_average_precision);
    }
  }
  return out.str();
}

}  // namespace seqsim
