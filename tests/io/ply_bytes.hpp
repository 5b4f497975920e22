#pragma once
// Writes PLY files byte by byte for the reader tests, in any of the three encodings.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <string>
#include <type_traits>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim::test {

enum class PlyEncoding { ascii, little_endian, big_endian };

inline const char* format_name(PlyEncoding e) {
  return e == PlyEncoding::ascii ? "ascii" : e == PlyEncoding::little_endian ? "binary_little_endian" : "binary_big_endian";
}

/// A PLY file under construction: the header, then values in the chosen encoding.
class PlyBytes {
 public:
  /// Starts the file with "ply", the format line and \p declarations, then "end_header".
  PlyBytes(PlyEncoding encoding, const std::string& declarations) : encoding_(encoding) {
    bytes_ = std::string("ply\nformat ") + format_name(encoding) + " 1.0\n" + declarations + "end_header\n";
  }

  /// Appends one value of type T: its bytes in binary, its text and a space in ascii.
  template <class T>
  PlyBytes& value(T v) {
    if (encoding_ == PlyEncoding::ascii) {
      std::ostringstream text;
      text << std::setprecision(17);
      if constexpr (sizeof(T) == 1 && std::is_integral_v<T>)
        text << static_cast<int>(v);
      else
        text << v;
      bytes_ += text.str() + " ";
      return *this;
    }
    char raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    const std::uint16_t probe = 1;
    const bool host_little = *reinterpret_cast<const unsigned char*>(&probe) == 1;
    if ((encoding_ == PlyEncoding::big_endian) == host_little) std::reverse(raw, raw + sizeof(T));
    bytes_.append(raw, sizeof(T));
    return *this;
  }
  /// Ends an element entry: a newline in ascii, nothing in binary.
  PlyBytes& end_entry() {
    if (encoding_ == PlyEncoding::ascii) bytes_ += "\n";
    return *this;
  }
  /// Raw bytes, for damaged files.
  PlyBytes& raw(const std::string& text) {
    bytes_ += text;
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  PlyEncoding encoding_;
  std::string bytes_;
};

/// \p mesh as PLY with double coordinates and int corners, which every encoding keeps exactly.
inline std::string ply_of(const TriangleSoup& mesh, PlyEncoding encoding) {
  PlyBytes out(encoding, "comment written by the seqsim tests\nelement vertex " + std::to_string(mesh.V.rows()) +
                             "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                             std::to_string(mesh.F.rows()) + "\nproperty list uchar int vertex_indices\n");
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) out.value(mesh.V(i, 0)).value(mesh.V(i, 1)).value(mesh.V(i, 2)).end_entry();
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    out.value<std::uint8_t>(3).value(mesh.F(f, 0)).value(mesh.F(f, 1)).value(mesh.F(f, 2)).end_entry();
  return out.bytes();
}

}  // namespace seqsim::test
