#include "seqsim/io/frame_list.hpp"

#include <glob.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "seqsim/core/error.hpp"
#include "seqsim/io/mesh_reader.hpp"

namespace seqsim {

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t i_end = i, j_end = j;
      while (i_end < a.size() && digit(a[i_end])) ++i_end;
      while (j_end < b.size() && digit(b[j_end])) ++j_end;
      // Compare the numbers without leading zeros: first by length, then digit by digit.
      std::size_t i_first = i, j_first = j;
      while (i_first + 1 < i_end && a[i_first] == '0') ++i_first;
      while (j_first + 1 < j_end && b[j_first] == '0') ++j_first;
      const std::size_t i_len = i_end - i_first, j_len = j_end - j_first;
      if (i_len != j_len) return i_len < j_len;
      const int cmp = a.compare(i_first, i_len, b, j_first, j_len);
      if (cmp != 0) return cmp < 0;
      i = i_end;
      j = j_end;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  if ((a.size() - i) != (b.size() - j)) return (a.size() - i) < (b.size() - j);
  return a < b;
}

namespace {

namespace fs = std::filesystem;

/// Refuses a path that exists but is not a regular file: reading a FIFO or a device would block
/// or never end, and a directory named x.obj is not a frame. A missing path passes: it becomes
/// a failed frame with its own message when read.
void require_regular_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status) || fs::is_regular_file(status)) return;
  if (fs::is_directory(status))
    throw InputError(path, 0, is_mesh_file_name(path) ? "not a regular file: a directory named like a mesh file"
                                                      : "not a regular file: a directory");
  throw InputError(path, 0, "not a regular file (a FIFO, socket or device), refused as a frame");
}

/// Hidden files, among them macOS's AppleDouble companions `._name.obj`, are not frames.
bool is_hidden(const fs::path& path) {
  const std::string name = path.filename().string();
  return !name.empty() && name[0] == '.';
}

/// The mesh files of one directory, in natural order.
std::vector<std::string> directory_frames(const std::string& directory) {
  std::vector<std::string> frames;
  std::error_code ec;
  fs::directory_iterator it(directory, ec);
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const fs::path& path = it->path();
    if (is_hidden(path) || !is_mesh_file_name(path.string())) continue;
    require_regular_file(path.string());
    frames.push_back(path.string());
  }
  if (ec) throw InputError(directory, 0, "cannot list directory: " + ec.message());
  if (frames.empty()) throw InputError(directory, 0, "directory holds no .obj, .off or .ply files");
  // Within a directory, listing order is arbitrary: always sort.
  std::sort(frames.begin(), frames.end(), natural_less);
  return frames;
}

}  // namespace

std::vector<std::string> collect_frame_paths(const std::vector<std::string>& arguments, bool keep_order) {
  std::vector<std::string> paths;
  for (const std::string& argument : arguments) {
    std::error_code ec;
    if (fs::is_directory(argument, ec) && !is_mesh_file_name(argument)) {
      const std::vector<std::string> frames = directory_frames(argument);
      paths.insert(paths.end(), frames.begin(), frames.end());
    } else {
      require_regular_file(argument);
      paths.push_back(argument);  // missing files become failed frames with a clear message
    }
  }
  if (!keep_order) std::stable_sort(paths.begin(), paths.end(), natural_less);
  return paths;
}

std::string default_clip_name(const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  return parent.empty() ? "." : parent;
}

std::vector<std::string> expand_clip_pattern(const std::string& pattern) {
  std::error_code ec;
  if (std::filesystem::is_directory(pattern, ec)) return collect_frame_paths({pattern}, false);
  glob_t matches{};
  const int status = ::glob(pattern.c_str(), 0, nullptr, &matches);
  std::vector<std::string> paths;
  if (status == 0)
    for (std::size_t k = 0; k < matches.gl_pathc; ++k) paths.emplace_back(matches.gl_pathv[k]);
  ::globfree(&matches);
  for (const std::string& path : paths) require_regular_file(path);
  if (paths.empty()) throw InputError(pattern, 0, "no frame files match this clip pattern");
  std::sort(paths.begin(), paths.end(), natural_less);
  return paths;
}

std::vector<ManifestClip> read_clip_manifest(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, 0, "is a directory, not a clip manifest");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, std::string("cannot open clip manifest: ") + std::strerror(errno));
  const fs::path directory = fs::path(path).parent_path();
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  std::vector<ManifestClip> clips;
  std::string text;
  for (std::size_t line = 1; std::getline(in, text); ++line) {
    for (std::size_t k = 0; k < text.size(); ++k)
      if (text[k] == '#' && (k == 0 || blank(text[k - 1]))) {
        text.resize(k);
        break;
      }
    std::size_t first = 0, last = text.size();
    while (first < last && blank(text[first])) ++first;
    while (last > first && blank(text[last - 1])) --last;
    if (first == last) continue;
    std::size_t name_end = first;
    while (name_end < last && !blank(text[name_end])) ++name_end;
    std::size_t pattern_start = name_end;
    while (pattern_start < last && blank(text[pattern_start])) ++pattern_start;
    ManifestClip clip;
    clip.name = text.substr(first, name_end - first);
    clip.line = line;
    if (pattern_start == last)
      throw InputError(path, line,
                       "clip '" + clip.name + "' has no pattern: expected NAME PATTERN, e.g. walk walk/*.obj");
    const std::string pattern = text.substr(pattern_start, last - pattern_start);
    clip.pattern = pattern.front() == '/' ? pattern : (directory / pattern).string();
    try {
      clip.frames = expand_clip_pattern(clip.pattern);
    } catch (const InputError& error) {
      throw InputError(path, line, "clip '" + clip.name + "': " + error.what());
    }
    clips.push_back(std::move(clip));
  }
  if (in.bad()) throw InputError(path, 0, "cannot read clip manifest");
  if (clips.empty()) throw InputError(path, 0, "the clip manifest lists no clip (one 'NAME PATTERN' a line)");
  return clips;
}

}  // namespace seqsim
