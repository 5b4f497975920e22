#pragma once
/// \file
/// Rotation-invariant spherical harmonic descriptor (`spherical-harmonics`): the volume is cut into
/// concentric shells about its centre of mass, the distribution of volume over directions within
/// each shell is expanded in spherical harmonics, and the norm of each frequency band l (the
/// energy sqrt(sum_m |a_lm|^2), unchanged by rotations) is kept, giving a shells x bandwidth 2D
/// histogram compared in L2.
///
/// Kazhdan, Funkhouser, Rusinkiewicz, "Rotation invariant spherical harmonic representation of 3D
/// shape descriptors", SGP 2003; Huang, Hilton, Starck, "Shape similarity for 3D video sequences of
/// people", IJCV 2010, section 3.4 and 5.1.4 (Ns = Nbw = 10).
///
/// The spherical function of shell s is the volume density sum_v w_v delta(u - u_v) of the voxels
/// v in the shell (interior voxels of the shared OpenVDB voxelization, weighted by their inside
/// fraction, total volume normalised to 1), so its coefficients are exact sums
/// a_slm = sum_v w_v Y_lm(u_v) over real orthonormal harmonics: no resampling of the sphere, and
/// hence no azimuthal FFT, is needed at this bandwidth. As the paper notes (5.2), the band
/// energies lose the relative orientation of bands and shells, so different shapes can share a
/// descriptor.

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/descriptors/shape_histogram.hpp"

namespace seqsim {

/// Band energies of \p points: entry s * bandwidth + l is sqrt(sum_m a_slm^2), a_slm the sum over
/// points of shell s (equal shells over [0, outer], the last taking everything beyond) of
/// weight x Y_lm(direction from the centre), l < bandwidth. Deterministic for any thread count.
Eigen::VectorXd spherical_harmonic_energies(const WeightedPoints& points, int shells, double outer, int bandwidth);

/// Real orthonormal spherical harmonics Y_lm(u) for l < bandwidth, entry l * l + l + m
/// (m = -l .. l; m > 0 cosines, m < 0 sines), at the unit vector \p u.
Eigen::VectorXd real_spherical_harmonics(const Eigen::Vector3d& u, int bandwidth);

struct SphericalHarmonicsParameters {
  /// Shells; temporal-sequence paper 5.1.4: Ns = Nbw = 10.
  int shells = 10;
  /// Bands kept, l = 0 .. bandwidth - 1; paper 5.1.4: Nbw = 10.
  int bandwidth = 10;
  /// Outer radius in units of L, as for the shell histograms.
  double radius = 0.6;
  VolumeSamplingParameters volume;
};
void describe(ParameterList& list, SphericalHarmonicsParameters& params);

class SphericalHarmonicsDescriptor final : public DescriptorWithParameters<SphericalHarmonicsParameters> {
 public:
  explicit SphericalHarmonicsDescriptor(SphericalHarmonicsParameters params = {});
  std::string_view name() const override { return "spherical-harmonics"; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  Metric default_metric() const override { return Metric::L2; }
  Invariance invariance() const override { return Invariance::similarity(); }
  /// \return shells x bandwidth band energies. \throw NumericalError when the frame has no
  /// interior.
  Eigen::VectorXd compute(const FrameContext& frame) const override;
};

}  // namespace seqsim
