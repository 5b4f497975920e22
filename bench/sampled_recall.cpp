// Recall@K of a finished --neighbors run (approximate lists), estimated on sampled rows, for runs
// too large for an exact search of every row.
//
//   seqsim_sampled_recall [-j THREADS] [--rows R] [--seed S] RUN_DIR DESCRIPTOR
//
// Draws R distinct rows uniformly (seeded; every row when the run has no more), finds each one's
// exact K nearest other rows by the descriptor's distance (default parameters) against every row
// of DESCRIPTOR.features.npy, read a block at a time so that the table may be larger than memory,
// and reports the share of those entries that the run's DESCRIPTOR.neighbors.npy lists, with a
// 95% interval over the sampled rows (mean +- 1.96 standard errors of the per-row recall, with
// the finite-population correction; a normal approximation, which says +- 0 when every sampled
// row is found whole). The descriptor has its default parameters: a run with others fails the
// check of its listed distances below (exit 1). The
// distances are those of the run, bit for bit: a run rounds its vectors to float32 before it
// measures them, which is what the table holds; each pair is measured with the later row first,
// as the run does, and ties go to the smaller row. Also checks that every listed distance of the
// sampled rows is the pair's distance.

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/io/npy.hpp"

using namespace seqsim;

int main(int argc, char** argv) {
  int threads = tbb::info::default_concurrency();
  long sample = 100;
  std::uint64_t seed = 1;
  for (;;) {
    const std::string flag = argc > 1 ? argv[1] : "";
    if ((flag == "-j" || flag == "--rows" || flag == "--seed") && argc > 2) {
      if (flag == "-j") threads = std::atoi(argv[2]);
      else if (flag == "--rows") sample = std::atol(argv[2]);
      else seed = std::strtoull(argv[2], nullptr, 10);
      argc -= 2;
      argv += 2;
    } else {
      break;
    }
  }
  if (argc != 3 || threads < 1 || sample < 1) {
    std::fprintf(stderr, "usage: seqsim_sampled_recall [-j THREADS] [--rows R] [--seed S] RUN_DIR DESCRIPTOR\n");
    return 2;
  }
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const std::string run = argv[1], name = argv[2];
  const auto descriptor = make_descriptor(name);
  const MatrixXiRowMajor lists = read_npy_int32(run + "/" + name + ".neighbors.npy");
  const MatrixXfRowMajor listed_distances = read_npy(run + "/" + name + ".neighbor_distances.npy");
  NpyRowReader table(run + "/" + name + ".features.npy");
  const Eigen::Index n = table.rows(), k = lists.cols();
  if (lists.rows() != n) {
    std::fprintf(stderr, "%s: %lld lists for %lld feature rows\n", run.c_str(), static_cast<long long>(lists.rows()),
                 static_cast<long long>(n));
    return 1;
  }
  const auto started = std::chrono::steady_clock::now();

  // The sampled rows (a partial Fisher-Yates shuffle of the described rows: those with a
  // neighbour; a row the descriptor could not describe is listed nowhere) and their vectors.
  std::vector<Eigen::Index> candidates;
  Eigen::VectorXf row(table.cols());
  for (Eigen::Index i = 0; i < n; ++i)
    if (k > 0 && lists(i, 0) >= 0) candidates.push_back(i);
  Rng rng(seed);
  const auto count = static_cast<std::size_t>(std::min<long>(sample, static_cast<long>(candidates.size())));
  if (count == 0) {
    std::fprintf(stderr, "%s: no row of %s has a neighbour listed\n", run.c_str(), name.c_str());
    return 1;
  }
  for (std::size_t s = 0; s < count; ++s) {
    const auto pick = s + static_cast<std::size_t>(rng.uniform() * static_cast<double>(candidates.size() - s));
    std::swap(candidates[s], candidates[std::min(pick, candidates.size() - 1)]);
  }
  std::vector<Eigen::Index> rows(candidates.begin(), candidates.begin() + static_cast<long>(count));
  std::vector<Eigen::VectorXd> vectors;
  for (Eigen::Index i : rows) {
    table.read_rows(i, 1, row.data());
    vectors.push_back(row.cast<double>());
  }

  // Every row of the table against the sampled ones, a block at a time.
  using Entry = std::pair<double, Eigen::Index>;  // (distance, row): ties to the smaller row
  std::vector<std::vector<Entry>> nearest(count);
  constexpr Eigen::Index block = 256;
  MatrixXfRowMajor rows_read(block, table.cols());
  for (Eigen::Index first = 0; first < n; first += block) {
    const Eigen::Index m = std::min(block, n - first);
    table.read_rows(first, m, rows_read.data());
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t s) {
      Eigen::VectorXd other;
      for (Eigen::Index r = 0; r < m; ++r) {
        const Eigen::Index j = first + r;
        if (j == rows[s] || std::isnan(rows_read(r, 0))) continue;  // NaN: a row not described
        other = rows_read.row(r).transpose().cast<double>();
        const double d = j > rows[s] ? descriptor->distance(other, vectors[s]) : descriptor->distance(vectors[s], other);
        auto& list = nearest[s];
        const Entry entry{d, j};
        if (static_cast<Eigen::Index>(list.size()) == k && !(entry < list.back())) continue;
        list.insert(std::upper_bound(list.begin(), list.end(), entry), entry);
        if (static_cast<Eigen::Index>(list.size()) > k) list.pop_back();
      }
    });
  }

  double sum = 0.0, sum_squares = 0.0;
  std::size_t wrong_distances = 0, entries = 0, found_entries = 0;
  for (std::size_t s = 0; s < count; ++s) {
    const Eigen::Index i = rows[s];
    std::size_t found = 0;
    for (const Entry& entry : nearest[s]) found += (lists.row(i).array() == entry.second).any() ? 1 : 0;
    const double share = nearest[s].empty() ? 1.0 : static_cast<double>(found) / static_cast<double>(nearest[s].size());
    sum += share;
    sum_squares += share * share;
    entries += nearest[s].size();
    found_entries += found;
    // Each listed distance against the pair's own, as float32 (the lists store float32).
    for (Eigen::Index c = 0; c < k; ++c) {
      const Eigen::Index j = lists(i, c);
      if (j < 0) continue;
      Eigen::VectorXf listed_row(table.cols());
      table.read_rows(j, 1, listed_row.data());
      const Eigen::VectorXd other = listed_row.cast<double>();
      const double d = j > i ? descriptor->distance(other, vectors[s]) : descriptor->distance(vectors[s], other);
      wrong_distances += static_cast<float>(d) != listed_distances(i, c) ? 1 : 0;
    }
  }
  const double r = static_cast<double>(count), mean = sum / r;
  // The standard error of the mean over the rows, with the finite-population correction (the
  // rows are drawn without replacement from the described ones: 0 when all of them are).
  const double population = static_cast<double>(candidates.size());
  const double correction = population > 1.0 ? std::sqrt(std::max(0.0, (population - r) / (population - 1.0))) : 0.0;
  const double spread =
      count > 1 ? correction * std::sqrt(std::max(0.0, (sum_squares - r * mean * mean) / (r - 1.0)) / r) : 0.0;
  std::printf("%s, %s: %lld rows, K = %lld; %zu rows sampled (seed %llu), recall@%lld %.4f +- %.4f (95%%: mean +- 1.96 "
              "standard errors over the rows; %zu of %zu entries), %zu listed distances that are not the pair's, %.1f s\n",
              run.c_str(), name.c_str(), static_cast<long long>(n), static_cast<long long>(k), count,
              static_cast<unsigned long long>(seed), static_cast<long long>(k), mean, 1.96 * spread, found_entries, entries,
              wrong_distances,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  return wrong_distances == 0 ? 0 : 1;
}
