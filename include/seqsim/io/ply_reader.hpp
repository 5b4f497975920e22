#pragma once
/// \file
/// A strict PLY 1.0 reader (ascii, binary_little_endian, binary_big_endian).

#include <string>
#include <string_view>

#include "seqsim/io/mesh_reader.hpp"

namespace seqsim {

/// Parses the bytes of a whole PLY file. \p path only names the source in error messages.
/// Reads x, y, z of element `vertex` (any numeric type) and the list `vertex_indices` (or
/// `vertex_index`) of element `face`; every other element and property is skipped by its
/// declared size. Vertices keep their order and count (row i of V is vertex i of the file);
/// polygons are fan-triangulated, degenerate and duplicate faces dropped and counted.
/// In ascii files each element instance takes one line.
/// \throw InputError naming the path, the line (header, ascii data) or the element number
/// (binary data) and what is wrong: a malformed header, counts the data cannot hold,
/// truncated or trailing data, non-finite coordinates, bad face indices.
LoadedMesh parse_ply(std::string_view bytes, const std::string& path);

}  // namespace seqsim
