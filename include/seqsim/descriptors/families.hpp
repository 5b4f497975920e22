#pragma once
/// \file
/// The families of plain-list descriptors (see family.hpp); the spectral and template families,
/// which have options of their own, are declared with their descriptors.

#include "seqsim/descriptors/family.hpp"

namespace seqsim {

/// d2, d1 (Osada et al. 2002; Huang, Hilton, Starck 2007).
const DescriptorFamily& shape_distribution_family();
/// Shell and spherical histograms of surface and volume samples (Ankerst et al. 1999).
const DescriptorFamily& shape_histogram_family();
/// Spin image and spherical harmonics.
const DescriptorFamily& surface_signature_family();
/// df, cf, cdf (Gal, Shamir, Cohen-Or 2007).
const DescriptorFamily& pose_oblivious_family();

}  // namespace seqsim
