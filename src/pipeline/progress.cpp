#include "seqsim/pipeline/progress.hpp"

#include <cstdio>

namespace seqsim {

ProgressLine::ProgressLine(bool enabled, std::size_t total)
    : enabled_(enabled), total_(total), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

void ProgressLine::update(std::size_t done, std::size_t failed) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_draw_ < std::chrono::milliseconds(200) && done != total_) return;
  last_draw_ = now;
  drawn_ = true;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  const double rate = seconds > 0.0 ? static_cast<double>(done) / seconds : 0.0;
  char failed_text[32] = "";
  if (failed > 0) std::snprintf(failed_text, sizeof failed_text, ", %zu failed", failed);
  if (total_ > 0) {
    const double eta = rate > 0.0 ? static_cast<double>(total_ - done) / rate : 0.0;
    std::fprintf(stderr, "\r\033[Kframes %zu/%zu%s  %.1f frames/s  ETA %d:%02d", done, total_, failed_text, rate,
                 static_cast<int>(eta) / 60, static_cast<int>(eta) % 60);
  } else {
    std::fprintf(stderr, "\r\033[Kframes %zu%s  %.1f frames/s", done, failed_text, rate);
  }
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (enabled_ && drawn_) std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace seqsim
