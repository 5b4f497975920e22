// A catalogue of malformed and unusual inputs for the three mesh readers, each with what the
// reader must do: accept with given vertex and face counts, or raise an InputError whose message
// names the file, the line where there is one, and the problem.

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdint>
#include <limits>

#include "seqsim/core/error.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/io/ply_reader.hpp"
#include "ply_bytes.hpp"

using namespace seqsim;
using namespace seqsim::test;
using Catch::Matchers::Contains;

namespace {

struct Case {
  std::string name;
  std::string file;   ///< its extension picks the parser
  std::string bytes;
  std::string error;  ///< a part of the message; empty: the input is accepted
  std::size_t line;   ///< the line the error names (0: none)
  Eigen::Index vertices = 0, faces = 0;  ///< when accepted
};

Case accepted(std::string name, std::string file, std::string bytes, Eigen::Index vertices, Eigen::Index faces) {
  return Case{std::move(name), std::move(file), std::move(bytes), "", 0, vertices, faces};
}
Case rejected(std::string name, std::string file, std::string bytes, std::string error, std::size_t line) {
  return Case{std::move(name), std::move(file), std::move(bytes), std::move(error), line};
}

LoadedMesh parse(const Case& c) {
  const std::string ext = c.file.substr(c.file.rfind('.') + 1);
  if (ext == "ply") return parse_ply(c.bytes, c.file);
  if (ext == "off") return parse_off(c.bytes, c.file);
  return parse_obj(c.bytes, c.file);
}

void check(const Case& c) {
  INFO("case: " << c.name);
  const auto start = std::chrono::steady_clock::now();
  if (c.error.empty()) {
    const LoadedMesh m = parse(c);
    CHECK(m.mesh.V.rows() == c.vertices);
    CHECK(m.mesh.F.rows() == c.faces);
  } else {
    try {
      parse(c);
      FAIL_CHECK("accepted, but should fail with: " << c.error);
    } catch (const InputError& e) {
      const std::string where = c.line == 0 ? c.file + ": " : c.file + ":" + std::to_string(c.line) + ": ";
      CHECK_THAT(e.what(), Contains(where) && Contains(c.error));
      CHECK(e.line() == c.line);
    }
  }
  // Huge counts in small files must fail fast, not allocate and loop.
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(1));
}

const std::string tri_obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
const std::string bom = "\xEF\xBB\xBF";

std::vector<Case> obj_cases() {
  return {
      accepted("byte-order mark", "a.obj", bom + tri_obj + "f 1 2 3\n", 3, 1),
      rejected("INT64_MIN relative index", "a.obj", tri_obj + "f 1 2 -9223372036854775808\n", "relative face index -9223372036854775808", 4),
      rejected("index below INT64_MIN", "a.obj", tri_obj + "f 1 2 -9223372036854775809\n", "out of range", 4),
      rejected("index above INT64_MAX", "a.obj", tri_obj + "f 1 2 99999999999999999999\n", "out of range", 4),
      rejected("index above INT_MAX", "a.obj", tri_obj + "f 1 2 2147483648\n", "face index 2147483648 out of range", 4),
      rejected("index INT_MAX, too few vertices", "a.obj", tri_obj + "f 1 2 2147483647\n", "face index 2147483647 out of range", 4),
      rejected("relative index below -INT_MAX", "a.obj", tri_obj + "f 1 2 -2147483649\n", "relative face index -2147483649", 4),
  };
}

std::vector<Case> off_cases() {
  const std::string tri = "0 0 0\n1 0 0\n0 1 0\n";
  return {
      accepted("byte-order mark", "a.off", bom + "OFF\n3 1 0\n" + tri + "3 0 1 2\n", 3, 1),
      accepted("4OFF", "a.off", "4OFF\n3 1 0\n0 0 0 1\n2 0 0 2\n0 -3 0 -3\n3 0 1 2\n", 3, 1),
      accepted("C4OFF with colours", "a.off", "C4OFF\n3 1 0\n0 0 0 1 1 0 0 1\n2 0 0 2 0 1 0 1\n0 3 0 3 0 0 1 1\n3 0 1 2\n", 3, 1),
      accepted("STCNOFF", "a.off", "STCNOFF\n3 1 0\n0 0 0 0 0 1 1 0 0 0.1 0.2\n1 0 0 0 0 1 0 1 0 0.3 0.4\n0 1 0 0 0 1 0 0 1 0.5 0.6\n3 0 1 2\n", 3, 1),
      accepted("STNOFF", "a.off", "STNOFF\n3 1 0\n0 0 0 0 0 1 0.1 0.2\n1 0 0 0 0 1 0.3 0.4\n0 1 0 0 0 1 0.5 0.6\n3 0 1 2\n", 3, 1),
      accepted("nOFF dimension 3", "a.off", "nOFF\n3\n3 1 0\n" + tri + "3 0 1 2\n", 3, 1),
      accepted("4nOFF dimension 3", "a.off", "4nOFF 3\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n", 3, 1),
      accepted("counts on the header line, face colours", "a.off", "OFF 3 1 0\n" + tri + "3 0 1 2 255 0 0\n", 3, 1),
      rejected("nOFF dimension 4", "a.off", "nOFF\n4\n3 1 0\n" + tri + "3 0 1 2\n", "vertex dimension 4", 2),
      rejected("4OFF w = 0", "a.off", "4OFF\n3 1 0\n0 0 0 1\n1 0 0 0\n0 1 0 1\n3 0 1 2\n", "w = 0", 4),
      rejected("prefixes out of order", "a.off", "4COFF\n3 1 0\n" + tri + "3 0 1 2\n", "missing OFF header", 1),
      rejected("1e9 vertices", "a.off", "OFF\n1000000000 1 0\n" + tri, "promises 1000000000 vertices", 2),
      rejected("1e17 vertices", "a.off", "OFF\n100000000000000000 1 0\n" + tri, "promises 100000000000000000 vertices", 2),
      rejected("1e17 faces", "a.off", "OFF\n3 100000000000000000 0\n" + tri + "3 0 1 2\n", "100000000000000000 faces", 2),
      rejected("count beyond 64 bits", "a.off", "OFF\n99999999999999999999 1 0\n" + tri, "vertex count '99999999999999999999' out of range", 2),
      rejected("negative count", "a.off", "OFF\n-3 1 0\n" + tri, "negative vertex count", 2),
      rejected("huge corner count", "a.off", "OFF\n3 1 0\n" + tri + "1000000000000 0 1 2\n", "only 3 values follow", 6),
      rejected("negative face index", "a.off", "OFF\n3 1 0\n" + tri + "3 0 -1 2\n", "negative face index", 6),
      rejected("face with 2 corners", "a.off", "OFF\n3 1 0\n" + tri + "2 0 1 0\n", "face with 2 corners", 6),
      rejected("too few values for the face count", "a.off", "OFF\n3 1 0\n" + tri + "2 0 1\n", "only 12 values follow", 2),
  };
}

/// An ascii PLY file: \p declarations between the format line and end_header, then \p data.
std::string ascii_ply(const std::string& declarations, const std::string& data) {
  return "ply\nformat ascii 1.0\n" + declarations + "end_header\n" + data;
}
const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
const std::string vertex3 = "element vertex 3\n" + xyz;
const std::string face1 = "element face 1\nproperty list uchar int vertex_indices\n";
const std::string tri_data = "0 0 0\n1 0 0\n0 1 0\n";

/// A binary PLY file with three vertices and one face of the given corner indices.
std::string binary_ply(PlyEncoding encoding, int a, int b, int c, float z = 0.0f) {
  PlyBytes ply(encoding, vertex3 + face1);
  ply.value(0.0f).value(0.0f).value(0.0f).value(1.0f).value(0.0f).value(0.0f).value(0.0f).value(1.0f).value(z);
  ply.value<std::uint8_t>(3).value(a).value(b).value(c);
  return ply.bytes();
}

std::vector<Case> ply_cases() {
  const std::string good = ascii_ply(vertex3 + face1, tri_data + "3 0 1 2\n");
  const std::string le = binary_ply(PlyEncoding::little_endian, 0, 1, 2);
  std::vector<Case> cases = {
      accepted("ascii triangle", "a.ply", good, 3, 1),
      accepted("binary little endian triangle", "a.ply", le, 3, 1),
      accepted("binary big endian triangle", "a.ply", binary_ply(PlyEncoding::big_endian, 0, 1, 2), 3, 1),
      accepted("vertex_index, blank lines and a trailing newline", "a.ply",
               ascii_ply(vertex3 + "element face 1\nproperty list uchar int vertex_index\n", "0 0 0\n\n1 0 0\n0 1 0\n3 0 1 2\n\n\n"), 3, 1),
      rejected("end_header at the end of the file, no newline, no entries", "a.ply",
               "ply\nformat binary_little_endian 1.0\nelement vertex 0\n" + xyz + "element face 0\nproperty list uchar int vertex_indices\nend_header",
               "no faces", 0),
      accepted("a skipped element of 0 entries with no properties", "a.ply",
               ascii_ply(vertex3 + "element nothing 0\n" + face1, tri_data + "3 0 1 2\n"), 3, 1),
      rejected("empty file", "a.ply", "", "not a PLY file", 1),
      rejected("missing magic", "a.ply", "plx\nformat ascii 1.0\nend_header\n", "not a PLY file", 1),
      rejected("magic followed by other text", "a.ply", "plywood\n", "not a PLY file", 1),
      rejected("magic only", "a.ply", "ply\n", "no end_header", 0),
      rejected("header without end_header", "a.ply", "ply\nformat ascii 1.0\n" + vertex3 + face1, "no end_header", 0),
      rejected("header of blank lines to the end", "a.ply", "ply\nformat ascii 1.0\n" + std::string(200000, '\n'), "no end_header", 0),
      rejected("header with a NUL-filled tail", "a.ply", "ply\nformat ascii 1.0\n" + std::string(100000, '\0'), "unknown header keyword", 3),
      rejected("property before element", "a.ply", ascii_ply(xyz + vertex3 + face1, tri_data + "3 0 1 2\n"), "property line before any element", 3),
      rejected("element before format", "a.ply", "ply\n" + vertex3 + "format ascii 1.0\nend_header\n", "element before the format line", 2),
      rejected("no format line", "a.ply", "ply\nend_header\n", "no format line", 2),
      rejected("unknown format", "a.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown format 'binary_middle_endian'", 2),
      rejected("version 2.0", "a.ply", "ply\nformat ascii 2.0\nend_header\n", "unsupported PLY version '2.0'", 2),
      rejected("unknown type", "a.ply", ascii_ply("element vertex 3\nproperty float128 x\n", ""), "unknown property type 'float128'", 4),
      rejected("unknown list item type", "a.ply", ascii_ply(vertex3 + "element face 1\nproperty list uchar integer vertex_indices\n", ""),
               "unknown property type 'integer'", 8),
      rejected("float list count", "a.ply", ascii_ply(vertex3 + "element face 1\nproperty list float int vertex_indices\n", ""),
               "list count type 'float' is not an integer type", 8),
      rejected("unknown keyword", "a.ply", ascii_ply("elemnt vertex 3\n", ""), "unknown header keyword 'elemnt'", 3),
      rejected("negative element count", "a.ply", ascii_ply("element vertex -3\n", ""), "malformed count '-3'", 3),
      rejected("count beyond 64 bits", "a.ply", ascii_ply("element vertex 99999999999999999999\n", ""), "malformed count", 3),
      rejected("property line without a name", "a.ply", ascii_ply("element vertex 3\nproperty float\n", ""), "needs a type and a name", 4),
      rejected("duplicate property", "a.ply", ascii_ply("element vertex 3\nproperty float x\nproperty double x\n", ""), "declared twice", 5),
      rejected("second vertex element", "a.ply", ascii_ply(vertex3 + vertex3, ""), "second element 'vertex'", 7),
      rejected("text after end_header", "a.ply", "ply\nformat ascii 1.0\nend_header now\n", "end_header followed by", 3),
      rejected("missing y", "a.ply", ascii_ply("element vertex 3\nproperty float x\nproperty float z\n" + face1, ""), "has no property 'y'", 3),
      rejected("x as a list", "a.ply", ascii_ply("element vertex 3\nproperty list uchar float x\nproperty float y\nproperty float z\n" + face1, ""),
               "'x' is a list", 3),
      rejected("no vertex element", "a.ply", ascii_ply(face1, "3 0 1 2\n"), "no 'vertex' element", 0),
      rejected("no face element", "a.ply", ascii_ply(vertex3, tri_data), "no 'face' element", 0),
      rejected("face without vertex_indices", "a.ply", ascii_ply(vertex3 + "element face 1\nproperty list uchar int corners\n", ""),
               "no list property 'vertex_indices'", 7),
      rejected("float corner indices", "a.ply", ascii_ply(vertex3 + "element face 1\nproperty list uchar float vertex_indices\n", ""),
               "non-integer item type", 7),
      rejected("scalar vertex_indices", "a.ply", ascii_ply(vertex3 + "element face 1\nproperty int vertex_indices\n", ""), "is not a list", 7),
      rejected("element with entries and no properties", "a.ply", ascii_ply(vertex3 + "element marker 2\n" + face1, ""), "no properties", 7),
      rejected("ascii: 1e12 vertices", "a.ply", ascii_ply("element vertex 1000000000000\n" + xyz + face1, tri_data),
               "promises 1000000000000 lines, but the data holds only 3 more lines", 3),
      rejected("ascii: face lines missing", "a.ply", ascii_ply(vertex3 + "element face 2\nproperty list uchar int vertex_indices\n", tri_data + "3 0 1 2\n"),
               "promises 2 lines, but the data holds only 1 more line", 7),
      rejected("ascii: a value missing", "a.ply", ascii_ply(vertex3 + face1, "0 0 0\n1 0\n0 1 0\n3 0 1 2\n"), "line ends before property 'z'", 11),
      rejected("ascii: a value too many", "a.ply", ascii_ply(vertex3 + face1, "0 0 0\n1 0 0 7\n0 1 0\n3 0 1 2\n"), "more values than element 'vertex'", 11),
      rejected("ascii: data after the last element", "a.ply", good + "3 0 2 1\n", "data after the last element", 14),
      rejected("ascii: malformed number", "a.ply", ascii_ply(vertex3 + face1, "0 0 0\n1 0.5.5 0\n0 1 0\n3 0 1 2\n"), "malformed number '0.5.5'", 11),
      rejected("ascii: nan", "a.ply", ascii_ply(vertex3 + face1, "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"), "non-finite vertex coordinate 'nan'", 11),
      rejected("ascii: inf", "a.ply", ascii_ply(vertex3 + face1, "0 0 0\n1 0 0\n0 1 -inf\n3 0 1 2\n"), "non-finite", 12),
      rejected("ascii: index out of range", "a.ply", ascii_ply(vertex3 + face1, tri_data + "3 0 1 3\n"), "vertex index 3 out of range", 13),
      rejected("ascii: negative index", "a.ply", ascii_ply(vertex3 + face1, tri_data + "3 0 -1 2\n"), "vertex index -1 out of range", 13),
      rejected("ascii: index beyond 64 bits", "a.ply", ascii_ply(vertex3 + face1, tri_data + "3 0 1 99999999999999999999\n"), "malformed vertex index", 13),
      rejected("ascii: face with 2 corners", "a.ply", ascii_ply(vertex3 + face1, tri_data + "2 0 1\n"), "face with 2 corners", 13),
      rejected("ascii: huge corner count", "a.ply", ascii_ply(vertex3 + face1, tri_data + "1000000000000 0 1 2\n"), "promises 1000000000000 values, the line holds 3", 13),
      rejected("ascii: every face degenerate", "a.ply", ascii_ply(vertex3 + face1, tri_data + "3 0 1 1\n"), "every face is degenerate", 0),
      rejected("binary: header at the end of the file", "a.ply", le.substr(0, le.find("end_header") + 11), "promises 3 entries of at least 12 bytes, but the data holds only 0 more bytes", 3),
      rejected("binary: truncated face", "a.ply", le.substr(0, le.size() - 2), "promises 1 entry of at least 13 bytes, but the data holds only 11 more bytes", 7),
      rejected("binary: trailing bytes", "a.ply", le + "xyz", "3 bytes of data after the last element", 0),
      rejected("binary: index out of range", "a.ply", binary_ply(PlyEncoding::little_endian, 0, 1, 3), "face 0: vertex index 3 out of range", 0),
      rejected("binary: negative index", "a.ply", binary_ply(PlyEncoding::big_endian, 0, -1, 2), "face 0: vertex index -1 out of range", 0),
      rejected("binary: INT_MIN index", "a.ply", binary_ply(PlyEncoding::little_endian, std::numeric_limits<int>::min(), 1, 2),
               "vertex index -2147483648 out of range", 0),
      rejected("binary: inf coordinate", "a.ply", binary_ply(PlyEncoding::little_endian, 0, 1, 2, std::numeric_limits<float>::infinity()),
               "vertex 2: non-finite vertex coordinate", 0),
      rejected("binary: nan coordinate", "a.ply", binary_ply(PlyEncoding::big_endian, 0, 1, 2, std::numeric_limits<float>::quiet_NaN()),
               "vertex 2: non-finite", 0),
  };
  {
    // Counts of up to 2^64 - 1 against a few bytes of data: refused before any allocation.
    for (const char* count : {"1000000000", "100000000000000000", "18446744073709551615"}) {
      cases.push_back(rejected(std::string("binary: ") + count + " vertices", "a.ply",
                               "ply\nformat binary_little_endian 1.0\nelement vertex " + std::string(count) + "\n" + xyz + face1 +
                                   "end_header\n" + le.substr(le.find("end_header") + 11),
                               "promises " + std::string(count) + " entries", 3));
      cases.push_back(rejected(std::string("binary: ") + count + " faces", "a.ply",
                               "ply\nformat binary_big_endian 1.0\n" + vertex3 + "element face " + count +
                                   "\nproperty list uchar int vertex_indices\nend_header\n" + le.substr(le.find("end_header") + 11),
                               "promises " + std::string(count) + " entries of at least 13 bytes", 7));
      cases.push_back(rejected(std::string("binary: ") + count + " entries of a skipped element", "a.ply",
                               "ply\nformat binary_little_endian 1.0\n" + vertex3 + face1 + "element edge " + count +
                                   "\nproperty int a\nproperty int b\nend_header\n" + le.substr(le.find("end_header") + 11),
                               "promises " + std::string(count) + " entries of at least 8 bytes", 9));
    }
  }
  {
    // A list length that runs past the end of the data.
    PlyBytes ply(PlyEncoding::little_endian, vertex3 + face1);
    for (int k = 0; k < 9; ++k) ply.value(float(k == 3 || k == 7));
    ply.value<std::uint8_t>(200).value(0).value(1).value(2);
    cases.push_back(rejected("binary: list longer than the data", "a.ply", ply.bytes(), "face 0, property 'vertex_indices': the data ends 788 bytes early", 0));
  }
  {
    // A face list longer than the shortest one the size check assumes, then a skipped element
    // of fixed size that the rest of the data cannot hold.
    PlyBytes ply(PlyEncoding::little_endian, vertex3 + face1 + "element edge 1\nproperty int a\nproperty int b\n");
    for (int k = 0; k < 9; ++k) ply.value(float(k == 3 || k == 7));
    ply.value<std::uint8_t>(4).value(0).value(1).value(2).value(0).value(7);
    cases.push_back(rejected("binary: skipped element past the end", "a.ply", ply.bytes(), "element 'edge': the data ends 4 bytes early", 0));
  }
  {
    // A negative list length from a signed count type.
    PlyBytes ply(PlyEncoding::big_endian, vertex3 + "element face 1\nproperty list int8 int vertex_indices\n");
    for (int k = 0; k < 9; ++k) ply.value(float(k == 3 || k == 7));
    ply.value<std::int8_t>(-3).value(0).value(1).value(2);
    cases.push_back(rejected("binary: negative list length", "a.ply", ply.bytes(), "negative list length -3", 0));
  }
  {
    // A face with two corners, in binary.
    PlyBytes ply(PlyEncoding::little_endian, vertex3 + face1);
    for (int k = 0; k < 9; ++k) ply.value(float(k == 3 || k == 7));
    ply.value<std::uint8_t>(2).value(0).value(1).value(2);
    cases.push_back(rejected("binary: face with 2 corners", "a.ply", ply.bytes(), "face 0: face with 2 corners", 0));
  }
  return cases;
}

}  // namespace

TEST_CASE("OBJ reader: catalogue of malformed and unusual inputs") {
  for (const Case& c : obj_cases()) check(c);
}

TEST_CASE("OFF reader: catalogue of malformed and unusual inputs") {
  for (const Case& c : off_cases()) check(c);
}

TEST_CASE("PLY reader: catalogue of malformed and unusual inputs") {
  for (const Case& c : ply_cases()) check(c);
}

TEST_CASE("OFF reader divides homogeneous coordinates by w") {
  const LoadedMesh m = parse_off("4OFF\n3 1 0\n0 0 0 1\n2 0 0 2\n0 -3 0 -3\n3 0 1 2\n", "a.off");
  CHECK(m.mesh.V.row(1) == Eigen::RowVector3d(1, 0, 0));
  CHECK(m.mesh.V.row(2) == Eigen::RowVector3d(0, 1, 0));
}
