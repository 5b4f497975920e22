#pragma once
/// \file
/// What became of one input frame, as the pipeline records it and frames.csv spells it.

#include <optional>
#include <string_view>

namespace seqsim {

enum class FrameStatus {
  Ok,      ///< read, and its descriptors computed
  Failed,  ///< left out of the matrices; frames.csv says why
};

/// "ok" or "failed", the spelling in frames.csv.
constexpr std::string_view frame_status_name(FrameStatus status) {
  return status == FrameStatus::Ok ? "ok" : "failed";
}

/// The status spelled \p text, or nothing for another word.
constexpr std::optional<FrameStatus> parse_frame_status(std::string_view text) {
  if (text == "ok") return FrameStatus::Ok;
  if (text == "failed") return FrameStatus::Failed;
  return std::nullopt;
}

}  // namespace seqsim
