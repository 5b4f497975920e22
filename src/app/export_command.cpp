// `seqsim export RUN_DIR -o FILE`: a finished run's own frames as an animation file (point
// cache, glTF or OBJ sequence), for viewing a capture in an animation package.

#include <boost/program_options.hpp>
#include <charconv>
#include <limits>
#include <optional>
#include <cstdio>
#include <iostream>

#include "animation_export.hpp"
#include "command_line.hpp"
#include "commands.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/transitions/transition_search.hpp"

namespace po = boost::program_options;

namespace seqsim::app {
namespace {

bool parse_int(const std::string& text, int& value) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && ec == std::errc() && ptr == text.data() + text.size();
}

/// The rows \p spec names, in playback order: "" (every clip, one after the other), "CLIP",
/// "CLIP:A-B" or, for a run of one clip, "A-B" (frame numbers within the clip, inclusive).
std::vector<int> selected_rows(const std::string& spec, const ClipLayout& layout) {
  std::vector<int> rows;
  if (spec.empty()) {
    for (const auto& clip : layout.rows_of_clip) rows.insert(rows.end(), clip.begin(), clip.end());
    return rows;
  }
  const auto colon = spec.rfind(':');
  std::string clip = colon == std::string::npos ? spec : spec.substr(0, colon);
  std::string range = colon == std::string::npos ? "" : spec.substr(colon + 1);
  auto clip_index = [&](const std::string& name) {
    for (std::size_t c = 0; c < layout.clip_names.size(); ++c)
      if (layout.clip_names[c] == name) return static_cast<int>(c);
    return -1;
  };
  if (colon == std::string::npos && clip_index(clip) < 0 && layout.clip_names.size() == 1) {
    range = spec;
    clip = layout.clip_names.front();
  }
  const int c = clip_index(clip);
  if (c < 0) throw OptionError("--frames '" + spec + "': the run has no clip named '" + clip + "'");
  int first = std::numeric_limits<int>::min(), last = std::numeric_limits<int>::max();
  if (!range.empty()) {
    const auto dash = range.find('-', 1);
    const std::string a = range.substr(0, dash), b = dash == std::string::npos ? a : range.substr(dash + 1);
    if (!parse_int(a, first) || !parse_int(b, last) || first > last)
      throw OptionError("--frames '" + spec + "': expected CLIP, CLIP:FIRST-LAST or FIRST-LAST (frame numbers, FIRST <= LAST)");
  }
  for (int row : layout.rows_of_clip[static_cast<std::size_t>(c)]) {
    const int frame = layout.frame_of_row[static_cast<std::size_t>(row)];
    if (frame >= first && frame <= last) rows.push_back(row);
  }
  if (rows.empty()) throw OptionError("--frames '" + spec + "': no frame of the run lies in that range");
  return rows;
}

}  // namespace

int export_command(const std::vector<std::string>& args) {
  std::string output, frames, up_name;
  double fps = 25.0;
  po::options_description general("Options");
  general.add_options()
      ("help,h", "print this help and exit")
      ("output,o", po::value(&output),
       "FILE.pc2 or FILE.mdd (a point cache, with FILE.obj as its base mesh), FILE.glb (glTF 2.0), "
       "or a directory of OBJ files (any other name) (required)")
      ("frames", po::value(&frames), "CLIP, CLIP:FIRST-LAST, or FIRST-LAST for a one-clip run (default: every frame, clip by clip)")
      ("fps", po::value(&fps)->default_value(fps), "frame rate of the animation")
      ("up", po::value(&up_name), "up axis x, y or z of the frames, for glTF (+Y up) (default: the run's --up, else y)")
      ("quiet,q", "no summary line");
  std::string directory;
  const auto vm = parse_with_directory(args, general, directory);
  if (vm.count("help")) {
    std::cout << "Usage: seqsim export RUN_DIR -o FILE [options]\n\n"
                 "Writes a finished run's frames (as read, where they were captured) as one animation\n"
                 "file that animation software opens; the format follows FILE's extension.\n"
                 "Point caches need one vertex count in every frame. See docs/transitions.md, \"Export\".\n\n"
              << general;
    return 0;
  }
  if (directory.empty()) throw OptionError("no run directory given");
  if (output.empty()) throw OptionError("-o FILE is required");
  if (!(fps > 0.0 && fps <= TransitionParameters::max_fps))
    throw OptionError("--fps must be in (0, " + std::to_string(static_cast<int>(TransitionParameters::max_fps)) + "]");
  const std::optional<Axis> up_option = up_name.empty() ? std::nullopt : std::optional<Axis>(parse_axis(up_name));
  const RunDirectory run = read_run_directory(directory, false);
  std::vector<PlaylistEntry> playlist;
  for (int row : selected_rows(frames, run.layout)) playlist.push_back({row, false, -1, 1.0});
  const Axis up = up_option.value_or(run.up.value_or(Axis::Y));
  const auto writer = open_animation(output, playlist.size(), {fps, up});
  write_playlist_frames(*writer, playlist, {}, run, PlaylistAlignment::none, false, show_progress(vm.count("quiet") > 0));
  if (!vm.count("quiet"))
    std::fprintf(stderr, "seqsim: %zu frames -> %s (%s)\n", playlist.size(), output.c_str(),
                 animation_format_name(animation_format_of(output)).c_str());
  return 0;
}

}  // namespace seqsim::app
