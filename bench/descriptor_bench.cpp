// Per-frame descriptor cost on a 20,480-face sphere, single-threaded and with all cores.

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "seqsim/descriptors/registry.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/sequences/synthetic_sequence.hpp"

namespace {

void descriptor_per_frame(benchmark::State& state, const std::string& name) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  const seqsim::TriangleSoup mesh = seqsim::icosphere(5, 1.0);
  const auto descriptor = seqsim::make_descriptor(name);
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const seqsim::FrameContext frame(mesh, 0, ++seed, 2.0);
    benchmark::DoNotOptimize(descriptor->compute(frame).data());
  }
}
BENCHMARK_CAPTURE(descriptor_per_frame, d2, std::string("d2"))->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(descriptor_per_frame, d1, std::string("d1"))->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(descriptor_per_frame, surface_shell, std::string("surface-shell"))->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

namespace {

/// What the Python binding's seqsim.describe() does after converting its arrays: the frame as
/// the first frame of a run of its own (bench/python_overhead.py times the Python call on the
/// same frame, frame 0 of the generated walk at 10,000 vertices).
void describe_first_frame(benchmark::State& state, const std::string& name) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  seqsim::SyntheticSequenceParameters walk;
  walk.motion = "walk";
  walk.frames = 1;
  walk.target_vertices = 10000;
  const seqsim::TriangleSoup mesh = seqsim::SyntheticSequence(walk).frame(0);
  const auto descriptor = seqsim::make_descriptor(name);
  for (auto _ : state) {
    const auto run = seqsim::RunContext::from_first_frame(mesh, seqsim::Axis::Y);
    const seqsim::FrameContext frame(mesh, 0, seqsim::frame_seed(1), run);
    benchmark::DoNotOptimize(descriptor->compute(frame).data());
  }
}
BENCHMARK_CAPTURE(describe_first_frame, d2_walk_10k, std::string("d2"))->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
