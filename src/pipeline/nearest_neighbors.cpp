#include "seqsim/pipeline/nearest_neighbors.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "seqsim/core/error.hpp"

#include "pipeline/proxy_index.hpp"

namespace seqsim {
namespace {

/// Candidates are taken in order of their bound, a block at a time; a block is judged by the
/// K-th distances found before it, so a larger block evaluates a few more pairs and a smaller one
/// parallelises less. The first block is the K smallest bounds (the new row has no K-th distance
/// before it), then blocks grow to bound_block. A fixed schedule, so which pairs are evaluated
/// does not depend on the thread count.
constexpr std::size_t bound_block = 256;

/// Room for rounding: distance() and its bound are computed along different paths.
bool rules_out(double bound, double kth) { return bound > kth + 1e-9 * kth + 1e-12; }

using Entry = std::pair<double, std::int32_t>;  // (distance, row), ordered lexicographically

/// The K-th distance of a list kept to K entries; infinity while it has fewer.
double kth_of(const std::vector<Entry>& list, std::size_t k) {
  return list.size() < k ? std::numeric_limits<double>::infinity() : list.back().first;
}

/// Adds \p entry to a sorted list kept to its \p k smallest entries.
void offer_to(std::vector<Entry>& list, Entry entry, std::size_t k) {
  if (list.size() == k && !(entry < list.back())) return;
  list.insert(std::upper_bound(list.begin(), list.end(), entry), entry);
  if (list.size() > k) list.pop_back();
}

/// Rows x k lists from sorted per-row entries, -1 and NaN padding a short row.
NeighborLists lists_of(const std::vector<std::vector<Entry>>& best, int k) {
  NeighborLists lists;
  const auto n = static_cast<Eigen::Index>(best.size());
  lists.rows = MatrixXiRowMajor::Constant(n, k, -1);
  lists.distances = MatrixXfRowMajor::Constant(n, k, std::numeric_limits<float>::quiet_NaN());
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& row = best[static_cast<std::size_t>(i)];
    for (std::size_t c = 0; c < row.size(); ++c) {
      lists.rows(i, static_cast<Eigen::Index>(c)) = row[c].second;
      lists.distances(i, static_cast<Eigen::Index>(c)) = static_cast<float>(row[c].first);
    }
  }
  return lists;
}

}  // namespace

NearestNeighborSearch::NearestNeighborSearch(const Descriptor& descriptor, int k, bool use_bound,
                                             int approximate_candidates)
    : descriptor_(descriptor),
      k_(k),
      // The approximate search finds candidates by the descriptor's proxy, not its bound.
      uses_bound_(use_bound && descriptor.has_distance_bound() && approximate_candidates == 0),
      candidates_(approximate_candidates) {
  if (k < 1) throw OptionError("nearest-neighbour search: K must be at least 1");
  if (candidates_ < 0) throw OptionError("approximate neighbour search: the candidates must be 0 (exact) or more");
  if (candidates_ > 0) {
    if (candidates_ < k) throw OptionError("--neighbors-approximate: the candidates a frame, " +
                                           std::to_string(candidates_) + ", must be at least K = " + std::to_string(k));
    index_ = std::make_unique<ProxyIndex>();
  }
}

NearestNeighborSearch::NearestNeighborSearch(NearestNeighborSearch&&) noexcept = default;
NearestNeighborSearch::~NearestNeighborSearch() = default;

std::vector<std::size_t> NearestNeighborSearch::approximate_candidates_of(std::size_t row, const Eigen::VectorXd& proxy,
                                                                          const std::vector<std::size_t>& band) {
  std::size_t wanted = static_cast<std::size_t>(candidates_);
  if (inside_) {
    // The frames of the playback band would crowd out the second lists' candidates: ask for
    // as many more as the band holds among the recent rows.
    const std::size_t recent = std::min<std::size_t>(row, 4 * static_cast<std::size_t>(candidates_) + 1024);
    if (rows_inside_) {
      for (std::size_t j : band) wanted += j >= row - recent && vectors_.described(j) ? 1 : 0;
    } else {
      for (std::size_t j = row - recent; j < row; ++j) wanted += vectors_.described(j) && inside_(j, row) ? 1 : 0;
    }
  }
  return index_->nearest(proxy, wanted);
}

double NearestNeighborSearch::kth(const std::vector<std::vector<Entry>>& lists, std::size_t row) const {
  return kth_of(lists[row], static_cast<std::size_t>(k_));
}

void NearestNeighborSearch::offer(std::vector<std::vector<Entry>>& lists, std::size_t row, Entry entry) const {
  offer_to(lists[row], entry, static_cast<std::size_t>(k_));
}

void NearestNeighborSearch::append(Eigen::VectorXd vector, Eigen::VectorXd key) {
  const std::size_t row = vectors_.size();
  best_.emplace_back();
  outside_best_.emplace_back();
  if (vector.size() == 0) {
    vectors_.push_back(Eigen::VectorXd());
    keys_.emplace_back();
    return;
  }
  if (uses_bound_ && key.size() == 0) throw NumericalError(std::string(descriptor_.name()) + ": no bound key");
  std::vector<std::size_t> others;
  std::vector<char> outside;  // whether the pair also counts for the second lists
  // Every earlier described row, for the exact search's candidates and the count of pairs
  // outside the band; the approximate search without a band needs neither.
  std::uint64_t described_outside = 0;
  // The band's earlier rows, when the caller lists them (asked once a row).
  const std::vector<std::size_t> band = index_ && rows_inside_ ? rows_inside_(row) : std::vector<std::size_t>();
  if (index_ && rows_inside_) {
    // The band's rows alone: every other described earlier row is outside it.
    std::uint64_t described_inside = 0;
    for (std::size_t j : band) described_inside += vectors_.described(j) ? 1 : 0;
    described_outside = described_rows_ - described_inside;
  } else if (!index_ || inside_) {
    for (std::size_t j = 0; j < row; ++j)
      if (vectors_.described(j)) {
        const bool out = inside_ && !inside_(j, row);
        described_outside += out ? 1 : 0;
        if (!index_) {
          others.push_back(j);
          outside.push_back(out ? 1 : 0);
        }
      }
  }
  const Eigen::VectorXd proxy = index_ ? descriptor_.neighbor_proxy(vector) : Eigen::VectorXd();
  if (index_)
    for (std::size_t j : approximate_candidates_of(row, proxy, band)) {
      others.push_back(j);
      outside.push_back(inside_ && !inside_(j, row) ? 1 : 0);
    }
  pairs_ += described_rows_;
  outside_pairs_ += described_outside;
  const auto me = static_cast<std::int32_t>(row);
  // The argument order of the dense matrices, so that a distance is the same number in both.
  const auto measure = [&](std::size_t j) {
    Eigen::VectorXd scratch;  // the earlier vector read back, when it is not in memory
    return descriptor_.distance(vector, vectors_.row(j, scratch));
  };
  const auto record = [&](std::size_t n, double distance) {
    const std::size_t j = others[n];
    offer(best_, row, {distance, static_cast<std::int32_t>(j)});
    offer(best_, j, {distance, me});
    if (outside[n]) {
      offer(outside_best_, row, {distance, static_cast<std::int32_t>(j)});
      offer(outside_best_, j, {distance, me});
      ++outside_exact_pairs_;
    }
  };
  if (!uses_bound_ || index_) {
    std::vector<double> distances(others.size());
    tbb::parallel_for(std::size_t{0}, others.size(), [&](std::size_t n) { distances[n] = measure(others[n]); });
    exact_pairs_ += others.size();
    for (std::size_t n = 0; n < others.size(); ++n) record(n, distances[n]);
    if (index_) index_->add(proxy, row);
  } else {
    std::vector<double> bounds(others.size());
    tbb::parallel_for(std::size_t{0}, others.size(),
                      [&](std::size_t n) { bounds[n] = descriptor_.distance_lower_bound(key, keys_[others[n]]); });
    std::vector<std::size_t> order(others.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return bounds[a] < bounds[b] || (bounds[a] == bounds[b] && a < b);
    });
    std::vector<std::size_t> chosen;  // positions in others
    std::vector<double> distances;
    std::size_t block = static_cast<std::size_t>(k_);
    for (std::size_t start = 0; start < order.size(); start += block, block = std::min(bound_block, 4 * block)) {
      const std::size_t end = std::min(order.size(), start + block);
      const double mine = kth(best_, row), mine_outside = kth(outside_best_, row);
      chosen.clear();
      for (std::size_t n = start; n < end; ++n) {
        const std::size_t at = order[n], j = others[at];
        const double bound = bounds[at];
        // Needed when it could enter either frame's list, or, for a pair outside the band,
        // either frame's second list (whose K-th is never nearer than the first's).
        const bool needed = outside[at] ? !rules_out(bound, mine_outside) || !rules_out(bound, kth(outside_best_, j))
                                        : !rules_out(bound, mine) || !rules_out(bound, kth(best_, j));
        if (needed) chosen.push_back(at);
      }
      distances.assign(chosen.size(), 0.0);
      tbb::parallel_for(std::size_t{0}, chosen.size(), [&](std::size_t n) { distances[n] = measure(others[chosen[n]]); });
      exact_pairs_ += chosen.size();
      for (std::size_t n = 0; n < chosen.size(); ++n) record(chosen[n], distances[n]);
    }
  }
  vectors_.push_back(std::move(vector));
  keys_.push_back(uses_bound_ ? std::move(key) : Eigen::VectorXd());  // 237 KB a frame for some: only if used
  ++described_rows_;
}

void NearestNeighborSearch::restore(std::vector<Eigen::VectorXd> vectors, std::vector<Eigen::VectorXd> keys,
                                    const MatrixXiRowMajor& rows, const MatrixXiRowMajor* outside_rows,
                                    std::uint64_t pairs, std::uint64_t exact_pairs, const std::string& source) {
  if (vectors_.size() > 0) throw std::logic_error("NearestNeighborSearch::restore after append");
  const std::size_t n = vectors.size();
  if (uses_bound_ && keys.size() != n) throw std::logic_error("NearestNeighborSearch::restore: one key per vector");
  if (!uses_bound_) keys.assign(n, Eigen::VectorXd());
  const auto lists_of = [&](const MatrixXiRowMajor& listed, const char* what) {
    if (static_cast<std::size_t>(listed.rows()) != n || listed.cols() != k_)
      throw InputError(source, 0, std::string(what) + " are " + std::to_string(listed.rows()) + " x " +
                                      std::to_string(listed.cols()) + ", not " + std::to_string(n) + " x " +
                                      std::to_string(k_));
    for (std::size_t i = 0; i < n; ++i)
      for (Eigen::Index c = 0; c < k_; ++c) {
        const std::int32_t j = listed(static_cast<Eigen::Index>(i), c);
        if (j == -1) continue;
        if (j < 0 || static_cast<std::size_t>(j) >= n || static_cast<std::size_t>(j) == i || vectors[i].size() == 0 ||
            vectors[static_cast<std::size_t>(j)].size() == 0)
          throw InputError(source, 0, std::string(what) + ": row " + std::to_string(i) + " lists row " +
                                          std::to_string(j) + ", which it cannot");
      }
    std::vector<std::vector<Entry>> best(n);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      for (Eigen::Index c = 0; c < k_; ++c) {
        const std::int32_t j = listed(static_cast<Eigen::Index>(i), c);
        if (j < 0) continue;
        // The later row first, as append() measured it.
        const std::size_t a = std::max(i, static_cast<std::size_t>(j)), b = std::min(i, static_cast<std::size_t>(j));
        best[i].emplace_back(descriptor_.distance(vectors[a], vectors[b]), j);
      }
      std::sort(best[i].begin(), best[i].end());
    });
    return best;
  };
  best_ = lists_of(rows, "neighbour lists");
  outside_best_ = outside_rows ? lists_of(*outside_rows, "transition candidates")
                               : std::vector<std::vector<Entry>>(n);
  keys_ = std::move(keys);
  described_rows_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (vectors[i].size() > 0) {
      ++described_rows_;
      if (index_) index_->add(descriptor_.neighbor_proxy(vectors[i]), i);
    }
    vectors_.push_back(std::move(vectors[i]));
  }
  pairs_ = pairs;
  exact_pairs_ = exact_pairs;
}

NeighborLists NearestNeighborSearch::to_lists(const std::vector<std::vector<Entry>>& best) const {
  return lists_of(best, k_);
}

NeighborLists NearestNeighborSearch::lists() const {
  NeighborLists lists = to_lists(best_);
  lists.pairs = pairs_;
  lists.exact_pairs = exact_pairs_;
  lists.rows_read_back = vectors_.described_rows_not_held();
  return lists;
}

NeighborLists NearestNeighborSearch::outside_lists() const {
  NeighborLists lists = to_lists(outside_best_);
  lists.pairs = outside_pairs_;
  lists.exact_pairs = outside_exact_pairs_;
  return lists;
}

NeighborLists exact_neighbor_rows(const Descriptor& descriptor, int k, const std::vector<Eigen::VectorXd>& vectors,
                                  const std::vector<Eigen::VectorXd>& keys, std::size_t first, std::size_t last,
                                  const std::function<bool(std::size_t, std::size_t)>& inside, NeighborLists* outside) {
  if (k < 1) throw OptionError("nearest-neighbour search: K must be at least 1");
  const std::size_t n = vectors.size();
  if (first > last || last > n) throw std::logic_error("exact_neighbor_rows: rows out of range");
  const bool bound = descriptor.has_distance_bound();
  if (bound && keys.size() != n) throw std::logic_error("exact_neighbor_rows: one bound key per vector");
  const bool second = static_cast<bool>(inside) && outside != nullptr;
  const auto K = static_cast<std::size_t>(k);
  const std::size_t count = last - first;
  std::vector<std::vector<Entry>> best(count), outside_best(count);
  std::vector<std::uint64_t> pairs(count, 0), outside_pairs(count, 0), evaluated(count, 0), outside_evaluated(count, 0);
  std::vector<std::size_t> described;
  for (std::size_t j = 0; j < n; ++j)
    if (vectors[j].size() > 0) described.push_back(j);

  tbb::parallel_for(first, last, [&](std::size_t row) {
    const std::size_t at = row - first;
    if (vectors[row].size() == 0) return;
    std::vector<std::size_t> others;
    std::vector<char> out;  // whether the pair also counts for the second lists
    std::vector<double> bounds;
    for (std::size_t j : described) {
      if (j == row) continue;
      const std::size_t later = std::max(j, row), earlier = std::min(j, row);
      const bool is_out = second && !inside(earlier, later);
      others.push_back(j);
      out.push_back(is_out ? 1 : 0);
      if (j < row) {
        ++pairs[at];
        outside_pairs[at] += is_out ? 1 : 0;
      }
      if (bound) bounds.push_back(descriptor.distance_lower_bound(keys[later], keys[earlier]));
    }
    const auto measure_and_offer = [&](std::size_t m) {
      const std::size_t j = others[m];
      const double distance = descriptor.distance(vectors[std::max(j, row)], vectors[std::min(j, row)]);
      const Entry entry{distance, static_cast<std::int32_t>(j)};
      offer_to(best[at], entry, K);
      ++evaluated[at];
      if (out[m]) {
        offer_to(outside_best[at], entry, K);
        ++outside_evaluated[at];
      }
    };
    if (!bound) {
      for (std::size_t m = 0; m < others.size(); ++m) measure_and_offer(m);
      return;
    }
    std::vector<std::size_t> order(others.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return bounds[a] < bounds[b] || (bounds[a] == bounds[b] && a < b);
    });
    for (std::size_t m : order) {
      // The second lists' K-th is never nearer than the first's: a pair outside the band is
      // needed while it can enter the second list, one inside while it can enter the first.
      const double mine = kth_of(best[at], K), mine_outside = second ? kth_of(outside_best[at], K) : mine;
      if (rules_out(bounds[m], std::max(mine, mine_outside))) break;  // and every later one
      if (!rules_out(bounds[m], out[m] ? mine_outside : mine)) measure_and_offer(m);
    }
  });

  const auto to_lists = [&](const std::vector<std::vector<Entry>>& lists, const std::vector<std::uint64_t>& pair_counts,
                            const std::vector<std::uint64_t>& evaluations) {
    NeighborLists result = lists_of(lists, k);
    for (std::size_t i = 0; i < count; ++i) result.pairs += pair_counts[i], result.exact_pairs += evaluations[i];
    return result;
  };
  if (second) *outside = to_lists(outside_best, outside_pairs, outside_evaluated);
  return to_lists(best, pairs, evaluated);
}

}  // namespace seqsim
