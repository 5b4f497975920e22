#pragma once
/// \file
/// 3D-video-like copies of a mesh sequence (`seqsim perturb`): every frame of 3D video is its own
/// reconstruction, with its own vertex count and connectivity, holes and noise. These are applied
/// to one frame at a time, each with a seed of its own, so a copy of a sequence with vertex
/// correspondence keeps the source as ground truth (`seqsim eval OUT --reference SRC`) while
/// no two frames share a tessellation any more. See docs/evaluation.md, "3D-video frames".

#include <cstdint>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

struct PerturbationOptions {
  /// Own topology per frame: quadric-error decimation (Garland-Heckbert, through OpenMesh) to a
  /// frame-specific 60-80% of the vertices, then 1-to-3 splits of random faces at random
  /// interior points back to about the source count (95-105%, again frame-specific).
  bool remesh = false;
  /// Fraction of the surface area removed, as holes of 0.5% of the area each (at least one),
  /// grown from random faces over shared edges. 0: none. In [0, 0.5].
  double holes = 0.0;
  /// Standard deviation of isotropic Gaussian vertex noise, as a fraction of the reference
  /// extent (the caller's: `seqsim perturb` uses the first frame's largest bounding-box side).
  double noise = 0.0;
  /// Random vertex order, face order and starting corner of each face (orientation kept).
  bool shuffle = false;
};

/// \p mesh perturbed by \p options, in that order: remesh, holes, noise, shuffle; deterministic
/// for a \p seed. \p extent: the length the noise is a fraction of. Vertices no face uses are
/// dropped. \throw OptionError for options out of range, NumericalError when nothing is left
/// (or the decimation fails).
TriangleSoup perturbed(const TriangleSoup& mesh, const PerturbationOptions& options, double extent, std::uint64_t seed);

}  // namespace seqsim
