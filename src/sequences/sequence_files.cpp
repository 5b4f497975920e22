#include "seqsim/sequences/sequence_files.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "seqsim/core/error.hpp"
#include "sequences/embedded_files.hpp"

namespace seqsim {
namespace {

struct KindInfo {
  const char* folder;  ///< under sequences/
  const char* extension;
  const char* noun;  ///< for messages
};

KindInfo info(SequenceKind kind) {
  if (kind == SequenceKind::motion) return {"motions/", ".motion", "motion"};
  return {"bodies/", ".body", "body"};
}

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}
bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::vector<std::string> built_in_names(SequenceKind kind) {
  const KindInfo k = info(kind);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < embedded::file_count; ++i) {
    const std::string path = embedded::file_paths[i];
    if (starts_with(path, k.folder) && ends_with(path, k.extension))
      names.push_back(
          path.substr(std::strlen(k.folder), path.size() - std::strlen(k.folder) - std::strlen(k.extension)));
  }
  return names;
}

bool names_a_file(const std::string& name_or_path, SequenceKind kind) {
  return name_or_path.find('/') != std::string::npos || ends_with(name_or_path, info(kind).extension);
}

SequenceFile find_sequence_file(const std::string& name_or_path, SequenceKind kind) {
  const KindInfo k = info(kind);
  SequenceFile file;
  if (names_a_file(name_or_path, kind)) {
    file.name = std::filesystem::path(name_or_path).stem().string();
    file.path = name_or_path;
    std::error_code error;
    if (std::filesystem::is_directory(name_or_path, error))
      throw InputError(name_or_path, 0, std::string("is a directory, not a ") + k.noun + " file");
    std::ifstream in(name_or_path, std::ios::binary);
    if (!in) throw InputError(name_or_path, 0, std::string("cannot open ") + k.noun + " file: " + std::strerror(errno));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw InputError(name_or_path, 0, std::string("cannot read ") + k.noun + " file");
    file.text = text.str();
    return file;
  }
  const std::string wanted = k.folder + name_or_path + k.extension;
  for (std::size_t i = 0; i < embedded::file_count; ++i)
    if (wanted == embedded::file_paths[i]) {
      file.name = name_or_path;
      file.path = "sequences/" + wanted + " (built in)";
      file.text.assign(embedded::file_texts[i], embedded::file_sizes[i]);
      file.built_in = true;
      return file;
    }
  std::string names;
  for (const std::string& name : built_in_names(kind)) names += (names.empty() ? "" : ", ") + name;
  throw OptionError("unknown " + std::string(k.noun) + " '" + name_or_path + "' (valid: " + names + ", or a " +
                    k.extension + " file)");
}

}  // namespace seqsim
