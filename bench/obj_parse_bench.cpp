// OBJ parsing speed on a 10,242-vertex, 20,480-face sphere written by seqsim itself.

#include <benchmark/benchmark.h>

#include <fstream>
#include <iterator>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/io/obj_writer.hpp"

namespace {

std::string sphere_obj_text() {
  const std::string path = "/tmp/seqsim_bench_sphere.obj";
  seqsim::write_obj(path, seqsim::icosphere(5, 0.9));
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void parse_obj_10k_vertices(benchmark::State& state) {
  const std::string text = sphere_obj_text();
  for (auto _ : state) {
    seqsim::LoadedMesh mesh = seqsim::parse_obj(text, "sphere.obj");
    benchmark::DoNotOptimize(mesh.mesh.V.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK(parse_obj_10k_vertices)->Unit(benchmark::kMillisecond);

void read_obj_file_10k_vertices(benchmark::State& state) {
  sphere_obj_text();
  for (auto _ : state) {
    seqsim::LoadedMesh mesh = seqsim::read_mesh("/tmp/seqsim_bench_sphere.obj");
    benchmark::DoNotOptimize(mesh.mesh.V.data());
  }
}
BENCHMARK(read_obj_file_10k_vertices)->Unit(benchmark::kMillisecond);

}  // namespace
