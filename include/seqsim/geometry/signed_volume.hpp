#pragma once

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// Signed volume enclosed by \p mesh by the divergence theorem: sum over faces of
/// a . (b x c) / 6. Positive for a closed mesh wound outwards, negative wound inwards; for an
/// open mesh it depends on the origin. The exact reference of the voxelization tests and the
/// orientation check of curvature and level-set meshing.
double signed_volume(const TriangleSoup& mesh);

}  // namespace seqsim
