#include "seqsim/io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

/// ": <reason>" from errno when the failed call set it, else nothing.
std::string reason(int code) { return code != 0 ? std::string(": ") + std::strerror(code) : std::string(); }

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  const std::filesystem::path target(path_);
  temporary_path_ = (target.parent_path() / ("." + target.filename().string() + ".tmp." +
                                             std::to_string(::getpid())))
                        .string();
  errno = 0;
  stream_.open(temporary_path_, std::ios::binary | std::ios::trunc);
  if (!stream_) {
    const int code = errno;
    throw OutputError("cannot write " + temporary_path_ + reason(code));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    stream_.close();
    std::remove(temporary_path_.c_str());
  }
}

void AtomicFile::commit() {
  errno = 0;
  stream_.flush();
  const bool ok = static_cast<bool>(stream_);
  stream_.close();
  if (!ok || stream_.fail()) {
    const int code = errno;
    throw OutputError("error while writing " + temporary_path_ + reason(code));
  }
  if (std::rename(temporary_path_.c_str(), path_.c_str()) != 0) {
    const int code = errno;
    throw OutputError("cannot rename " + temporary_path_ + " to " + path_ + reason(code));
  }
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  file.stream() << content;
  file.commit();
}

}  // namespace seqsim
