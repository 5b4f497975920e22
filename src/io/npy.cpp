#include "seqsim/io/npy.hpp"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>

#include "seqsim/core/error.hpp"
#include "seqsim/io/atomic_file.hpp"

namespace seqsim {

void write_npy(const std::string& path, const MatrixXfRowMajor& matrix) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(matrix.rows()) +
                       ", " + std::to_string(matrix.cols()) + "), }";
  // Magic (6) + version (2) + length (2) + header + '\n' is padded to a multiple of 64.
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  AtomicFile file(path);
  auto& out = file.stream();
  out.write("\x93NUMPY\x01\x00", 8);
  const std::uint16_t length = static_cast<std::uint16_t>(header.size());
  const char length_bytes[2] = {static_cast<char>(length & 0xff), static_cast<char>(length >> 8)};
  out.write(length_bytes, 2);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  static_assert(sizeof(float) == 4, "float32 expected");
  out.write(reinterpret_cast<const char*>(matrix.data()),
            static_cast<std::streamsize>(matrix.size() * sizeof(float)));
  file.commit();
}

MatrixXfRowMajor read_npy(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, 0, "cannot open NPY file (missing or not a file)");
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, 0, "cannot read the size of the NPY file");
  std::ifstream in(path, std::ios::binary);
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
  std::smatch m;
  const bool is_f4 = header.find("'<f4'") != std::string::npos;
  const bool is_f8 = header.find("'<f8'") != std::string::npos;
  if ((!is_f4 && !is_f8) || header.find("'fortran_order': False") == std::string::npos ||
      !std::regex_search(header, m, std::regex("'shape': \\((\\d{1,18}), (\\d{1,18})\\)")))
    throw InputError(path, 0, "expected a 2-D little-endian float array in C order");
  const auto dimension = [&](const std::string& text) {
    std::uint64_t value = 0;
    const auto [ptr, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || ptr != text.data() + text.size()) throw InputError(path, 0, "malformed NPY shape");
    return value;
  };
  const std::uint64_t rows = dimension(m[1]), cols = dimension(m[2]);
  const std::uint64_t item = is_f4 ? 4 : 8;
  // The shape must describe exactly the bytes that follow: checked before allocating, so a
  // header that promises terabytes is an error, not an allocation attempt.
  const std::uint64_t data_bytes = file_size - 10 - header_length;
  if ((cols != 0 && rows > data_bytes / item / cols) || rows * cols * item != data_bytes)
    throw InputError(path, 0,
                     "NPY shape (" + std::to_string(rows) + ", " + std::to_string(cols) + ") does not match the " +
                         std::to_string(data_bytes) + " bytes of data in the file");
  const auto r = static_cast<Eigen::Index>(rows), c = static_cast<Eigen::Index>(cols);
  MatrixXfRowMajor matrix(r, c);
  if (is_f4) {
    in.read(reinterpret_cast<char*>(matrix.data()), static_cast<std::streamsize>(matrix.size() * 4));
  } else {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> wide(r, c);
    in.read(reinterpret_cast<char*>(wide.data()), static_cast<std::streamsize>(wide.size() * 8));
    matrix = wide.cast<float>();
  }
  if (!in) throw InputError(path, 0, "NPY file is truncated");
  return matrix;
}

}  // namespace seqsim
