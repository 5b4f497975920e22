#pragma once
/// \file
/// Closed, outward-oriented test and template shapes built in code.

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// Icosahedron subdivided \p subdivisions times, vertices projected to the sphere
/// (20 x 4^s faces).
TriangleSoup icosphere(int subdivisions, double radius = 1.0);

/// Axis-aligned box centred at the origin with the given side lengths, each face split into
/// \p divisions x \p divisions squares (so sampling-based tests see many small triangles).
TriangleSoup box(const Eigen::Vector3d& sides, int divisions = 8);

/// Closed cylinder along z centred at the origin: \p segments around, \p rings along, capped.
TriangleSoup cylinder(double radius, double height, int segments = 64, int rings = 16);

/// Torus about the z axis: major radius \p major, tube radius \p minor.
TriangleSoup torus(double major, double minor, int major_segments = 96, int minor_segments = 48);

}  // namespace seqsim
