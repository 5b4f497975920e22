#include <catch2/catch.hpp>
#include <tbb/global_control.h>

#include <atomic>
#include <functional>
#include <cmath>
#include <limits>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/pipeline/nearest_neighbors.hpp"
#include "seqsim/pipeline/run.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {

/// Points in the plane under L2, bounded below by the distance of their x coordinates; counts
/// its distance() calls.
struct PlaneParameters {};
void describe(ParameterList&, PlaneParameters&) {}

class PlanePoints : public DescriptorWithParameters<PlaneParameters> {
 public:
  PlanePoints() : DescriptorWithParameters(PlaneParameters{}, Metric::L2) {}
  std::string_view name() const override { return "plane"; }
  std::string_view summary() const override { return "a point in the plane"; }
  std::string_view citation() const override { return "a test"; }
  Metric default_metric() const override { return Metric::L2; }
  Invariance invariance() const override { return {}; }
  Eigen::VectorXd compute(const FrameContext&) const override { return {}; }
  double distance(ConstVectorRef a, ConstVectorRef b) const override {
    ++calls;
    return (a - b).norm();
  }
  bool has_distance_bound() const override { return bounded; }
  Eigen::VectorXd distance_bound_key(ConstVectorRef v) const override { return v.head(1); }
  double distance_lower_bound(ConstVectorRef a, ConstVectorRef b) const override {
    return std::abs(a(0) - b(0));
  }
  bool bounded = true;
  mutable std::atomic<long> calls{0};
};

/// A slow random walk of \p n points in the plane from (5, 5): consecutive rows are near, as
/// consecutive frames are.
std::vector<Eigen::VectorXd> random_walk(int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::VectorXd> points;
  Eigen::Vector2d p(5.0, 5.0);
  for (int k = 0; k < n; ++k) points.push_back(p += Eigen::Vector2d(rng.uniform() - 0.5, rng.uniform() - 0.5));
  return points;
}

/// Checks \p lists against the distances \p d (rows x rows, NaN = not measurable): each row's
/// entries are other rows, nearest first, with their distances, and no row left out is nearer
/// than the last one listed; fewer than K only when fewer others are measurable.
template <class Distance>
void check_exact(const NeighborLists& lists, std::size_t rows, Distance d) {
  const Eigen::Index k = lists.rows.cols();
  REQUIRE(static_cast<std::size_t>(lists.rows.rows()) == rows);
  for (std::size_t i = 0; i < rows; ++i) {
    INFO("row " << i);
    std::vector<bool> listed(rows, false);
    Eigen::Index count = 0;
    double last = -1.0;
    for (Eigen::Index c = 0; c < k; ++c) {
      const int j = lists.rows(static_cast<Eigen::Index>(i), c);
      if (j < 0) {
        CHECK(std::isnan(lists.distances(static_cast<Eigen::Index>(i), c)));
        continue;
      }
      REQUIRE(static_cast<std::size_t>(j) < rows);
      CHECK(static_cast<std::size_t>(j) != i);
      CHECK(count == c);  // padding only at the end
      ++count;
      listed[static_cast<std::size_t>(j)] = true;
      const double value = d(i, static_cast<std::size_t>(j));
      CHECK(lists.distances(static_cast<Eigen::Index>(i), c) == static_cast<float>(value));
      CHECK(value >= last);
      last = value;
    }
    std::size_t measurable = 0;
    for (std::size_t j = 0; j < rows; ++j) {
      if (j == i || std::isnan(d(i, j))) continue;
      ++measurable;
      if (!listed[j] && count == k) CHECK(d(i, j) >= last);
    }
    CHECK(static_cast<std::size_t>(count) == std::min<std::size_t>(measurable, static_cast<std::size_t>(k)));
  }
}

}  // namespace

TEST_CASE("the nearest-neighbour search with a bound gives the brute-force lists and skips most pairs") {
  Rng rng(11);
  std::vector<Eigen::VectorXd> points;
  for (int n = 0; n < 400; ++n) points.push_back(Eigen::Vector2d(10.0 * rng.uniform(), 10.0 * rng.uniform()));
  for (const int k : {1, 5, 20}) {
    INFO("K = " << k);
    PlanePoints plane;
    NearestNeighborSearch search(plane, k);
    REQUIRE(search.uses_bound());
    for (const auto& p : points) search.append(p, plane.distance_bound_key(p));
    const NeighborLists lists = search.lists();
    check_exact(lists, points.size(), [&](std::size_t i, std::size_t j) { return (points[i] - points[j]).norm(); });
    CHECK(lists.pairs == 400u * 399u / 2u);
    CHECK(lists.exact_pairs == static_cast<std::uint64_t>(plane.calls.load()));
    CHECK(lists.exact_pairs < lists.pairs / 2);  // x alone rules out most pairs of a 10 x 10 square
  }
  // Without the bound every pair is measured, with the same lists.
  PlanePoints with, without;
  without.bounded = false;
  NearestNeighborSearch a(with, 7), b(without, 7);
  for (const auto& p : points) a.append(p, with.distance_bound_key(p)), b.append(p);
  CHECK(a.lists().rows == b.lists().rows);
  CHECK(a.lists().distances == b.lists().distances);
  CHECK(b.lists().exact_pairs == b.lists().pairs);
}

TEST_CASE("second lists outside a band are those of the brute-force search among the pairs outside") {
  const std::vector<Eigen::VectorXd> points = random_walk(300, 3);
  const auto inside = [](std::size_t a, std::size_t b) { return (a > b ? a - b : b - a) < 12; };
  for (const bool bounded : {true, false}) {
    INFO("bound " << bounded);
    PlanePoints plane;
    plane.bounded = bounded;
    NearestNeighborSearch search(plane, 6);
    search.also_list_outside(inside);
    for (const auto& q : points) search.append(q, plane.distance_bound_key(q));
    const auto euclid = [&](std::size_t i, std::size_t j) { return (points[i] - points[j]).norm(); };
    check_exact(search.lists(), points.size(), euclid);
    check_exact(search.outside_lists(), points.size(), [&](std::size_t i, std::size_t j) {
      return inside(i, j) ? std::numeric_limits<double>::quiet_NaN() : euclid(i, j);
    });
    CHECK(search.outside_lists().pairs == 300u * 299u / 2u - (11u * 300u - 11u * 12u / 2u));
    CHECK(search.lists().exact_pairs == static_cast<std::uint64_t>(plane.calls.load()));
  }
}

TEST_CASE("ties between neighbours go to the smaller row, and rows with fewer others are padded") {
  PlanePoints plane;
  NearestNeighborSearch search(plane, 4);
  // Rows 0..3 on a unit square's corners around row 4 at its centre; row 5 is not described.
  for (const auto& p : {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 1),
                        Eigen::Vector2d(0.5, 0.5)})
    search.append(p, plane.distance_bound_key(p));
  search.append({});
  const NeighborLists lists = search.lists();
  CHECK(lists.rows.row(4) == Eigen::RowVector4i(0, 1, 2, 3));  // four equal distances
  CHECK(lists.rows.row(0) == Eigen::RowVector4i(4, 1, 2, 3));
  CHECK(lists.rows.row(5) == Eigen::RowVector4i(-1, -1, -1, -1));
  CHECK(std::isnan(lists.distances(5, 0)));
  for (Eigen::Index i = 0; i < 5; ++i)
    for (Eigen::Index c = 0; c < 4; ++c) CHECK(lists.rows(i, c) != 5);
  NearestNeighborSearch big(plane, 10);  // K above the row count: padded with -1 and NaN
  for (const auto& p : {Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 0), Eigen::Vector2d(1, 0)})
    big.append(p, plane.distance_bound_key(p));
  const NeighborLists padded = big.lists();
  CHECK(padded.rows.row(0).head(3) == Eigen::RowVector3i(2, 1, -1));
  CHECK(padded.rows(0, 9) == -1);
  CHECK(std::isnan(padded.distances(0, 2)));
}

TEST_CASE("lists found row by row in shares are those of the incremental search, with and without the bound") {
  // Rounded points: many exact ties, which both must break towards the smaller row.
  std::vector<Eigen::VectorXd> points = random_walk(240, 5);
  for (auto& p : points) p = (p * 4.0).array().round() / 4.0;
  points[17].resize(0);  // rows a descriptor could not describe
  points[200].resize(0);
  const auto inside = [](std::size_t a, std::size_t b) { return (a > b ? a - b : b - a) < 9; };
  for (const bool bounded : {true, false}) {
    INFO("bound " << bounded);
    PlanePoints plane;
    plane.bounded = bounded;
    NearestNeighborSearch search(plane, 5);
    search.also_list_outside(inside);
    std::vector<Eigen::VectorXd> keys;
    for (const auto& p : points) {
      keys.push_back(p.size() > 0 ? plane.distance_bound_key(p) : Eigen::VectorXd());
      search.append(p, keys.back());
    }
    const NeighborLists whole = search.lists(), whole_outside = search.outside_lists();
    // Three shares of uneven size, as three processes would find them, stacked.
    NeighborLists stacked, stacked_outside;
    stacked.rows.resize(0, 5);
    stacked_outside.rows.resize(0, 5);
    const std::size_t cuts[] = {0, 31, 170, points.size()};
    for (int share = 0; share < 3; ++share) {
      NeighborLists outside;
      const NeighborLists part =
          exact_neighbor_rows(plane, 5, points, bounded ? keys : std::vector<Eigen::VectorXd>(), cuts[share],
                              cuts[share + 1], inside, &outside);
      REQUIRE(part.rows.rows() == static_cast<Eigen::Index>(cuts[share + 1] - cuts[share]));
      const auto stack = [](NeighborLists& all, const NeighborLists& more) {
        MatrixXiRowMajor rows(all.rows.rows() + more.rows.rows(), 5);
        rows << all.rows, more.rows;
        MatrixXfRowMajor distances(all.distances.rows() + more.distances.rows(), 5);
        distances << all.distances, more.distances;
        all.rows = rows;
        all.distances = distances;
        all.pairs += more.pairs;
        all.exact_pairs += more.exact_pairs;
      };
      stack(stacked, part);
      stack(stacked_outside, outside);
    }
    CHECK(stacked.rows == whole.rows);
    const auto same = stacked.distances.array() == whole.distances.array() ||
                      (stacked.distances.array().isNaN() && whole.distances.array().isNaN());
    CHECK(same.all());
    CHECK(stacked_outside.rows == whole_outside.rows);
    CHECK(stacked.pairs == whole.pairs);
    CHECK(stacked_outside.pairs == whole_outside.pairs);
    if (bounded) CHECK(stacked.exact_pairs < stacked.pairs);  // the bound still prunes, row by row
    else CHECK(stacked.exact_pairs == 2 * stacked.pairs);     // each pair once from either row
  }
}

namespace {

RunConfig neighbour_config(const std::vector<std::string>& paths, int neighbors) {
  RunConfig config;
  config.frame_paths = paths;
  config.neighbors = neighbors;
  for (const std::string name : {"d2", "surface-spherical-rotation", "volume-spherical-rotation"}) {
    std::shared_ptr<Descriptor> d = make_descriptor(name);
    if (name != "volume-spherical-rotation") d->set_parameter("samples", "20000");
    config.descriptors.push_back(d);
  }
  return config;
}

}  // namespace

TEST_CASE("a run with neighbors K lists what the dense matrices rank first, on any thread count") {
  const auto paths = test::write_breathing_sequence(test::fresh_directory("run-neighbours"), 11);
  const RunResult dense = run_sequence(neighbour_config(paths, 0));
  RunConfig one = neighbour_config(paths, 3), two = neighbour_config(paths, 3);
  one.threads = 1;
  two.threads = 2;
  const RunResult a = run_sequence(one), b = run_sequence(two);
  CHECK(a.distances.empty());
  REQUIRE(a.neighbors.size() == 3);
  for (std::size_t d = 0; d < 3; ++d) {
    INFO(a.descriptor_names[d]);
    const MatrixXfRowMajor& m = dense.distances[d];
    // The dense matrix holds float32: compare as the lists store distances, and rank by it.
    check_exact(a.neighbors[d], 11, [&](std::size_t i, std::size_t j) {
      return static_cast<double>(m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)));
    });
    CHECK(a.neighbors[d].rows == b.neighbors[d].rows);
    CHECK(a.neighbors[d].distances == b.neighbors[d].distances);
    CHECK(a.neighbors[d].exact_pairs == b.neighbors[d].exact_pairs);
    CHECK(a.features[d] == dense.features[d]);
    CHECK(a.neighbors[d].pairs == 55u);
  }
  CHECK(a.neighbors[0].exact_pairs == 55u);  // d2 has no bound
}

TEST_CASE("the bound holds in a run with a tilted rotation search and for fused") {
  const auto paths = test::write_breathing_sequence(test::fresh_directory("run-neighbours-tilt"), 8);
  const auto config = [&](int neighbors) {
    RunConfig c;
    c.frame_paths = paths;
    c.neighbors = neighbors;
    std::shared_ptr<Descriptor> tilted = make_descriptor("surface-spherical-rotation");
    tilted->set_parameter("samples", "20000");
    tilted->set_parameter("tilt_max", "10");  // several queries per frame
    c.descriptors = {tilted, make_descriptor("fused")};
    return c;
  };
  const RunResult dense = run_sequence(config(0)), sparse = run_sequence(config(2));
  for (std::size_t d = 0; d < 2; ++d) {
    INFO(sparse.descriptor_names[d]);
    REQUIRE(config(2).descriptors[d]->has_distance_bound());
    const MatrixXfRowMajor& m = dense.distances[d];
    check_exact(sparse.neighbors[d], 8, [&](std::size_t i, std::size_t j) {
      return static_cast<double>(m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)));
    });
  }
}

TEST_CASE("a search restored from another's first rows goes on to the same lists and counts") {
  Rng rng(5);
  std::vector<Eigen::VectorXd> points;
  for (int n = 0; n < 120; ++n) points.push_back(Eigen::Vector2d(10.0 * rng.uniform(), 10.0 * rng.uniform()));
  points[30].resize(0);  // a row the descriptor could not describe
  PlanePoints plane;
  const auto key = [&](const Eigen::VectorXd& p) { return p.size() > 0 ? plane.distance_bound_key(p) : Eigen::VectorXd(); };
  const auto inside = [](std::size_t earlier, std::size_t row) { return row - earlier < 10; };
  NearestNeighborSearch whole(plane, 4), first(plane, 4);
  whole.also_list_outside(inside);
  first.also_list_outside(inside);
  for (const auto& p : points) whole.append(p, key(p));
  for (std::size_t n = 0; n < 70; ++n) first.append(points[n], key(points[n]));

  NearestNeighborSearch continued(plane, 4);
  continued.also_list_outside(inside);
  std::vector<Eigen::VectorXd> vectors(points.begin(), points.begin() + 70), keys;
  for (const auto& p : vectors) keys.push_back(key(p));
  const MatrixXiRowMajor outside = first.outside_lists().rows;
  continued.restore(vectors, keys, first.lists().rows, &outside, first.lists().pairs, first.lists().exact_pairs, "test");
  for (std::size_t n = 70; n < points.size(); ++n) continued.append(points[n], key(points[n]));
  CHECK(continued.lists().rows == whole.lists().rows);
  const MatrixXfRowMajor a = continued.lists().distances, b = whole.lists().distances;
  CHECK(((a.array().isNaN() && b.array().isNaN()) || a.array() == b.array()).all());  // row 30: NaN
  CHECK(continued.outside_lists().rows == whole.outside_lists().rows);
  CHECK(continued.lists().pairs == whole.lists().pairs);
  CHECK(continued.lists().exact_pairs == whole.lists().exact_pairs);

  // Lists that name the row itself, a row out of range or a row without a vector are refused.
  for (const std::int32_t bad : {0, 70, 30}) {
    INFO("row 0 lists " << bad);
    MatrixXiRowMajor rows = first.lists().rows;
    rows(0, 0) = bad;
    NearestNeighborSearch broken(plane, 4);
    CHECK_THROWS_AS(broken.restore(vectors, keys, rows, nullptr, 0, 0, "test"), InputError);
  }
}

namespace {

/// The share of the brute-force K nearest of each row that \p lists holds.
double recall(const NeighborLists& lists, const std::vector<Eigen::VectorXd>& points,
              const std::function<bool(std::size_t, std::size_t)>& excluded = {}) {
  const Eigen::Index k = lists.rows.cols();
  std::size_t found = 0, wanted = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::vector<std::pair<double, std::size_t>> all;
    for (std::size_t j = 0; j < points.size(); ++j)
      if (j != i && !(excluded && excluded(i, j))) all.emplace_back((points[i] - points[j]).norm(), j);
    std::sort(all.begin(), all.end());
    for (Eigen::Index c = 0; c < k && c < static_cast<Eigen::Index>(all.size()); ++c) {
      ++wanted;
      const auto row = lists.rows.row(static_cast<Eigen::Index>(i));
      found += (row.array() == static_cast<int>(all[static_cast<std::size_t>(c)].second)).any() ? 1 : 0;
    }
  }
  return static_cast<double>(found) / static_cast<double>(wanted);
}

}  // namespace

TEST_CASE("the approximate search lists exact distances, finds nearly all neighbours and measures few pairs") {
  const std::vector<Eigen::VectorXd> points = random_walk(800, 5);
  const auto euclid = [&](std::size_t i, std::size_t j) { return (points[i] - points[j]).norm(); };
  PlanePoints plane;
  plane.bounded = false;  // the proxy is then the vector itself
  NearestNeighborSearch search(plane, 5, true, 20);
  REQUIRE(search.approximate_candidates() == 20);
  for (const auto& q : points) search.append(q);
  const NeighborLists lists = search.lists();
  CHECK(lists.pairs == 800u * 799u / 2u);
  CHECK(lists.exact_pairs <= 800u * 20u);
  CHECK(lists.exact_pairs == static_cast<std::uint64_t>(plane.calls.load()));
  // Every listed distance is the pair's own, nearest first; only the choice of pairs is approximate.
  for (Eigen::Index i = 0; i < lists.rows.rows(); ++i)
    for (Eigen::Index c = 0; c < lists.rows.cols(); ++c) {
      const int j = lists.rows(i, c);
      REQUIRE(j >= 0);
      CHECK(lists.distances(i, c) == static_cast<float>(euclid(static_cast<std::size_t>(i), static_cast<std::size_t>(j))));
      if (c > 0) CHECK(lists.distances(i, c) >= lists.distances(i, c - 1));
    }
  const double found = recall(lists, points);
  INFO("recall@5 " << found);
  CHECK(found >= 0.95);

  // With as many candidates as frames, every pair is measured: the exact lists.
  PlanePoints all_pairs;
  all_pairs.bounded = false;
  NearestNeighborSearch wide(all_pairs, 5, true, 800), exact(all_pairs, 5);
  for (const auto& q : points) wide.append(q), exact.append(q);
  CHECK(wide.lists().rows == exact.lists().rows);
  CHECK(recall(wide.lists(), points) == 1.0);

  CHECK_THROWS_AS(NearestNeighborSearch(plane, 5, true, 4), OptionError);
}

TEST_CASE("the approximate search does not depend on the thread count and keeps second lists outside a band") {
  const std::vector<Eigen::VectorXd> points = random_walk(500, 9);
  const auto inside = [](std::size_t a, std::size_t b) { return (a > b ? a - b : b - a) < 12; };
  std::vector<NeighborLists> results;
  for (const int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    PlanePoints plane;  // with its bound, which the approximate search does not use
    NearestNeighborSearch search(plane, 6, true, 40);
    search.also_list_outside(inside);
    for (const auto& q : points) search.append(q, plane.distance_bound_key(q));
    results.push_back(search.outside_lists());
    if (threads == 1) {
      INFO("recall@6 outside the band " << recall(results.back(), points, inside) << ", of all "
                                         << recall(search.lists(), points));
      CHECK(recall(results.back(), points, inside) >= 0.8);
      CHECK(recall(search.lists(), points) >= 0.8);
      for (Eigen::Index i = 0; i < results.back().rows.rows(); ++i)
        for (Eigen::Index c = 0; c < results.back().rows.cols(); ++c) {
          const int j = results.back().rows(i, c);
          if (j >= 0) CHECK_FALSE(inside(static_cast<std::size_t>(i), static_cast<std::size_t>(j)));
        }
    }
  }
  CHECK(results[0].rows == results[1].rows);
  CHECK(results[0].distances == results[1].distances);

  // The band given by its rows as well (what a run does, so that no row asks about every
  // earlier one): the same lists and counts.
  PlanePoints plane;
  NearestNeighborSearch by_predicate(plane, 6, true, 40), by_rows(plane, 6, true, 40);
  by_predicate.also_list_outside(inside);
  by_rows.also_list_outside(inside, [](std::size_t row) {
    std::vector<std::size_t> rows;
    for (std::size_t j = row >= 11 ? row - 11 : 0; j < row; ++j) rows.push_back(j);
    return rows;
  });
  for (const auto& q : points) by_predicate.append(q), by_rows.append(q);
  CHECK(by_rows.outside_lists().rows == by_predicate.outside_lists().rows);
  CHECK(by_rows.outside_lists().pairs == by_predicate.outside_lists().pairs);
  CHECK(by_rows.outside_lists().exact_pairs == by_predicate.outside_lists().exact_pairs);
  CHECK(by_rows.lists().rows == by_predicate.lists().rows);
}

TEST_CASE("vectors past the memory budget are read back and give the same lists") {
  // The rows a reader serves, as a run's feature table would: float32.
  std::vector<Eigen::VectorXd> points = random_walk(300, 13);
  for (auto& p : points) p = p.cast<float>().cast<double>();
  points[40].resize(0);  // a row the descriptor could not describe
  std::atomic<long> reads{0}, undescribed_reads{0};  // counted on worker threads, checked after
  const auto reader = [&](std::size_t row, float* values) {
    ++reads;
    if (points[row].size() != 2) {
      ++undescribed_reads;
      return;
    }
    for (Eigen::Index c = 0; c < 2; ++c) values[c] = static_cast<float>(points[row](c));
  };

  SECTION("the store keeps its first rows and reads the rest back") {
    VectorRows rows(10 * 2 * sizeof(double), reader);  // room for ten vectors
    for (const auto& p : points) rows.push_back(p);
    CHECK(rows.size() == points.size());
    CHECK(rows.rows_in_memory() == 10);
    CHECK(rows.bytes_in_memory() == 10 * 2 * sizeof(double));
    Eigen::VectorXd scratch;
    for (std::size_t i = 0; i < points.size(); ++i) {
      CHECK(rows.described(i) == (points[i].size() > 0));
      const Eigen::VectorXd& back = rows.row(i, scratch);
      CHECK(back.size() == points[i].size());
      if (back.size() > 0) CHECK(back == points[i]);
      CHECK((&back == &scratch) == (i >= 10));
    }
    CHECK(reads.load() == 299 - 10);  // every described row past the tenth, once
    CHECK(rows.described_rows_not_held() == 299 - 10);
    CHECK(undescribed_reads.load() == 0);
    VectorRows unlimited(1e300, {});  // no reader: everything in memory, whatever the budget
    for (const auto& p : points) unlimited.push_back(p);
    CHECK(unlimited.rows_in_memory() == points.size());
  }

  SECTION("exact with and without the bound, approximate, and second lists outside a band") {
    const auto inside = [](std::size_t a, std::size_t b) { return (a > b ? a - b : b - a) < 12; };
    for (const bool bounded : {true, false})
      for (const int candidates : {0, 30}) {
        INFO("bound " << bounded << ", candidates " << candidates);
        PlanePoints plane;
        plane.bounded = bounded;
        NearestNeighborSearch in_memory(plane, 5, true, candidates), read_back(plane, 5, true, candidates);
        read_back.keep_vectors(20 * 2 * sizeof(double), reader);
        in_memory.also_list_outside(inside);
        read_back.also_list_outside(inside);
        const long before = reads.load();
        for (const auto& p : points) {
          const Eigen::VectorXd key = p.size() > 0 && bounded ? plane.distance_bound_key(p) : Eigen::VectorXd();
          in_memory.append(p, key);
          read_back.append(p, key);
        }
        CHECK(reads.load() > before);
        CHECK(undescribed_reads.load() == 0);
        CHECK(read_back.lists().rows_read_back == 299 - 20);
        CHECK(read_back.vectors().rows_in_memory() == 20);
        CHECK(read_back.lists().rows == in_memory.lists().rows);
        const MatrixXfRowMajor a = read_back.lists().distances, b = in_memory.lists().distances;
        CHECK(((a.array().isNaN() && b.array().isNaN()) || a.array() == b.array()).all());  // row 40: NaN
        CHECK(read_back.outside_lists().rows == in_memory.outside_lists().rows);
        CHECK(read_back.lists().exact_pairs == in_memory.lists().exact_pairs);
      }
  }
}
