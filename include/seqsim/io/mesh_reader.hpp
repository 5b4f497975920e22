#pragma once
/// \file
/// Reading one frame: OBJ (own fast parser), OFF (own parser) and PLY (own strict reader, ply_reader.hpp).

#include <cstddef>
#include <string>
#include <string_view>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// What the reader repaired on the way; reported per frame in frames.csv.
struct MeshReadStats {
  std::size_t degenerate_faces_dropped = 0;  ///< zero area or a repeated corner
  std::size_t duplicate_faces_dropped = 0;   ///< same three vertices as an earlier face
  std::size_t polygons_triangulated = 0;     ///< faces with more than three corners, fan-split
  /// Vertices that no face of the file references: removed (the rest keep their order), so a
  /// stray point cannot set the run's extent, voxel size or registration point sets.
  std::size_t unreferenced_vertices_dropped = 0;
};

struct LoadedMesh {
  TriangleSoup mesh;
  MeshReadStats stats;
};

/// Parses OBJ text. \p path only names the source in error messages.
/// Reads `v` and `f` (forms i, i/t, i//n, i/t/n, negative indices, n-gons fan-triangulated);
/// every other OBJ statement is accepted and ignored. A leading UTF-8 byte-order mark is skipped.
/// Indices beyond the int range are errors, never wrapped.
/// \throw InputError naming the path, the line and what is wrong.
LoadedMesh parse_obj(std::string_view text, const std::string& path);

/// Parses OFF text. The header keyword may carry Geomview's prefixes [ST][C][N][4][n]OFF:
/// texture coordinates, colours and normals are read past; 4 means homogeneous x y z w (divided
/// by w, which must not be 0); n means a vertex dimension follows, which must be 3. A leading
/// UTF-8 byte-order mark is skipped. The header's counts are checked against the values in the
/// text before anything is allocated.
/// \throw InputError naming the path, the line and what is wrong.
LoadedMesh parse_off(std::string_view text, const std::string& path);

/// Reads a mesh file chosen by its extension (.obj, .off, .ply; case-insensitive).
/// \throw InputError when the file is missing, unreadable, not a regular file (a directory, a
/// FIFO, a device: refused without waiting on it), of another format or malformed.
LoadedMesh read_mesh(const std::string& path);

/// True for the extensions read_mesh understands.
bool is_mesh_file_name(const std::string& path);

/// Removes the vertices no face references, renumbering the faces; counted in \p stats.
/// \pre every face index is in range.
void drop_unreferenced_vertices(TriangleSoup& mesh, MeshReadStats& stats);

/// What every reader does last: drop_unreferenced_vertices, then
/// drop_degenerate_and_duplicate_faces. \throw InputError naming \p path when no face is left.
void finish_loaded_mesh(LoadedMesh& loaded, const std::string& path);

/// Drops zero-area and duplicate faces in place, counting them in \p stats.
void drop_degenerate_and_duplicate_faces(TriangleSoup& mesh, MeshReadStats& stats);

}  // namespace seqsim
