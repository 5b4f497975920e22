#include "seqsim/io/npy.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <stdexcept>

#include "seqsim/core/error.hpp"
#include "seqsim/io/atomic_file.hpp"

namespace seqsim {

namespace {

/// The magic, version, length and header of a 2-D C-order array of \p descr, padded with spaces
/// to a multiple of 64 bytes and to at least \p at_least bytes.
std::string npy_preamble(const char* descr, Eigen::Index rows, Eigen::Index cols, std::size_t at_least = 0) {
  std::string header = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  // Magic (6) + version (2) + length (2) + header + '\n' is padded to a multiple of 64.
  std::size_t total = 10 + header.size() + 1;
  total = std::max(total + (64 - total % 64) % 64, at_least);
  header.append(total - 10 - header.size() - 1, ' ');
  header.push_back('\n');
  const std::uint16_t length = static_cast<std::uint16_t>(header.size());
  std::string preamble("\x93NUMPY\x01\x00", 8);
  preamble.push_back(static_cast<char>(length & 0xff));
  preamble.push_back(static_cast<char>(length >> 8));
  return preamble + header;
}

/// Writes a 2-D C-order array of \p item-byte elements described by \p descr.
void write_array(const std::string& path, const char* descr, Eigen::Index rows, Eigen::Index cols, const void* data,
                 std::size_t item) {
  AtomicFile file(path);
  auto& out = file.stream();
  const std::string preamble = npy_preamble(descr, rows, cols);
  out.write(preamble.data(), static_cast<std::streamsize>(preamble.size()));
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(static_cast<std::size_t>(rows * cols) * item));
  file.commit();
}

/// Room for any shape of up to 18 digits a side (what open_npy reads), so the final shape fits
/// where the first was written.
constexpr std::size_t row_writer_preamble = 128;

/// An opened NPY file positioned at its data: the element type and shape from its header.
struct NpyArray {
  std::ifstream in;
  std::string descr;  ///< "<f4", "<f8", "<i4"
  Eigen::Index rows = 0, cols = 0;
};

/// Opens \p path and checks that its header describes a 2-D C-order array of one of \p accepted
/// types whose shape matches the file's size exactly (before anything is allocated).
NpyArray open_npy(const std::string& path, std::initializer_list<const char*> accepted, const char* expected) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, 0, "cannot open NPY file (missing or not a file)");
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, 0, "cannot read the size of the NPY file");
  NpyArray array;
  array.in.open(path, std::ios::binary);
  std::ifstream& in = array.in;
  if (!in) throw InputError(path, 0, "cannot open NPY file");
  char magic[10];
  in.read(magic, 10);
  if (!in || std::memcmp(magic, "\x93NUMPY", 6) != 0) throw InputError(path, 0, "not an NPY file");
  const std::size_t header_length =
      static_cast<unsigned char>(magic[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(magic[9])) << 8);
  if (magic[6] != 1) throw InputError(path, 0, "only NPY version 1.0 is supported");
  if (10 + header_length > file_size) throw InputError(path, 0, "NPY header is truncated");
  std::string header(header_length, '\0');
  in.read(header.data(), static_cast<std::streamsize>(header_length));
  if (!in) throw InputError(path, 0, "NPY header is truncated");
  for (const char* type : accepted)
    if (header.find(std::string("'") + type + "'") != std::string::npos) array.descr = type;
  std::smatch m;
  if (array.descr.empty() || header.find("'fortran_order': False") == std::string::npos ||
      !std::regex_search(header, m, std::regex("'shape': \\((\\d{1,18}), (\\d{1,18})\\)")))
    throw InputError(path, 0, std::string("expected a 2-D ") + expected + " array in C order");
  const auto dimension = [&](const std::string& text) {
    std::uint64_t value = 0;
    const auto [ptr, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || ptr != text.data() + text.size()) throw InputError(path, 0, "malformed NPY shape");
    return value;
  };
  const std::uint64_t rows = dimension(m[1]), cols = dimension(m[2]);
  const std::uint64_t item = array.descr == "<f8" ? 8 : 4;
  // The shape must describe exactly the bytes that follow: checked before allocating, so a
  // header that promises terabytes is an error, not an allocation attempt.
  const std::uint64_t data_bytes = file_size - 10 - header_length;
  if ((cols != 0 && rows > data_bytes / item / cols) || rows * cols * item != data_bytes)
    throw InputError(path, 0,
                     "NPY shape (" + std::to_string(rows) + ", " + std::to_string(cols) + ") does not match the " +
                         std::to_string(data_bytes) + " bytes of data in the file");
  array.rows = static_cast<Eigen::Index>(rows);
  array.cols = static_cast<Eigen::Index>(cols);
  return array;
}

}  // namespace

void write_npy(const std::string& path, const MatrixXfRowMajor& matrix) {
  static_assert(sizeof(float) == 4, "float32 expected");
  write_array(path, "<f4", matrix.rows(), matrix.cols(), matrix.data(), sizeof(float));
}

void write_npy_int32(const std::string& path, const MatrixXiRowMajor& matrix) {
  write_array(path, "<i4", matrix.rows(), matrix.cols(), matrix.data(), sizeof(std::int32_t));
}

MatrixXfRowMajor read_npy(const std::string& path) {
  NpyArray array = open_npy(path, {"<f4", "<f8"}, "little-endian float");
  MatrixXfRowMajor matrix(array.rows, array.cols);
  if (array.descr == "<f4") {
    array.in.read(reinterpret_cast<char*>(matrix.data()), static_cast<std::streamsize>(matrix.size() * 4));
  } else {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> wide(array.rows, array.cols);
    array.in.read(reinterpret_cast<char*>(wide.data()), static_cast<std::streamsize>(wide.size() * 8));
    matrix = wide.cast<float>();
  }
  if (!array.in) throw InputError(path, 0, "NPY file is truncated");
  return matrix;
}

struct NpyRowReader::File {
  NpyArray array;
  std::streamoff data = 0;  // where the rows start
};

NpyRowReader::NpyRowReader(const std::string& path) : path_(path), file_(std::make_unique<File>()) {
  file_->array = open_npy(path, {"<f4"}, "little-endian float32");
  file_->data = file_->array.in.tellg();
  rows_ = file_->array.rows;
  cols_ = file_->array.cols;
}

NpyRowReader::~NpyRowReader() = default;

void NpyRowReader::read_rows(Eigen::Index first, Eigen::Index count, float* values) {
  if (first < 0 || count < 0 || first + count > rows_) throw std::logic_error("NpyRowReader::read_rows: no such rows");
  std::ifstream& in = file_->array.in;
  in.seekg(file_->data + static_cast<std::streamoff>(first) * cols_ * 4);
  in.read(reinterpret_cast<char*>(values), static_cast<std::streamsize>(count * cols_ * 4));
  if (!in) throw InputError(path_, 0, "NPY file is truncated");
}

MatrixXiRowMajor read_npy_int32(const std::string& path) {
  NpyArray array = open_npy(path, {"<i4"}, "little-endian int32");
  MatrixXiRowMajor matrix(array.rows, array.cols);
  array.in.read(reinterpret_cast<char*>(matrix.data()), static_cast<std::streamsize>(matrix.size() * 4));
  if (!array.in) throw InputError(path, 0, "NPY file is truncated");
  return matrix;
}

NpyRowWriter::NpyRowWriter(std::string path, Eigen::Index cols)
    : file_(std::make_unique<AtomicFile>(std::move(path))), cols_(cols) {
  const std::string preamble = npy_preamble("<f4", 0, cols_, row_writer_preamble);
  file_->stream().write(preamble.data(), static_cast<std::streamsize>(preamble.size()));
  read_fd_ = ::open(file_->temporary_path().c_str(), O_RDONLY | O_CLOEXEC);
  if (read_fd_ < 0) read_error_ = errno;  // said by read_row, the only reader
}

NpyRowWriter::~NpyRowWriter() {
  if (read_fd_ >= 0) ::close(read_fd_);
}

void NpyRowWriter::append(const float* row) {
  if (finished_) throw std::logic_error("NpyRowWriter::append after finish");
  file_->stream().write(reinterpret_cast<const char*>(row), static_cast<std::streamsize>(cols_ * sizeof(float)));
  file_->flush();  // says why a write failed (a full disk), not only later when a row is read back
  ++rows_;
}

void NpyRowWriter::read_row(Eigen::Index row, float* values) const {
  if (row < 0 || row >= rows_) throw std::logic_error("NpyRowWriter::read_row: no such row");
  const auto bytes = static_cast<std::size_t>(cols_) * sizeof(float);
  auto offset = static_cast<off_t>(row_writer_preamble + static_cast<std::size_t>(row) * bytes);
  char* into = reinterpret_cast<char*>(values);
  std::size_t left = bytes;
  while (left > 0) {
    errno = read_error_;
    const ssize_t got = read_fd_ >= 0 ? ::pread(read_fd_, into, left, offset) : -1;
    if (got < 0 && errno == EINTR && read_fd_ >= 0) continue;
    if (got <= 0) {
      const int code = got < 0 ? errno : 0;
      throw OutputError("cannot read back row " + std::to_string(row) + " of " + file_->temporary_path() +
                        (code != 0 ? std::string(": ") + std::strerror(code) : std::string(": the file is shorter")));
    }
    into += got;
    offset += got;
    left -= static_cast<std::size_t>(got);
  }
}

void NpyRowWriter::finish() {
  if (finished_) return;
  const std::string preamble = npy_preamble("<f4", rows_, cols_, row_writer_preamble);
  file_->overwrite(0, preamble.data(), preamble.size());
  file_->finish();
  finished_ = true;
}

void NpyRowWriter::commit() {
  finish();
  file_->commit();
}

}  // namespace seqsim
