#include "seqsim/pipeline/vector_rows.hpp"

#include <stdexcept>
#include <vector>

namespace seqsim {

VectorRows::VectorRows(std::vector<Eigen::VectorXd> vectors) {
  for (Eigen::VectorXd& vector : vectors) push_back(std::move(vector));
}

void VectorRows::push_back(Eigen::VectorXd vector) {
  const double bytes = static_cast<double>(vector.size()) * sizeof(double);
  push_back(std::move(vector), bytes_ + bytes <= budget_);
}

void VectorRows::push_back(Eigen::VectorXd vector, bool hold) {
  const double bytes = static_cast<double>(vector.size()) * sizeof(double);
  // Once a row is read back, every later one is too: the rows in memory are the first ones.
  const bool keep = !reader_ || (vectors_.size() == sizes_.size() && hold);
  sizes_.push_back(vector.size());
  if (keep) {
    if (vector.size() > 0) bytes_ += bytes;
    vectors_.push_back(std::move(vector));
  } else if (vector.size() > 0) {
    ++not_held_;
  }
}

const Eigen::VectorXd& VectorRows::row(std::size_t i, Eigen::VectorXd& scratch) const {
  if (i >= sizes_.size()) throw std::logic_error("VectorRows::row: no such row");
  if (i < vectors_.size()) return vectors_[i];
  if (sizes_[i] == 0) {
    scratch.resize(0);
    return scratch;
  }
  thread_local std::vector<float> values;  // one read buffer a thread, reused
  values.resize(static_cast<std::size_t>(sizes_[i]));
  reader_(i, values.data());
  scratch = Eigen::Map<const Eigen::VectorXf>(values.data(), sizes_[i]).cast<double>();
  return scratch;
}

}  // namespace seqsim
