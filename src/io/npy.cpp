#include "seqsim/io/npy.hpp"

#include <cstdint>
#include <cstring>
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open NPY file");
  char magic[10];
  in.read(magic, 10);
  if (!in || std::memcmp(magic, "\x93NUMPY", 6) != 0) throw InputError(path, 0, "not an NPY file");
  const std::size_t header_length =
      static_cast<unsigned char>(magic[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(magic[9])) << 8);
  if (magic[6] != 1) throw InputError(path, 0, "only NPY version 1.0 is supported");
  std::string header(header_length, '\0');
  in.read(header.data(), static_cast<std::streamsize>(header_length));
  std::smatch m;
  const bool is_f4 = header.find("'<f4'") != std::string::npos;
  const bool is_f8 = header.find("'<f8'") != std::string::npos;
  if ((!is_f4 && !is_f8) || header.find("'fortran_order': False") == std::string::npos ||
      !std::regex_search(header, m, std::regex("'shape': \\((\\d+), (\\d+)\\)")))
    throw InputError(path, 0, "expected a 2-D little-endian float array in C order");
  const Eigen::Index rows = std::stol(m[1]), cols = std::stol(m[2]);
  MatrixXfRowMajor matrix(rows, cols);
  if (is_f4) {
    in.read(reinterpret_cast<char*>(matrix.data()), static_cast<std::streamsize>(matrix.size() * 4));
  } else {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> wide(rows, cols);
    in.read(reinterpret_cast<char*>(wide.data()), static_cast<std::streamsize>(wide.size() * 8));
    matrix = wide.cast<float>();
  }
  if (!in) throw InputError(path, 0, "NPY file is truncated");
  return matrix;
}

}  // namespace seqsim
