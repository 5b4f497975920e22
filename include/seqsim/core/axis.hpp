#pragma once
/// \file
/// A coordinate axis, as the up direction of a run's frames.

#include <string>

namespace seqsim {

enum class Axis { X = 0, Y = 1, Z = 2 };

/// 0, 1 or 2: the coordinate column of \p axis.
constexpr int axis_index(Axis axis) { return static_cast<int>(axis); }

/// "x", "y" or "z" (case-insensitive). \throw OptionError otherwise.
Axis parse_axis(const std::string& name);

/// "x", "y" or "z".
std::string axis_name(Axis axis);

}  // namespace seqsim
