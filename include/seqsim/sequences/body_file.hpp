#pragma once
/// \file
/// The .body format (sequences/README.md): a body shape's proportions, one field a line,
///
///     description TEXT        what `seqsim generate --list` shows
///     FIELD = EXPRESSION      every field of BodyProportions, once each
///
/// with constant expressions (seqsim::Expression over numbers, pi and the fields set above).

#include <string>
#include <vector>

#include "seqsim/sequences/sequence_files.hpp"

namespace seqsim {

/// Relative sizes of a body shape; 1 (0 for belly) is the default body. Lengths and radii are
/// fractions of the height before the final normalisation to the exact requested height.
struct BodyProportions {
  double leg_length = 1.0;
  double arm_length = 1.0;
  double trunk_length = 1.0;
  double trunk_width = 1.0;      ///< lateral spread of the two columns that form the trunk
  double trunk_thickness = 1.0;  ///< radii of the trunk columns
  double limb_thickness = 1.0;   ///< radii of arms, legs and neck
  double shoulder_width = 1.0;
  double head_size = 1.0;
  double belly = 0.0;  ///< radius of a sphere bulging from the abdomen (0: none)
};

/// A parsed .body file.
struct BodyDefinition {
  std::string name;  ///< the built-in name or the file's stem
  std::string description;
  BodyProportions proportions;
};

/// Parses \p file.
/// \throw InputError naming file.path, the line and what is wrong: bad syntax, an unknown field
///        or variable, a field set twice, a missing field (line 0), a value that is not finite
///        and positive (belly: not negative).
BodyDefinition parse_body_file(const SequenceFile& file);

/// The field names, in BodyProportions order.
std::vector<std::string> body_field_names();

}  // namespace seqsim
