#include <catch2/catch.hpp>
#include <cmath>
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
       {Layout{200, 40, 9}, Layout{3, 8, 5}, Layout{5, 7, 3}, Layout{1, 1, 12}, Layout{4, 6, 1}}) {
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
