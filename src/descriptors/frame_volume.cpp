#include "seqsim/descriptors/frame_volume.hpp"

#include <cstdio>
#include <string>

#include "seqsim/core/error.hpp"

namespace seqsim {
double run_voxel_size(const RunReference& reference, int voxels_across) {
  const double extent = reference.first_frame_extent.maxCoeff();
  if (!(extent > 0.0) || voxels_across < 1)
    throw NumericalError("volume sampling: the run's first frame has no extent to choose a voxel size from");
  return extent / voxels_across;
}

const VolumeSamples& frame_volume(const FrameContext& frame, const VolumeSamplingParameters& volume) {
  // A product per resolution: descriptors may ask for different ones.
  char key[96];
  std::snprintf(key, sizeof key, "%d|%a|%d", volume.voxels, volume.hole_closing, volume.subsamples);
  return frame.product<VolumeSamples>(key, [&] {
    try {
      VoxelizationOptions options;
      options.voxel_size = run_voxel_size(frame.reference(), volume.voxels);
      options.hole_closing = volume.hole_closing;
      options.subsamples = volume.subsamples;
      return voxelize_interior(frame.mesh(), options);
    } catch (const NumericalError& error) {
      throw NumericalError("frame " + std::to_string(frame.frame_index()) + ": " + error.what());
    }
  });
}

}  // namespace seqsim
