#include <algorithm>
#include <catch2/catch.hpp>

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/registry.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

TEST_CASE("every registered descriptor has a name, a paper and documented parameters") {
  const auto names = descriptor_names();
  REQUIRE(names.size() >= 3);
  CHECK(std::vector<std::string>(names.begin(), names.begin() + 3) ==
        std::vector<std::string>{"d2", "d1", "surface-shell"});
  std::vector<std::string> sorted = names;
  std::sort(sorted.begin(), sorted.end());
  CHECK(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
  for (const std::string& name : names) {
    const auto descriptor = make_descriptor(name);
    CHECK(descriptor->name() == name);
    CHECK_FALSE(descriptor->citation().empty());
    CHECK(descriptor->metric() == descriptor->default_metric());
    for (const ParameterValue& p : descriptor->parameters()) {
      INFO(name << "." << p.name);
      CHECK_FALSE(p.doc.empty());
      CHECK(p.value == p.default_value);
    }
  }
  CHECK(make_descriptor("shell")->name() == "surface-shell");
  CHECK_THROWS_WITH(make_descriptor("d3"), Contains("unknown descriptor 'd3'") && Contains("d2, d1, surface-shell"));
}

TEST_CASE("the metrics of the pose-oblivious paper give their textbook values") {
  Eigen::VectorXd a(3), b(3);
  a << 0.5, 0.5, 0.0;
  b << 0.0, 0.5, 0.5;
  CHECK(metric_distance(Metric::L1, a, b) == Approx(1.0));
  CHECK(metric_distance(Metric::L2, a, b) == Approx(std::sqrt(0.5)));
  CHECK(metric_distance(Metric::ChiSquare, a, b) == Approx(0.25 / 0.5 + 0.0 + 0.25 / 0.5));
  // Pearson correlation of (0.5, 0.5, 0) and (0, 0.5, 0.5) is -0.5.
  CHECK(metric_distance(Metric::Correlation, a, b) == Approx(1.5));
  CHECK(metric_distance(Metric::Correlation, a, a) == Approx(0.0).margin(1e-12));
  for (Metric m : all_metrics()) {
    CHECK(metric_distance(m, a, a) == Approx(0.0).margin(1e-12));
    CHECK(parse_metric(metric_name(m)) == m);
  }
  CHECK_THROWS_AS(parse_metric("cosine"), OptionError);
}
