#include "seqsim/similarity/fusion.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace embedded_text {
extern const char default_fusion_weights[];
}

namespace {

using nlohmann::json;

constexpr const char* format_name = "seqsim-fusion-weights";
constexpr int format_version = 1;

json score_json(const FusionRunScore& score) {
  json entry = {{"run", score.run},
                {"fused_average_precision", score.fused_average_precision},
                {"best_single_descriptor", score.best_single_descriptor},
                {"best_single_average_precision", score.best_single_average_precision}};
  if (!score.weights.empty()) {
    json weights = json::object();
    for (const auto& [name, weight] : score.weights) weights[name] = weight;
    entry["weights"] = weights;
  }
  if (!score.training_choice_descriptor.empty()) {
    entry["training_choice_descriptor"] = score.training_choice_descriptor;
    entry["training_choice_average_precision"] = score.training_choice_average_precision;
  }
  return entry;
}

template <class T>
T field(const json& object, const char* name, const std::string& where, const std::string& source) {
  if (!object.contains(name)) throw InputError(source, 0, where + " has no \"" + name + "\"");
  try {
    return object.at(name).get<T>();
  } catch (const json::exception&) {
    throw InputError(source, 0, where + ": \"" + name + "\" has the wrong type");
  }
}

FusionRunScore parse_score(const json& entry, const std::string& source) {
  if (!entry.is_object()) throw InputError(source, 0, "a training score is not an object");
  FusionRunScore score;
  score.run = field<std::string>(entry, "run", "a training score", source);
  score.fused_average_precision = field<double>(entry, "fused_average_precision", "score of " + score.run, source);
  score.best_single_descriptor = field<std::string>(entry, "best_single_descriptor", "score of " + score.run, source);
  score.best_single_average_precision =
      field<double>(entry, "best_single_average_precision", "score of " + score.run, source);
  if (entry.contains("weights") && entry["weights"].is_object())
    for (const auto& [name, weight] : entry["weights"].items())
      if (weight.is_number()) score.weights.emplace_back(name, weight.get<double>());
  if (entry.contains("training_choice_descriptor") && entry["training_choice_descriptor"].is_string()) {
    score.training_choice_descriptor = entry["training_choice_descriptor"].get<std::string>();
    score.training_choice_average_precision =
        field<double>(entry, "training_choice_average_precision", "score of " + score.run, source);
  }
  return score;
}

}  // namespace

double fused_distance(const FusionWeights& weights, const std::vector<double>& component_distances) {
  double sum = 0.0;
  for (std::size_t k = 0; k < weights.components.size(); ++k)
    sum += weights.components[k].weight * component_distances[k] / weights.components[k].scale;
  return sum;
}

void validate_fusion_weights(const FusionWeights& weights, const std::string& source) {
  if (weights.components.empty()) throw InputError(source, 0, "no components: a fused distance needs at least one");
  std::set<std::string> seen;
  double total = 0.0;
  for (const FusionComponent& c : weights.components) {
    if (c.descriptor.empty()) throw InputError(source, 0, "a component has an empty descriptor name");
    if (c.descriptor == "fused") throw InputError(source, 0, "the fused distance cannot be a component of itself");
    if (!seen.insert(c.descriptor).second) throw InputError(source, 0, "component " + c.descriptor + " is listed twice");
    if (!(std::isfinite(c.scale) && c.scale > 0.0))
      throw InputError(source, 0, "component " + c.descriptor + ": scale must be positive and finite");
    if (!(std::isfinite(c.weight) && c.weight >= 0.0))
      throw InputError(source, 0, "component " + c.descriptor + ": weight must be non-negative and finite");
    total += c.weight;
  }
  if (std::abs(total - 1.0) > 1e-6) {
    std::ostringstream message;
    message << "the weights sum to " << total << ", not 1";
    throw InputError(source, 0, message.str());
  }
}

std::string fusion_weights_json(const FusionWeights& weights) {
  json components = json::array();
  for (const FusionComponent& c : weights.components) {
    json parameters = json::object();
    for (const auto& [name, value] : c.parameters) parameters[name] = value;
    components.push_back({{"descriptor", c.descriptor},
                          {"metric", metric_name(c.metric)},
                          {"parameters", parameters},
                          {"scale", c.scale},
                          {"weight", c.weight}});
  }
  json training_scores = json::array();
  for (const FusionRunScore& score : weights.training_scores) training_scores.push_back(score_json(score));
  json leave_one_out = json::array();
  for (const FusionRunScore& score : weights.leave_one_run_out) leave_one_out.push_back(score_json(score));
  const json document = {
      {"format", format_name},
      {"version", format_version},
      {"distance", "sum over components of weight * distance / scale"},
      {"components", components},
      {"training",
       {{"runs", weights.training_runs},
        {"mean_average_precision", weights.training_mean_average_precision},
        {"scores", training_scores},
        {"leave_one_run_out", leave_one_out}}}};
  return document.dump(2) + "\n";
}

FusionWeights parse_fusion_weights(const std::string& text, const std::string& source) {
  const json document = json::parse(text, nullptr, false);
  if (document.is_discarded()) throw InputError(source, 0, "not valid JSON");
  if (!document.is_object()) throw InputError(source, 0, "not a JSON object");
  if (!document.contains("format") || document["format"] != format_name)
    throw InputError(source, 0, std::string("not a fusion weights file (\"format\" is not \"") + format_name + "\")");
  if (!document.contains("version") || !document["version"].is_number_integer() || document["version"] != format_version)
    throw InputError(source, 0, "version " + (document.contains("version") ? document["version"].dump() : std::string("(none)")) +
                                    " is not the supported version 1");
  if (!document.contains("components") || !document["components"].is_array())
    throw InputError(source, 0, "no \"components\" array");
  FusionWeights weights;
  for (const json& entry : document["components"]) {
    if (!entry.is_object()) throw InputError(source, 0, "a component is not an object");
    FusionComponent c;
    c.descriptor = field<std::string>(entry, "descriptor", "a component", source);
    const std::string where = "component " + c.descriptor;
    try {
      c.metric = parse_metric(field<std::string>(entry, "metric", where, source));
    } catch (const OptionError& e) {
      throw InputError(source, 0, where + ": " + e.what());
    }
    c.scale = field<double>(entry, "scale", where, source);
    c.weight = field<double>(entry, "weight", where, source);
    if (entry.contains("parameters")) {
      if (!entry["parameters"].is_object()) throw InputError(source, 0, where + ": \"parameters\" is not an object");
      for (const auto& [name, value] : entry["parameters"].items()) {
        if (!value.is_string())
          throw InputError(source, 0, where + ": parameter " + name + " is not a string (values are in their --param text form)");
        c.parameters.emplace_back(name, value.get<std::string>());
      }
    }
    weights.components.push_back(std::move(c));
  }
  if (document.contains("training") && document["training"].is_object()) {
    const json& training = document["training"];
    if (training.contains("runs") && training["runs"].is_array())
      for (const json& run : training["runs"])
        if (run.is_string()) weights.training_runs.push_back(run.get<std::string>());
    if (training.contains("mean_average_precision") && training["mean_average_precision"].is_number())
      weights.training_mean_average_precision = training["mean_average_precision"].get<double>();
    if (training.contains("scores") && training["scores"].is_array())
      for (const json& entry : training["scores"]) weights.training_scores.push_back(parse_score(entry, source));
    if (training.contains("leave_one_run_out") && training["leave_one_run_out"].is_array())
      for (const json& entry : training["leave_one_run_out"]) weights.leave_one_run_out.push_back(parse_score(entry, source));
  }
  validate_fusion_weights(weights, source);
  return weights;
}

FusionWeights read_fusion_weights(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the fusion weights file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_fusion_weights(text.str(), path);
}

const FusionWeights& default_fusion_weights() {
  static const FusionWeights weights =
      parse_fusion_weights(embedded_text::default_fusion_weights, "the built-in fusion weights (src/similarity/default_fusion_weights.json)");
  return weights;
}

}  // namespace seqsim
