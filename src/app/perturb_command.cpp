// `seqsim perturb SRC DST`: frames -> perturbed() per frame -> OBJ frames in DST.

#include <tbb/parallel_for.h>

#include <atomic>
#include <boost/program_options.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>

#include "command_line.hpp"
#include "commands.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/io/frame_list.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/io/obj_writer.hpp"
#include "seqsim/pipeline/progress.hpp"
#include "seqsim/sequences/perturbation.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace seqsim::app {
namespace {

std::string usage_text(const po::options_description& options) {
  std::ostringstream out;
  out << "Usage: seqsim perturb SRC DST [options]\n\n"
         "Writes a 3D-video-like copy of the frames SRC (a directory, a mesh file, or several) into\n"
         "DST, one OBJ per frame under the source file's name: each frame perturbed on its own, as\n"
         "every frame of 3D video is its own reconstruction. A copy of frames with vertex\n"
         "correspondence keeps the source as ground truth: seqsim eval OUT --reference SRC.\n\n"
      << options
      << "\nSteps in this order: remesh, holes, noise, shuffle; each frame's draws come from --seed and\n"
         "the frame's position, so the same command writes the same files. See docs/evaluation.md,\n"
         "\"3D-video frames\".\n"
         "Exit status: 0 success, 1 a frame could not be read or written (the frames that were\n"
         "written are kept; frames are perturbed in parallel), 2 bad options.\n";
  return out.str();
}

}  // namespace

int perturb_command(const std::vector<std::string>& args) {
  po::options_description options("Options");
  PerturbationOptions perturbation;
  std::uint64_t seed = 1;
  std::vector<std::string> positional_values;
  // clang-format off
  options.add_options()
      ("help,h", "print this help and exit")
      ("remesh", "own vertices and connectivity per frame: quadric decimation to 60-80% of the vertices, "
                 "then splits of random faces back to 95-105%")
      ("holes", po::value(&perturbation.holes)->default_value(0.0),
       "fraction of the surface area removed, as holes of 0.5% of it each, in [0, 0.5]")
      ("noise", po::value(&perturbation.noise)->default_value(0.0),
       "Gaussian vertex noise, standard deviation as a fraction of the first frame's largest bounding-box side, "
       "in [0, 0.1] (0.002: 0.2%)")
      ("shuffle", "random vertex and face order (face orientation kept)")
      ("seed", po::value(&seed)->default_value(1), "seed of every random choice")
      ("quiet,q", "no progress line");
  // clang-format on
  po::options_description hidden;
  hidden.add_options()("paths", po::value(&positional_values)->composing());
  po::positional_options_description positional;
  positional.add("paths", -1);
  const po::variables_map vm = parse_command_line(args, options, hidden, positional, "perturb: ");
  if (vm.count("help")) {
    std::cout << usage_text(options);
    return 0;
  }
  if (positional_values.size() < 2) throw OptionError("perturb: expected SRC... DST");
  perturbation.remesh = vm.count("remesh") > 0;
  perturbation.shuffle = vm.count("shuffle") > 0;
  if (!(perturbation.holes >= 0.0 && perturbation.holes <= 0.5)) throw OptionError("perturb: --holes must be in [0, 0.5]");
  if (!(perturbation.noise >= 0.0 && perturbation.noise <= 0.1)) throw OptionError("perturb: --noise must be in [0, 0.1]");
  const std::string destination = positional_values.back();
  positional_values.pop_back();
  const std::vector<std::string> frames = collect_frame_paths(positional_values, false);
  // One output per frame under its source name: two sources of one name would overwrite.
  std::vector<std::string> outputs;
  std::set<std::string> names;
  for (const std::string& frame : frames) {
    const std::string name = fs::path(frame).stem().string() + ".obj";
    if (!names.insert(name).second)
      throw OptionError("perturb: two frames would be written as " + name + " (" + frame + "); perturb each directory on its own");
    outputs.push_back((fs::path(destination) / name).string());
  }
  std::error_code ec;
  fs::create_directories(destination, ec);
  if (ec) throw OutputError(destination + ": cannot create the directory: " + ec.message());
  for (const std::string& frame : frames)
    if (fs::equivalent(fs::absolute(frame).parent_path(), destination, ec))
      throw OptionError("perturb: DST is the source directory; the copy would overwrite its frames");

  const double extent = bounding_box_extent(read_mesh(frames.front()).mesh).maxCoeff();
  ProgressLine progress(show_progress(vm.count("quiet") > 0), frames.size());
  std::mutex progress_mutex;
  std::atomic<std::size_t> done{0};
  std::vector<std::exception_ptr> failures(frames.size());
  tbb::parallel_for(std::size_t{0}, frames.size(), [&](std::size_t k) {
    try {
      const TriangleSoup mesh = read_mesh(frames[k]).mesh;
      TriangleSoup copy;
      try {
        copy = perturbed(mesh, perturbation, extent, derive_seed(seed, k, hash_name("perturb")));
      } catch (const NumericalError& e) {
        throw InputError(frames[k], 0, std::string("cannot perturb the frame: ") + e.what());
      }
      write_obj(outputs[k], copy);
    } catch (...) {
      failures[k] = std::current_exception();
      return;
    }
    const std::lock_guard<std::mutex> lock(progress_mutex);
    progress.update(++done, 0);
  });
  progress.finish();
  for (const std::exception_ptr& failure : failures)
    if (failure) std::rethrow_exception(failure);
  if (!vm.count("quiet")) std::fprintf(stderr, "seqsim perturb: %zu frames -> %s\n", frames.size(), destination.c_str());
  return 0;
}

}  // namespace seqsim::app
