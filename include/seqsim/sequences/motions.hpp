#pragma once
/// \file
/// Procedural motions for the synthetic humanoid: joint-angle curves (shaped sinusoids of the
/// gait phase) and a root path, defined over the normalised sequence time t in [0, 1). The
/// curves are data, .motion files (see motion_file.hpp and sequences/README.md); the built-in
/// ones are sequences/motions/*.motion, built into the library.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "seqsim/sequences/skeleton.hpp"

namespace seqsim {

class MotionDefinition;

/// The built-in motions, in the order listed: "run-circle", "dance", "sprint", "walk", "jump".
/// run-circle, dance (rock and roll) and sprint mirror the synthetic set of Huang, Hilton and
/// Starck, "A Study of Shape Similarity for Temporal Surface Sequences of People" (3DIM 2007),
/// Section 4, which used 150-frame motion-capture clips of an articulated character.
std::vector<std::string> motion_names();
/// One line saying what the motion does: the description line of its file.
/// \throw OptionError for an unknown name; InputError for a bad file.
std::string motion_description(const std::string& name_or_file);

/// Small random changes that make sequences with different seeds differ (drawn from the seed
/// with seqsim::Rng, so the same seed always gives the same motion).
struct MotionVariation {
  double leg_amplitude = 1.0;  ///< scales the leg swing angles, in [0.9, 1.1]
  double arm_amplitude = 1.0;  ///< scales the arm swing angles, in [0.9, 1.1]
  double phase = 0.0;          ///< gait phase at t = 0 in radians, in [0, 2 pi)
  double lean_degrees = 0.0;   ///< added forward lean of the trunk, in [-2, 2]
  double path_scale = 1.0;     ///< scales the root path (circle radius, stride), in [0.9, 1.1]
};

/// The variation of \p motion (a built-in name or a file's stem) for \p seed; seed 0 gives no
/// variation (the nominal motion).
MotionVariation motion_variation(const std::string& motion, std::uint64_t seed);

/// One instant of a motion: the pose (its root offset is horizontal only) and how far above the
/// ground the body's lowest point is (0 while a foot is planted, positive in flight).
struct MotionSample {
  Pose pose;
  double lift = 0.0;
};

/// A motion with its variation, for a body of a given height (paths and lifts scale with the
/// height). Every built-in motion completes a whole number of cycles over t in [0, 1), and
/// run-circle and dance return to their start, so those sequences loop.
class Motion {
 public:
  /// \p name_or_file: a built-in name, or a .motion file (a path with a '/' or ending in
  /// .motion, see names_a_file); a file's variation is drawn as for a motion named by its stem.
  /// \throw OptionError for an unknown name (the message lists the valid ones); InputError for
  ///        a file that cannot be read or is not a valid motion (naming file and line).
  Motion(const std::string& name_or_file, std::uint64_t seed, double height);

  /// The built-in name, or the file's stem.
  const std::string& name() const;
  const MotionVariation& variation() const { return variation_; }
  /// The motion at normalised time \p t (frame k of n is at t = k / n).
  /// \throw NumericalError when the file's curves give a value that is not finite.
  MotionSample sample(double t) const;

 private:
  std::shared_ptr<const MotionDefinition> definition_;
  MotionVariation variation_;
  double height_;
};

}  // namespace seqsim
