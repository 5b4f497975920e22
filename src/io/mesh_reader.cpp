#include "seqsim/io/mesh_reader.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>
#include <limits>
#include <cerrno>
#include <cmath>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "seqsim/core/error.hpp"
#include "seqsim/io/ply_reader.hpp"

namespace seqsim {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/// Cursor over one line of text with the number parsing both text readers need.
struct LineScanner {
  const char* pos;
  const char* end;
  const std::string& path;
  std::size_t line;

  void skip_space() {
    while (pos < end && is_space(*pos)) ++pos;
  }
  bool at_end() {
    skip_space();
    return pos >= end || *pos == '#';
  }
  std::string_view token() {
    skip_space();
    const char* start = pos;
    while (pos < end && !is_space(*pos)) ++pos;
    return {start, static_cast<std::size_t>(pos - start)};
  }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path, line, what); }

  double real(const char* what) {
    const std::string_view text = token();
    double value = 0.0;
    // from_chars rejects a leading '+', which some writers emit.
    const char* first = text.data();
    if (!text.empty() && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, text.data() + text.size(), value);
    if (text.empty()) fail(std::string("missing ") + what);
    if (ec != std::errc() || ptr != text.data() + text.size())
      fail(std::string("malformed number '") + std::string(text) + "' for " + what);
    if (!std::isfinite(value)) fail(std::string("non-finite ") + what + " '" + std::string(text) + "'");
    return value;
  }

  long integer(std::string_view text, const char* what) const {
    long value = 0;
    const char* first = text.data();
    if (!text.empty() && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
      fail(std::string("malformed ") + what + " '" + std::string(text) + "'");
    return value;
  }
};

/// Rejects content that is plainly not the expected text format, with a hint of what it is.
void check_is_text(std::string_view text, const std::string& path, const char* format) {
  const std::string_view head = text.substr(0, 4096);
  if (head.find('\0') != std::string_view::npos)
    throw InputError(path, 0, std::string("binary content, not a text ") + format + " file");
  auto starts = [&](std::string_view word) {
    return head.size() >= word.size() && head.substr(0, word.size()) == word &&
           (head.size() == word.size() || std::isspace(static_cast<unsigned char>(head[word.size()])));
  };
  if (std::string_view(format) != "PLY" && starts("ply"))
    throw InputError(path, 1, std::string("this is a PLY file, not ") + format + " (rename it to .ply)");
  if (std::string_view(format) != "OFF" && (starts("OFF") || starts("COFF") || starts("NOFF")))
    throw InputError(path, 1, std::string("this is an OFF file, not ") + format + " (rename it to .off)");
  if (starts("solid")) throw InputError(path, 1, std::string("this looks like an STL file, not ") + format);
}

bool is_ignored_obj_statement(std::string_view k) {
  static constexpr std::array<std::string_view, 30> known = {
      "vt",  "vn",       "vp",  "o",    "g",      "s",          "usemtl",     "mtllib",
      "l",   "p",        "cstype", "deg", "bmat", "step",       "curv",       "curv2",
      "surf", "parm",    "trim", "hole", "scrv",  "sp",         "end",        "con",
      "mg",  "bevel",    "c_interp", "d_interp", "lod", "usemap"};
  static constexpr std::array<std::string_view, 6> more = {"maplib", "shadow_obj", "trace_obj",
                                                           "ctech",  "stech",      "call"};
  return std::find(known.begin(), known.end(), k) != known.end() ||
         std::find(more.begin(), more.end(), k) != more.end();
}

/// The whole file. Opened without blocking and checked to be a regular file first, so a FIFO
/// or a device given as a frame is refused instead of waited on.
std::string read_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(path, 0, "cannot open file (missing or unreadable)");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) throw InputError(path, 0, "cannot read file");
  if (S_ISDIR(info.st_mode)) throw InputError(path, 0, "not a regular file (a directory)");
  if (!S_ISREG(info.st_mode)) throw InputError(path, 0, "not a regular file (a FIFO, socket or device)");
  std::string text(static_cast<std::size_t>(info.st_size), '\0');
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t got = ::read(fd, text.data() + done, text.size() - done);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) throw InputError(path, 0, "cannot read file (it shrank while being read?)");
    done += static_cast<std::size_t>(got);
  }
  return text;
}

std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

TriangleSoup to_soup(const std::vector<double>& xyz, const std::vector<int>& tri) {
  TriangleSoup mesh;
  mesh.V = Eigen::Map<const Vertices>(xyz.data(), static_cast<Eigen::Index>(xyz.size() / 3), 3);
  mesh.F = Eigen::Map<const Faces>(tri.data(), static_cast<Eigen::Index>(tri.size() / 3), 3);
  return mesh;
}

}  // namespace

LoadedMesh parse_obj(std::string_view text, const std::string& path) {
  check_is_text(text, path, "OBJ");
  std::vector<double> xyz;
  std::vector<int> tri;
  xyz.reserve(text.size() / 12);
  tri.reserve(text.size() / 8);
  std::vector<long> corners;
  MeshReadStats stats;
  long max_index = 0;
  std::size_t max_index_line = 0;

  const char* cursor = text.data();
  const char* const text_end = text.data() + text.size();
  std::size_t line_number = 0;
  while (cursor < text_end) {
    const char* line_end = static_cast<const char*>(std::memchr(cursor, '\n', static_cast<std::size_t>(text_end - cursor)));
    if (!line_end) line_end = text_end;
    ++line_number;
    LineScanner scan{cursor, line_end, path, line_number};
    cursor = line_end + 1;
    if (scan.at_end()) continue;
    const std::string_view keyword = scan.token();
    if (keyword == "v") {
      for (const char* axis : {"x coordinate", "y coordinate", "z coordinate"}) {
        if (scan.at_end()) scan.fail("vertex has fewer than 3 coordinates");
        xyz.push_back(scan.real(axis));
      }
      // An optional w or vertex colour may follow: read for validity, then ignored.
      while (!scan.at_end()) scan.real("extra vertex value");
    } else if (keyword == "f") {
      corners.clear();
      const long vertex_count = static_cast<long>(xyz.size() / 3);
      while (!scan.at_end()) {
        const std::string_view corner = scan.token();
        const std::string_view index_text = corner.substr(0, corner.find('/'));
        long index = scan.integer(index_text, "face index");
        if (index == 0) scan.fail("face index 0 (OBJ indices start at 1)");
        if (index < 0) {
          if (-index > vertex_count)
            scan.fail("relative face index " + std::to_string(index) + " reaches before the first vertex (" +
                      std::to_string(vertex_count) + " vertices so far)");
          index = vertex_count + index + 1;
        } else if (index > max_index) {
          max_index = index;
          max_index_line = line_number;
        }
        corners.push_back(index - 1);
      }
      if (corners.size() < 3)
        scan.fail("face with " + std::to_string(corners.size()) + " corner" + (corners.size() == 1 ? "" : "s") +
                  ", at least 3 needed (truncated file?)");
      if (corners.size() > 3) ++stats.polygons_triangulated;
      for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
        tri.push_back(static_cast<int>(corners[0]));
        tri.push_back(static_cast<int>(corners[k]));
        tri.push_back(static_cast<int>(corners[k + 1]));
      }
    } else if (!is_ignored_obj_statement(keyword)) {
      scan.fail("unknown statement '" + std::string(keyword.substr(0, 32)) + "' (not an OBJ file?)");
    }
  }
  const long vertex_count = static_cast<long>(xyz.size() / 3);
  if (max_index > vertex_count)
    throw InputError(path, max_index_line,
                     "face index " + std::to_string(max_index) + " out of range (the file has " +
                         std::to_string(vertex_count) + " vertices)");
  if (tri.empty()) throw InputError(path, 0, "no faces (a point cloud or an empty file?)");
  if (max_index > std::numeric_limits<int>::max())
    throw InputError(path, max_index_line, "too many vertices");
  LoadedMesh loaded{to_soup(xyz, tri), stats};
  drop_degenerate_and_duplicate_faces(loaded.mesh, loaded.stats);
  if (loaded.mesh.F.rows() == 0) throw InputError(path, 0, "every face is degenerate (zero area)");
  return loaded;
}

LoadedMesh parse_off(std::string_view text, const std::string& path) {
  check_is_text(text, path, "OFF");
  // Tokens across lines (OFF allows free layout), remembering each token's line for messages.
  const char* cursor = text.data();
  const char* const text_end = text.data() + text.size();
  std::size_t line_number = 0;
  std::vector<std::pair<std::string_view, std::size_t>> tokens;
  while (cursor < text_end) {
    const char* line_end = static_cast<const char*>(std::memchr(cursor, '\n', static_cast<std::size_t>(text_end - cursor)));
    if (!line_end) line_end = text_end;
    ++line_number;
    LineScanner scan{cursor, line_end, path, line_number};
    cursor = line_end + 1;
    while (!scan.at_end()) tokens.emplace_back(scan.token(), line_number);
  }
  std::size_t next = 0;
  auto take = [&](const char* what) -> std::pair<std::string_view, std::size_t> {
    if (next >= tokens.size()) throw InputError(path, line_number, std::string("unexpected end of file, expected ") + what);
    return tokens[next++];
  };
  auto number = [&](const char* what) {
    const auto [tok, line] = take(what);
    std::string copy(tok);
    LineScanner scan{copy.data(), copy.data() + copy.size(), path, line};
    return scan.real(what);
  };
  auto count = [&](const char* what) {
    const auto [tok, line] = take(what);
    LineScanner scan{tok.data(), tok.data() + tok.size(), path, line};
    const long value = scan.integer(tok, what);
    if (value < 0) throw InputError(path, line, std::string("negative ") + what);
    return value;
  };
  const auto [header, header_line] = take("the OFF header");
  bool has_colours = false, has_normals = false, has_texture = false;
  std::string_view h = header;
  if (h.size() >= 2 && h.substr(0, 2) == "ST") has_texture = true, h.remove_prefix(2);
  if (!h.empty() && h.front() == 'C') has_colours = true, h.remove_prefix(1);
  if (!h.empty() && h.front() == 'N') has_normals = true, h.remove_prefix(1);
  if (h != "OFF") throw InputError(path, header_line, "missing OFF header (found '" + std::string(header.substr(0, 16)) + "')");
  const long nv = count("vertex count");
  const long nf = count("face count");
  count("edge count");
  std::vector<double> xyz;
  std::vector<int> tri;
  xyz.reserve(static_cast<std::size_t>(nv) * 3);
  for (long i = 0; i < nv; ++i) {
    for (const char* axis : {"x coordinate", "y coordinate", "z coordinate"}) xyz.push_back(number(axis));
    if (has_normals) for (int k = 0; k < 3; ++k) number("normal component");
    if (has_colours) {
      // Colours take 3 or 4 values; the next vertex starts on a new line, so skip the rest of it.
      const std::size_t line = tokens[next - 1].second;
      while (next < tokens.size() && tokens[next].second == line) ++next;
    }
    if (has_texture) for (int k = 0; k < 2; ++k) number("texture coordinate");
  }
  MeshReadStats stats;
  for (long f = 0; f < nf; ++f) {
    const long corners = count("face corner count");
    const std::size_t line = tokens[next - 1].second;
    if (corners < 3)
      throw InputError(path, line, "face with " + std::to_string(corners) + " corners, at least 3 needed");
    std::vector<int> face;
    for (long k = 0; k < corners; ++k) {
      const long index = count("face index");
      if (index >= nv)
        throw InputError(path, line, "face index " + std::to_string(index) + " out of range (the file has " +
                                         std::to_string(nv) + " vertices)");
      face.push_back(static_cast<int>(index));
    }
    if (corners > 3) ++stats.polygons_triangulated;
    for (std::size_t k = 1; k + 1 < face.size(); ++k) tri.insert(tri.end(), {face[0], face[k], face[k + 1]});
    // Face colours may follow on the same line: skip them.
    while (next < tokens.size() && tokens[next].second == line) ++next;
  }
  if (tri.empty()) throw InputError(path, 0, "no faces");
  LoadedMesh loaded{to_soup(xyz, tri), stats};
  drop_degenerate_and_duplicate_faces(loaded.mesh, loaded.stats);
  if (loaded.mesh.F.rows() == 0) throw InputError(path, 0, "every face is degenerate (zero area)");
  return loaded;
}

bool is_mesh_file_name(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == "obj" || ext == "off" || ext == "ply";
}

LoadedMesh read_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == "ply") return parse_ply(read_file(path), path);
  if (ext == "off") return parse_off(read_file(path), path);
  // OBJ is the default, also for names like run.obj.10 without a known extension.
  return parse_obj(read_file(path), path);
}

void drop_degenerate_and_duplicate_faces(TriangleSoup& mesh, MeshReadStats& stats) {
  const Eigen::Index nf = mesh.F.rows();
  std::vector<char> keep(static_cast<std::size_t>(nf), 1);
  std::vector<std::array<int, 4>> sorted;  // three sorted corners and the face index
  sorted.reserve(static_cast<std::size_t>(nf));
  for (Eigen::Index f = 0; f < nf; ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    const Eigen::Vector3d pa = mesh.V.row(a), pb = mesh.V.row(b), pc = mesh.V.row(c);
    // Exactly zero area: a repeated corner or three collinear points.
    if (a == b || b == c || a == c || (pb - pa).cross(pc - pa).squaredNorm() == 0.0) {
      keep[static_cast<std::size_t>(f)] = 0;
      ++stats.degenerate_faces_dropped;
      continue;
    }
    std::array<int, 4> key{a, b, c, static_cast<int>(f)};
    std::sort(key.begin(), key.begin() + 3);
    sorted.push_back(key);
  }
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 1; k < sorted.size(); ++k) {
    if (std::equal(sorted[k].begin(), sorted[k].begin() + 3, sorted[k - 1].begin())) {
      keep[static_cast<std::size_t>(sorted[k][3])] = 0;  // the later face of the two goes
      ++stats.duplicate_faces_dropped;
    }
  }
  if (stats.degenerate_faces_dropped == 0 && stats.duplicate_faces_dropped == 0) return;
  Faces kept(std::count(keep.begin(), keep.end(), 1), 3);
  Eigen::Index row = 0;
  for (Eigen::Index f = 0; f < nf; ++f)
    if (keep[static_cast<std::size_t>(f)]) kept.row(row++) = mesh.F.row(f);
  mesh.F = std::move(kept);
}

}  // namespace seqsim
