#pragma once
/// \file
/// The .motion format (sequences/README.md has the full description and an example): a motion
/// as named joint-angle curves, one statement a line,
///
///     description TEXT                  what `seqsim generate --list` shows
///     cycles = 8                        gait cycles over the sequence; defines phase and p
///     let NAME = EXPRESSION             a variable for the lines below
///     CHANNEL = EXPRESSION              a joint angle (degrees), root offset or lift (metres)
///     pelvis = about_y(E) * about_z(E)  the pelvis rotation, a product of axis rotations
///
/// with expressions of seqsim::Expression over t, phase, p, side, height, pi, the variation
/// (leg_amplitude, arm_amplitude, phase_offset, lean_degrees, path_scale) and earlier names.

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "seqsim/sequences/expression.hpp"
#include "seqsim/sequences/motions.hpp"
#include "seqsim/sequences/sequence_files.hpp"

namespace seqsim {

/// One side's limb angles in degrees, as set_leg and set_arm in motions.cpp apply them.
struct LimbAngles {
  double hip_flexion = 0.0;         ///< thigh forward
  double hip_abduction = 0.0;       ///< thigh outward
  double knee_flexion = 0.0;        ///< shank back (negative values count as 0)
  double ankle_dorsiflexion = 0.0;  ///< toes up
  double arm_swing = 0.0;           ///< upper arm forward
  double arm_abduction = 0.0;       ///< upper arm outward from hanging straight down
  double elbow_flexion = 0.0;       ///< forearm forward (negative values count as 0)
};

/// A rotation about a rest-pose axis (0 = x, left; 1 = y, up; 2 = z, forward), in degrees.
struct AxisRotation {
  int axis = 0;
  double degrees = 0.0;
};

/// Everything a motion file sets at one instant.
struct MotionChannels {
  std::array<LimbAngles, 2> limbs;  ///< [0] left, [1] right
  double trunk_lean = 0.0;          ///< forward, split over spine and chest
  double pelvis_twist = 0.0;        ///< the chest turns back by it (see set_trunk)
  double chest_twist = 0.0;
  double side_bend = 0.0;
  std::vector<AxisRotation> pelvis;   ///< pelvis rotation R0 * R1 * ...; none: the identity
  double root_x = 0.0, root_z = 0.0;  ///< horizontal root offset, metres
  double lift = 0.0;                  ///< lowest point above the ground, metres
};

/// A parsed .motion file. Evaluation gives bit-identical results to the same expressions
/// written in C++ (see seqsim::Expression).
class MotionDefinition {
 public:
  /// Parses \p file.
  /// \throw InputError naming file.path, the line and what is wrong: bad syntax, an unknown
  ///        variable, function or channel, a name defined twice, a missing required channel
  ///        (line 0), a global channel that depends on the side.
  explicit MotionDefinition(const SequenceFile& file);

  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }

  /// The channels at normalised time \p t for \p variation and a body \p height metres tall.
  /// \throw NumericalError when a channel is not finite (naming it, its line and t).
  MotionChannels evaluate(double t, const MotionVariation& variation, double height) const;

  /// The channel names: limb channels (required, evaluated once per side), then the others
  /// (optional, 0 by default), then "pelvis" and the setting "cycles".
  static std::vector<std::string> channel_names();
  /// The variables every expression may use, with what they hold, as "name: meaning" lines.
  static std::vector<std::string> built_in_variables();

 private:
  /// One compiled line.
  struct Statement {
    enum class Kind { let, cycles, channel, pelvis };
    Kind kind = Kind::let;
    std::size_t line = 0;
    int slot = -1;                                    ///< the variable it defines (let, cycles, channel)
    int channel = -1;                                 ///< index in the channel table (channel)
    bool per_side = false;                            ///< evaluated again for the right side
    Expression expression;                            ///< let, cycles, channel
    std::vector<std::pair<int, Expression>> factors;  ///< pelvis: axis and angle of each rotation
  };

  std::string name_, description_, path_;
  std::vector<Statement> statements_;
  std::size_t slot_count_ = 0;
};

}  // namespace seqsim
