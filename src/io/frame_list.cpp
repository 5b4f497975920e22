#include "seqsim/io/frame_list.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <glob.h>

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

std::vector<std::string> collect_frame_paths(const std::vector<std::string>& arguments, bool keep_order) {
  namespace fs = std::filesystem;
  std::vector<std::string> paths;
  for (const std::string& argument : arguments) {
    std::error_code ec;
    if (fs::is_directory(argument, ec)) {
      std::vector<std::string> in_directory;
      for (const auto& entry : fs::directory_iterator(argument, ec))
        if (entry.is_regular_file() && is_mesh_file_name(entry.path().string()))
          in_directory.push_back(entry.path().string());
      if (ec) throw InputError(argument, 0, "cannot list directory: " + ec.message());
      if (in_directory.empty()) throw InputError(argument, 0, "directory holds no .obj, .off or .ply files");
      // Within a directory, listing order is arbitrary: always sort.
      std::sort(in_directory.begin(), in_directory.end(), natural_less);
      paths.insert(paths.end(), in_directory.begin(), in_directory.end());
    } else {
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
  if (paths.empty()) throw InputError(pattern, 0, "no frame files match this clip pattern");
  std::sort(paths.begin(), paths.end(), natural_less);
  return paths;
}

}  // namespace seqsim
