#pragma once
/// \file
/// Mesh simplification to a vertex budget for template meshes: Garland and Heckbert's quadric
/// error metric (SIGGRAPH 1997, the QSlim the template paper uses for its templates, section 9.2)
/// driving halfedge collapses (OpenMesh's Decimater with ModQuadric). A halfedge collapse moves
/// no vertex: every kept vertex is one of the input vertices, at its input position.

#include <vector>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// \p mesh simplified to at most \p vertices vertices (as given when it has no more), unused
/// vertices dropped. Faces OpenMesh cannot add (non-manifold) are left out. \p kept, when
/// given, receives the input index of each output vertex (so another frame of the same
/// connectivity can be shown with the same vertices and faces).
/// \throw NumericalError when nothing is left or the decimater cannot be initialised.
TriangleSoup decimated(const TriangleSoup& mesh, int vertices, std::vector<int>* kept = nullptr);

}  // namespace seqsim
