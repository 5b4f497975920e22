#pragma once
/// \file
/// Output files that appear complete or not at all: written to a temporary name beside the
/// target, flushed, then renamed over it (rename is atomic within a file system).

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>

namespace seqsim {

class AtomicFile {
 public:
  /// Opens "<dir>/.<name>.tmp.<pid>" for writing. \throw OutputError when it cannot, saying why.
  explicit AtomicFile(std::string path);
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return stream_; }
  /// Writes what the stream holds to the file. \throw OutputError with the system's reason.
  void flush();
  /// Where the bytes are until commit(): "<dir>/.<name>.tmp.<pid>".
  const std::string& temporary_path() const { return temporary_path_; }
  /// Replaces \p size bytes already written at \p offset (a header completed at the end), after
  /// flushing the stream. \throw OutputError with the system's reason.
  void overwrite(std::uint64_t offset, const char* data, std::size_t size);
  /// Flushes and closes the temporary file without renaming it: after it, only commit()'s rename
  /// is left, so a caller can complete several files before it renames any.
  /// \throw OutputError as commit().
  void finish();
  /// Flushes, closes (unless finish() did) and renames onto the final path. \throw OutputError on any failure, with
  /// the system's reason (a full disk: "No space left on device").
  void commit();

 private:
  class Buffer;
  std::string path_;
  std::string temporary_path_;
  std::unique_ptr<Buffer> buffer_;
  std::ostream stream_;
  bool committed_ = false;
  bool finished_ = false;
};

/// Writes \p content to \p path atomically.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace seqsim
