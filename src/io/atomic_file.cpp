#include "seqsim/io/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "seqsim/core/error.hpp"

namespace seqsim {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  const std::filesystem::path target(path_);
  temporary_path_ = (target.parent_path() / ("." + target.filename().string() + ".tmp." +
                                             std::to_string(::getpid())))
                        .string();
  stream_.open(temporary_path_, std::ios::binary | std::ios::trunc);
  if (!stream_) throw OutputError("cannot write " + temporary_path_);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    stream_.close();
    std::remove(temporary_path_.c_str());
  }
}

void AtomicFile::commit() {
  stream_.flush();
  const bool ok = static_cast<bool>(stream_);
  stream_.close();
  if (!ok || stream_.fail()) throw OutputError("error while writing " + temporary_path_);
  if (std::rename(temporary_path_.c_str(), path_.c_str()) != 0)
    throw OutputError("cannot rename " + temporary_path_ + " to " + path_);
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  file.stream() << content;
  file.commit();
}

}  // namespace seqsim
