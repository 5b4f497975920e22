#include "seqsim/sequences/synthetic_sequence.hpp"

#include <tbb/parallel_for.h>

#include <cstdio>
#include <filesystem>
#include <regex>
#include <stdexcept>
#include <system_error>

#include "seqsim/core/error.hpp"
#include "seqsim/io/obj_writer.hpp"

namespace seqsim {
namespace {

/// Checks what no component checks itself: the names, vertex target and height are checked by
/// Motion, make_humanoid and mesh_rest_pose, all before the meshing starts.
const SyntheticSequenceParameters& validated(const SyntheticSequenceParameters& parameters) {
  if (parameters.frames < 1 || parameters.frames > max_frames)
    throw OptionError("frames must be between 1 and " + std::to_string(max_frames) + ", not " +
                      std::to_string(parameters.frames));
  return parameters;
}

void check_index(int index, int frames) {
  if (index < 0 || index >= frames)
    throw std::out_of_range("frame " + std::to_string(index) + " outside [0, " + std::to_string(frames) + ")");
}

}  // namespace

SyntheticSequence::SyntheticSequence(const SyntheticSequenceParameters& parameters)
    : parameters_(validated(parameters)),
      model_(make_humanoid(parameters.body, parameters.height)),
      motion_(parameters.motion, parameters.seed, parameters.height),
      rest_(mesh_rest_pose(model_, parameters.target_vertices)),
      weights_(skin_weights(model_, rest_.mesh.V)) {}

Pose SyntheticSequence::frame_pose(int index) const {
  check_index(index, parameters_.frames);
  MotionSample sample = motion_.sample(static_cast<double>(index) / parameters_.frames);
  // Stand the posed body on the ground: shift it so its lowest point is at the motion's lift.
  sample.pose.root_offset.y() = 0.0;
  const double lowest = lowest_point(model_, joint_transforms(model_.joints, sample.pose));
  sample.pose.root_offset.y() = sample.lift - lowest;
  return sample.pose;
}

TriangleSoup SyntheticSequence::frame(int index) const {
  TriangleSoup mesh;
  mesh.V = linear_blend_skinning(rest_.mesh.V, weights_, joint_transforms(model_.joints, frame_pose(index)));
  mesh.F = rest_.mesh.F;
  return mesh;
}

std::string frame_file_name(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.obj", index);
  return name;
}

std::vector<std::string> write_sequence(const SyntheticSequence& sequence, const std::string& directory) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(directory, error);
  if (error || !fs::is_directory(directory))
    throw OutputError("cannot create directory " + directory + ": " + (error ? error.message() : "not a directory"));

  // Frames of an earlier, longer sequence in the same place would silently join this one.
  const std::regex frame_pattern(R"(frame_(\d{4,9})\.obj)");
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(directory, error), end; !error && it != end; it.increment(error)) {
    std::smatch match;
    const std::string name = it->path().filename().string();
    if (std::regex_match(name, match, frame_pattern) && std::stol(match[1].str()) >= sequence.frame_count())
      stale.push_back(it->path());
  }
  for (const fs::path& path : stale)
    if (!error) fs::remove(path, error);
  if (error) throw OutputError("cannot clear old frames from " + directory + ": " + error.message());

  std::vector<std::string> paths(static_cast<std::size_t>(sequence.frame_count()));
  for (int k = 0; k < sequence.frame_count(); ++k)
    paths[static_cast<std::size_t>(k)] = (fs::path(directory) / frame_file_name(k)).string();
  tbb::parallel_for(0, sequence.frame_count(), [&](int k) {
    write_obj(paths[static_cast<std::size_t>(k)], sequence.frame(k));
  });
  return paths;
}

}  // namespace seqsim
