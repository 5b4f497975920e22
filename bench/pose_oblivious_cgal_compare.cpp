// seqsim's shape diameter against CGAL's sdf_values (Surface_mesh_segmentation), the reference
// implementation: same mesh, cone angle and ray count; raw per-face values from both (seqsim at
// face centres along face normals, and seqsim's vertex DF averaged to faces); their Pearson
// correlation, the ratio of their means, and the time of each. Built only when CMake finds CGAL.
//
// Usage: seqsim_cgal_sdf_compare [--rays N] [--cone DEGREES] [MESH...]   (no mesh: sphere, cylinder, torus)

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/mesh_segmentation.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/geometry/ray_scene.hpp"
#include "seqsim/geometry/shape_diameter.hpp"
#include "seqsim/io/mesh_reader.hpp"

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Clock = std::chrono::steady_clock;
constexpr double pi = 3.14159265358979323846;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : std::nan("");
}

double mean(const std::vector<double>& a) {
  double s = 0;
  for (double x : a) s += x;
  return s / static_cast<double>(a.size());
}

double relative_spread(const std::vector<double>& a) {
  const double m = mean(a);
  double s = 0;
  for (double x : a) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(a.size())) / m;
}

void compare(const std::string& name, const seqsim::TriangleSoup& mesh, int rays, double cone) {
  // CGAL: a Surface_mesh of the same faces (non-manifold faces it refuses are left out of both).
  CgalMesh cgal;
  std::vector<CgalMesh::Vertex_index> vertices;
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) vertices.push_back(cgal.add_vertex({mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2)}));
  std::vector<Eigen::Index> kept;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    if (cgal.add_face(vertices[mesh.F(f, 0)], vertices[mesh.F(f, 1)], vertices[mesh.F(f, 2)]) != CgalMesh::null_face())
      kept.push_back(f);
  auto sdf = cgal.add_property_map<CgalMesh::Face_index, double>("f:sdf").first;
  auto start = Clock::now();
  CGAL::sdf_values(cgal, sdf, cone * pi / 180.0, static_cast<std::size_t>(rays), false);
  const double cgal_seconds = seconds_since(start);
  std::vector<double> cgal_values;
  for (CgalMesh::Face_index f : cgal.faces()) cgal_values.push_back(sdf[f]);

  // seqsim at face centres along face normals, one thread and all threads.
  seqsim::Vertices centres(static_cast<Eigen::Index>(kept.size()), 3), normals(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const Eigen::Index f = kept[k];
    const Eigen::RowVector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    centres.row(static_cast<Eigen::Index>(k)) = (a + b + c) / 3.0;
    normals.row(static_cast<Eigen::Index>(k)) = (b - a).cross(c - a).normalized();
  }
  seqsim::ShapeDiameterOptions options;
  options.cone_angle = cone;
  options.rays = rays;
  const seqsim::RayScene scene(mesh, false);
  seqsim::RayCounts counts;
  Eigen::VectorXd ours;
  double one_thread = 0, all_threads = 0;
  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    start = Clock::now();
    ours = seqsim::shape_diameter_at_points(scene, mesh, centres, normals, options, 1, &counts);
    one_thread = seconds_since(start);
  }
  start = Clock::now();
  ours = seqsim::shape_diameter_at_points(scene, mesh, centres, normals, options, 1, &counts);
  all_threads = seconds_since(start);
  const seqsim::ShapeDiameterValues vertex_df = seqsim::shape_diameter(mesh, scene, options, 1);

  // Faces where both have a value (CGAL gives 0 where no ray was accepted, seqsim NaN).
  std::vector<double> a, b, a2, c;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const Eigen::Index f = kept[k];
    const double vertex_mean = (vertex_df.smoothed[mesh.F(f, 0)] + vertex_df.smoothed[mesh.F(f, 1)] + vertex_df.smoothed[mesh.F(f, 2)]) / 3.0;
    if (cgal_values[k] > 0.0) {
      a2.push_back(cgal_values[k]);
      c.push_back(vertex_mean);
    }
    if (cgal_values[k] > 0.0 && std::isfinite(ours[static_cast<Eigen::Index>(k)])) {
      a.push_back(cgal_values[k]);
      b.push_back(ours[static_cast<Eigen::Index>(k)]);
    }
  }
  std::printf("%s: %zu faces x %d rays, cone %.0f deg\n", name.c_str(), kept.size(), rays, cone);
  std::printf("  CGAL sdf_values (1 thread): %.3f s, %.0f rays/s\n", cgal_seconds,
              static_cast<double>(kept.size()) * rays / cgal_seconds);
  std::printf("  seqsim at face centres: %.3f s 1 thread (%.0f rays/s, %.1fx CGAL), %.3f s all threads; %lld missed, %lld rejected\n",
              one_thread, static_cast<double>(counts.cast) / one_thread, cgal_seconds / one_thread, all_threads,
              static_cast<long long>(counts.missed), static_cast<long long>(counts.rejected));
  std::printf("  per-face correlation with CGAL: face centres %.4f (%zu faces), vertex DF averaged to faces %.4f\n",
              correlation(a, b), a.size(), correlation(a2, c));
  std::printf("  mean seqsim / mean CGAL: face centres %.4f; relative spread CGAL %.4f, seqsim %.4f\n",
              mean(b) / mean(a), relative_spread(a), relative_spread(b));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    int rays = 25;        // CGAL's default, as in docs/reference-results (CGAL 3.7 s on the crane frame)
    double cone = 120.0;  // the paper's and CGAL's default
    std::vector<std::string> paths;
    for (int k = 1; k < argc; ++k) {
      const std::string arg = argv[k];
      if (arg == "--rays" && k + 1 < argc) rays = std::atoi(argv[++k]);
      else if (arg == "--cone" && k + 1 < argc) cone = std::atof(argv[++k]);
      else paths.push_back(arg);
    }
    if (paths.empty()) {
      compare("sphere (icosphere 4)", seqsim::icosphere(4, 1.0), rays, cone);
      compare("cylinder r 0.5 h 4", seqsim::cylinder(0.5, 4.0, 64, 64), rays, cone);
      compare("torus 1 / 0.3", seqsim::torus(1.0, 0.3, 96, 48), rays, cone);
    }
    for (const std::string& path : paths) compare(path, seqsim::read_mesh(path).mesh, rays, cone);
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "seqsim_cgal_sdf_compare: %s\n", error.what());
    return 1;
  }
}
