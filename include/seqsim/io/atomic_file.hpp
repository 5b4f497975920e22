#pragma once
/// \file
/// Output files that appear complete or not at all: written to a temporary name beside the
/// target, flushed, then renamed over it (rename is atomic within a file system).

#include <fstream>
#include <string>

namespace seqsim {

class AtomicFile {
 public:
  /// Opens "<dir>/.<name>.tmp.<pid>" for writing. \throw OutputError when it cannot.
  explicit AtomicFile(std::string path);
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return stream_; }
  /// Flushes, closes and renames onto the final path. \throw OutputError on any failure.
  void commit();

 private:
  std::string path_;
  std::string temporary_path_;
  std::ofstream stream_;
  bool committed_ = false;
};

/// Writes \p content to \p path atomically.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace seqsim
