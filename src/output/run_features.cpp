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

std::function<std::vector<double>(std::size_t, const std::vector<std::pair<std::size_t, std::size_t>>&)>
feature_pair_distances(const std::string& directory) {
  return [directory](std::size_t d, const std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
    const RunIndex run = read_run_index(directory);
    const RunDescriptorFiles& files = run.descriptors.at(d);
    std::shared_ptr<Descriptor> descriptor = make_descriptor(files.name);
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
    std::vector<Eigen::VectorXd> vectors(run.rows());
    for (std::size_t i = 0; i < run.rows(); ++i)
      if (!table.row(static_cast<Eigen::Index>(i)).array().isNaN().any())
        vectors[i] = table.row(static_cast<Eigen::Index>(i)).transpose().cast<double>();
    for (const auto& [i, j] : pairs)
      if (i >= run.rows() || j >= run.rows())
        throw std::out_of_range("feature_pair_distances: a pair names a row out of range");
    std::vector<double> distances(pairs.size(), std::numeric_limits<double>::quiet_NaN());
    tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t p) {
      const std::size_t a = std::max(pairs[p].first, pairs[p].second), b = std::min(pairs[p].first, pairs[p].second);
      if (vectors[a].size() > 0 && vectors[b].size() > 0)
        distances[p] = static_cast<float>(descriptor->distance(vectors[a], vectors[b]));
    });
    return distances;
  };
}

}  // namespace seqsim
