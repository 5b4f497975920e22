// `seqsim [run]`: options -> RunConfig -> run_sequence -> outputs.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/program_options.hpp>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "command_line.hpp"
#include "commands.hpp"
#include "transition_options.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/io/frame_list.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/output/run_continuation.hpp"
#include "seqsim/output/run_outputs.hpp"
#include "seqsim/pipeline/distributed_run.hpp"
#include "seqsim/pipeline/run.hpp"
#include "seqsim/version.hpp"

namespace po = boost::program_options;

namespace seqsim::app {
namespace {

/// Option ranges: more threads than any machine has cores, or more frames in flight than any
/// memory holds, is a typo, and TBB would try to honour it.
constexpr int max_threads = 1024;
constexpr int max_frames_in_flight = 100'000;
constexpr int max_neighbors = 10'000;
/// A dense run's budget for the earlier frames' vectors (RunConfig::dense_vector_memory_bytes).
constexpr double dense_vector_memory_bytes = 512.0 * (1 << 20);

/// What the machine (or the cgroup the process runs in, when it sets a lower limit) can hold,
/// in bytes; 0 when unknown.
double available_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  double bytes = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");
  double limit = 0.0;
  if (cgroup >> limit && limit > 0.0 && (bytes == 0.0 || limit < bytes)) bytes = limit;
  return bytes;
}

/// Refuses, before the first frame, a dense run whose matrices cannot fit in \p limit_bytes.
void check_dense_fits(std::size_t frames, std::size_t descriptors, double limit_bytes) {
  if (limit_bytes <= 0.0 || frames < 2) return;
  const double needed = dense_matrix_bytes(frames, descriptors);
  if (needed <= limit_bytes) return;
  std::ostringstream message;
  message << std::setprecision(3) << frames << " frames x " << descriptors
          << " descriptors: the dense N x N distance matrices need about " << needed / (1 << 30) << " GiB, more than the "
          << limit_bytes / (1 << 30) << " GiB available; use --neighbors K (each frame's K nearest frames, exact, in "
          << "O(N K) memory), fewer descriptors (-d), or --max-memory to set the limit";
  throw OptionError(message.str());
}

/// Leaves out of \p config the frame paths that \p earlier already took (the same file, however
/// named), saying how many, and gives directory-named clips the run's clip of that directory
/// (RunContinuation::takes). \return how many were left out.
std::size_t skip_frames_in_run(const RunContinuation& earlier, RunConfig& config) {
  std::vector<std::string> paths, clips;
  for (std::size_t k = 0; k < config.frame_paths.size(); ++k) {
    std::string clip = config.frame_clips[k];
    if (earlier.takes(config.frame_paths[k], clip)) {
      paths.push_back(config.frame_paths[k]);
      clips.push_back(clip);
    }
  }
  const std::size_t skipped = config.frame_paths.size() - paths.size();
  if (skipped > 0)
    std::fprintf(stderr, "seqsim: %zu of the frames given are already in %s and are skipped\n", skipped,
                 earlier.source.c_str());
  config.frame_paths = std::move(paths);
  config.frame_clips = std::move(clips);
  return skipped;
}

std::atomic<bool> stop_requested{false};
extern "C" void request_stop(int) { stop_requested.store(true); }

std::string usage_text(const po::options_description& options) {
  std::ostringstream out;
  out << "Usage: seqsim [run] FRAME... [options]\n"
         "       seqsim generate --motion NAME -o DIR [options]   (see seqsim generate --help)\n"
         "       seqsim eval|transitions|path|export|plot|view RUN_DIR [options]   (on a finished run;\n"
         "       see seqsim COMMAND --help)\n"
         "       seqsim learn-fusion RUN_DIR... -o WEIGHTS.json   (weights of the fused distance)\n"
         "       seqsim perturb SRC DST [options]   (a 3D-video-like copy of a sequence)\n\n"
         "Computes shape descriptors for every frame of a mesh sequence (OBJ, OFF, PLY; one file\n"
         "per frame) in a streaming pipeline and writes frame-to-frame distance matrices.\n"
         "FRAME is a mesh file, a directory (all mesh files in it) or '-' (paths one per line on\n"
         "standard input, taken in arrival order while the run goes on). Frames are ordered by\n"
         "natural, numeric-aware file name order (2.obj before 10.obj) unless --keep-order.\n"
         "Started by mpirun or srun (a build with MPI), the processes share one run with the same\n"
         "outputs: mpirun -np 4 seqsim FRAMES -o OUT -j 8 (see docs/scaling.md).\n\n"
      << options
      << "\nOutputs in the output directory: frames.csv, <descriptor>.npy (N x N float32\n"
         "distances; with --neighbors K, <descriptor>.neighbors.npy and .neighbor_distances.npy,\n"
         "N x K), <descriptor>.features.npy (N x D), run.json. See docs/output-formats.md.\n"
         "Exit status: 0 success, 1 a frame failed (with --on-error=fail) or no frame could be\n"
         "used, 2 bad options, 130 interrupted (finished frames are still written). A descriptor\n"
         "that could not describe some frames is reported on stderr, exit status 0.\n";
  return out.str();
}

std::string descriptor_listing() {
  std::ostringstream out;
  for (const std::string& name : descriptor_names()) {
    const auto descriptor = make_descriptor(name);
    out << name << ": " << descriptor->summary() << "\n"
        << "  paper: " << descriptor->citation() << "\n"
        << "  metric: " << metric_name(descriptor->default_metric()) << " (default)\n";
    for (const ParameterValue& p : descriptor->parameters())
      out << "  " << name << "." << p.name << " = " << p.default_value << "  (" << p.constraint << ") " << p.doc << "\n";
  }
  return out.str();
}

/// Applies "--metric l1" (all descriptors) or "--metric d2=chi2,shell=l1".
void apply_metrics(const std::vector<std::string>& specs, std::vector<std::shared_ptr<Descriptor>>& descriptors) {
  for (const std::string& spec_list : specs)
    for (const std::string& spec : option_list_items("metric", {spec_list})) {
      const auto eq = spec.find('=');
      if (eq == std::string::npos) {
        const Metric metric = parse_metric(spec);
        for (auto& d : descriptors)
          if (d->uses_metric()) d->set_metric(metric);
        continue;
      }
      const auto probe = make_descriptor(spec.substr(0, eq));
      const std::string name(probe->name());
      if (!probe->uses_metric())
        throw OptionError("--metric " + spec + ": " + name + " combines its components' own distances; it takes no metric");
      const Metric metric = parse_metric(spec.substr(eq + 1));
      // A known descriptor that is not selected is let be, so one option set serves many -d lists.
      for (auto& d : descriptors)
        if (d->name() == name) d->set_metric(metric);
    }
}

/// Applies "--param d2.samples=200000,d1.bins=32" (a list value keeps its commas:
/// "NAME.template=sphere,a.obj,d1.bins=32" is two assignments, see split_assignments()).
void apply_parameters(const std::vector<std::string>& specs, std::vector<std::shared_ptr<Descriptor>>& descriptors) {
  for (const std::string& spec_list : specs)
    for (const std::string& spec : split_assignments(spec_list)) {
      const auto dot = spec.find('.');
      const auto eq = spec.find('=');
      if (dot == std::string::npos || eq == std::string::npos || eq < dot)
        throw OptionError("--param " + spec + ": expected DESCRIPTOR.NAME=VALUE");
      const auto probe = make_descriptor(spec.substr(0, dot));
      const std::string name(probe->name());
      probe->set_parameter(spec.substr(dot + 1, eq - dot - 1), spec.substr(eq + 1));  // rejects bad names and values
      for (auto& d : descriptors)
        if (d->name() == name) d->set_parameter(spec.substr(dot + 1, eq - dot - 1), spec.substr(eq + 1));
    }
}

/// Every family's own options (--template, --dictionary, ...), declared by the families.
struct FamilyOptionValues {
  const DescriptorFamily* family;
  FamilyOption option;
  std::vector<std::string> values;
};

std::vector<FamilyOptionValues> family_options() {
  std::vector<FamilyOptionValues> all;
  for (const DescriptorFamily* family : descriptor_families())
    for (const FamilyOption& option : family->options()) all.push_back({family, option, {}});
  return all;
}

/// Applies the given family options to the selected descriptors of each family, in family order.
void apply_family_options(std::vector<FamilyOptionValues>& options, const std::vector<std::shared_ptr<Descriptor>>& descriptors,
                          const FamilySetup& setup) {
  for (const FamilyOptionValues& entry : options) {
    if (entry.values.empty()) continue;
    std::vector<std::shared_ptr<Descriptor>> selected;
    for (const auto& d : descriptors)
      if (&family_of(std::string(d->name())) == entry.family) selected.push_back(d);
    if (!entry.family->configure(entry.option, entry.values, selected, setup))
      std::fprintf(stderr, "seqsim: --%s ignored: no selected descriptor of the %s family uses it\n",
                   entry.option.name.c_str(), std::string(entry.family->name()).c_str());
  }
}

}  // namespace


int run_command(const std::vector<std::string>& args, int argc, char** argv, const ProcessGroup* group) {
  po::options_description options("Options");
  std::string output_directory, descriptor_list, on_error, up;
  std::vector<std::string> metric_specs, parameter_specs, inputs, clip_specs, clip_manifests;
  std::vector<FamilyOptionValues> family_values = family_options();
  int threads = 0, max_in_flight = 0, neighbors = 0, neighbor_candidates = 0, fill_holes = 0, smoothing = 0;
  double max_memory_gib = 0.0;
  std::uint64_t seed = 1;
  options.add_options()
      ("help,h", "print this help and exit")
      ("version", "print the version and exit")
      ("list-descriptors", "list descriptors with their parameters, defaults and papers, and exit")
      ("output,o", po::value(&output_directory)->default_value("seqsim-out"), "output directory")
      ("descriptors,d", po::value(&descriptor_list)->default_value("all"),
       "comma-separated descriptors to compute, or 'all'")
      ("metric,m", po::value(&metric_specs)->composing(),
       "distance per descriptor, e.g. d2=chi2,shell=l1, or one metric for all: l1, l2, chi2, correlation")
      ("param,p", po::value(&parameter_specs)->composing(),
       "descriptor parameter, e.g. d2.samples=200000 (repeatable; see --list-descriptors); settings for descriptors not selected are ignored")
      ("threads,j", po::value(&threads)->default_value(0),
       "worker threads, 0 = all cores, at most 1024 (results do not depend on it)")
      ("seed", po::value(&seed)->default_value(1), "run seed; every random choice derives from it, the same for every frame")
      ("on-error", po::value(&on_error)->default_value("fail"),
       "a frame that cannot be read: fail = stop there, keep what finished, exit 1; skip = record it and go "
       "on. A descriptor that cannot describe a frame never stops the run: NaN in its matrix row")
      ("clip", po::value(&clip_specs)->multitoken()->composing(),
       "NAME PATTERN: a named clip of the frames matching the quoted glob PATTERN (or a directory); "
       "repeatable, clips in the order given. Without it each frame's clip is its directory")
      ("clips", po::value(&clip_manifests)->composing()->value_name("FILE"),
       "clips listed in a manifest, one 'NAME PATTERN' a line, patterns relative to the manifest's directory "
       "(see sequences/README.md); repeatable. Same as a --clip for each line; --clip clips come after them")
      ("up", po::value(&up)->default_value("y"), "up axis of the frames: x, y or z (for descriptors that need one)")
      ("fill-holes", po::value(&fill_holes)->default_value(0)->value_name("EDGES"),
       "close every hole (boundary loop) of at most EDGES edges with a fan of triangles before any descriptor "
       "sees the frame (3D video; see docs/evaluation.md); 0 = none")
      ("smooth", po::value(&smoothing)->default_value(0)->value_name("N"),
       "N iterations of Taubin lambda|mu smoothing of every frame after --fill-holes (noisy 3D video); 0 = none")
      ("keep-order", "keep frames in the order given instead of natural file-name order")
      ("append", "continue the finished run in --output with these further frames, computing only theirs and the "
       "new rows: the result is that of one run over all the frames in that order. Its settings (descriptors, "
       "metrics, parameters, --seed, --up, --fill-holes, --smooth, --neighbors, --neighbors-approximate) must be the run's; frames it already has are skipped, so "
       "the same command resumes an interrupted run")
      ("neighbors", po::value(&neighbors)->default_value(0)->value_name("K"),
       "K > 0: per descriptor, each frame's K nearest frames (<descriptor>.neighbors.npy and "
       ".neighbor_distances.npy, exact) instead of the dense N x N matrices, in O(N K) memory; transitions are "
       "searched among each frame's K nearest outside its playback band; 0 = dense; at most 10000")
      ("neighbors-approximate", po::value(&neighbor_candidates)->default_value(0)->value_name("C"),
       "with --neighbors K: C >= K, approximate lists: each frame is compared exactly with only its C nearest "
       "earlier frames by a proxy (its vector, or a rotation-invariant spectrum of it, under L2) found in an HNSW graph "
       "(hnswlib), trading recall for time; 0 = exact; at most 10000")
      ("max-memory", po::value(&max_memory_gib)->default_value(0.0)->value_name("GIB"),
       "memory the dense matrices may take, GiB; a dense run that needs more is refused before it starts; "
       "with --neighbors, half of it may hold the descriptor vectors (shared equally among the descriptors), and "
       "later ones are read back from the feature tables when needed; a dense run holds the vectors of its first "
       "frames up to 0.5 GiB or a quarter of it, whichever is less, and reads later ones back (0 = the machine's "
       "memory, or the cgroup's limit when lower)")
      ("max-in-flight", po::value(&max_in_flight)->default_value(0),
       "frames in the pipeline at once, bounding memory; 0 = 2 x threads + 2, at most 100000")
      ("quiet,q", "no progress line (it is shown only on a terminal anyway, and never when CI is set)")
      ("progress", "draw the progress line even where standard error is not a terminal, e.g. under mpirun (whose "
       "processes never see the terminal: rank 0 draws the whole job's)");
  for (FamilyOptionValues& entry : family_values)
    options.add_options()(entry.option.name.c_str(),
                          po::value(&entry.values)->composing()->value_name(entry.option.value_name),
                          entry.option.help.c_str());
  TransitionOptions transition_options;
  options.add_options()("no-transitions", "do not search for motion-graph transitions");
  const po::options_description transition_group = transition_options_description(transition_options);
  po::options_description hidden;
  hidden.add_options()("input", po::value(&inputs)->composing());
  po::positional_options_description positional;
  positional.add("input", -1);
  po::options_description shown;
  shown.add(options).add(transition_group);
  const po::variables_map vm = parse_command_line(args, shown, hidden, positional);
  if (vm.count("help")) {
    std::cout << usage_text(shown);
    return 0;
  }
  if (vm.count("version")) {
    std::cout << "seqsim " << version_string << "\n";
    return 0;
  }
  if (vm.count("list-descriptors")) {
    std::cout << descriptor_listing();
    return 0;
  }
  if (inputs.empty() && clip_specs.empty() && clip_manifests.empty()) throw OptionError("no frames given");
  if (clip_specs.size() % 2 != 0) throw OptionError("--clip takes a name and a pattern: --clip walk 'walk/*.obj'");
  // Manifests are read (and their patterns matched) now, so a bad one leaves an earlier run's outputs.
  std::vector<ManifestClip> manifest_clips;
  for (const std::string& manifest : clip_manifests)
    for (ManifestClip& clip : read_clip_manifest(manifest)) manifest_clips.push_back(std::move(clip));
  if (threads < 0 || threads > max_threads)
    throw OptionError("--threads must be in [0, " + std::to_string(max_threads) + "], not " + std::to_string(threads));
  if (max_in_flight < 0 || max_in_flight > max_frames_in_flight)
    throw OptionError("--max-in-flight must be in [0, " + std::to_string(max_frames_in_flight) + "], not " +
                      std::to_string(max_in_flight));

  if (neighbors < 0 || neighbors > max_neighbors)
    throw OptionError("--neighbors must be in [0, " + std::to_string(max_neighbors) + "], not " + std::to_string(neighbors));
  if (neighbor_candidates != 0 && neighbors == 0) throw OptionError("--neighbors-approximate needs --neighbors K");
  if (neighbor_candidates != 0 && (neighbor_candidates < neighbors || neighbor_candidates > max_neighbors))
    throw OptionError("--neighbors-approximate must be 0 or in [K, " + std::to_string(max_neighbors) + "] (K = " +
                      std::to_string(neighbors) + "), not " + std::to_string(neighbor_candidates));
  if (!(max_memory_gib >= 0.0 && max_memory_gib < 1e9))
    throw OptionError("--max-memory must be in [0, 1e9) GiB, not " + std::to_string(max_memory_gib));

  RunConfig config;
  config.neighbors = neighbors;
  config.neighbor_candidates = neighbor_candidates;
  config.threads = threads;
  config.seed = seed;
  config.max_frames_in_flight = max_in_flight;
  if (on_error == "fail") config.on_error = OnError::Fail;
  else if (on_error == "skip") config.on_error = OnError::Skip;
  else throw OptionError("--on-error must be fail or skip, not '" + on_error + "'");
  if (up != "x" && up != "y" && up != "z") throw OptionError("--up must be x, y or z, not '" + up + "'");
  config.up_axis = parse_axis(up);
  config.repair.max_hole_edges = fill_holes;
  config.repair.smoothing_iterations = smoothing;
  validate(config.repair, "--fill-holes", "--smooth");
  const std::vector<std::string> names =
      descriptor_list == "all" ? descriptor_names() : option_list_items("descriptors", {descriptor_list});
  for (const std::string& name : names) {
    std::shared_ptr<Descriptor> descriptor = make_descriptor(name);
    for (const auto& chosen : config.descriptors)
      if (chosen->name() == descriptor->name()) throw OptionError("descriptor " + name + " given twice");
    config.descriptors.push_back(std::move(descriptor));
  }
  apply_metrics(metric_specs, config.descriptors);
  // Family options that set parameters go before --param (NAME.x=... still sets one
  // descriptor's own), the others after it, on the final parameters (see FamilyOption).
  std::vector<FamilyOptionValues> before_parameters, after_parameters;
  for (const FamilyOptionValues& entry : family_values)
    (entry.option.sets_parameters ? before_parameters : after_parameters).push_back(entry);
  std::vector<std::function<void(const FrameContext&)>> frame_hooks;
  FamilySetup setup;
  setup.threads = threads;
  setup.output_directory = output_directory;
  setup.add_frame_hook = [&frame_hooks](std::function<void(const FrameContext&)> hook) {
    frame_hooks.push_back(std::move(hook));
  };
  apply_family_options(before_parameters, config.descriptors, setup);
  apply_parameters(parameter_specs, config.descriptors);
  apply_family_options(after_parameters, config.descriptors, setup);
  if (!frame_hooks.empty())
    config.frame_hook = [frame_hooks](const FrameContext& frame) {
      for (const auto& hook : frame_hooks) hook(frame);
    };

  // Everything that can be checked without a frame is checked before the first one is read.
  if (!vm.count("no-transitions")) check_transition_options(transition_options, config.descriptors);
  std::string neighbor_transition_name;
  if (!vm.count("no-transitions") && neighbors > 0) {
    // With neighbour lists the run collects the transition candidates as it goes, for one descriptor.
    std::vector<std::string> names;
    for (const auto& d : config.descriptors) names.emplace_back(d->name());
    const auto chosen = transition_descriptors(transition_options, names);
    if (chosen.size() != 1)
      throw OptionError("--neighbors: transitions are searched with one descriptor, and --transition-descriptor names " +
                        std::to_string(chosen.size()) + "; name one, or add --no-transitions");
    neighbor_transition_name = chosen.front().name;
    config.transition_descriptor =
        static_cast<int>(std::find(names.begin(), names.end(), neighbor_transition_name) - names.begin());
    config.transition_min_gap_frames = transition_options.parameters.min_gap_frames();
  }

  RunProvenance provenance;
  provenance.keep_order = vm.count("keep-order") > 0;
  for (int k = 0; k < argc; ++k) provenance.command_line += (k ? " " : "") + std::string(argv[k]);
  const bool from_stdin = inputs.size() == 1 && inputs.front() == "-" && clip_specs.empty() && clip_manifests.empty();
  if (from_stdin) {
    config.path_stream = &std::cin;
    provenance.frame_source = "stdin";
  } else {
    for (const auto& input : inputs)
      if (input == "-") throw OptionError("'-' (paths on standard input) cannot be combined with other inputs");
    if (!inputs.empty()) config.frame_paths = collect_frame_paths(inputs, provenance.keep_order);
    config.frame_clips.resize(config.frame_paths.size());
    std::transform(config.frame_paths.begin(), config.frame_paths.end(), config.frame_clips.begin(), default_clip_name);
    for (const ManifestClip& clip : manifest_clips) {
      config.frame_paths.insert(config.frame_paths.end(), clip.frames.begin(), clip.frames.end());
      config.frame_clips.insert(config.frame_clips.end(), clip.frames.size(), clip.name);
    }
    for (std::size_t k = 0; k + 1 < clip_specs.size(); k += 2) {
      for (const std::string& path : expand_clip_pattern(clip_specs[k + 1])) {
        config.frame_paths.push_back(path);
        config.frame_clips.push_back(clip_specs[k]);
      }
    }
    provenance.frame_source = "arguments";
  }
  const bool append = vm.count("append") > 0;
  // Under mpirun the processes share the run; rank 0 alone reads standard input and writes.
  const bool shared = group != nullptr && group->size() > 1;
  const bool writes = !shared || group->rank() == 0;
  if (shared && append) throw OptionError("--append is not available under MPI: continue the run with one process");
  std::shared_ptr<RunContinuation> earlier;
  std::size_t earlier_rows = 0, earlier_frames = 0;
  if (append) {
    earlier = read_run_continuation(output_directory, config);
    for (const FrameRecord& frame : earlier->frames) earlier_rows += frame.matrix_row >= 0;
    if (!from_stdin) {
      skip_frames_in_run(*earlier, config);
      if (config.frame_paths.empty()) {
        std::fprintf(stderr, "seqsim: every frame given is already in %s; nothing to add\n", output_directory.c_str());
        return 0;
      }
    }
    earlier_frames = earlier->frames.size();
    config.continuation = earlier;
  }
  double memory_limit = max_memory_gib > 0.0 ? max_memory_gib * (1 << 30) : available_memory_bytes();
  // Rank 0's machine holds the matrices: its limit is every process's, so that all decide alike.
  if (shared) memory_limit = std::stod(group->broadcast(std::to_string(memory_limit)));
  if (neighbors == 0 && !from_stdin)
    check_dense_fits(earlier_rows + config.frame_paths.size(), config.descriptors.size(), memory_limit);
  // Streamed paths: the count is not known before the run, which stops at the limit instead.
  if (neighbors == 0 && from_stdin) config.dense_memory_limit_bytes = memory_limit;
  if (writes)
    if (const std::size_t removed = prepare_output_directory(output_directory, append); removed > 0)
      std::fprintf(stderr, "seqsim: removed the outputs of an earlier run in %s (%zu files)\n",
                   output_directory.c_str(), removed);
  config.show_progress = writes && !vm.count("quiet") && (vm.count("progress") || show_progress(false));
  config.stop_requested = &stop_requested;
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);

  // The feature tables are written while the run goes, not held in memory until the end.
  std::vector<std::string> descriptor_names_in_order;
  for (const auto& d : config.descriptors) descriptor_names_in_order.emplace_back(d->name());
  std::optional<FeatureTableFiles> feature_tables;
  if (writes) {
    feature_tables.emplace(output_directory, descriptor_names_in_order);
    if (earlier)
      for (std::size_t d = 0; d < earlier->vectors.size(); ++d)
        for (const Eigen::VectorXd& vector : earlier->vectors[d]) feature_tables->add_row(d, vector);
    config.feature_rows = [&feature_tables](std::size_t d, const Eigen::VectorXd& vector) {
      feature_tables->add_row(d, vector);
    };
    // Past a budget the earlier frames' vectors are read back from the tables when needed.
    // Neighbour lists need only O(N K) memory, so the vectors are what grows: half the memory
    // limit. Dense matrices grow as N^2 themselves, and the vectors (1.6 MB a frame for the
    // default descriptors as float32) would grow beside them: a fixed 512 MiB, or a quarter
    // of the limit when that is less.
    config.read_feature_row = [&feature_tables](std::size_t d, std::size_t row, float* values) {
      feature_tables->read_row(d, row, values);
    };
    if (neighbors > 0) config.neighbor_vector_memory_bytes = memory_limit / 2.0;
    else
      config.dense_vector_memory_bytes =
          memory_limit > 0.0 ? std::min(dense_vector_memory_bytes, memory_limit / 4.0) : dense_vector_memory_bytes;
  }

  const RunResult result = shared ? run_sequence_distributed(config, *group) : run_sequence(config);
  if (!writes) return 0;  // rank 0 writes the outputs and reports
  // Every file is completed beside the directory's own before any replaces one, so that a
  // failure (a full disk) leaves an earlier run that --append continues as it was.
  feature_tables->finish();
  StagingDirectory staging(output_directory);
  write_run_tables(staging.path(), result);
  std::string transition_summary;
  std::vector<std::string> clips;  // of the matrix rows
  std::vector<int> frames;
  for (const FrameRecord& frame : result.frames)
    if (frame.matrix_row >= 0) clips.push_back(frame.clip), frames.push_back(static_cast<int>(frame.frame_in_clip));
  if (!vm.count("no-transitions") && clips.size() >= 2) {
    const ClipLayout layout = ClipLayout::from_rows(clips, frames);
    transition_summary =
        neighbors > 0
            ? find_and_write_neighbor_transitions(
                  staging.path(), neighbor_transition_name,
                  *config.descriptors[static_cast<std::size_t>(config.transition_descriptor)], result, layout,
                  transition_options)
            : find_and_write_transitions(staging.path(), result.descriptor_names, result.distances, layout,
                                         transition_options);
  }
  // Then the renames: a continued run's directory is without run.json from the first to the last.
  if (append) remove_derived_outputs(output_directory);
  feature_tables->commit();
  staging.move_into_place();
  write_run_json(output_directory, config, result, provenance);

  std::size_t ok = 0;
  for (const auto& frame : result.frames) ok += frame.status == FrameStatus::Ok;
  if (!vm.count("quiet"))
    std::fprintf(stderr, "seqsim: %zu frames, %zu failed, %zu descriptors, %.2f s -> %s\n", result.frames.size(),
                 result.failed_frames, result.descriptor_names.size(), result.wall_seconds,
                 output_directory.c_str());
  if (earlier && result.frames_already_in_run > 0)  // said as for frames given as arguments
    std::fprintf(stderr, "seqsim: %zu of the frames streamed are already in %s and were skipped\n",
                 result.frames_already_in_run, output_directory.c_str());
  if (!vm.count("quiet") && earlier)
    std::fprintf(stderr, "seqsim: %zu frames added to the %zu of the earlier run\n",
                 result.frames.size() - earlier_frames, earlier_frames);
  if (!vm.count("quiet") && !transition_summary.empty()) std::fprintf(stderr, "seqsim: %s\n", transition_summary.c_str());
  for (const auto& frame : result.frames)
    if (frame.status != FrameStatus::Ok && frame.index >= earlier_frames)
      std::fprintf(stderr, "seqsim: frame %zu failed: %s\n", frame.index, frame.message.c_str());
  // Descriptors that could not describe some frames: one line each, with the first reason.
  for (std::size_t d = 0; d < result.descriptor_names.size(); ++d) {
    if (result.descriptor_failed_frames[d] == 0) continue;
    const FrameRecord* first = nullptr;
    const DescriptorFailure* why = nullptr;
    for (const FrameRecord& frame : result.frames)
      for (const DescriptorFailure& failure : frame.descriptor_failures)
        if (!why && failure.descriptor == d) first = &frame, why = &failure;
    std::fprintf(stderr,
                 "seqsim: %s could not describe %zu of %zu frames (NaN in its matrix rows); first, frame %zu (%s): %s\n",
                 result.descriptor_names[d].c_str(), result.descriptor_failed_frames[d], ok, first->index,
                 first->path.c_str(), why->message.c_str());
  }
  if (result.interrupted) {
    std::fprintf(stderr, "seqsim: interrupted; the %zu finished frames were written\n", ok);
    return 130;
  }
  if (result.stopped_on_memory) {
    std::fprintf(stderr,
                 "seqsim: stopped after %zu frames: the dense matrices of one more would not fit in the %.3g GiB "
                 "available; the frames before were written. Use --neighbors K for longer inputs (or --max-memory)\n",
                 ok, memory_limit / (1 << 30));
    return 1;
  }
  if (result.stopped_on_error) return 1;
  if (ok == 0) {
    std::fprintf(stderr, "seqsim: no frame could be used\n");
    return 1;
  }
  return 0;
}

}  // namespace seqsim::app
