#pragma once
/// \file
/// Retrieval statistics of a distance matrix over a class-labelled shape collection, as in the
/// Princeton Shape Benchmark (Shilane et al., "The Princeton Shape Benchmark", SMI 2004,
/// section 4), reported by the pose-oblivious signature paper (Gal et al., section 5: nearest
/// neighbour, first and second tier, E-measure, DCG) and the spectral-signature paper (e-Measure
/// and mAP).

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace seqsim {

/// One class of a .cla file.
struct ShapeClass {
  std::string name;
  std::string parent;        ///< "0" for a top-level class
  std::vector<long> models;  ///< model ids = rows of the distance matrix
  std::size_t line = 0;      ///< line of the class header in the file
};

/// A Princeton Shape Benchmark classification.
struct Classification {
  std::string path;  ///< the file it was read from, for messages
  std::vector<ShapeClass> classes;
  std::size_t model_count = 0;  ///< numModels of the header
};

/// Parses the PSB .cla format: "PSB 1", then "numClasses numModels", then per class
/// "name parent count" followed by count model ids (whitespace and blank lines free).
/// \p path only names the source in messages.
/// \throw InputError naming the path and line: bad header, counts that do not add up, a
/// negative or repeated model id, a missing parent class, trailing text.
Classification parse_cla(std::string_view text, const std::string& path);

/// Reads and parses a .cla file. \throw InputError.
Classification read_cla(const std::string& path);

/// Mean over queries of the PSB statistics, each in [0, 1].
struct RetrievalStatistics {
  std::size_t queries = 0;              ///< models whose class has another member
  double nearest_neighbor = 0.0;        ///< closest match in the query's class
  double first_tier = 0.0;              ///< recall within the first |C| - 1 results
  double second_tier = 0.0;             ///< recall within the first 2 (|C| - 1) results
  double e_measure = 0.0;               ///< 2 P R / (P + R) over the first 32 results
  double dcg = 0.0;                     ///< discounted cumulative gain over the ideal one
  double mean_average_precision = 0.0;  ///< mean over queries of the average precision
};

/// Leave-one-out retrieval: each classified model queries all other classified models,
/// ranked by \p distances (N x N, row = query); models in no class take no part. Equal
/// distances rank by model id, so results are deterministic. Queries from classes of one
/// model have nothing to retrieve and are left out.
/// \throw InputError (naming the class file and class line) when a model id is not a row.
/// \throw NumericalError when the matrix is not square or no query remains.
RetrievalStatistics retrieval_statistics(const Eigen::MatrixXd& distances, const Classification& classification);

}  // namespace seqsim
