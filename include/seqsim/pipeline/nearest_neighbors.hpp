#pragma once
/// \file
/// Exact k-nearest-neighbour lists of a growing set of frames under one descriptor's distance,
/// kept in O(N K) memory instead of the N x N matrix (`seqsim --neighbors K`).
///
/// Frames arrive one at a time (the run's serial last stage); each new frame is compared with
/// every earlier one, and the pair enters the new frame's list and the earlier frame's list when
/// it is among their K closest so far. Where the descriptor has a cheap lower bound of its
/// distance (Descriptor::has_distance_bound: the rotation-searched histograms, and fused through
/// them), the earlier frames are taken in order of the bound, and distance() is evaluated only
/// for a pair whose bound does not exceed both frames' current K-th distance: a skipped pair
/// can enter neither list, so the lists are those of the brute-force search. Ties are broken
/// by the smaller row. Results do not depend on the thread count.
///
/// Approximate mode (`--neighbors-approximate C`): instead of every earlier frame, each new
/// frame is compared exactly with its C nearest earlier frames by a proxy, found in a
/// hierarchical navigable small-world graph (hnswlib; Malkov and Yashunin, TPAMI 2020) of the
/// earlier frames' proxies (Descriptor::neighbor_proxy: the vector itself, or for the
/// rotation-searched histograms their rings' azimuthal spectral magnitudes) under L2. The pairs are offered to both frames' lists as in the exact search, so an earlier frame
/// gains a neighbour whenever a later frame finds it. Deterministic (the graph is built
/// serially with a fixed seed); the lists are those of the exact search restricted to the
/// pairs measured, so each listed distance is exact and recall is what is traded.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/pipeline/vector_rows.hpp"

namespace seqsim {

class ProxyIndex;  // the HNSW graph of the approximate mode; hnswlib's types stay out of this header

/// The K nearest other rows of every row, nearest first.
struct NeighborLists {
  /// N x K rows; -1 pads a row with fewer than K measurable other rows (all -1 for a row the
  /// descriptor could not describe).
  MatrixXiRowMajor rows;
  /// N x K distances, float32 as the dense matrices; NaN where rows is -1.
  MatrixXfRowMajor distances;
  std::uint64_t pairs = 0;        ///< pairs of described rows (i < j), excluded pairs not counted
  std::uint64_t exact_pairs = 0;  ///< of them, pairs whose distance() was evaluated
  /// Described rows whose vectors the search did not hold but read back when needed (keep_vectors()).
  std::size_t rows_read_back = 0;
};

/// The exact lists of rows [first, last) of a finished set of \p vectors, each row searched
/// against every other: the lists NearestNeighborSearch (exact) builds by appending all the rows
/// one by one, with the same distances (each pair measured as distance(later row, earlier row))
/// and ties, found row by row so that processes can share the rows of one search (the
/// distributed run). \p keys: the vectors' bound keys when the descriptor has a bound (then
/// used as in NearestNeighborSearch), else empty. With \p inside, \p outside receives the second
/// lists (NearestNeighborSearch::also_list_outside). pairs counts the described pairs (earlier
/// row, row) of these rows, exact_pairs the distance() evaluations. Parallel over the rows.
NeighborLists exact_neighbor_rows(const Descriptor& descriptor, int k, const std::vector<Eigen::VectorXd>& vectors,
                                  const std::vector<Eigen::VectorXd>& keys, std::size_t first, std::size_t last,
                                  const std::function<bool(std::size_t earlier, std::size_t row)>& inside = {},
                                  NeighborLists* outside = nullptr);

class NearestNeighborSearch {
 public:
  /// \param descriptor compares the vectors (its bound, when it has one and \p use_bound).
  /// \param k >= 1.
  /// \param approximate_candidates 0: exact. C > 0: approximate, C candidates a frame (>= k).
  NearestNeighborSearch(const Descriptor& descriptor, int k, bool use_bound = true, int approximate_candidates = 0);
  NearestNeighborSearch(NearestNeighborSearch&&) noexcept;
  NearestNeighborSearch(const NearestNeighborSearch&) = delete;  // the graph is not copied
  ~NearestNeighborSearch();

  /// Keeps, in the same pass, second lists of each row's K nearest rows among the pairs (earlier
  /// row, new row) for which \p inside is false: e.g. outside one clip's playback band, for the
  /// transition search. Call before the first append(). \p rows_inside, when given, returns the
  /// earlier rows j < row for which inside(j, row) is true (in any order): the approximate search
  /// then counts the band from them instead of asking \p inside about every earlier row, which
  /// made it O(N^2).
  void also_list_outside(std::function<bool(std::size_t earlier, std::size_t row)> inside,
                         std::function<std::vector<std::size_t>(std::size_t row)> rows_inside = {}) {
    inside_ = std::move(inside);
    rows_inside_ = std::move(rows_inside);
  }

  /// Keeps the vectors in memory only while they take at most \p memory_bytes, and reads later
  /// rows back through \p reader when a pair with them is measured (VectorRows): for a run
  /// whose vectors are written as it goes (its feature tables). The lists do not change. Call
  /// before the first append() or restore().
  void keep_vectors(double memory_bytes, VectorRows::Reader reader) {
    vectors_ = VectorRows(memory_bytes, std::move(reader));
  }

  /// Continues from the rows of a finished search (`seqsim --append`): their \p vectors, \p keys
  /// (when uses_bound()), lists \p rows (N x K, -1 pads) and, with also_list_outside(), the second
  /// lists \p outside_rows. The listed pairs' distances are measured again from the vectors, so
  /// the search goes on exactly as if it had appended those rows itself; \p pairs and
  /// \p exact_pairs carry its counts on. Call before the first append().
  /// \throw InputError (naming \p source) when a list names a row out of range, itself, or a row
  /// without a vector.
  void restore(std::vector<Eigen::VectorXd> vectors, std::vector<Eigen::VectorXd> keys, const MatrixXiRowMajor& rows,
               const MatrixXiRowMajor* outside_rows, std::uint64_t pairs, std::uint64_t exact_pairs,
               const std::string& source);

  /// Whether append() wants each vector's bound key (the exact search with a bound; the
  /// approximate search computes its proxies itself).
  bool uses_bound() const { return uses_bound_; }
  /// C of the approximate mode; 0 when exact.
  int approximate_candidates() const { return candidates_; }

  /// Adds the next row: \p vector empty for a row the descriptor could not describe; \p key its
  /// Descriptor::distance_bound_key when uses_bound(), else ignored. Runs parallel loops.
  void append(Eigen::VectorXd vector, Eigen::VectorXd key = {});

  std::size_t rows() const { return vectors_.size(); }
  /// The vectors appended, by row (none for a row the descriptor could not describe).
  const VectorRows& vectors() const { return vectors_; }
  /// The vectors, moved out; nothing may be appended after.
  VectorRows take_vectors() { return std::move(vectors_); }
  /// The lists of the rows so far.
  NeighborLists lists() const;
  /// The second lists (also_list_outside); pairs and exact_pairs count the pairs outside.
  NeighborLists outside_lists() const;

 private:
  using Entry = std::pair<double, std::int32_t>;  // (distance, row), ordered lexicographically
  void offer(std::vector<std::vector<Entry>>& lists, std::size_t row, Entry entry) const;
  double kth(const std::vector<std::vector<Entry>>& lists, std::size_t row) const;
  NeighborLists to_lists(const std::vector<std::vector<Entry>>& best) const;
  /// The earlier rows the approximate search compares \p row with (its proxy's nearest); \p band:
  /// the band's earlier rows when rows_inside_ lists them.
  std::vector<std::size_t> approximate_candidates_of(std::size_t row, const Eigen::VectorXd& proxy,
                                                     const std::vector<std::size_t>& band);

  const Descriptor& descriptor_;
  int k_;
  bool uses_bound_;
  VectorRows vectors_;
  std::vector<Eigen::VectorXd> keys_;
  std::vector<std::vector<Entry>> best_;          // per row, sorted, at most k
  std::vector<std::vector<Entry>> outside_best_;  // the same among pairs outside (also_list_outside)
  std::function<bool(std::size_t, std::size_t)> inside_;
  std::function<std::vector<std::size_t>(std::size_t)> rows_inside_;
  int candidates_ = 0;
  std::unique_ptr<ProxyIndex> index_;
  std::uint64_t pairs_ = 0, exact_pairs_ = 0, outside_pairs_ = 0, outside_exact_pairs_ = 0;
  std::uint64_t described_rows_ = 0;  // rows appended with a vector
};

}  // namespace seqsim
