// `seqsim generate`: options -> SyntheticSequenceParameters -> SyntheticSequence -> OBJ frames.

#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/sequences/synthetic_sequence.hpp"

namespace po = boost::program_options;

namespace seqsim::app {
namespace {

std::string usage_text(const po::options_description& options) {
  std::ostringstream out;
  out << "Usage: seqsim generate --motion NAME -o DIR [options]\n\n"
         "Writes a synthetic mesh sequence of a procedural humanoid, DIR/frame_0000.obj ...,\n"
         "one closed triangle mesh per frame. All frames share the same vertices (in the same\n"
         "order) and triangles, so the vertex correspondence between frames is known. The body\n"
         "stands on y = 0, up +y, facing +z at the start; units are metres. The same options give\n"
         "the same files, byte for byte. Frame files of a longer earlier sequence in DIR are removed.\n\n"
      << options
      << "\nA motion or body is a built-in name (see --list) or a definition file: a path with a '/'\n"
         "or ending in .motion (.body). The built-in ones are the files of sequences/ in the source\n"
         "tree (installed to share/seqsim/sequences), built into the program; copy one to start a new\n"
         "one. See sequences/README.md for the formats, docs/sequences.md for how the body and the\n"
         "motions are built.\n";
  return out.str();
}

std::string listing() {
  std::ostringstream out;
  out << "motions:\n";
  for (const std::string& name : motion_names()) out << "  " << name << ": " << motion_description(name) << "\n";
  out << "bodies:\n";
  for (const std::string& name : body_names()) out << "  " << name << ": " << body_description(name) << "\n";
  return out.str();
}

}  // namespace

int generate_command(const std::vector<std::string>& args) {
  const SyntheticSequenceParameters defaults;
  SyntheticSequenceParameters parameters;
  std::string output_directory;
  po::options_description options("Options");
  options.add_options()
      ("help,h", "print this help and exit")
      ("list", "list the built-in motions and body shapes and exit")
      ("motion,m", po::value(&parameters.motion)->default_value(defaults.motion),
       "motion: a built-in name (see --list) or a .motion file")
      ("output,o", po::value(&output_directory), "output directory, created if missing (required)")
      ("frames,n", po::value(&parameters.frames)->default_value(defaults.frames),
       "frames; the motion always spans the whole sequence, so this sets the sampling density")
      ("vertices", po::value(&parameters.target_vertices)->default_value(defaults.target_vertices),
       "target vertex count of the mesh (reached within a few per cent)")
      ("seed", po::value(&parameters.seed)->default_value(defaults.seed),
       "seed of the small random variation of amplitudes, phase, lean and path; 0 = none")
      ("height", po::value(&parameters.height)->default_value(defaults.height, "1.70"),
       "body height in metres (soles to the top of the head, rest pose)")
      ("body,b", po::value(&parameters.body)->default_value(defaults.body),
       "body shape: a built-in name (see --list) or a .body file")
      ("quiet,q", "no summary line on stderr");
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(options).run(), vm);
    po::notify(vm);
  } catch (const po::error& error) {
    throw OptionError(error.what());
  }
  if (vm.count("help")) {
    std::cout << usage_text(options);
    return 0;
  }
  if (vm.count("list")) {
    std::cout << listing();
    return 0;
  }
  if (output_directory.empty()) throw OptionError("generate: no output directory given (-o DIR)");

  const auto start = std::chrono::steady_clock::now();
  const SyntheticSequence sequence(parameters);
  const std::vector<std::string> paths = write_sequence(sequence, output_directory);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!vm.count("quiet"))
    std::fprintf(stderr, "seqsim generate: %s, %s body, %zu frames, %ld vertices, %ld triangles, %.2f m, seed %llu, %.2f s -> %s\n",
                 parameters.motion.c_str(), parameters.body.c_str(), paths.size(),
                 static_cast<long>(sequence.rest_mesh().V.rows()), static_cast<long>(sequence.rest_mesh().F.rows()),
                 parameters.height, static_cast<unsigned long long>(parameters.seed), seconds, output_directory.c_str());
  return 0;
}

}  // namespace seqsim::app
