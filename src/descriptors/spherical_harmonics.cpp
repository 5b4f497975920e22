#include "seqsim/descriptors/spherical_harmonics.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/sampled_histogram.hpp"

namespace seqsim {
namespace {

/// The constants of the recurrences below for l, m < bandwidth, made once per call rather than
/// once per sample (they are most of the square roots): the same doubles either way.
struct HarmonicRecurrence {
  explicit HarmonicRecurrence(int bandwidth)
      : bandwidth(bandwidth),
        a(static_cast<std::size_t>(bandwidth) * bandwidth),
        b(static_cast<std::size_t>(bandwidth) * bandwidth),
        step(static_cast<std::size_t>(bandwidth)),
        first(static_cast<std::size_t>(bandwidth)) {
    for (int m = 1; m < bandwidth; ++m) step[static_cast<std::size_t>(m)] = std::sqrt((2.0 * m + 1.0) / (2.0 * m));
    for (int m = 0; m < bandwidth; ++m) first[static_cast<std::size_t>(m)] = std::sqrt(2.0 * m + 3.0);
    for (int m = 0; m < bandwidth; ++m)
      for (int l = m + 2; l < bandwidth; ++l) {
        a[at(l, m)] = std::sqrt((4.0 * l * l - 1.0) / (static_cast<double>(l) * l - static_cast<double>(m) * m));
        b[at(l, m)] = std::sqrt((static_cast<double>(l - 1) * (l - 1) - static_cast<double>(m) * m) /
                                (4.0 * (l - 1) * (l - 1) - 1.0));
      }
  }
  std::size_t at(int l, int m) const { return static_cast<std::size_t>(l) * static_cast<std::size_t>(bandwidth) + m; }
  int bandwidth;
  std::vector<double> a, b;  // N_lm = a_lm (x N_{l-1,m} - b_lm N_{l-2,m}), l >= m + 2
  std::vector<double> step;  // N_mm = step_m sin(theta) N_{m-1,m-1}
  std::vector<double> first;  // N_{m+1,m} = first_m x N_mm
};

/// Adds weight x Y_lm(u) for l < bandwidth to coefficients[l * l + l + m]. Fully normalised
/// associated Legendre functions by the standard stable recurrences in l (for fixed m), cos and
/// sin of m phi by angle addition; no Condon-Shortley phase (band energies do not depend on it).
void add_harmonics(const Eigen::Vector3d& u, double weight, const HarmonicRecurrence& recurrence, double* coefficients) {
  const int bandwidth = recurrence.bandwidth;
  const double x = std::clamp(u.z(), -1.0, 1.0);
  const double rho = std::hypot(u.x(), u.y());
  const double cos_phi = rho > 0.0 ? u.x() / rho : 1.0, sin_phi = rho > 0.0 ? u.y() / rho : 0.0;
  const double sin_theta = std::sqrt(std::max(0.0, 1.0 - x * x));
  const double sqrt2 = std::sqrt(2.0);
  double p_mm = std::sqrt(1.0 / (4.0 * M_PI));  // N_00
  double cos_m = 1.0, sin_m = 0.0;              // cos(m phi), sin(m phi)
  for (int m = 0; m < bandwidth; ++m) {
    if (m > 0) {
      p_mm *= recurrence.step[static_cast<std::size_t>(m)] * sin_theta;
      const double c = cos_m * cos_phi - sin_m * sin_phi;
      sin_m = sin_m * cos_phi + cos_m * sin_phi;
      cos_m = c;
    }
    const double root2 = m == 0 ? 1.0 : sqrt2;
    double p_prev = 0.0, p_l = p_mm;  // N_{l-1,m}, N_{l,m} starting at l = m
    for (int l = m; l < bandwidth; ++l) {
      if (l == m + 1) {
        p_prev = p_l;
        p_l = recurrence.first[static_cast<std::size_t>(m)] * x * p_mm;
      } else if (l > m + 1) {
        const std::size_t k = recurrence.at(l, m);
        const double next = recurrence.a[k] * (x * p_l - recurrence.b[k] * p_prev);
        p_prev = p_l;
        p_l = next;
      }
      const int centre = l * l + l;
      if (m == 0) {
        coefficients[centre] += weight * p_l;
      } else {
        coefficients[centre + m] += weight * root2 * p_l * cos_m;
        coefficients[centre - m] += weight * root2 * p_l * sin_m;
      }
    }
  }
}

}  // namespace

Eigen::VectorXd real_spherical_harmonics(const Eigen::Vector3d& u, int bandwidth) {
  Eigen::VectorXd values = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(bandwidth) * bandwidth);
  add_harmonics(u.normalized(), 1.0, HarmonicRecurrence(bandwidth), values.data());
  return values;
}

Eigen::VectorXd spherical_harmonic_energies(const WeightedPoints& points, int shells, double outer, int bandwidth) {
  const Eigen::Index n = points.points.rows();
  const std::size_t per_shell = static_cast<std::size_t>(bandwidth) * static_cast<std::size_t>(bandwidth);
  const std::size_t per_chunk = per_shell * static_cast<std::size_t>(shells);
  constexpr Eigen::Index chunk_size = 4096;
  const Eigen::Index chunks = (n + chunk_size - 1) / chunk_size;
  const HarmonicRecurrence recurrence(bandwidth);
  // One coefficient table per fixed chunk, summed in chunk order: deterministic on any thread count.
  std::vector<double> partial(static_cast<std::size_t>(chunks) * per_chunk, 0.0);
  tbb::parallel_for(Eigen::Index{0}, chunks, [&](Eigen::Index chunk) {
    double* table = partial.data() + static_cast<std::size_t>(chunk) * per_chunk;
    const Eigen::Index last = std::min(n, (chunk + 1) * chunk_size);
    for (Eigen::Index i = chunk * chunk_size; i < last; ++i) {
      const Eigen::Vector3d d = points.points.row(i).transpose() - points.centre;
      const double r = d.norm();
      const int shell = clamped_bin(r, outer, shells);
      const Eigen::Vector3d u = r > 0.0 ? Eigen::Vector3d(d / r) : Eigen::Vector3d::UnitZ();
      add_harmonics(u, points.weights[i], recurrence, table + static_cast<std::size_t>(shell) * per_shell);
    }
  });
  std::vector<double> coefficients(per_chunk, 0.0);
  for (Eigen::Index chunk = 0; chunk < chunks; ++chunk)
    for (std::size_t k = 0; k < per_chunk; ++k)
      coefficients[k] += partial[static_cast<std::size_t>(chunk) * per_chunk + k];
  Eigen::VectorXd energies(static_cast<Eigen::Index>(shells) * bandwidth);
  for (int s = 0; s < shells; ++s)
    for (int l = 0; l < bandwidth; ++l) {
      double sum = 0.0;
      for (int m = -l; m <= l; ++m) {
        const double a =
            coefficients[static_cast<std::size_t>(s) * per_shell + static_cast<std::size_t>(l * l + l + m)];
        sum += a * a;
      }
      energies[static_cast<Eigen::Index>(s) * bandwidth + l] = std::sqrt(sum);
    }
  return energies;
}

void describe(ParameterList& list, SphericalHarmonicsParameters& p) {
  list.integer("shells", p.shells, Range::at_least(1), "concentric shells (temporal-sequence paper 5.1.4: Ns = 10)");
  list.integer("bandwidth", p.bandwidth, Range::between(1, 64), "frequency bands kept, l < bandwidth (paper 5.1.4: Nbw = 10)");
  list.real("radius", p.radius, Range::positive(),
            "outer radius in units of L = run length unit (first frame's centroid-ball diameter)");
  describe(list, p.volume);
}

SphericalHarmonicsDescriptor::SphericalHarmonicsDescriptor(SphericalHarmonicsParameters params)
    : DescriptorWithParameters(params, Metric::L2) {
  validate(params_);
}

std::string_view SphericalHarmonicsDescriptor::summary() const {
  return "energies of the spherical harmonic bands of the volume in concentric shells (rotation invariant)";
}

std::string_view SphericalHarmonicsDescriptor::citation() const {
  return "Kazhdan, Funkhouser, Rusinkiewicz, rotation invariant spherical harmonics, SGP 2003; Huang, Hilton, "
         "Starck, IJCV 2010, 3.4";
}

Eigen::VectorXd SphericalHarmonicsDescriptor::compute(const FrameContext& frame) const {
  return spherical_harmonic_energies(volume_points(frame, params_.volume), params_.shells,
                                     params_.radius * frame.reference_length(), params_.bandwidth);
}

}  // namespace seqsim
