#include "seqsim/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <streambuf>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

/// ": <reason>" for an errno value, or nothing for 0.
std::string reason(int code) { return code != 0 ? std::string(": ") + std::strerror(code) : std::string(); }

}  // namespace

/// A buffered stream over a file descriptor that keeps the errno of its first failed write, so
/// that the error says why (std::ofstream loses it between the write and the check).
class AtomicFile::Buffer : public std::streambuf {
 public:
  explicit Buffer(int fd) : fd_(fd) { setp(data_.data(), data_.data() + data_.size()); }
  ~Buffer() override { close(); }

  int error() const { return error_; }
  /// Flushes and closes; false (with error() set) on any failure.
  bool close() {
    if (fd_ < 0) return error_ == 0;
    const bool flushed = drain();
    if (::close(fd_) != 0 && error_ == 0) error_ = errno;
    fd_ = -1;
    return flushed && error_ == 0;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n >= static_cast<std::streamsize>(data_.size())) {  // large blocks (matrices) go straight out
      if (!drain() || !write_all(s, static_cast<std::size_t>(n))) return 0;
      return n;
    }
    return std::streambuf::xsputn(s, n);
  }
  int sync() override { return drain() ? 0 : -1; }

 public:
  /// Writes what is buffered, then \p n bytes at \p offset (inside what is written).
  bool write_at(std::uint64_t offset, const char* s, std::size_t n) {
    if (!drain()) return false;
    return write_loop(s, n, [&](const char* p, std::size_t k) {
      const ssize_t written = ::pwrite(fd_, p, k, static_cast<off_t>(offset));
      if (written > 0) offset += static_cast<std::uint64_t>(written);
      return written;
    });
  }

 private:
  bool drain() {
    const auto pending = static_cast<std::size_t>(pptr() - pbase());
    const bool ok = write_all(pbase(), pending);
    setp(data_.data(), data_.data() + data_.size());
    return ok;
  }
  bool write_all(const char* s, std::size_t n) {
    if (error_ != 0) return false;
    return write_loop(s, n, [&](const char* p, std::size_t k) { return ::write(fd_, p, k); });
  }
  /// Calls \p write until all \p n bytes are out, retrying on EINTR; keeps errno of a failure.
  template <class Write>
  bool write_loop(const char* s, std::size_t n, Write write) {
    while (n > 0) {
      const ssize_t written = write(s, n);
      if (written < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      s += written;
      n -= static_cast<std::size_t>(written);
    }
    return true;
  }

  int fd_;
  int error_ = 0;
  std::array<char, 1 << 16> data_{};
};

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), stream_(nullptr) {
  const std::filesystem::path target(path_);
  temporary_path_ = (target.parent_path() / ("." + target.filename().string() + ".tmp." +
                                             std::to_string(::getpid())))
                        .string();
  const int fd = ::open(temporary_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int code = errno;
    throw OutputError("cannot write " + temporary_path_ + reason(code));
  }
  buffer_ = std::make_unique<Buffer>(fd);
  stream_.rdbuf(buffer_.get());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    buffer_->close();
    std::remove(temporary_path_.c_str());
  }
}

void AtomicFile::overwrite(std::uint64_t offset, const char* data, std::size_t size) {
  if (!stream_.flush() || !buffer_->write_at(offset, data, size))
    throw OutputError("error while writing " + temporary_path_ + reason(buffer_->error()));
}

void AtomicFile::flush() {
  if (!stream_.flush()) throw OutputError("error while writing " + temporary_path_ + reason(buffer_->error()));
}

void AtomicFile::finish() {
  if (finished_) return;
  stream_.flush();
  const bool written = static_cast<bool>(stream_);
  if (!buffer_->close() || !written) {
    const int code = buffer_->error();
    throw OutputError("error while writing " + temporary_path_ + reason(code));
  }
  finished_ = true;
}

void AtomicFile::commit() {
  finish();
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
