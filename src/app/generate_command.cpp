// `seqsim generate`: options -> SyntheticSequenceParameters -> SyntheticSequence -> OBJ frames.

#include <boost/program_options.hpp>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

#include "commands.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/parameters.hpp"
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

/// `--clips C`: C sequences, one per clip directory, motions cycling and seeds counting up.
int generate_library(SyntheticSequenceParameters parameters, bool every_motion, int clips,
                     const std::string& directory, bool quiet) {
  const std::vector<std::string> motions =
      every_motion ? motion_names() : split_commas(parameters.motion);
  if (motions.empty()) throw OptionError("generate: --motion names no motion");
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t first_seed = parameters.seed;
  std::size_t frames = 0;
  long vertices = 0;
  std::set<std::string> written;
  for (int k = 0; k < clips; ++k) {
    parameters.motion = motions[static_cast<std::size_t>(k) % motions.size()];
    parameters.seed = first_seed == 0 ? 0 : first_seed + static_cast<std::uint64_t>(k);
    const SyntheticSequence sequence(parameters);
    char number[16];
    std::snprintf(number, sizeof number, "%04d", k);
    // A file motion's clip is named after its file.
    const std::string motion_name = std::filesystem::path(parameters.motion).stem().string();
    const std::string clip = number + ("-" + motion_name);
    frames += write_sequence(sequence, (std::filesystem::path(directory) / clip).string()).size();
    written.insert(clip);
    vertices = static_cast<long>(sequence.rest_mesh().V.rows());
  }
  // Clips of an earlier, longer or other library in DIR (NNNN-NAME folders of frame files only)
  // are removed, so that the directory holds exactly this library, as a sequence's does.
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(directory, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::size_t digits = 0;
    while (digits < name.size() && std::isdigit(static_cast<unsigned char>(name[digits]))) ++digits;
    if (!it->is_directory() || digits < 4 || digits + 1 >= name.size() || name[digits] != '-' || written.count(name)) continue;
    bool frames_only = true;
    for (fs::directory_iterator f(it->path(), ec), fend; !ec && f != fend; f.increment(ec)) {
      const std::string file = f->path().filename().string();
      frames_only = frames_only && f->is_regular_file() && file.rfind("frame_", 0) == 0 && f->path().extension() == ".obj";
    }
    if (frames_only && !ec) stale.push_back(it->path());
  }
  for (const fs::path& clip : stale) fs::remove_all(clip, ec);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!quiet && !stale.empty())
    std::fprintf(stderr, "seqsim generate: removed %zu clips of an earlier library in %s\n", stale.size(), directory.c_str());
  if (!quiet)
    std::fprintf(stderr, "seqsim generate: %d clips (%zu motions), %zu frames, %ld vertices, %.2f s -> %s\n", clips,
                 motions.size(), frames, vertices, seconds, directory.c_str());
  return 0;
}

}  // namespace

int generate_command(const std::vector<std::string>& args) {
  const SyntheticSequenceParameters defaults;
  SyntheticSequenceParameters parameters;
  std::string output_directory;
  int clips = 0;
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
      ("clips", po::value(&clips)->default_value(0)->value_name("C"),
       "a motion library instead of one sequence: C clips of --frames frames each, DIR/NNNN-MOTION/frame_*.obj, "
       "clip k with motion k of --motion (a comma-separated list; default every built-in motion), cycling, and seed "
       "--seed + k, so clips of one motion vary; run it as seqsim DIR/* (each clip a directory). At most 100000")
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

  if (clips < 0 || clips > 100000) throw OptionError("generate: --clips must be in [0, 100000], not " + std::to_string(clips));
  if (clips > 0) return generate_library(parameters, vm["motion"].defaulted(), clips, output_directory, vm.count("quiet") > 0);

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
