#include "seqsim/core/axis.hpp"

#include <algorithm>
#include <cctype>

#include "seqsim/core/error.hpp"

namespace seqsim {

Axis parse_axis(const std::string& name) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == "x") return Axis::X;
  if (lower == "y") return Axis::Y;
  if (lower == "z") return Axis::Z;
  throw OptionError("axis must be x, y or z, not '" + name + "'");
}

std::string axis_name(Axis axis) { return axis == Axis::X ? "x" : axis == Axis::Y ? "y" : "z"; }

}  // namespace seqsim
