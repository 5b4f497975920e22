#include "seqsim/output/run_features.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/io/run_directory.hpp"

namespace seqsim {

namespace {

/// One descriptor of a finished run, as run.json records it, with its vectors by matrix row
/// (empty where it described no frame) from its feature table.
struct RunFeatures {
  std::shared_ptr<Descriptor> descriptor;
  std::vector<Eigen::VectorXd> vectors;

  RunFeatures(const std::string& directory, std::size_t d) {
    const RunIndex run = read_run_index(directory);
    const RunDescriptorFiles& files = run.descriptors.at(d);
    descriptor = make_descriptor(files.name);
    try {
      if (!files.metric.empty()) descriptor->set_metric(parse_metric(files.metric));
      for (const auto& [name, value] : files.parameters) descriptor->set_parameter(name, value);
    } catch (const OptionError& error) {
      throw InputError(run.run_json_path, 0, "descriptor " + files.name + ": " + error.what());
    }
    if (files.features.empty()) throw InputError(run.run_json_path, 0, "descriptor " + files.name + " names no feature table");
    const std::string path = (std::filesystem::path(directory) / files.features).string();
    const MatrixXfRowMajor table = read_npy(path);
    if (static_cast<std::size_t>(table.rows()) != run.rows())
      throw InputError(path, 0, std::to_string(table.rows()) + " rows, but the run has " + std::to_string(run.rows()));
    vectors.resize(run.rows());
    for (std::size_t i = 0; i < run.rows(); ++i)
      if (!table.row(static_cast<Eigen::Index>(i)).array().isNaN().any())
        vectors[i] = table.row(static_cast<Eigen::Index>(i)).transpose().cast<double>();
  }

  /// As the dense matrix holds it: the later row first, float32; NaN without both vectors.
  double distance(std::size_t i, std::size_t j) const {
    if (i >= vectors.size() || j >= vectors.size()) throw std::out_of_range("run features: a row out of range");
    const Eigen::VectorXd& a = vectors[std::max(i, j)];
    const Eigen::VectorXd& b = vectors[std::min(i, j)];
    if (a.size() == 0 || b.size() == 0) return std::numeric_limits<double>::quiet_NaN();
    if (i == j) return 0.0;
    return static_cast<float>(descriptor->distance(a, b));
  }
};

}  // namespace

std::function<std::vector<double>(std::size_t, const std::vector<std::pair<std::size_t, std::size_t>>&)>
feature_pair_distances(const std::string& directory) {
  return [directory](std::size_t d, const std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
    const RunFeatures features(directory, d);
    for (const auto& [i, j] : pairs)
      if (i >= features.vectors.size() || j >= features.vectors.size())
        throw std::out_of_range("feature_pair_distances: a pair names a row out of range");
    std::vector<double> distances(pairs.size());
    tbb::parallel_for(std::size_t{0}, pairs.size(),
                      [&](std::size_t p) { distances[p] = features.distance(pairs[p].first, pairs[p].second); });
    return distances;
  };
}

std::function<double(int, int)> feature_pair_distance(const std::string& directory, std::size_t d) {
  const auto features = std::make_shared<const RunFeatures>(directory, d);
  return [features](int i, int j) { return features->distance(static_cast<std::size_t>(i), static_cast<std::size_t>(j)); };
}

}  // namespace seqsim
