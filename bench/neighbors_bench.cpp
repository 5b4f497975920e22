// The nearest-neighbour search against all pairs, on descriptor vectors of finished runs.
//
//   seqsim_neighbors_bench [-j THREADS] DESCRIPTOR K RUN_DIR...
//
// Reads DESCRIPTOR.features.npy of each run (rows concatenated: a small "motion library"), makes
// the descriptor with its default parameters, and times, on all cores: every pair's distance (what
// a dense run computes), the search with the descriptor's lower bound, and the search without it.
// Checks that both searches give the lists the all-pairs distances rank first, and prints how many
// pairs each evaluated. The features are float32 as stored, so the distances are not bit for bit
// those of the runs; the comparison is between the three methods on the same vectors.

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "seqsim/descriptors/registry.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/pipeline/nearest_neighbors.hpp"

using namespace seqsim;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

NeighborLists search(const Descriptor& descriptor, int k, const std::vector<Eigen::VectorXd>& vectors,
                     const std::vector<Eigen::VectorXd>& keys, bool bound, double& seconds) {
  const auto start = Clock::now();
  NearestNeighborSearch search(descriptor, k, bound);
  for (std::size_t i = 0; i < vectors.size(); ++i) search.append(vectors[i], bound ? keys[i] : Eigen::VectorXd());
  seconds = seconds_since(start);
  return search.lists();
}

}  // namespace

int main(int argc, char** argv) {
  int threads = tbb::info::default_concurrency();
  if (argc > 2 && std::string(argv[1]) == "-j") {
    threads = std::atoi(argv[2]);
    argc -= 2;
    argv += 2;
  }
  if (argc < 4 || threads < 1) {
    std::fprintf(stderr, "usage: seqsim_neighbors_bench [-j THREADS] DESCRIPTOR K RUN_DIR...\n");
    return 2;
  }
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const std::string name = argv[1];
  const int k = std::atoi(argv[2]);
  const auto descriptor = make_descriptor(name);
  std::vector<Eigen::VectorXd> vectors;
  for (int a = 3; a < argc; ++a) {
    const MatrixXfRowMajor features = read_npy(std::string(argv[a]) + "/" + name + ".features.npy");
    for (Eigen::Index i = 0; i < features.rows(); ++i) vectors.push_back(features.row(i).transpose().cast<double>());
  }
  const std::size_t n = vectors.size();
  std::printf("%s, %zu frames from %d runs, K = %d, %d threads\n", name.c_str(), n, argc - 3, k, threads);

  auto start = Clock::now();
  std::vector<std::vector<double>> rows(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    rows[i].resize(i);
    for (std::size_t j = 0; j < i; ++j) rows[i][j] = descriptor->distance(vectors[i], vectors[j]);
  });
  const double all_pairs = seconds_since(start);
  const auto distance = [&](std::size_t i, std::size_t j) { return i > j ? rows[i][j] : rows[j][i]; };
  std::printf("all pairs:          %8.3f s, %zu distances\n", all_pairs, n * (n - 1) / 2);

  // The bound keys, as the run computes them in its parallel per-frame stage.
  std::vector<Eigen::VectorXd> keys(n);
  if (descriptor->has_distance_bound()) {
    start = Clock::now();
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { keys[i] = descriptor->distance_bound_key(vectors[i]); });
    std::printf("bound keys:         %8.3f s (%lld doubles a frame)\n", seconds_since(start),
                static_cast<long long>(keys.front().size()));
    start = Clock::now();
    std::vector<double> below(n, 0.0);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      for (std::size_t j = 0; j < i; ++j) below[i] += descriptor->distance_lower_bound(keys[i], keys[j]) / distance(i, j);
    });
    double mean = 0.0;
    for (double b : below) mean += b;
    std::printf("bound of all pairs: %8.3f s, mean bound / distance %.3f\n", seconds_since(start),
                mean / static_cast<double>(n * (n - 1) / 2));
  }
  for (const bool bound : {true, false}) {
    if (bound && !descriptor->has_distance_bound()) continue;
    double seconds = 0.0;
    const NeighborLists lists = search(*descriptor, k, vectors, keys, bound, seconds);
    // The lists against the all-pairs ranking: each listed distance, and nothing left out nearer.
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<bool> listed(n, false);
      for (int c = 0; c < k; ++c) {
        const int j = lists.rows(static_cast<Eigen::Index>(i), c);
        if (j < 0) continue;
        listed[static_cast<std::size_t>(j)] = true;
        wrong += lists.distances(static_cast<Eigen::Index>(i), c) != static_cast<float>(distance(i, static_cast<std::size_t>(j)));
      }
      const double last = lists.distances(static_cast<Eigen::Index>(i), k - 1);
      for (std::size_t j = 0; j < n; ++j)
        if (j != i && !listed[j] && distance(i, j) < last) ++wrong;
    }
    std::printf("search, %s bound: %8.3f s, %llu of %llu pairs evaluated (%.1f%%), %zu disagreements with all pairs\n",
                bound ? "with   " : "without", seconds, static_cast<unsigned long long>(lists.exact_pairs),
                static_cast<unsigned long long>(lists.pairs), 100.0 * lists.exact_pairs / lists.pairs, wrong);
  }
  return 0;
}
