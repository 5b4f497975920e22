// `seqsim transitions OUTDIR` (search again with other settings) and `seqsim path OUTDIR`
// (playlists for animation synthesis), both on a finished run directory.

#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command_line.hpp"
#include "commands.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/evaluation/rigid_registration.hpp"
#include "seqsim/io/atomic_file.hpp"
#include "seqsim/io/csv_table.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/io/obj_writer.hpp"
#include "seqsim/output/run_outputs.hpp"
#include "animation_export.hpp"
#include "transition_options.hpp"

namespace po = boost::program_options;

namespace seqsim::app {
namespace {

/// A playlist is held in memory and written as CSV and JSON: ten million frames (over four days
/// at 25 fps) is more than any use and still fits.
constexpr int max_walk_frames = 10'000'000;

/// Settings of the transitions.json a run left, so `path` uses the graph the user saw. A file
/// that is present but malformed is an error naming it, never a silent fallback to defaults.
void load_saved_parameters(const std::string& directory, TransitionOptions& options) {
  const std::string path = (std::filesystem::path(directory) / "transitions.json").string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return;
  const nlohmann::json saved = nlohmann::json::parse(in, nullptr, false);
  if (saved.is_discarded() || !saved.is_object()) throw InputError(path, 0, "not valid JSON (an object expected)");
  if (!saved.contains("parameters")) return;
  const nlohmann::json& p = saved["parameters"];
  if (!p.is_object()) throw InputError(path, 0, "\"parameters\" is not an object");
  const auto number = [&](const char* key, double& field) {
    if (!p.contains(key)) return;
    if (!p[key].is_number()) throw InputError(path, 0, std::string("parameters.") + key + " is not a number");
    field = p[key].get<double>();
  };
  TransitionParameters& t = options.parameters;
  number("fps", t.fps);
  number("window_seconds", t.window_seconds);
  number("min_gap_seconds", t.min_gap_seconds);
  number("threshold", t.threshold);
  number("threshold_factor", t.threshold_factor);
  const auto frame_count = [&](const char* key, int& field, int most, const std::string& range) {
    if (!p.contains(key)) return;
    const nlohmann::json& frames = p[key];
    if (!frames.is_number_integer() || frames.get<long long>() < 0 || frames.get<long long>() > most)
      throw InputError(path, 0, std::string("parameters.") + key + " is not a frame count in " + range);
    field = frames.get<int>();
  };
  frame_count("neighbourhood_frames", t.neighbourhood_frames, 1'000'000'000, "[0, 1e9]");
  frame_count("refine_frames", t.refine_frames, TransitionParameters::max_refine_frames,
              "[0, " + std::to_string(TransitionParameters::max_refine_frames) + "]");
  try {
    validate(t);
  } catch (const OptionError& error) {
    throw InputError(path, 0, std::string("saved parameters: ") + error.what());
  }
  const nlohmann::json descriptors = saved.value("descriptors", nlohmann::json::array());
  if (!descriptors.is_array()) throw InputError(path, 0, "\"descriptors\" is not an array");
  std::string spec;
  for (const auto& d : descriptors) {
    if (!d.is_object() || !d.contains("name") || !d["name"].is_string() ||
        (d.contains("weight") && !d["weight"].is_number()))
      throw InputError(path, 0, "a \"descriptors\" entry needs a \"name\" string and a numeric \"weight\"");
    spec += (spec.empty() ? "" : ",") + d["name"].get<std::string>() + ":" + std::to_string(d.value("weight", 1.0));
  }
  if (!spec.empty()) options.descriptors = spec;
}

/// Playlist rows as CSV and JSON; \p placements (floor alignment) and \p centroids (when the
/// frames were exported) may be empty.
void write_playlist(const std::string& base, const std::vector<PlaylistEntry>& playlist, const RunDirectory& run,
                    const std::string& alignment, Axis up, const std::vector<PlaylistPlacement>& placements,
                    const std::vector<Eigen::Vector3d>& centroids) {
  const ClipLayout& layout = run.layout;
  auto clip_of = [&](int row) { return layout.clip_names[static_cast<std::size_t>(layout.clip_of_row[static_cast<std::size_t>(row)])]; };
  auto placement_json = [](const FloorTransform& place) {
    const Eigen::Matrix4d m = place.matrix();
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
    return nlohmann::json{{"yaw_degrees", place.yaw * 180.0 / M_PI},
                          {"shift", {place.shift.x(), place.shift.y(), place.shift.z()}},
                          {"matrix", rows}};
  };
  std::ostringstream csv;
  csv << std::setprecision(9);
  csv << "output_frame,clip,frame,row,via_transition,blend_from_clip,blend_from_frame,blend_weight,path,"
         "yaw_degrees,shift_x,shift_y,shift_z\n";
  nlohmann::json entries = nlohmann::json::array();
  for (std::size_t k = 0; k < playlist.size(); ++k) {
    const PlaylistEntry& e = playlist[k];
    const bool blends = e.blend_from_row >= 0;
    FloorTransform place;
    place.up = up;
    if (!placements.empty()) place = placements[k].placement;
    csv << k << "," << csv_field(clip_of(e.row)) << "," << layout.frame_of_row[static_cast<std::size_t>(e.row)] << "," << e.row
        << "," << (e.via_transition ? 1 : 0) << "," << (blends ? csv_field(clip_of(e.blend_from_row)) : "") << ","
        << (blends ? std::to_string(layout.frame_of_row[static_cast<std::size_t>(e.blend_from_row)]) : "") << ","
        << e.blend_weight << "," << csv_field(run.row_paths[static_cast<std::size_t>(e.row)]) << ","
        << place.yaw * 180.0 / M_PI << "," << place.shift.x() << "," << place.shift.y() << "," << place.shift.z() << "\n";
    nlohmann::json entry = {{"output_frame", k},
                            {"clip", clip_of(e.row)},
                            {"frame", layout.frame_of_row[static_cast<std::size_t>(e.row)]},
                            {"row", e.row},
                            {"via_transition", e.via_transition},
                            {"blend_weight", e.blend_weight},
                            {"path", run.row_paths[static_cast<std::size_t>(e.row)]}};
    if (blends) {
      entry["blend_from_clip"] = clip_of(e.blend_from_row);
      entry["blend_from_frame"] = layout.frame_of_row[static_cast<std::size_t>(e.blend_from_row)];
    }
    if (!placements.empty()) {
      entry["placement"] = placement_json(placements[k].placement);
      if (blends) entry["blend_from_placement"] = placement_json(placements[k].blend_placement);
    }
    if (!centroids.empty()) entry["centroid"] = {centroids[k].x(), centroids[k].y(), centroids[k].z()};
    entries.push_back(entry);
  }
  write_file_atomically(base + ".csv", csv.str());
  write_file_atomically(base + ".json",
                        nlohmann::json{{"alignment", alignment}, {"up", axis_name(up)}, {"frames", entries}}.dump(2) + "\n");
}

/// The row of \p reference, which must be a frame of the pruned motion graph.
int graph_row(const std::string& reference, const RunDirectory& run, const MotionGraph& graph) {
  const int row = parse_frame_reference(reference, run.layout);
  if (!graph.kept[static_cast<std::size_t>(row)])
    throw Error("frame " + reference + " is not in the motion graph: pruning to its largest strongly connected " +
                "component kept " + std::to_string(graph.node_count()) + " of " + std::to_string(graph.rows) +
                " frames (see transitions.json; a looser --transition-factor in `seqsim transitions` keeps more)");
  return row;
}

}  // namespace

int transitions_command(const std::vector<std::string>& args) {
  TransitionOptions options;
  po::options_description general("Options");
  general.add_options()("help,h", "print this help and exit")("quiet,q", "no summary line");
  general.add(transition_options_description(options));
  std::string directory;
  const auto vm = parse_with_directory(args, general, directory);
  if (vm.count("help")) {
    std::cout << "Usage: seqsim transitions RUN_DIR [options]\n\n"
                 "Searches a finished run's distance matrices again for motion-graph transitions and\n"
                 "rewrites RUN_DIR/transitions.json, transitions.csv and motion_graph.dot. A --neighbors\n"
                 "run is searched among the transition candidates it kept (its playback band), with\n"
                 "distances from its feature tables.\n\n"
              << general;
    return 0;
  }
  if (directory.empty()) throw OptionError("no run directory given");
  const RunDirectory run = read_run_directory(directory);
  const std::string summary = find_and_write_run_directory_transitions(run, options);
  if (!vm.count("quiet")) std::fprintf(stderr, "seqsim: %s\n", summary.c_str());
  return 0;
}

int path_command(const std::vector<std::string>& args) {
  std::string from, to, start, name = "playlist", obj_directory, export_path, alignment_name = "floor", up_name;
  double fps = 0.0;
  int walk = 0;
  double penalty = -1.0;
  std::uint64_t seed = 1;
  po::options_description general("Options");
  general.add_options()
      ("help,h", "print this help and exit")
      ("from", po::value(&from), "CLIP:FRAME (or FRAME for a one-clip run) where the cheapest path starts")
      ("to", po::value(&to), "CLIP:FRAME where it ends")
      ("walk", po::value(&walk), "instead: a random walk of this many frames (1 to 10000000) that avoids repeating itself")
      ("start", po::value(&start), "first frame of the walk (default: the first frame in the graph)")
      ("seed", po::value(&seed)->default_value(1), "seed of the walk")
      ("penalty", po::value(&penalty)->default_value(-1.0, "auto"),
       "cost added per transition so paths do not hop needlessly; auto = the transition threshold")
      ("name", po::value(&name)->default_value(name), "playlist file names in RUN_DIR: NAME.csv and NAME.json")
      ("export", po::value(&export_path),
       "also write the playlist's frames: FILE.pc2 or FILE.mdd (a point cache, with FILE.obj as its base mesh), "
       "FILE.glb (glTF 2.0), or a directory of OBJ files (any other name)")
      ("write-obj", po::value(&obj_directory), "the same as --export DIR: an OBJ sequence in this directory")
      ("align", po::value(&alignment_name)->default_value(alignment_name),
       "placing exported frames: floor (turn about the up axis and move along the floor so each clip continues "
       "where the last one stood, accumulated along the playlist), rigid (frames where captured, the outgoing "
       "frame of a blend fitted rigidly), none")
      ("no-blend", "with --export: copy frames instead of cross-fading after transitions")
      ("fps", po::value(&fps), "frame rate of the exported animation (default: the run's transition --fps)")
      ("up", po::value(&up_name), "up axis x, y or z for --align floor and glTF (default: the run's --up, else y)")
      ("quiet,q", "no summary line");
  std::string directory;
  const auto vm = parse_with_directory(args, general, directory);
  if (vm.count("help")) {
    std::cout << "Usage: seqsim path RUN_DIR --from CLIP:FRAME --to CLIP:FRAME [options]\n"
                 "       seqsim path RUN_DIR --walk FRAMES [--start CLIP:FRAME] [options]\n\n"
                 "Plays a finished run's motion graph (with the transition settings saved in\n"
                 "RUN_DIR/transitions.json): the cheapest frame sequence between two frames, or a\n"
                 "random walk. Writes RUN_DIR/NAME.csv and NAME.json (output frame -> clip, frame,\n"
                 "via_transition, blend weight, placement) and, with --export, the frames as an\n"
                 "animation (PC2, MDD, glTF or OBJ files), each clip turned and moved along the floor\n"
                 "so that it continues where the last one stood. See docs/transitions.md.\n\n"
              << general;
    return 0;
  }
  if (directory.empty()) throw OptionError("no run directory given");
  if ((walk > 0) == (!from.empty() || !to.empty()))
    throw OptionError("give either --from and --to, or --walk");
  if (walk == 0 && (from.empty() || to.empty())) throw OptionError("--from and --to go together");
  if (walk < 0 || walk > max_walk_frames)
    throw OptionError("--walk must be in [1, " + std::to_string(max_walk_frames) + "] frames");
  if (!obj_directory.empty() && !export_path.empty()) throw OptionError("give --export or --write-obj, not both");
  if (!obj_directory.empty()) export_path = obj_directory;
  const PlaylistAlignment alignment = parse_alignment(alignment_name);
  if (vm.count("fps") && !(fps > 0.0 && fps <= TransitionParameters::max_fps))
    throw OptionError("--fps must be in (0, " + std::to_string(static_cast<int>(TransitionParameters::max_fps)) + "]");
  const std::optional<Axis> up_option = up_name.empty() ? std::nullopt : std::optional<Axis>(parse_axis(up_name));
  const RunDirectory run = read_run_directory(directory);
  const Axis up = up_option.value_or(run.up.value_or(Axis::Y));
  TransitionOptions options;
  load_saved_parameters(directory, options);
  if (!vm.count("fps")) fps = options.parameters.fps;
  std::string driver;
  const RunTransitions t = run_directory_transitions(run, options, &driver);
  std::vector<PlaylistEntry> playlist;
  if (walk > 0) {
    int first = -1;
    if (!start.empty()) first = graph_row(start, run, t.graph);
    else
      for (int row = 0; row < run.layout.rows() && first < 0; ++row)
        if (t.graph.kept[static_cast<std::size_t>(row)]) first = row;
    if (first < 0) throw Error("the motion graph is empty: no transitions form a loop (try a looser --transition-factor)");
    playlist = random_walk_playlist(t.graph, first, walk, seed);
    assign_blend_weights(playlist, t.graph, run.layout);
  } else {
    const double hop = penalty >= 0.0 ? penalty : t.search.threshold;
    playlist = shortest_playlist(t.graph, run.layout, t.search.playback, graph_row(from, run, t.graph),
                                 graph_row(to, run, t.graph), hop);
  }
  std::vector<PlaylistPlacement> placements;
  if (alignment == PlaylistAlignment::floor) {
    std::map<std::pair<int, int>, FloorTransform> fitted;  // a walk takes the same transitions again and again
    placements = accumulate_floor_placements(playlist, t.graph, up, [&](const Transition& transition) {
      const auto key = std::make_pair(transition.from, transition.to);
      auto it = fitted.find(key);
      if (it == fitted.end()) it = fitted.emplace(key, align_transition_on_floor(run, transition, up)).first;
      return it->second;
    });
  }
  // The playlist first: it stands without the frames, and stays when an export fails.
  const std::string base = (std::filesystem::path(directory) / name).string();
  write_playlist(base, playlist, run, alignment_name, up, placements, {});
  if (!export_path.empty()) {
    const auto writer = open_animation(export_path, playlist.size(), {fps, up});
    const std::vector<Eigen::Vector3d> centroids = write_playlist_frames(
        *writer, playlist, placements, run, alignment, !vm.count("no-blend"), show_progress(vm.count("quiet") > 0));
    write_playlist(base, playlist, run, alignment_name, up, placements, centroids);
  }
  std::size_t hops = 0;
  for (const auto& e : playlist) hops += e.via_transition;
  if (!vm.count("quiet"))
    std::fprintf(stderr, "seqsim: playlist of %zu frames with %zu transitions -> %s.csv\n", playlist.size(), hops,
                 base.c_str());
  return 0;
}

}  // namespace seqsim::app
