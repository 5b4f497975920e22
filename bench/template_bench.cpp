// Template family cost: basis precomputation per template (icosphere 642 vertices: 20
// eigenpairs, or diffusion wavelets; a frame decimated to 500 vertices: normalisation +
// decimation + Laplacian + 20 eigenpairs) and the
// per-frame descriptor for each mapping on one frame (normalisation, feature, mapping to the
// 642 template vertices, expansion). The frame is $SEQSIM_TEMPLATE_MESH (e.g. a crane or
// elephant-gallop frame), else a 10,242-vertex icosphere so that the benchmark always runs.
//
// template_mvc_interpolation times the mean-value mapping alone, exact and with the far field.
//
//   SEQSIM_TEMPLATE_MESH=/tmp/data/crane/mesh_0000.obj build-tmpl/bench/seqsim_bench --benchmark_filter=template

#include <benchmark/benchmark.h>
#include <Eigen/Geometry>

#include <tbb/global_control.h>

#include <cstdlib>
#include <string>

#include "seqsim/descriptors/template_basis.hpp"
#include "seqsim/descriptors/template_descriptors.hpp"
#include "seqsim/geometry/decimation.hpp"
#include "seqsim/geometry/frame_normalization.hpp"
#include "seqsim/geometry/mean_value_coordinates.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/io/mesh_reader.hpp"

namespace {

using namespace seqsim;

const TriangleSoup& template_bench_mesh() {
  static const TriangleSoup mesh = [] {
    const char* path = std::getenv("SEQSIM_TEMPLATE_MESH");
    return path ? read_mesh(path).mesh : icosphere(5, 1.0);
  }();
  return mesh;
}

void template_basis_sphere(benchmark::State& state) {
  const TriangleSoup sphere = icosphere(3);
  for (auto _ : state) benchmark::DoNotOptimize(laplace_beltrami_basis(sphere, 20).vectors.data());
  state.counters["template_vertices"] = static_cast<double>(sphere.V.rows());
}
BENCHMARK(template_basis_sphere)->Unit(benchmark::kMillisecond);

void template_basis_sphere_wavelets(benchmark::State& state) {
  const TriangleSoup sphere = icosphere(3);
  for (auto _ : state) benchmark::DoNotOptimize(diffusion_wavelet_basis(sphere, 20).vectors.data());
  state.counters["template_vertices"] = static_cast<double>(sphere.V.rows());
}
BENCHMARK(template_basis_sphere_wavelets)->Unit(benchmark::kMillisecond);

void template_basis_decimated_frame(benchmark::State& state) {
  const TriangleSoup& mesh = template_bench_mesh();
  Eigen::Index vertices = 0;
  for (auto _ : state) {
    const TriangleSoup t = decimated(normalized(mesh, frame_normalization(mesh)), 500);
    vertices = t.V.rows();
    benchmark::DoNotOptimize(laplace_beltrami_basis(t, 20).vectors.data());
  }
  state.counters["frame_vertices"] = static_cast<double>(mesh.V.rows());
  state.counters["template_vertices"] = static_cast<double>(vertices);
}
BENCHMARK(template_basis_decimated_frame)->Unit(benchmark::kMillisecond);

/// Arg: mapping (0 projection, 1 Shepard, 2 mean-value, 3 nearest point). The sphere basis is made before timing.
void template_descriptor_frame(benchmark::State& state) {
  const auto mapping = static_cast<TemplateMapping>(state.range(0));
  const TemplateDescriptor descriptor(TemplateDescriptor::Source::Sphere, mapping);
  const TriangleSoup& mesh = template_bench_mesh();
  const auto reference = RunContext::from_first_frame(mesh);
  descriptor.compute(FrameContext(mesh, 0, 1, reference));  // the run-level basis
  for (auto _ : state) {
    const FrameContext frame(mesh, 1, 2, reference);  // fresh per-frame intermediates
    benchmark::DoNotOptimize(descriptor.compute(frame).data());
  }
  state.SetLabel(mapping_name(mapping));
  state.counters["frame_vertices"] = static_cast<double>(mesh.V.rows());
}
BENCHMARK(template_descriptor_frame)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Mean-value interpolation alone, of the distance to the centre (the family's default feature) of
/// the normalised frame. Args: points (0: the 642-vertex template sphere, 1: the frame decimated
/// to 500 vertices and turned, standing in for the first frame on a later one) and evaluation (0 exact,
/// 1 the default far field). Single-threaded, so CPU time is the cost per frame on one core.
void template_mvc_interpolation(benchmark::State& state) {
  const TriangleSoup& raw = template_bench_mesh();
  const TriangleSoup mesh = normalized(raw, frame_normalization(raw));
  const TriangleSoup sphere = icosphere(3, 1.0);
  Vertices points = state.range(0) == 0 ? Vertices(normalized(sphere, frame_normalization(sphere)).V)
                                        : Vertices(decimated(mesh, 500).V);
  // The first frame's vertices lie near, not on, a later frame: turned by 0.2 rad about y here
  // (on the frame itself every point would take a vertex's value).
  if (state.range(0) == 1) points = points * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix().transpose();
  const Eigen::MatrixXd values = mesh.V.rowwise().norm();
  MeanValueOptions options;
  if (state.range(1) == 0) options.far_field = 0.0;
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  for (auto _ : state) benchmark::DoNotOptimize(mean_value_interpolate(mesh, values, points, options).data());
  state.SetLabel(std::string(state.range(0) == 0 ? "sphere" : "frame") + (state.range(1) == 0 ? " exact" : " far field"));
  state.counters["faces"] = static_cast<double>(mesh.F.rows());
  state.counters["points"] = static_cast<double>(points.rows());
}
BENCHMARK(template_mvc_interpolation)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMillisecond);

}  // namespace
