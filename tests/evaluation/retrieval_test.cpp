#include "seqsim/evaluation/retrieval.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "seqsim/core/error.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {
Eigen::MatrixXd symmetric(int n, std::initializer_list<std::tuple<int, int, double>> entries) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  for (const auto& [i, j, d] : entries) D(i, j) = D(j, i) = d;
  return D;
}

/// Expects parse_cla to fail on \p text at \p line with \p words in the message.
void check_parse_error(const std::string& text, std::size_t line, const std::string& words) {
  try {
    parse_cla(text, "test.cla");
    FAIL("no error for:\n" << text);
  } catch (const InputError& error) {
    INFO(error.what());
    CHECK(error.path() == "test.cla");
    CHECK(error.line() == line);
    CHECK(std::string(error.what()).find(words) != std::string::npos);
  }
}
}  // namespace

TEST_CASE("parse_cla reads the Princeton Shape Benchmark format") {
  const Classification c = parse_cla(
      "PSB 1\n"
      "3 4\n"
      "\n"
      "animal 0 0\n"
      "\n"
      "dog animal 3\n"
      "7\n"
      "2\n"
      "5\n"
      "\n"
      "car 0 1\n"
      "0\n",
      "x.cla");
  REQUIRE(c.classes.size() == 3);
  CHECK(c.model_count == 4);
  CHECK(c.classes[1].name == "dog");
  CHECK(c.classes[1].parent == "animal");
  CHECK(c.classes[1].line == 6);
  CHECK(c.classes[1].models == std::vector<long>{7, 2, 5});
  CHECK(c.classes[2].models == std::vector<long>{0});
  CHECK(c.classes[0].models.empty());
}

TEST_CASE("parse_cla errors name the line and the problem") {
  check_parse_error("PSB 2\n1 1\nx 0 1\n0\n", 1, "version");
  check_parse_error("OFF\n", 1, "not a PSB");
  check_parse_error("PSB 1\n1 one\n", 2, "number of models");
  check_parse_error("PSB 1\n2 2\na 0 1\n0\nb 0 1\n0\n", 6, "listed in class a and again in b");
  check_parse_error("PSB 1\n1 3\na 0 3\n0\n1\n", 5, "file ends");
  check_parse_error("PSB 1\n1 1\na 0 1\n0\nextra\n", 5, "unexpected text");
  check_parse_error("PSB 1\n1 5\na 0 1\n0\n", 2, "announces 5 models but the classes list 1");
  check_parse_error("PSB 1\n1 1\na nowhere 1\n0\n", 3, "parent nowhere");
  check_parse_error("PSB 1\n1 1\na 0 1\n-4\n", 4, "non-negative");
  check_parse_error("PSB 1\n2 2\na 0 1\n0\na 0 1\n1\n", 5, "defined twice");
  CHECK_THROWS_AS(read_cla("/nonexistent/classes.cla"), InputError);
}

TEST_CASE("retrieval statistics of a hand-checked example") {
  // Classes A = {0, 1, 2}, B = {3} (too small to query); model 4 is in no class and must be
  // ignored although it is the nearest match of 1 and 2.
  const Eigen::MatrixXd D = symmetric(5, {{0, 1, .2},
                                          {0, 2, .5},
                                          {0, 3, .1},
                                          {0, 4, .3},
                                          {1, 2, .4},
                                          {1, 3, .6},
                                          {1, 4, .05},
                                          {2, 3, .45},
                                          {2, 4, .01},
                                          {3, 4, .7}});
  const Classification classes = parse_cla("PSB 1\n2 4\nA 0 3\n0\n1\n2\nB 0 1\n3\n", "t.cla");
  const RetrievalStatistics s = retrieval_statistics(D, classes);
  // Rankings: query 0: 3 1 2; query 1: 0 2 3; query 2: 1 3 0 (|C| - 1 = 2 relevant each).
  CHECK(s.queries == 3);
  CHECK(s.nearest_neighbor == Approx(2.0 / 3.0));          // 0, 1, 1
  CHECK(s.first_tier == Approx((0.5 + 1.0 + 0.5) / 3.0));  // hits in the first 2
  CHECK(s.second_tier == Approx(1.0));                     // all within the first 4
  CHECK(s.e_measure == Approx(0.8));                       // P = 2/3, R = 1 for each query
  const double rank3 = 1.0 / std::log2(3.0);
  // DCG over the ideal 1 + 1/log2(2) = 2: ranks {2,3}, {1,2}, {1,3}.
  CHECK(s.dcg == Approx(((1.0 + rank3) / 2.0 + 1.0 + (1.0 + rank3) / 2.0) / 3.0));
  // AP: (1/2 + 2/3)/2, (1 + 1)/2, (1 + 2/3)/2.
  CHECK(s.mean_average_precision == Approx((7.0 / 12.0 + 1.0 + 5.0 / 6.0) / 3.0));
}

TEST_CASE("retrieval breaks distance ties by model id") {
  // A = {0, 2}, B = {1, 3}, every distance equal: the lowest other id ranks first, so only
  // query 2 (first result 0) has its nearest neighbour in its class.
  Eigen::MatrixXd D = Eigen::MatrixXd::Ones(4, 4);
  D.diagonal().setZero();
  const RetrievalStatistics s = retrieval_statistics(D, parse_cla("PSB 1\n2 4\nA 0 2\n0\n2\nB 0 2\n1\n3\n", "t.cla"));
  CHECK(s.nearest_neighbor == Approx(0.25));
}

TEST_CASE("retrieval statistics of a perfect matrix are all 1") {
  Eigen::MatrixXd D(6, 6);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) D(i, j) = i == j ? 0.0 : (i / 3 == j / 3 ? 1.0 + 0.1 * (i + j) : 10.0 + i + j);
  const RetrievalStatistics s = retrieval_statistics(D, parse_cla("PSB 1\n2 6\nA 0 3\n0 1 2\nB 0 3\n3 4 5\n", "p.cla"));
  CHECK(s.nearest_neighbor == 1.0);
  CHECK(s.first_tier == 1.0);
  CHECK(s.second_tier == 1.0);
  CHECK(s.dcg == Approx(1.0));
  CHECK(s.mean_average_precision == 1.0);
  // E-measure: 2 relevant among 5 results: P = 2/5, R = 1, E = 2PR/(P+R) = 4/7.
  CHECK(s.e_measure == Approx(4.0 / 7.0));
}

TEST_CASE("retrieval rejects model ids beyond the matrix") {
  const Classification classes = parse_cla("PSB 1\n1 2\nA 0 2\n0\n9\n", "big.cla");
  try {
    retrieval_statistics(Eigen::MatrixXd::Zero(3, 3), classes);
    FAIL("no error");
  } catch (const InputError& error) {
    CHECK(error.path() == "big.cla");
    CHECK(error.line() == 3);
    CHECK(std::string(error.what()).find("model 9") != std::string::npos);
  }
  CHECK_THROWS_AS(retrieval_statistics(Eigen::MatrixXd::Zero(3, 3), parse_cla("PSB 1\n1 1\nA 0 1\n0\n", "s.cla")),
                  NumericalError);
}
