#include "seqsim/geometry/mean_value_coordinates.hpp"

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

constexpr double pi = 3.14159265358979323846;

/// One triangle's contribution by Ju, Schaefer, Warren 2005, figure 4, from the unit vectors
/// \p u and distances \p d of its corners p seen from the point. \return false when the point
/// lies on the triangle: then \p on_triangle holds its 2D barycentric weights (unnormalised).
/// Otherwise \p w holds the three vertex weights (zero for a point outside the triangle in its plane).
bool triangle_weights(const Eigen::Vector3d* u[3], const double d[3], double epsilon, double w[3],
                      double on_triangle[3]) {
  double theta[3], l[3];
  for (int i = 0; i < 3; ++i) {
    l[i] = (*u[(i + 1) % 3] - *u[(i + 2) % 3]).norm();
    theta[i] = 2.0 * std::asin(std::min(1.0, 0.5 * l[i]));
  }
  const double h = 0.5 * (theta[0] + theta[1] + theta[2]);
  if (pi - h < epsilon) {  // x on the triangle: 2D barycentric coordinates
    for (int i = 0; i < 3; ++i) on_triangle[i] = std::sin(theta[i]) * d[(i + 2) % 3] * d[(i + 1) % 3];
    return false;
  }
  const double det = u[0]->dot(u[1]->cross(*u[2]));
  const double sign = det < 0.0 ? -1.0 : 1.0;
  // theta = 2 asin(l / 2), so sin theta = l sqrt(1 - l^2 / 4) and cos theta = 1 - l^2 / 2:
  // one sin/cos pair per triangle instead of four sines.
  double c[3], s[3], sin_theta[3], cos_theta[3];
  for (int i = 0; i < 3; ++i) {
    const double half = std::min(1.0, 0.5 * l[i]);
    sin_theta[i] = 2.0 * half * std::sqrt(1.0 - half * half);
    cos_theta[i] = 1.0 - 2.0 * half * half;
  }
  const double sin_h = std::sin(h), cos_h = std::cos(h);
  bool coplanar = false;
  for (int i = 0; i < 3; ++i) {
    const double denominator = sin_theta[(i + 1) % 3] * sin_theta[(i + 2) % 3];
    const double sin_h_minus_theta = sin_h * cos_theta[i] - cos_h * sin_theta[i];
    c[i] = denominator > 0.0 ? 2.0 * sin_h * sin_h_minus_theta / denominator - 1.0 : 1.0;
    s[i] = sign * std::sqrt(std::max(0.0, 1.0 - c[i] * c[i]));
    if (std::abs(s[i]) <= epsilon) coplanar = true;
  }
  if (coplanar) {  // x outside the triangle, in its plane: no contribution
    w[0] = w[1] = w[2] = 0.0;
    return true;
  }
  for (int i = 0; i < 3; ++i) {
    const int next = (i + 1) % 3, previous = (i + 2) % 3;
    w[i] = (theta[i] - c[next] * theta[previous] - c[previous] * theta[next]) / (d[i] * sin_theta[next] * s[previous]);
  }
  return true;
}

/// One point, exactly: Ju, Schaefer, Warren 2005, figure 4, over every triangle. \p u and \p d
/// are scratch of size #V.
Eigen::RowVectorXd interpolate_exactly(const TriangleSoup& mesh, const Eigen::MatrixXd& values, const Eigen::Vector3d& x,
                                       double epsilon, std::vector<Eigen::Vector3d>& u, std::vector<double>& d) {
  const Eigen::Index n = mesh.V.rows();
  double scale = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Vector3d e = mesh.V.row(j).transpose() - x;
    d[j] = e.norm();
    scale = std::max(scale, d[j]);
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    if (d[j] <= epsilon * scale) {  // at a vertex: its value (Lagrange property)
      return values.row(j);
    }
    u[j] = (mesh.V.row(j).transpose() - x) / d[j];
  }
  const int k = static_cast<int>(values.cols());
  Eigen::RowVectorXd total = Eigen::RowVectorXd::Zero(k);
  double total_weight = 0.0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const int p[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    const Eigen::Vector3d* corner_u[3] = {&u[p[0]], &u[p[1]], &u[p[2]]};
    const double corner_d[3] = {d[p[0]], d[p[1]], d[p[2]]};
    double w[3], b[3];
    if (!triangle_weights(corner_u, corner_d, epsilon, w, b))
      return (b[0] * values.row(p[0]) + b[1] * values.row(p[1]) + b[2] * values.row(p[2])) / (b[0] + b[1] + b[2]);
    for (int i = 0; i < 3; ++i) {
      total += w[i] * values.row(p[i]);
      total_weight += w[i];
    }
  }
  if (!(std::abs(total_weight) > 0.0) || !std::isfinite(total_weight))
    throw NumericalError("mean-value interpolation: zero total weight at a point (empty or degenerate mesh)");
  return total / total_weight;
}

/// Far-field moments of one column about a node's centre z. The mean-value numerator of a cluster
/// is the sum over its triangles of the integral of f(y) n.g(y - x) dA with g(r) = r / |r|^4 (Ju et
/// al. 2005, section 3: a vertex's weight is the integral of its hat function over the triangles'
/// projection on the unit sphere around x, divided by the distance; f linear on each triangle).
/// Expanded at y = z, r = z - x, to second order in e = y - z:
///   n.g(r + e) = n.g + n_i e_j dg_i/dr_j + 1/2 n_i e_j e_k d2g_i/dr_j dr_k + O(|e|^3 / |r|^6)
/// integrated against f: P, D, Q below.
struct Moments {
  double P[3];     ///< P_i = sum of n_i times the integral of f: sum A n_i mean(f)
  double D[3][3];  ///< D[j][i] = sum of n_i times the integral of f e_j
  double Q[3][6];  ///< Q[i][jk] = sum of n_i times the integral of f e_j e_k, jk = 00 11 22 01 02 12
  double mass;     ///< sum of A max |f| over the triangles
};

/// Index of the symmetric pair (j, k) in Moments::Q.
constexpr int pair_index(int j, int k) {
  return j == k ? j : (j + k == 1 ? 3 : (j + k == 2 ? 4 : 5));
}

struct Node {
  Eigen::Vector3d centre;  ///< area centroid of the node's triangles
  double radius = 0.0;     ///< bounds the distance of the node's triangles from the centre
  double area = 0.0;       ///< of the node's triangles
  int first = 0, count = 0;   ///< triangles order[first, first + count) of a leaf
  int left = -1, right = -1;  ///< children of an inner node
};

/// A bounding-volume hierarchy of the triangles (median splits of the centroids along the longest
/// axis) with the far-field moments of the weights (block 0) and of each column of values less
/// its mid-range (blocks 1..k).
class MomentTree {
 public:
  MomentTree(const TriangleSoup& mesh, const Eigen::MatrixXd& shifted, int leaf_size) : mesh_(mesh), shifted_(shifted) {
    const Eigen::Index nf = mesh.F.rows();
    blocks_ = static_cast<int>(shifted.cols()) + 1;
    centroid_.resize(static_cast<std::size_t>(nf));
    vector_area_.resize(static_cast<std::size_t>(nf));
    area_.resize(static_cast<std::size_t>(nf));
    for (Eigen::Index f = 0; f < nf; ++f) {
      const Eigen::Vector3d a = corner(f, 0), b = corner(f, 1), c = corner(f, 2);
      centroid_[f] = (a + b + c) / 3.0;
      vector_area_[f] = 0.5 * (b - a).cross(c - a);
      area_[f] = vector_area_[f].norm();
    }
    order_.resize(static_cast<std::size_t>(nf));
    std::iota(order_.begin(), order_.end(), 0);
    nodes_.reserve(static_cast<std::size_t>(2 * (nf / std::max(1, leaf_size) + 1) * 2));
    split(0, static_cast<int>(nf), std::max(1, leaf_size));
    // Children come after their parent: one backward pass fills centres, radii and moments.
    moments_.assign(nodes_.size() * static_cast<std::size_t>(blocks_), Moments{});
    for (std::size_t index = nodes_.size(); index-- > 0;) {
      if (nodes_[index].left < 0)
        fill_leaf(static_cast<int>(index));
      else
        fill_inner(static_cast<int>(index));
    }
  }

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<int>& order() const { return order_; }
  /// Moments of \p block (0: weights, 1 + j: column j) of \p node.
  const Moments& moments(int node, int block) const { return moments_[static_cast<std::size_t>(node * blocks_ + block)]; }
  int blocks() const { return blocks_; }

 private:
  Eigen::Vector3d corner(Eigen::Index f, int i) const { return mesh_.V.row(mesh_.F(f, i)).transpose(); }
  Moments& moments_of(int node, int block) { return moments_[static_cast<std::size_t>(node * blocks_ + block)]; }

  /// Makes the node over order_[first, last) and its subtree (topology only); \return its index.
  int split(int first, int last, int leaf_size) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    nodes_[index].first = first;
    nodes_[index].count = last - first;
    if (last - first <= leaf_size) return index;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(HUGE_VAL), hi = Eigen::Vector3d::Constant(-HUGE_VAL);
    for (int t = first; t < last; ++t) {
      lo = lo.cwiseMin(centroid_[order_[t]]);
      hi = hi.cwiseMax(centroid_[order_[t]]);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const int middle = first + (last - first) / 2;
    std::nth_element(order_.begin() + first, order_.begin() + middle, order_.begin() + last, [&](int a, int b) {
      return centroid_[a][axis] < centroid_[b][axis] || (centroid_[a][axis] == centroid_[b][axis] && a < b);
    });
    const int left = split(first, middle, leaf_size);
    const int right = split(middle, last, leaf_size);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
  }

  /// A leaf: area centroid, the exact bounding radius about it, moments from its triangles.
  void fill_leaf(int index) {
    Node& node = nodes_[index];
    Eigen::Vector3d weighted = Eigen::Vector3d::Zero(), mean = Eigen::Vector3d::Zero();
    double area = 0.0;
    for (int t = node.first; t < node.first + node.count; ++t) {
      const int f = order_[t];
      weighted += area_[f] * centroid_[f];
      mean += centroid_[f];
      area += area_[f];
    }
    node.area = area;
    node.centre = area > 0.0 ? Eigen::Vector3d(weighted / area) : Eigen::Vector3d(mean / node.count);
    double radius2 = 0.0;
    for (int t = node.first; t < node.first + node.count; ++t)
      for (int i = 0; i < 3; ++i) radius2 = std::max(radius2, (corner(order_[t], i) - node.centre).squaredNorm());
    node.radius = std::sqrt(radius2);
    leaf_moments(index);
  }

  /// An inner node: the children's area centroid, a bounding radius from theirs, their moments
  /// moved to its centre.
  void fill_inner(int index) {
    Node& node = nodes_[index];
    const Node& l = nodes_[node.left];
    const Node& r = nodes_[node.right];
    node.area = l.area + r.area;
    node.centre = node.area > 0.0 ? Eigen::Vector3d((l.area * l.centre + r.area * r.centre) / node.area)
                                  : Eigen::Vector3d(0.5 * (l.centre + r.centre));
    node.radius = std::max((l.centre - node.centre).norm() + l.radius, (r.centre - node.centre).norm() + r.radius);
    for (const int child : {node.left, node.right}) {
      // Moments about the child's centre c moved to this node's: e = (y - c) + s, s = c - z.
      const Eigen::Vector3d shift = nodes_[child].centre - node.centre;
      for (int b = 0; b < blocks_; ++b) {
        const Moments& m = moments(child, b);
        Moments& sum = moments_of(index, b);
        sum.mass += m.mass;
        for (int i = 0; i < 3; ++i) sum.P[i] += m.P[i];
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i) sum.D[j][i] += m.D[j][i] + shift[j] * m.P[i];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            for (int k = j; k < 3; ++k)
              sum.Q[i][pair_index(j, k)] +=
                  m.Q[i][pair_index(j, k)] + shift[k] * m.D[j][i] + shift[j] * m.D[k][i] + shift[j] * shift[k] * m.P[i];
      }
    }
  }

  /// Moments of a leaf's triangles about its centre, for f linear on each triangle: with
  /// e_l = v_l - z, E = sum e_l and the integrals of products of barycentric coordinates
  /// (integral of phi_i phi_l = A (1 + delta_il) / 12, of phi_i phi_l phi_m = A (1 + delta_il +
  /// delta_im + delta_lm + 2 delta_ilm) / 60).
  void leaf_moments(int index) {
    const Node& node = nodes_[index];
    for (int t = node.first; t < node.first + node.count; ++t) {
      const int f = order_[t];
      const Eigen::Vector3d& an = vector_area_[f];
      Eigen::Vector3d e[3];
      for (int l = 0; l < 3; ++l) e[l] = corner(f, l) - node.centre;
      const Eigen::Vector3d E = e[0] + e[1] + e[2];
      const Eigen::Matrix3d ee = e[0] * e[0].transpose() + e[1] * e[1].transpose() + e[2] * e[2].transpose();
      for (int b = 0; b < blocks_; ++b) {
        Moments& m = moments_of(index, b);
        double fi[3] = {1.0, 1.0, 1.0};
        if (b > 0)
          for (int i = 0; i < 3; ++i) fi[i] = shifted_(mesh_.F(f, i), b - 1);
        const double fs = fi[0] + fi[1] + fi[2];
        const Eigen::Vector3d g = fi[0] * e[0] + fi[1] * e[1] + fi[2] * e[2];
        const Eigen::Vector3d first = (fs * E + g) / 12.0;  // integral of f e, over A
        const Eigen::Matrix3d second =                       // integral of f e e^T, over A
            (fs * E * E.transpose() + g * E.transpose() + E * g.transpose() + fs * ee +
             2.0 * (fi[0] * e[0] * e[0].transpose() + fi[1] * e[1] * e[1].transpose() + fi[2] * e[2] * e[2].transpose())) /
            60.0;
        m.mass += area_[f] * std::max({std::abs(fi[0]), std::abs(fi[1]), std::abs(fi[2])});
        for (int i = 0; i < 3; ++i) {
          m.P[i] += fs / 3.0 * an[i];
          for (int j = 0; j < 3; ++j) m.D[j][i] += first[j] * an[i];
          for (int j = 0; j < 3; ++j)
            for (int k = j; k < 3; ++k) m.Q[i][pair_index(j, k)] += second(j, k) * an[i];
        }
      }
    }
  }

  const TriangleSoup& mesh_;
  const Eigen::MatrixXd& shifted_;
  int blocks_ = 1;
  std::vector<Eigen::Vector3d> centroid_, vector_area_;
  std::vector<double> area_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
  std::vector<Moments> moments_;
};

/// Per-thread scratch of the fast evaluation.
struct Scratch {
  std::vector<int> stack, near;
  std::vector<Eigen::Vector3d> u;  ///< 3 per near triangle
  std::vector<double> d;           ///< 3 per near triangle
  std::vector<double> total;       ///< one per block
  double absolute = 0.0;           ///< sum of the absolute weights (far nodes: of 2 area / distance^3)
  std::vector<Eigen::Vector3d> exact_u;
  std::vector<double> exact_d;
};

/// What accumulate() did at a point.
enum class Outcome {
  snapped,  ///< the point is at a vertex or on a triangle: its value is set
  summed    ///< Scratch::total and Scratch::absolute hold the sums
};

/// One point, hierarchically: nodes that look small from x (radius < theta |centre - x|) by
/// their moments, the triangles of the others by Ju et al.'s formula.
Outcome accumulate(const TriangleSoup& mesh, const Eigen::MatrixXd& values, const Eigen::MatrixXd& shifted,
                   const MomentTree& tree, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& x,
                   double theta, double epsilon, Scratch& s, Eigen::RowVectorXd& out) {
  const int blocks = tree.blocks();
  const std::vector<Node>& nodes = tree.nodes();
  const double theta2 = theta * theta;
  s.total.assign(static_cast<std::size_t>(blocks), 0.0);
  s.absolute = 0.0;
  s.near.clear();
  s.stack.clear();
  s.stack.push_back(0);
  while (!s.stack.empty()) {
    const int index = s.stack.back();
    s.stack.pop_back();
    const Node& node = nodes[static_cast<std::size_t>(index)];
    const Eigen::Vector3d r = node.centre - x;
    const double r2 = r.squaredNorm();
    if (node.radius * node.radius < theta2 * r2) {
      // The formula's weights are twice the integrals (figure 4 leaves out the 1/2 of the mean
      // vector's solution), so the moments enter doubled.
      const double inv2 = 1.0 / r2, inv4 = 2.0 * inv2 * inv2, inv6 = inv4 * inv2, inv8 = inv6 * inv2;
      s.absolute += tree.moments(index, 0).mass * inv4 * std::sqrt(r2);  // 2 area / |r|^3
      for (int b = 0; b < blocks; ++b) {
        const Moments& m = tree.moments(index, b);
        double pr = 0.0, trace = 0.0, rdr = 0.0, q1 = 0.0, q3 = 0.0, q4 = 0.0;
        for (int i = 0; i < 3; ++i) {
          const double* q = m.Q[i];
          pr += m.P[i] * r[i];
          trace += m.D[i][i];
          rdr += r[i] * (m.D[i][0] * r[0] + m.D[i][1] * r[1] + m.D[i][2] * r[2]);
          // sum_k r_k Q[i][ik], sum_j Q[i][jj], r^T Q[i] r
          q1 += r[0] * q[pair_index(i, 0)] + r[1] * q[pair_index(i, 1)] + r[2] * q[pair_index(i, 2)];
          q3 += r[i] * (q[0] + q[1] + q[2]);
          q4 += r[i] * (r[0] * r[0] * q[0] + r[1] * r[1] * q[1] + r[2] * r[2] * q[2] +
                        2.0 * (r[0] * r[1] * q[3] + r[0] * r[2] * q[4] + r[1] * r[2] * q[5]));
        }
        // n.g, n_i e_j (delta_ij / r^4 - 4 r_i r_j / r^6) and 1/2 n_i e_j e_k of
        // -4 (delta_ij r_k + delta_ik r_j + delta_jk r_i) / r^6 + 24 r_i r_j r_k / r^8.
        const double second = -2.0 * (2.0 * q1 + q3) * inv6 + 12.0 * q4 * inv8;
        s.total[static_cast<std::size_t>(b)] += pr * inv4 + trace * inv4 - 4.0 * rdr * inv6 + second;
      }
    } else if (node.left < 0) {
      for (int t = node.first; t < node.first + node.count; ++t) s.near.push_back(tree.order()[t]);
    } else {
      s.stack.push_back(node.right);
      s.stack.push_back(node.left);
    }
  }
  // Ju et al.'s vertex test needs the largest vertex distance; the farthest corner of the bounding
  // box bounds it within a factor sqrt(3) without visiting every vertex.
  double scale2 = 0.0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1], (c & 4) ? hi[2] : lo[2]);
    scale2 = std::max(scale2, (corner - x).squaredNorm());
  }
  const double snap = epsilon * std::sqrt(scale2);
  const std::size_t near = s.near.size();
  s.u.resize(3 * near);
  s.d.resize(3 * near);
  for (std::size_t t = 0; t < near; ++t) {
    for (int i = 0; i < 3; ++i) {
      const int v = mesh.F(s.near[t], i);
      const Eigen::Vector3d e = mesh.V.row(v).transpose() - x;
      const double d = e.norm();
      if (d <= snap) {  // at a vertex: its value (Lagrange property)
        out = values.row(v);
        return Outcome::snapped;
      }
      s.d[3 * t + i] = d;
      s.u[3 * t + i] = e / d;
    }
  }
  for (std::size_t t = 0; t < near; ++t) {
    const int f = s.near[t];
    const Eigen::Vector3d* corner_u[3] = {&s.u[3 * t], &s.u[3 * t + 1], &s.u[3 * t + 2]};
    double w[3], bary[3];
    if (!triangle_weights(corner_u, &s.d[3 * t], epsilon, w, bary)) {
      const int p[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
      out = (bary[0] * values.row(p[0]) + bary[1] * values.row(p[1]) + bary[2] * values.row(p[2])) /
            (bary[0] + bary[1] + bary[2]);
      return Outcome::snapped;
    }
    for (int i = 0; i < 3; ++i) {
      const int v = mesh.F(f, i);
      s.total[0] += w[i];
      s.absolute += std::abs(w[i]);
      for (int b = 1; b < blocks; ++b) s.total[static_cast<std::size_t>(b)] += w[i] * shifted(v, b - 1);
    }
  }
  return Outcome::summed;
}

/// Where the weights cancel (points outside the surface: the near and far sides' weights have
/// opposite signs), the far field's error relative to the total weight grows by the ratio of the
/// absolute to the net weight; a point whose ratio exceeds this is summed again with the opening
/// ratio reduced by the square root of the excess.
constexpr double cancellation_limit = 2.0;
/// Below this opening ratio a point is evaluated exactly.
constexpr double smallest_far_field = 0.01;

/// One point: accumulate() at the opening ratio, again at a smaller one where the weights cancel.
/// \return false when the point must be evaluated exactly (the total weight is not usable, or the
/// reduced opening ratio is below smallest_far_field).
bool interpolate_fast(const TriangleSoup& mesh, const Eigen::MatrixXd& values, const Eigen::MatrixXd& shifted,
                      const Eigen::RowVectorXd& shift, const MomentTree& tree, const Eigen::Vector3d& lo,
                      const Eigen::Vector3d& hi, const Eigen::Vector3d& x, const MeanValueOptions& options, Scratch& s,
                      Eigen::RowVectorXd& out) {
  if (accumulate(mesh, values, shifted, tree, lo, hi, x, options.far_field, options.epsilon, s, out) == Outcome::snapped)
    return true;
  double weight = s.total[0];
  if (!(std::abs(weight) > 0.0) || !std::isfinite(weight)) return false;
  const double cancellation = s.absolute / std::abs(weight);
  if (cancellation > cancellation_limit) {
    const double theta = options.far_field * std::sqrt(cancellation_limit / cancellation);
    if (theta < smallest_far_field) return false;
    if (accumulate(mesh, values, shifted, tree, lo, hi, x, theta, options.epsilon, s, out) == Outcome::snapped) return true;
    weight = s.total[0];
    if (!(std::abs(weight) > 0.0) || !std::isfinite(weight)) return false;
  }
  for (Eigen::Index b = 1; b < static_cast<Eigen::Index>(s.total.size()); ++b)
    out[b - 1] = s.total[static_cast<std::size_t>(b)] / weight + shift[b - 1];
  return true;
}

}  // namespace

Eigen::MatrixXd mean_value_interpolate(const TriangleSoup& mesh, const Eigen::MatrixXd& values, const Vertices& points,
                                       const MeanValueOptions& options) {
  if (values.rows() != mesh.V.rows())
    throw NumericalError("mean-value interpolation: " + std::to_string(values.rows()) + " values for " +
                         std::to_string(mesh.V.rows()) + " vertices");
  if (mesh.F.rows() == 0) throw NumericalError("mean-value interpolation: the mesh has no faces");
  if (!(options.far_field >= 0.0 && options.far_field < 1.0))
    throw OptionError("mean-value interpolation: far_field must lie in [0, 1), got " + std::to_string(options.far_field));
  Eigen::MatrixXd out(points.rows(), values.cols());
  const auto exact = [&](const Eigen::Vector3d& x, std::vector<Eigen::Vector3d>& u, std::vector<double>& d) {
    u.resize(static_cast<std::size_t>(mesh.V.rows()));
    d.resize(static_cast<std::size_t>(mesh.V.rows()));
    return interpolate_exactly(mesh, values, x, options.epsilon, u, d);
  };
  if (options.far_field == 0.0) {
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 8), [&](const tbb::blocked_range<Eigen::Index>& r) {
      std::vector<Eigen::Vector3d> u;
      std::vector<double> d;
      for (Eigen::Index q = r.begin(); q != r.end(); ++q) out.row(q) = exact(points.row(q).transpose(), u, d);
    });
    return out;
  }
  const Eigen::RowVectorXd lo_value = values.colwise().minCoeff(), hi_value = values.colwise().maxCoeff();
  const Eigen::RowVectorXd shift = 0.5 * (lo_value + hi_value);
  const Eigen::MatrixXd shifted = values.rowwise() - shift;
  const MomentTree tree(mesh, shifted, 8);
  const Eigen::Vector3d lo = mesh.V.colwise().minCoeff().transpose(), hi = mesh.V.colwise().maxCoeff().transpose();
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 8), [&](const tbb::blocked_range<Eigen::Index>& r) {
    Scratch s;
    Eigen::RowVectorXd value(values.cols());
    for (Eigen::Index q = r.begin(); q != r.end(); ++q) {
      const Eigen::Vector3d x = points.row(q).transpose();
      if (interpolate_fast(mesh, values, shifted, shift, tree, lo, hi, x, options, s, value))
        out.row(q) = value;
      else
        out.row(q) = exact(x, s.exact_u, s.exact_d);
    }
  });
  return out;
}

}  // namespace seqsim
