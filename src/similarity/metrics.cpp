#include "seqsim/similarity/metrics.hpp"

#include <cassert>
#include <cmath>

#include "seqsim/core/error.hpp"

namespace seqsim {

std::string_view metric_name(Metric metric) {
  switch (metric) {
    case Metric::L1: return "l1";
    case Metric::L2: return "l2";
    case Metric::ChiSquare: return "chi2";
    case Metric::Correlation: return "correlation";
  }
  return "?";
}

Metric parse_metric(std::string_view name) {
  if (name == "l1") return Metric::L1;
  if (name == "l2") return Metric::L2;
  if (name == "chi2" || name == "chi-square") return Metric::ChiSquare;
  if (name == "correlation" || name == "corr") return Metric::Correlation;
  throw OptionError("unknown metric '" + std::string(name) + "' (choose l1, l2, chi2 or correlation)");
}

std::vector<Metric> all_metrics() { return {Metric::L1, Metric::L2, Metric::ChiSquare, Metric::Correlation}; }

double metric_distance(Metric metric, ConstVectorRef a, ConstVectorRef b) {
  assert(a.size() == b.size());
  switch (metric) {
    case Metric::L1: return (a - b).cwiseAbs().sum();
    case Metric::L2: return (a - b).norm();
    case Metric::ChiSquare: {
      double sum = 0.0;
      for (Eigen::Index i = 0; i < a.size(); ++i) {
        const double denominator = a[i] + b[i];
        if (denominator > 0.0) sum += (a[i] - b[i]) * (a[i] - b[i]) / denominator;
      }
      return sum;
    }
    case Metric::Correlation: {
      const Eigen::ArrayXd x = a.array() - a.mean();
      const Eigen::ArrayXd y = b.array() - b.mean();
      const double norm = std::sqrt((x * x).sum() * (y * y).sum());
      // A constant vector has no defined correlation: equal vectors are at distance 0, else 1.
      if (!(norm > 0.0)) return (a - b).squaredNorm() == 0.0 ? 0.0 : 1.0;
      return 1.0 - (x * y).sum() / norm;
    }
  }
  return 0.0;
}

}  // namespace seqsim
