// Per-frame cost of the voxelization and of each volume / spherical-histogram descriptor, and the
// per-pair cost of the rotation search (FFT against trying every shift).
//
// Frames: the mesh files listed in SEQSIM_BENCH_FRAMES (comma-separated, e.g. a crane and an
// elephant-gallop frame), else a 20,480-face sphere built in code.
//   SEQSIM_BENCH_FRAMES=/data/crane/mesh_0000.obj,/data/elephant-gallop/1.obj
//   seqsim_bench --benchmark_filter='voxel|volume|spherical|spin|pair'

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "seqsim/descriptors/frame_volume.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/geometry/voxelization.hpp"
#include "seqsim/io/mesh_reader.hpp"

namespace {

struct BenchFrame {
  std::string label;
  seqsim::TriangleSoup mesh;
};

const std::vector<BenchFrame>& frames() {
  static const std::vector<BenchFrame> list = [] {
    std::vector<BenchFrame> out;
    if (const char* env = std::getenv("SEQSIM_BENCH_FRAMES")) {
      std::stringstream paths(env);
      std::string path;
      while (std::getline(paths, path, ','))
        if (!path.empty())
          out.push_back({std::filesystem::path(path).parent_path().filename().string() + "/" +
                             std::filesystem::path(path).filename().string(),
                         seqsim::read_mesh(path).mesh});
    }
    if (out.empty()) out.push_back({"sphere20k", seqsim::icosphere(5, 1.0)});
    return out;
  }();
  return list;
}

/// Voxelization alone (narrow-band distances, flood fill, 3^3 samples per voxel), 64 voxels across.
void voxelize(benchmark::State& state, const BenchFrame* frame) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  seqsim::VoxelizationOptions options;
  options.voxel_size = seqsim::bounding_box_extent(frame->mesh).maxCoeff() / 64.0;
  options.subsamples = 3;
  Eigen::Index samples = 0;
  for (auto _ : state) {
    const seqsim::VolumeSamples volume = seqsim::voxelize_interior(frame->mesh, options);
    samples = volume.points.rows();
    benchmark::DoNotOptimize(volume.weights.data());
  }
  state.counters["samples"] = static_cast<double>(samples);
}

/// One descriptor's compute() on a frame whose voxelization is already made (shared, as in a run
/// where another volume descriptor came first), so the time is the descriptor's own.
void descriptor_only(benchmark::State& state, const BenchFrame* frame, std::string name) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  const auto descriptor = seqsim::make_descriptor(name);
  const seqsim::FrameContext context(frame->mesh, 0, 1, seqsim::RunContext::from_first_frame(frame->mesh));
  seqsim::frame_volume(context, seqsim::VolumeSamplingParameters{});
  for (auto _ : state) benchmark::DoNotOptimize(descriptor->compute(context).data());
}

/// distance() of two frames' volume-spherical-rotation vectors: FFT or every shift one by one.
void pair_distance(benchmark::State& state, const BenchFrame* frame, bool brute_force) {
  const auto descriptor = seqsim::make_descriptor("volume-spherical-rotation");
  if (brute_force) descriptor->set_parameter("brute_force", "1");
  const auto reference = seqsim::RunContext::from_first_frame(frame->mesh);
  const seqsim::TriangleSoup turned = seqsim::transformed(
      frame->mesh, Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitY()).toRotationMatrix(), Eigen::Vector3d::Zero());
  const seqsim::FrameContext a(frame->mesh, 0, 1, reference), b(turned, 1, 1, reference);
  const Eigen::VectorXd va = descriptor->compute(a), vb = descriptor->compute(b);
  for (auto _ : state) benchmark::DoNotOptimize(descriptor->distance(va, vb));
}

/// 8 x 16 pairs of distinct volume-spherical-rotation vectors (24 vectors, 18 MB: beyond the
/// core's caches, as in a run), measured one distance() call per pair or by one distances()
/// call; the per_pair counter is the time of one pair. The vectors are copies of two frames'
/// scaled by 1 + k / 1000, so that each is its own memory (the work does not depend on the values).
void pair_block(benchmark::State& state, const BenchFrame* frame, bool together) {
  const auto descriptor = seqsim::make_descriptor("volume-spherical-rotation");
  const auto reference = seqsim::RunContext::from_first_frame(frame->mesh);
  const seqsim::TriangleSoup turned = seqsim::transformed(
      frame->mesh, Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitY()).toRotationMatrix(), Eigen::Vector3d::Zero());
  const seqsim::FrameContext a(frame->mesh, 0, 1, reference), b(turned, 1, 1, reference);
  const Eigen::VectorXd va = descriptor->compute(a), vb = descriptor->compute(b);
  std::vector<Eigen::VectorXd> vectors;
  for (int k = 0; k < 24; ++k) vectors.push_back((k % 2 ? vb : va) * (1.0 + k / 1000.0));
  std::vector<seqsim::ConstVectorRef> rows, columns;
  for (int k = 0; k < 8; ++k) rows.emplace_back(vectors[static_cast<std::size_t>(k)]);
  for (int k = 8; k < 24; ++k) columns.emplace_back(vectors[static_cast<std::size_t>(k)]);
  std::vector<double> out(rows.size() * columns.size());
  for (auto _ : state) {
    if (together) {
      descriptor->distances(rows, columns, out.data());
    } else {
      for (std::size_t i = 0; i < rows.size(); ++i)
        for (std::size_t j = 0; j < columns.size(); ++j) out[i * columns.size() + j] = descriptor->distance(rows[i], columns[j]);
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["per_pair"] = benchmark::Counter(static_cast<double>(out.size()),
                                                  benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

const bool registered = [] {
  for (const BenchFrame& frame : frames()) {
    benchmark::RegisterBenchmark(("voxelize/" + frame.label).c_str(), voxelize, &frame)
        ->Arg(1)
        ->Arg(2)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    for (const char* name : {"volume-shell", "volume-spherical-pca", "volume-spherical-rotation", "spherical-harmonics",
                             "surface-spherical-pca", "surface-spherical-rotation", "spin-image"})
      benchmark::RegisterBenchmark((std::string(name) + "/" + frame.label).c_str(), descriptor_only, &frame,
                                   std::string(name))
          ->Arg(1)
          ->Arg(2)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    benchmark::RegisterBenchmark(("pair/fft/" + frame.label).c_str(), pair_distance, &frame, false)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("pair/brute_force/" + frame.label).c_str(), pair_distance, &frame, true)
        ->Unit(benchmark::kMicrosecond);
    for (const bool together : {false, true})
      benchmark::RegisterBenchmark(("pair/fft_8x16_" + std::string(together ? "together/" : "one_by_one/") + frame.label).c_str(),
                                   pair_block, &frame, together)
          ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
