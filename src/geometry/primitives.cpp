#include "seqsim/geometry/primitives.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace seqsim {
namespace {

TriangleSoup from_lists(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3i>& faces) {
  TriangleSoup mesh;
  mesh.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) mesh.V.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  for (std::size_t f = 0; f < faces.size(); ++f) mesh.F.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  return mesh;
}

}  // namespace

TriangleSoup icosphere(int subdivisions, double radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : points) p.normalize();
  std::vector<Eigen::Vector3i> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                        {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                        {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                        {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto middle = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto found = midpoint.find(key);
      if (found != midpoint.end()) return found->second;
      points.push_back((points[static_cast<std::size_t>(a)] + points[static_cast<std::size_t>(b)]).normalized());
      const int index = static_cast<int>(points.size()) - 1;
      midpoint.emplace(key, index);
      return index;
    };
    std::vector<Eigen::Vector3i> finer;
    finer.reserve(faces.size() * 4);
    for (const auto& f : faces) {
      const int ab = middle(f[0], f[1]), bc = middle(f[1], f[2]), ca = middle(f[2], f[0]);
      finer.insert(finer.end(), {{f[0], ab, ca}, {f[1], bc, ab}, {f[2], ca, bc}, {ab, bc, ca}});
    }
    faces = std::move(finer);
  }
  for (auto& p : points) p *= radius;
  return from_lists(points, faces);
}

TriangleSoup box(const Eigen::Vector3d& sides, int divisions) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> faces;
  const Eigen::Vector3d half = sides / 2.0;
  // Each of the six faces: a normal axis, a sign and two in-plane axes ordered for outward winding.
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      const int u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
      const int base = static_cast<int>(points.size());
      for (int i = 0; i <= divisions; ++i)
        for (int j = 0; j <= divisions; ++j) {
          Eigen::Vector3d p;
          p[axis] = sign * half[axis];
          p[u_axis] = -half[u_axis] + sides[u_axis] * i / divisions;
          p[v_axis] = -half[v_axis] + sides[v_axis] * j / divisions;
          points.push_back(p);
        }
      auto at = [&](int i, int j) { return base + i * (divisions + 1) + j; };
      for (int i = 0; i < divisions; ++i)
        for (int j = 0; j < divisions; ++j) {
          Eigen::Vector3i f1(at(i, j), at(i + 1, j), at(i + 1, j + 1));
          Eigen::Vector3i f2(at(i, j), at(i + 1, j + 1), at(i, j + 1));
          if (sign < 0) std::swap(f1[1], f1[2]), std::swap(f2[1], f2[2]);
          faces.push_back(f1);
          faces.push_back(f2);
        }
    }
  }
  // Merge the duplicated edge vertices so the box is one closed surface.
  std::map<std::tuple<long, long, long>, int> unique;
  std::vector<int> remap(points.size());
  std::vector<Eigen::Vector3d> merged;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto key = std::make_tuple(std::lround(points[i].x() * 1e9), std::lround(points[i].y() * 1e9),
                                     std::lround(points[i].z() * 1e9));
    const auto [it, inserted] = unique.emplace(key, static_cast<int>(merged.size()));
    if (inserted) merged.push_back(points[i]);
    remap[i] = it->second;
  }
  for (auto& f : faces)
    for (int k = 0; k < 3; ++k) f[k] = remap[static_cast<std::size_t>(f[k])];
  return from_lists(merged, faces);
}

TriangleSoup cylinder(double radius, double height, int segments, int rings) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> faces;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double angle = 2.0 * M_PI * s / segments;
      points.emplace_back(radius * std::cos(angle), radius * std::sin(angle), -height / 2 + height * r / rings);
    }
  auto at = [&](int r, int s) { return r * segments + (s % segments); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      faces.emplace_back(at(r, s), at(r, s + 1), at(r + 1, s + 1));
      faces.emplace_back(at(r, s), at(r + 1, s + 1), at(r + 1, s));
    }
  const int bottom = static_cast<int>(points.size());
  points.emplace_back(0, 0, -height / 2);
  const int top = static_cast<int>(points.size());
  points.emplace_back(0, 0, height / 2);
  for (int s = 0; s < segments; ++s) {
    faces.emplace_back(bottom, at(0, s + 1), at(0, s));
    faces.emplace_back(top, at(rings, s), at(rings, s + 1));
  }
  return from_lists(points, faces);
}

TriangleSoup torus(double major, double minor, int major_segments, int minor_segments) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> faces;
  for (int i = 0; i < major_segments; ++i)
    for (int j = 0; j < minor_segments; ++j) {
      const double u = 2.0 * M_PI * i / major_segments, v = 2.0 * M_PI * j / minor_segments;
      const double ring = major + minor * std::cos(v);
      points.emplace_back(ring * std::cos(u), ring * std::sin(u), minor * std::sin(v));
    }
  auto at = [&](int i, int j) { return (i % major_segments) * minor_segments + (j % minor_segments); };
  for (int i = 0; i < major_segments; ++i)
    for (int j = 0; j < minor_segments; ++j) {
      faces.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      faces.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  return from_lists(points, faces);
}

}  // namespace seqsim
