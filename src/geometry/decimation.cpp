#include "seqsim/geometry/decimation.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <array>
#include <vector>

#include "seqsim/core/error.hpp"

namespace seqsim {

TriangleSoup decimated(const TriangleSoup& mesh, int vertices, std::vector<int>* kept_indices) {
  if (mesh.V.rows() <= vertices) {
    if (kept_indices) {
      kept_indices->resize(static_cast<std::size_t>(mesh.V.rows()));
      for (std::size_t i = 0; i < kept_indices->size(); ++i) (*kept_indices)[i] = static_cast<int>(i);
    }
    return mesh;
  }
  // OpenMesh reports each face it cannot add ("complex edge": a non-manifold edge or vertex, as
  // 3D-video frames have) on stderr; those faces are left out on purpose, and a run's output
  // stays seqsim's own. Once, for the process (thread-safe static initialisation); this silences
  // OpenMesh's error stream for a host process (Python) too, which has no other use of it here.
  static const bool quiet = [] {
    omerr().disable();
    return true;
  }();
  (void)quiet;
  using Mesh = OpenMesh::TriMesh_ArrayKernelT<>;
  Mesh m;
  std::vector<Mesh::VertexHandle> handles;
  handles.reserve(static_cast<std::size_t>(mesh.V.rows()));
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    handles.push_back(m.add_vertex(Mesh::Point(static_cast<float>(mesh.V(i, 0)), static_cast<float>(mesh.V(i, 1)),
                                               static_cast<float>(mesh.V(i, 2)))));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    m.add_face(handles[static_cast<std::size_t>(mesh.F(f, 0))], handles[static_cast<std::size_t>(mesh.F(f, 1))],
               handles[static_cast<std::size_t>(mesh.F(f, 2))]);  // an invalid handle: non-manifold, left out
  OpenMesh::Decimater::DecimaterT<Mesh> decimater(m);
  OpenMesh::Decimater::ModQuadricT<Mesh>::Handle quadric;
  decimater.add(quadric);
  if (!decimater.initialize()) throw NumericalError("decimation: the decimater could not be initialised");
  decimater.decimate_to(static_cast<std::size_t>(vertices));
  // Kept vertices keep their input positions: take them from the input (double precision) by
  // the index each OpenMesh vertex was made from (handles are created in input order).
  std::vector<int> new_index(static_cast<std::size_t>(mesh.V.rows()), -1);
  TriangleSoup out;
  std::vector<int> kept;
  std::vector<std::array<int, 3>> faces;
  for (const auto fh : m.faces()) {
    if (m.status(fh).deleted()) continue;
    std::array<int, 3> face{};
    int k = 0;
    for (const auto vh : m.fv_range(fh)) {
      const int original = vh.idx();
      if (new_index[static_cast<std::size_t>(original)] < 0) {
        new_index[static_cast<std::size_t>(original)] = static_cast<int>(kept.size());
        kept.push_back(original);
      }
      if (k < 3) face[static_cast<std::size_t>(k)] = new_index[static_cast<std::size_t>(original)];
      ++k;
    }
    if (k == 3) faces.push_back(face);
  }
  if (faces.empty()) throw NumericalError("decimation: no face is left");
  out.V.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = mesh.V.row(kept[i]);
  out.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) out.F(static_cast<Eigen::Index>(f), k) = faces[f][static_cast<std::size_t>(k)];
  if (kept_indices) *kept_indices = std::move(kept);
  return out;
}

}  // namespace seqsim
