#pragma once
/// \file
/// A finished run's distances recomputed from its feature tables, which hold the descriptor
/// vectors exactly: what a --neighbors run has instead of its dense matrices, for `seqsim eval`.

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace seqsim {

/// Descriptor d's distances of pairs of matrix rows of the run in \p directory, each the number
/// its dense matrix would hold (float32, the later row first, NaN where a frame was not
/// described), from its feature table and the descriptor as run.json records it (name, metric,
/// parameters). The function reads the run when called.
/// \throw InputError (when called) naming a missing or malformed file.
std::function<std::vector<double>(std::size_t d, const std::vector<std::pair<std::size_t, std::size_t>>& pairs)>
feature_pair_distances(const std::string& directory);

/// The same for one descriptor, pair by pair, its table read now: for the transition search of a
/// --neighbors run (PairDistance). \throw InputError as feature_pair_distances, now.
std::function<double(int, int)> feature_pair_distance(const std::string& directory, std::size_t d);

}  // namespace seqsim
