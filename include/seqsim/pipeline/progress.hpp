#pragma once
/// \file
/// A one-line progress report on stderr: frames done, rate, ETA.

#include <chrono>
#include <cstddef>

namespace seqsim {

class ProgressLine {
 public:
  /// \param total frames expected, 0 when unknown (paths streamed from stdin).
  ProgressLine(bool enabled, std::size_t total);
  /// Redraws at most five times a second.
  void update(std::size_t done, std::size_t failed);
  /// Clears the line.
  void finish();

 private:
  bool enabled_;
  std::size_t total_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  bool drawn_ = false;
};

}  // namespace seqsim
