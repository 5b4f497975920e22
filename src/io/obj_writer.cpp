#include "seqsim/io/obj_writer.hpp"

#include <cstdio>
#include <string>

#include "seqsim/io/atomic_file.hpp"

namespace seqsim {

void write_obj(const std::string& path, const TriangleSoup& mesh) {
  std::string text;
  text.reserve(static_cast<std::size_t>(mesh.V.rows() * 40 + mesh.F.rows() * 24));
  char line[128];
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    const int n = std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));
    text.append(line, static_cast<std::size_t>(n));
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const int n = std::snprintf(line, sizeof line, "f %d %d %d\n", mesh.F(f, 0) + 1, mesh.F(f, 1) + 1, mesh.F(f, 2) + 1);
    text.append(line, static_cast<std::size_t>(n));
  }
  write_file_atomically(path, text);
}

}  // namespace seqsim
