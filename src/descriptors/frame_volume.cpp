#include "seqsim/descriptors/frame_volume.hpp"

#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <utility>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

/// Per-frame cache of voxelizations by resolution (descriptors may ask for different ones).
struct FrameVolumeCache {
  struct Entry {
    std::once_flag once;
    std::shared_ptr<const VolumeSamples> samples;
    std::exception_ptr failure;
  };
  struct Slots {
    std::mutex mutex;
    std::map<std::tuple<int, double, int>, std::shared_ptr<Entry>> entries;
  };
  std::shared_ptr<Slots> slots = std::make_shared<Slots>();
};

}  // namespace

double run_voxel_size(const RunReference& reference, int voxels_across) {
  const double extent = reference.first_frame_extent.maxCoeff();
  if (!(extent > 0.0) || voxels_across < 1)
    throw NumericalError("volume sampling: the run's first frame has no extent to choose a voxel size from");
  return extent / voxels_across;
}

const VolumeSamples& frame_volume(const FrameContext& frame, const VolumeSamplingParameters& volume) {
  const auto& cache = frame.shared<FrameVolumeCache>([](const FrameContext&) { return FrameVolumeCache{}; });
  std::shared_ptr<FrameVolumeCache::Entry> entry;
  {
    std::lock_guard<std::mutex> lock(cache.slots->mutex);
    auto& slot = cache.slots->entries[{volume.voxels, volume.hole_closing, volume.subsamples}];
    if (!slot) slot = std::make_shared<FrameVolumeCache::Entry>();
    entry = slot;
  }
  std::call_once(entry->once, [&] {
    try {
      VoxelizationOptions options;
      options.voxel_size = run_voxel_size(frame.reference(), volume.voxels);
      options.hole_closing = volume.hole_closing;
      options.subsamples = volume.subsamples;
      entry->samples = std::make_shared<const VolumeSamples>(voxelize_interior(frame.mesh(), options));
    } catch (const NumericalError& error) {
      entry->failure =
          std::make_exception_ptr(NumericalError("frame " + std::to_string(frame.frame_index()) + ": " + error.what()));
    }
  });
  if (entry->failure) std::rethrow_exception(entry->failure);
  return *entry->samples;
}

}  // namespace seqsim
