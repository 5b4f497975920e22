#pragma once
/// \file
/// Repairs for 3D-video frames, made before any descriptor sees a frame (`seqsim --fill-holes`,
/// `--smooth`): closing small boundary loops and removing vertex noise.
///
/// Every frame of 3D video is its own reconstruction, with holes where the cameras saw no
/// surface and noise of the order of its edges. Holes open the surface (the volume family finds
/// no interior, every sampled distribution loses the missing area in other places in every
/// frame) and noise wrinkles it (on the shared captures 0.2% of the extent adds 17-68% to the
/// area). Both change from frame to frame, and so they become distance between frames that are
/// alike. docs/evaluation.md ("Repairing the frames") measures what the repairs give back.
///
/// - Hole filling closes every boundary loop of at most `max_hole_edges` edges with a fan of
///   triangles around one new vertex at the loop's length-weighted centre (a loop of three edges
///   with one triangle), oriented against the loop's faces, so a consistently oriented surface
///   stays so. Loops are walked along boundary edges (edges of exactly one face) in the direction
///   of that face; where a walk comes back to a vertex it passed (two holes touching at a vertex),
///   the part since then is closed as a loop of its own. A chain that does not close (faces of
///   inconsistent orientation) is left open.
/// - Smoothing is Taubin's lambda|mu filter ("A signal processing approach to fair surface
///   design", SIGGRAPH 1995): each iteration moves every vertex by lambda = 0.5 of its umbrella
///   vector (mean of its neighbours minus itself), then by mu = -0.53, which removes the short
///   wavelengths (noise) without the shrinking of plain Laplacian smoothing. Updates are made
///   from the previous positions of all vertices (Jacobi), so the result does not depend on the
///   vertex order.

#include <cstddef>
#include <string>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

struct MeshRepairOptions {
  /// Boundary loops of at most this many edges are closed; 0 closes none.
  int max_hole_edges = 0;
  /// Taubin lambda|mu iterations (each a lambda and a mu step); 0 smooths nothing.
  int smoothing_iterations = 0;
  bool any() const { return max_hole_edges > 0 || smoothing_iterations > 0; }
};

/// A hole of more edges than any frame has is a typo; smoothing beyond this has erased the shape.
constexpr int max_hole_edges_limit = 100'000'000;
constexpr int max_smoothing_iterations = 10'000;

/// \throw OptionError naming \p holes_name or \p smoothing_name (the option as the caller
/// spells it: "--fill-holes", "fill_holes") when a field is out of its range.
void validate(const MeshRepairOptions& options, const std::string& holes_name, const std::string& smoothing_name);

/// What repair_mesh did to one frame (frames.csv reports holes_filled).
struct MeshRepairReport {
  std::size_t holes_filled = 0;      ///< boundary loops closed
  std::size_t faces_added = 0;       ///< triangles of their fans
  std::size_t holes_left_open = 0;   ///< loops longer than the bound, and each walk that ended in a chain
};

/// Closes the boundary loops of at most \p max_hole_edges edges of \p mesh (file comment).
/// New vertices are appended after the existing ones, new faces after the existing faces.
MeshRepairReport fill_holes(TriangleSoup& mesh, int max_hole_edges);

/// \p iterations of Taubin lambda|mu smoothing over the mesh's edge graph (file comment).
/// Vertices in no face do not move.
void taubin_smooth(TriangleSoup& mesh, int iterations, double lambda = 0.5, double mu = -0.53);

/// Hole filling, then smoothing (so the fans are smoothed with the rest).
MeshRepairReport repair_mesh(TriangleSoup& mesh, const MeshRepairOptions& options);

}  // namespace seqsim
