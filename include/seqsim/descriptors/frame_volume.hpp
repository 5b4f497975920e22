#pragma once
/// \file
/// A frame's interior voxels, computed at most once per frame and resolution and shared by every
/// descriptor that samples the volume (volume shape histograms, spherical harmonics).

#include "seqsim/descriptors/frame_context.hpp"
#include "seqsim/descriptors/shape_histogram.hpp"
#include "seqsim/geometry/voxelization.hpp"

namespace seqsim {

/// Voxel size of a run: the largest side of the run's first-frame bounding box over
/// \p voxels_across (the same for every frame, so that frames are comparable).
/// \throw NumericalError when the first frame has no extent.
double run_voxel_size(const RunReference& reference, int voxels_across);

/// The volume samples of \p frame at run_voxel_size(frame.reference(), volume.voxels) with the
/// hole closing and subsamples of \p volume (see VoxelizationOptions), made on first request and
/// shared through frame.product() by every descriptor asking for the same settings; a failure (no
/// interior) is remembered and thrown again to every descriptor that asks, without voxelizing
/// again. \throw NumericalError naming the frame when the frame has no interior.
const VolumeSamples& frame_volume(const FrameContext& frame, const VolumeSamplingParameters& volume);

}  // namespace seqsim
