#pragma once
/// \file
/// Writing a mesh as OBJ text (v and f lines only), atomically.

#include <string>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// Vertices with 9 significant digits (float32 precision is 7), faces 1-based. \throw OutputError.
void write_obj(const std::string& path, const TriangleSoup& mesh);

}  // namespace seqsim
