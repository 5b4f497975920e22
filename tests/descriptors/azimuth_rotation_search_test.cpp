#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/azimuth_rotation_search.hpp"

using namespace seqsim;

namespace {

std::vector<double> random_histogram(Rng& rng, std::size_t size) {
  std::vector<double> h(size);
  double sum = 0.0;
  for (double& x : h) sum += (x = rng.uniform() * rng.uniform());
  for (double& x : h) x /= sum;
  return h;
}

struct Layout {
  int rings, coarse, per;
};

}  // namespace

TEST_CASE("FFT rotation search finds the same minimum as trying every shift, on random histograms") {
  // The paper's layout (10 shells x 20 polar bins, 40 azimuth bins of 9 degrees, 1 degree shifts:
  // 360 shifts) and small odd ones.
  for (const Layout layout :
       {Layout{200, 40, 9}, Layout{3, 8, 5}, Layout{3, 16, 1}, Layout{5, 7, 3}, Layout{1, 1, 12}, Layout{4, 6, 1}}) {
    INFO(layout.rings << " rings, " << layout.coarse << " coarse bins x " << layout.per);
    const AzimuthRotationSearch search(layout.rings, layout.coarse, layout.per);
    const std::size_t fine_size = static_cast<std::size_t>(layout.rings) * search.fine_bins();
    const std::size_t coarse_size = static_cast<std::size_t>(layout.rings) * layout.coarse;
    Rng rng(static_cast<std::uint64_t>(layout.rings * 1000 + layout.coarse));
    for (int trial = 0; trial < 4; ++trial) {
      const std::vector<double> fine = random_histogram(rng, fine_size);
      const std::vector<double> coarse = random_histogram(rng, coarse_size);
      std::vector<double> target(static_cast<std::size_t>(search.target_size()));
      std::vector<double> query(static_cast<std::size_t>(search.query_size()));
      search.make_target(fine.data(), target.data());
      search.make_query(coarse.data(), query.data());
      int fft_shift = -1, brute_shift = -1;
      const double fft = search.min_squared_distance(query.data(), target.data(), &fft_shift);
      const double brute = search.min_squared_distance_brute_force(coarse.data(), fine.data(), &brute_shift);
      CHECK(fft == Approx(brute).epsilon(1e-9).margin(1e-15));
      if (layout.coarse > 1) CHECK(fft_shift == brute_shift);  // one coarse bin: every shift ties
      // The brute-force value at that shift, computed the plainest way.
      std::vector<double> shifted(coarse_size);
      search.shifted_coarse(fine.data(), brute_shift, shifted.data());
      double plain = 0.0;
      for (std::size_t k = 0; k < coarse_size; ++k) plain += (coarse[k] - shifted[k]) * (coarse[k] - shifted[k]);
      CHECK(brute == Approx(plain).epsilon(1e-12));
      // Round trips through the stored spectra.
      std::vector<double> fine_back(fine_size), coarse_back(coarse_size);
      search.fine_from_target(target.data(), fine_back.data());
      search.coarse_from_query(query.data(), coarse_back.data());
      for (std::size_t k = 0; k < fine_size; ++k) CHECK(fine_back[k] == Approx(fine[k]).margin(1e-15));
      for (std::size_t k = 0; k < coarse_size; ++k) CHECK(coarse_back[k] == Approx(coarse[k]).margin(1e-15));
    }
  }
}

TEST_CASE("measuring many pairs at once gives each pair's minimum bit for bit") {
  // Register-sized chunks of the coarse bins (40, 16, 8), a last chunk past the stored
  // frequencies that reads into the norms (40 x 9) or from a padded copy (16 x 1), and bin counts
  // that are no multiple of a chunk (7, 6); odd numbers of queries, so that a group is partial.
  for (const Layout layout :
       {Layout{200, 40, 9}, Layout{3, 16, 1}, Layout{4, 8, 5}, Layout{5, 7, 3}, Layout{4, 6, 1}, Layout{2, 40, 18}}) {
    INFO(layout.rings << " rings, " << layout.coarse << " coarse bins x " << layout.per);
    const AzimuthRotationSearch search(layout.rings, layout.coarse, layout.per);
    Rng rng(static_cast<std::uint64_t>(layout.rings * 31 + layout.coarse));
    const std::size_t fine_size = static_cast<std::size_t>(layout.rings) * search.fine_bins();
    const std::size_t coarse_size = static_cast<std::size_t>(layout.rings) * layout.coarse;
    // Each array exactly as long as its data, so that reading past it would be a fault under ASan.
    std::vector<std::vector<double>> targets(4), queries(5);
    for (auto& target : targets) {
      target.resize(static_cast<std::size_t>(search.target_size()));
      search.make_target(random_histogram(rng, fine_size).data(), target.data());
    }
    for (auto& query : queries) {
      query.resize(static_cast<std::size_t>(search.query_size()));
      search.make_query(random_histogram(rng, coarse_size).data(), query.data());
    }
    std::vector<const double*> t, q;
    for (const auto& target : targets) t.push_back(target.data());
    for (const auto& query : queries) q.push_back(query.data());
    for (const int count : {1, 2, 5}) {
      std::vector<double> together(static_cast<std::size_t>(count) * t.size());
      search.min_squared_distances(q.data(), count, t.data(), static_cast<int>(t.size()), together.data());
      for (int i = 0; i < count; ++i)
        for (std::size_t j = 0; j < t.size(); ++j) {
          INFO("query " << i << " of " << count << ", target " << j);
          const double alone = search.min_squared_distance(q[static_cast<std::size_t>(i)], t[j]);
          CHECK(together[static_cast<std::size_t>(i) * t.size() + j] == alone);
          std::vector<double> coarse(coarse_size), fine(fine_size);
          search.coarse_from_query(q[static_cast<std::size_t>(i)], coarse.data());
          search.fine_from_target(t[j], fine.data());
          CHECK(alone == Approx(search.min_squared_distance_brute_force(coarse.data(), fine.data())).epsilon(1e-9).margin(1e-15));
        }
    }
  }
}

TEST_CASE("FFT rotation search recovers a known shift exactly") {
  const AzimuthRotationSearch search(6, 40, 9);
  Rng rng(5);
  const std::vector<double> fine = random_histogram(rng, 6u * 360u);
  for (int shift : {0, 1, 8, 9, 37, 181, 359}) {
    INFO("shift " << shift);
    std::vector<double> coarse(6u * 40u);
    search.shifted_coarse(fine.data(), shift, coarse.data());
    std::vector<double> target(static_cast<std::size_t>(search.target_size())),
        query(static_cast<std::size_t>(search.query_size()));
    search.make_target(fine.data(), target.data());
    search.make_query(coarse.data(), query.data());
    int found = -1;
    CHECK(search.min_squared_distance(query.data(), target.data(), &found) < 1e-15);
    CHECK(found == shift);
  }
}

TEST_CASE("a thread's search objects for several layouts live side by side") {
  // A caller holds the reference across nested parallel work, in which this thread may ask for
  // another layout: the first object must stay valid (it used to be freed and replaced).
  const AzimuthRotationSearch& first = azimuth_rotation_search(20, 40, 9);
  const AzimuthRotationSearch& other = azimuth_rotation_search(10, 20, 9);
  CHECK(&first != &other);
  CHECK(&azimuth_rotation_search(20, 40, 9) == &first);
  CHECK(first.rings() == 20);
  CHECK(first.coarse_bins() == 40);
  CHECK(other.rings() == 10);
  Rng rng(3);
  const auto fine = random_histogram(rng, static_cast<std::size_t>(first.rings() * first.fine_bins()));
  std::vector<double> target(static_cast<std::size_t>(first.target_size()));
  first.make_target(fine.data(), target.data());
  std::vector<double> back(fine.size());
  first.fine_from_target(target.data(), back.data());
  for (std::size_t k = 0; k < fine.size(); ++k) CHECK(back[k] == Approx(fine[k]).margin(1e-12));
}

namespace {

/// One frame as the rotation descriptors store it: a fine histogram, its re-binned coarse one as
/// the first query and \p extra_queries other coarse histograms (tilts), with target, queries
/// and bound key.
struct SearchFrame {
  std::vector<double> fine;
  std::vector<std::vector<double>> coarse;  // one per query
  std::vector<double> target;
  std::vector<std::vector<double>> queries;
  std::vector<double> key;
};

SearchFrame search_frame(const AzimuthRotationSearch& search, std::vector<double> fine, Rng& rng, int extra_queries) {
  SearchFrame frame;
  frame.fine = std::move(fine);
  const std::size_t coarse_size = static_cast<std::size_t>(search.rings()) * search.coarse_bins();
  frame.coarse.emplace_back(coarse_size);
  search.shifted_coarse(frame.fine.data(), 0, frame.coarse.front().data());
  for (int t = 0; t < extra_queries; ++t) frame.coarse.push_back(random_histogram(rng, coarse_size));
  frame.target.resize(static_cast<std::size_t>(search.target_size()));
  search.make_target(frame.fine.data(), frame.target.data());
  std::vector<const double*> pointers;
  for (const auto& coarse : frame.coarse) {
    frame.queries.emplace_back(static_cast<std::size_t>(search.query_size()));
    search.make_query(coarse.data(), frame.queries.back().data());
  }
  for (const auto& query : frame.queries) pointers.push_back(query.data());
  const int count = static_cast<int>(frame.queries.size());
  frame.key.resize(static_cast<std::size_t>(search.bound_key_size(count)));
  search.make_bound_key(frame.target.data(), pointers.data(), count, frame.key.data());
  return frame;
}

/// The symmetric search by trying every shift: every query of each against the other's target.
double brute_force_symmetric(const AzimuthRotationSearch& search, const SearchFrame& a, const SearchFrame& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& coarse : a.coarse) best = std::min(best, search.min_squared_distance_brute_force(coarse.data(), b.fine.data()));
  for (const auto& coarse : b.coarse) best = std::min(best, search.min_squared_distance_brute_force(coarse.data(), a.fine.data()));
  return best;
}

double bound(const AzimuthRotationSearch& search, const SearchFrame& a, const SearchFrame& b) {
  return search.squared_distance_lower_bound(a.key.data(), static_cast<int>(a.queries.size()), b.key.data(),
                                             static_cast<int>(b.queries.size()));
}

}  // namespace

TEST_CASE("the rotation search's lower bound never exceeds the searched distance, on random histograms") {
  for (const Layout layout :
       {Layout{200, 40, 9}, Layout{3, 8, 5}, Layout{5, 7, 3}, Layout{1, 1, 12}, Layout{4, 6, 1}, Layout{6, 4, 2}}) {
    INFO(layout.rings << " rings, " << layout.coarse << " coarse bins x " << layout.per);
    const AzimuthRotationSearch search(layout.rings, layout.coarse, layout.per);
    const std::size_t fine_size = static_cast<std::size_t>(layout.rings) * search.fine_bins();
    Rng rng(static_cast<std::uint64_t>(layout.rings * 7919 + layout.coarse * 31 + layout.per));
    std::vector<double> ratios;
    for (int trial = 0; trial < 12; ++trial) {
      const int extra_a = trial % 3, extra_b = (trial / 3) % 2;  // tilted queries on either side
      const SearchFrame a = search_frame(search, random_histogram(rng, fine_size), rng, extra_a);
      // b: a shifted by a random number of fine bins plus noise, or unrelated.
      std::vector<double> fine_b = random_histogram(rng, fine_size);
      if (trial % 2 == 0) {
        const int shift = static_cast<int>(rng.uniform() * search.fine_bins());
        for (int r = 0; r < layout.rings; ++r)
          for (int n = 0; n < search.fine_bins(); ++n)
            fine_b[static_cast<std::size_t>(r * search.fine_bins() + (n + shift) % search.fine_bins())] =
                a.fine[static_cast<std::size_t>(r * search.fine_bins() + n)] * (0.8 + 0.4 * rng.uniform());
      }
      const SearchFrame b = search_frame(search, std::move(fine_b), rng, extra_b);
      const double exact = brute_force_symmetric(search, a, b);
      const double lower = bound(search, a, b);
      INFO("trial " << trial << ": bound " << lower << ", searched " << exact);
      CHECK(lower >= 0.0);
      CHECK(lower <= exact * (1 + 1e-9) + 1e-15);
      CHECK(bound(search, b, a) == Approx(lower).epsilon(1e-12).margin(1e-18));  // symmetric
      if (exact > 0.0) ratios.push_back(std::sqrt(lower / exact));
    }
    // Not a trivial bound: on the paper's layout it keeps a good part of the distance (on crane
    // frames, measured offline, the median bound is 0.86 of the distance with three kept
    // frequencies and 0.90 with five; four are kept. Random histograms are harder).
    std::sort(ratios.begin(), ratios.end());
    if (layout.rings == 200) CHECK(ratios[ratios.size() / 2] > 0.4);
  }
}

TEST_CASE("the lower bound is zero for a frame and its rotation by whole coarse bins") {
  const AzimuthRotationSearch search(12, 10, 3);
  Rng rng(5);
  const std::size_t fine_size = static_cast<std::size_t>(12) * search.fine_bins();
  const SearchFrame a = search_frame(search, random_histogram(rng, fine_size), rng, 0);
  std::vector<double> rotated(fine_size);
  for (int r = 0; r < 12; ++r)
    for (int n = 0; n < search.fine_bins(); ++n)
      rotated[static_cast<std::size_t>(r * search.fine_bins() + (n + 6) % search.fine_bins())] =
          a.fine[static_cast<std::size_t>(r * search.fine_bins() + n)];
  const SearchFrame b = search_frame(search, rotated, rng, 0);
  CHECK(brute_force_symmetric(search, a, b) == Approx(0.0).margin(1e-15));
  CHECK(bound(search, a, b) == Approx(0.0).margin(1e-15));
  CHECK(bound(search, a, a) == Approx(0.0).margin(1e-15));
}
