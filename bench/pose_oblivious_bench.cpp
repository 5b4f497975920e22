// Pose-oblivious signature costs: Embree scene build and refit, rays per second, DF per frame,
// CF exact and fast, and the fast mode's error against exact.
//
// Mesh: SEQSIM_BENCH_MESH (any OBJ/OFF/PLY frame), and SEQSIM_BENCH_MESH2, a later frame of the
// same topology, for the refit benchmarks; without them an icosphere of 10,242 vertices and a
// stretched copy of it. Example (one line):
//   SEQSIM_BENCH_MESH=crane/mesh_0000.obj SEQSIM_BENCH_MESH2=crane/mesh_0100.obj
//   seqsim_bench --benchmark_filter=pose_oblivious

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cstdlib>
#include <map>
#include <memory>

#include "seqsim/descriptors/pose_oblivious_values.hpp"
#include "seqsim/geometry/centricity.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/geometry/ray_scene.hpp"
#include "seqsim/geometry/shape_diameter.hpp"
#include "seqsim/io/mesh_reader.hpp"

namespace {

using namespace seqsim;

const TriangleSoup& bench_mesh(int which) {
  static const std::map<int, TriangleSoup> meshes = [] {
    std::map<int, TriangleSoup> loaded;
    const char* first = std::getenv("SEQSIM_BENCH_MESH");
    const char* second = std::getenv("SEQSIM_BENCH_MESH2");
    loaded[0] = first ? read_mesh(first).mesh : icosphere(5, 1.0);
    if (second) {
      loaded[1] = read_mesh(second).mesh;
    } else {
      loaded[1] = loaded[0];
      loaded[1].V.col(0) *= 1.6;
    }
    return loaded;
  }();
  return meshes.at(which);
}

void set_threads(benchmark::State& state, std::unique_ptr<tbb::global_control>& control) {
  control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<std::size_t>(state.range(0)));
}

/// A new BVH for every frame (arg 1: refittable build, 0: plain build).
void pose_oblivious_scene_build(benchmark::State& state) {
  const TriangleSoup& mesh = bench_mesh(0);
  for (auto _ : state) {
    const RayScene scene(mesh, state.range(0) != 0);
    benchmark::DoNotOptimize(&scene);
  }
  state.counters["faces"] = static_cast<double>(mesh.F.rows());
}
BENCHMARK(pose_oblivious_scene_build)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

/// Vertex buffer update and refit, alternating between the two frames.
void pose_oblivious_scene_refit(benchmark::State& state) {
  RayScene scene(bench_mesh(0), true);
  int k = 0;
  for (auto _ : state) scene.update_vertices(bench_mesh(++k % 2).V);
}
BENCHMARK(pose_oblivious_scene_refit)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

/// The DF rays of every vertex of the second frame, on a scene built for it (arg 0) or built for
/// the first frame and refitted to the second (arg 1): what a refit costs in ray speed.
void pose_oblivious_rays(benchmark::State& state) {
  std::unique_ptr<tbb::global_control> control;
  set_threads(state, control);
  const TriangleSoup& mesh = bench_mesh(1);
  std::unique_ptr<RayScene> scene;
  if (state.range(1) == 0) {
    scene = std::make_unique<RayScene>(mesh, false);
  } else {
    scene = std::make_unique<RayScene>(bench_mesh(0), true);
    scene->update_vertices(mesh.V);
  }
  const Vertices normals = vertex_normals(mesh);
  const ShapeDiameterOptions options;
  RayCounts counts;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const Eigen::VectorXd values = shape_diameter_at_points(*scene, mesh, mesh.V, normals, options, ++seed, &counts);
    benchmark::DoNotOptimize(values.data());
  }
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(counts.cast) * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
  state.counters["missed"] = static_cast<double>(counts.missed);
  state.counters["rejected"] = static_cast<double>(counts.rejected);
}
BENCHMARK(pose_oblivious_rays)->Args({1, 0})->Args({1, 1})->Args({2, 0})->Args({2, 1})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

/// DF of one frame as the pipeline computes it, frames alternating: a new BVH per frame (arg 1 = 0,
/// the default) or a pooled scene refitted (arg 1 = 1), rays, gap filling, smoothing, normalisation.
void pose_oblivious_df_frame(benchmark::State& state) {
  std::unique_ptr<tbb::global_control> control;
  set_threads(state, control);
  ShapeDiameterOptions options;
  options.refit = static_cast<int>(state.range(1));
  int k = 0;
  for (auto _ : state) {
    const FrameContext frame(bench_mesh(k % 2), static_cast<std::size_t>(k), static_cast<std::uint64_t>(k), 1.0);
    ++k;
    benchmark::DoNotOptimize(frame_shape_diameter(frame, options).normalized.data());
  }
  state.counters["vertices"] = static_cast<double>(bench_mesh(0).V.rows());
}
BENCHMARK(pose_oblivious_df_frame)
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({2, 0})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

/// The exact CF (all pairs) of the first frame, computed on first use and kept for the error
/// counters of pose_oblivious_cf_fast (an exact run on a 42k-vertex frame takes minutes).
bool exact_cached = false;
const CentricityValues& exact_centricity() {
  static const CentricityValues exact = [] {
    CentricityOptions options;
    options.exact = 1;
    return centricity(bench_mesh(0), options, 1);
  }();
  exact_cached = true;
  return exact;
}

/// Times the one computation of exact_centricity() (so it must run before pose_oblivious_cf_fast,
/// as registered).
void pose_oblivious_cf_exact(benchmark::State& state) {
  std::unique_ptr<tbb::global_control> control;
  set_threads(state, control);
  if (exact_cached) {
    state.SkipWithError("the exact CF was computed before this benchmark: nothing left to time");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(exact_centricity().normalized.data());
  state.counters["vertices"] = static_cast<double>(bench_mesh(0).V.rows());
}
BENCHMARK(pose_oblivious_cf_exact)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->MeasureProcessCPUTime()->UseRealTime();

/// CF fast mode with range(1) sources; counters: its error against exact, over seeds 1..5 (the
/// histogram with 64 bins, L1 and chi-square; the largest per-vertex error of the normalised CF).
void pose_oblivious_cf_fast(benchmark::State& state) {
  std::unique_ptr<tbb::global_control> control;
  set_threads(state, control);
  const TriangleSoup& mesh = bench_mesh(0);
  CentricityOptions options;
  options.sources = static_cast<int>(state.range(1));
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(centricity(mesh, options, ++seed).normalized.data());
  const FrameContext frame(mesh, 0, 1, 1.0);
  const Eigen::VectorXd& weights = frame_vertex_weights(frame);
  const Eigen::VectorXd exact = weighted_unit_histogram(exact_centricity().normalized, weights, 64);
  double l1 = 0.0, chi2 = 0.0, worst = 0.0;
  const int seeds = 5;
  for (int s = 1; s <= seeds; ++s) {
    const CentricityValues fast = centricity(mesh, options, static_cast<std::uint64_t>(s));
    const Eigen::VectorXd h = weighted_unit_histogram(fast.normalized, weights, 64);
    l1 += metric_distance(Metric::L1, h, exact) / seeds;
    chi2 += metric_distance(Metric::ChiSquare, h, exact) / seeds;
    worst = std::max(worst, (fast.normalized - exact_centricity().normalized).cwiseAbs().maxCoeff());
  }
  state.counters["hist_L1"] = l1;
  state.counters["hist_chi2"] = chi2;
  state.counters["max_vertex_err"] = worst;
}
BENCHMARK(pose_oblivious_cf_fast)
    ->Args({2, 64})
    ->Args({2, 128})
    ->Args({2, 256})
    ->Args({2, 512})
    ->Args({2, 1024})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
