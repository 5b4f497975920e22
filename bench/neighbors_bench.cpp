// The nearest-neighbour search against all pairs, on descriptor vectors of finished runs.
//
//   seqsim_neighbors_bench [-j THREADS] [--repeat R] [--search-only] [--approximate C] DESCRIPTOR K RUN_DIR...
//
// --approximate C: also the approximate search (C candidates a frame from an HNSW graph), timed,
// with its recall@K against the exact lists of the search with the bound.
// --repeat R: the library R times, every copy after the first with each value scaled by a random
// factor in [0.995, 1.005] (seeded), for a large N; --search-only: only the search with the
// bound (no all-pairs reference, which needs N^2 / 2 doubles), with the peak RSS.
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

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/pipeline/nearest_neighbors.hpp"

using namespace seqsim;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// The search over copies of the vectors and keys made before the clock starts (the run moves
/// its vectors into the search; copying 770 KB vectors would be timed otherwise).
NeighborLists search(const Descriptor& descriptor, int k, const std::vector<Eigen::VectorXd>& vectors,
                     const std::vector<Eigen::VectorXd>& keys, bool bound, double& seconds, int candidates = 0) {
  std::vector<Eigen::VectorXd> vector_copies = vectors, key_copies = bound ? keys : std::vector<Eigen::VectorXd>();
  key_copies.resize(vectors.size());
  const auto start = Clock::now();
  NearestNeighborSearch search(descriptor, k, bound, candidates);
  for (std::size_t i = 0; i < vectors.size(); ++i) search.append(std::move(vector_copies[i]), std::move(key_copies[i]));
  seconds = seconds_since(start);
  return search.lists();
}

/// The share of \p exact's entries that \p approximate lists in the same row.
double recall(const NeighborLists& exact, const NeighborLists& approximate) {
  std::size_t found = 0, wanted = 0;
  for (Eigen::Index i = 0; i < exact.rows.rows(); ++i)
    for (Eigen::Index c = 0; c < exact.rows.cols(); ++c) {
      if (exact.rows(i, c) < 0) continue;
      ++wanted;
      found += (approximate.rows.row(i).array() == exact.rows(i, c)).any() ? 1 : 0;
    }
  return wanted ? static_cast<double>(found) / static_cast<double>(wanted) : 1.0;
}

void report_approximate(const Descriptor& descriptor, int k, int candidates, const std::vector<Eigen::VectorXd>& vectors,
                        const std::vector<Eigen::VectorXd>& keys, const NeighborLists& exact) {
  double seconds = 0.0;
  const NeighborLists lists = search(descriptor, k, vectors, keys, true, seconds, candidates);
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  std::printf("approximate, C = %d: %.3f s, %llu of %llu pairs evaluated (%.2f%%), recall@%d %.4f, peak RSS %.0f MiB\n",
              candidates, seconds, static_cast<unsigned long long>(lists.exact_pairs),
              static_cast<unsigned long long>(lists.pairs), 100.0 * static_cast<double>(lists.exact_pairs) / static_cast<double>(lists.pairs),
              k, recall(exact, lists), static_cast<double>(usage.ru_maxrss) / 1024.0);
}

}  // namespace

int main(int argc, char** argv) {
  int threads = tbb::info::default_concurrency(), repeat = 1, candidates = 0;
  bool search_only = false;
  for (;;) {
    const std::string flag = argc > 1 ? argv[1] : "";
    if ((flag == "-j" || flag == "--repeat" || flag == "--approximate") && argc > 2) {
      (flag == "-j" ? threads : flag == "--repeat" ? repeat : candidates) = std::atoi(argv[2]);
      argc -= 2;
      argv += 2;
    } else if (flag == "--search-only") {
      search_only = true;
      argc -= 1;
      argv += 1;
    } else {
      break;
    }
  }
  if (argc < 4 || threads < 1 || repeat < 1) {
    std::fprintf(stderr, "usage: seqsim_neighbors_bench [-j THREADS] [--repeat R] [--search-only] [--approximate C] "
                         "DESCRIPTOR K RUN_DIR...\n");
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
  const std::size_t library = vectors.size();
  Rng rng(7);
  for (int r = 1; r < repeat; ++r)
    for (std::size_t i = 0; i < library; ++i) {
      Eigen::VectorXd v = vectors[i];
      for (Eigen::Index e = 0; e < v.size(); ++e) v(e) *= 0.995 + 0.01 * rng.uniform();
      vectors.push_back(std::move(v));
    }
  const std::size_t n = vectors.size();
  std::printf("%s, %zu frames from %d runs (x %d), K = %d, %d threads\n", name.c_str(), n, argc - 3, repeat, k, threads);
  if (search_only) {
    std::vector<Eigen::VectorXd> keys(n);
    if (descriptor->has_distance_bound())
      tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { keys[i] = descriptor->distance_bound_key(vectors[i]); });
    double seconds = 0.0;
    const NeighborLists lists = search(*descriptor, k, vectors, keys, true, seconds);
    rusage usage{};
    ::getrusage(RUSAGE_SELF, &usage);
    std::printf("search: %.3f s, %llu of %llu pairs evaluated (%.1f%%), peak RSS %.0f MiB\n", seconds,
                static_cast<unsigned long long>(lists.exact_pairs), static_cast<unsigned long long>(lists.pairs),
                100.0 * static_cast<double>(lists.exact_pairs) / static_cast<double>(lists.pairs),
                static_cast<double>(usage.ru_maxrss) / 1024.0);
    if (candidates > 0) report_approximate(*descriptor, k, candidates, vectors, keys, lists);
    return 0;
  }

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
      for (std::size_t j = 0; j < i; ++j) {
        const double bound = descriptor->distance_lower_bound(keys[i], keys[j]);
        if (distance(i, j) > 0.0) below[i] += bound / distance(i, j);
      }
    });
    double mean = 0.0;
    for (double b : below) mean += b;
    std::printf("bound of all pairs: %8.3f s, mean bound / distance %.3f (pairs at distance 0 left out)\n", seconds_since(start),
                mean / static_cast<double>(n * (n - 1) / 2));
  }
  for (const bool bound : {true, false}) {
    if (bound && !descriptor->has_distance_bound()) continue;
    double seconds = 0.0;
    const NeighborLists lists = search(*descriptor, k, vectors, keys, bound, seconds);
    if (candidates > 0 && (bound || !descriptor->has_distance_bound()))
      report_approximate(*descriptor, k, candidates, vectors, keys, lists);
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
      // Compared as the lists store distances (float32): a distance between the K-th in double and
      // its float rounding is not nearer.
      for (std::size_t j = 0; j < n; ++j)
        if (j != i && !listed[j] && static_cast<float>(distance(i, j)) < last) ++wrong;
    }
    std::printf("search, %s bound: %8.3f s, %llu of %llu pairs evaluated (%.1f%%), %zu disagreements with all pairs\n",
                bound ? "with   " : "without", seconds, static_cast<unsigned long long>(lists.exact_pairs),
                static_cast<unsigned long long>(lists.pairs), 100.0 * lists.exact_pairs / lists.pairs, wrong);
  }
  return 0;
}
