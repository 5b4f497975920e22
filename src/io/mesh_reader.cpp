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
    if (ec == std::errc::result_out_of_range && ptr == text.data() + text.size())
      fail(std::string(what) + " '" + std::string(text.substr(0, 40)) + "' out of range");
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
      fail(std::string("malformed ") + what + " '" + std::string(text.substr(0, 40)) + "'");
    return value;
  }
};

/// Calls \p use(scan) with a scanner over each line of \p text in turn (lines counted from 1).
template <class Use>
void for_each_line(std::string_view text, const std::string& path, Use&& use) {
  const char* cursor = text.data();
  const char* const text_end = text.data() + text.size();
  std::size_t line_number = 0;
  while (cursor < text_end) {
    const char* line_end = static_cast<const char*>(std::memchr(cursor, '\n', static_cast<std::size_t>(text_end - cursor)));
    if (!line_end) line_end = text_end;
    LineScanner scan{cursor, line_end, path, ++line_number};
    cursor = line_end + 1;
    use(scan);
  }
}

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

/// \p text without a leading UTF-8 byte-order mark (some Windows editors write one).
std::string_view without_byte_order_mark(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return text;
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
  text = without_byte_order_mark(text);
  check_is_text(text, path, "OBJ");
  std::vector<double> xyz;
  std::vector<int> tri;
  xyz.reserve(text.size() / 12);
  tri.reserve(text.size() / 8);
  std::vector<long> corners;
  MeshReadStats stats;
  long max_index = 0;
  std::size_t max_index_line = 0;

  for_each_line(text, path, [&](LineScanner& scan) {
    if (scan.at_end()) return;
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
        // Compared without negating: -index overflows for the most negative long.
        if (index < 0) {
          if (index < -vertex_count)
            scan.fail("relative face index " + std::to_string(index) + " reaches before the first vertex (" +
                      std::to_string(vertex_count) + " vertices so far)");
          index = vertex_count + index + 1;
        } else if (index > std::numeric_limits<int>::max()) {
          scan.fail("face index " + std::to_string(index) + " out of range (more than " +
                    std::to_string(std::numeric_limits<int>::max()) + ")");
        } else if (index > max_index) {
          max_index = index;
          max_index_line = scan.line;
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
  });
  const long vertex_count = static_cast<long>(xyz.size() / 3);
  if (max_index > vertex_count)
    throw InputError(path, max_index_line,
                     "face index " + std::to_string(max_index) + " out of range (the file has " +
                         std::to_string(vertex_count) + " vertices)");
  if (tri.empty()) throw InputError(path, 0, "no faces (a point cloud or an empty file?)");
  if (vertex_count > std::numeric_limits<int>::max()) throw InputError(path, 0, "too many vertices");
  LoadedMesh loaded{to_soup(xyz, tri), stats};
  finish_loaded_mesh(loaded, path);
  return loaded;
}

LoadedMesh parse_off(std::string_view text, const std::string& path) {
  text = without_byte_order_mark(text);
  check_is_text(text, path, "OFF");
  // Tokens across lines (OFF allows free layout), remembering each token's line for messages.
  std::vector<std::pair<std::string_view, std::size_t>> tokens;
  std::size_t last_line = 0;
  for_each_line(text, path, [&](LineScanner& scan) {
    last_line = scan.line;
    while (!scan.at_end()) tokens.emplace_back(scan.token(), scan.line);
  });
  std::size_t next = 0;
  auto take = [&](const char* what) -> std::pair<std::string_view, std::size_t> {
    if (next >= tokens.size()) throw InputError(path, last_line, std::string("unexpected end of file, expected ") + what);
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
  // The header keyword is [ST][C][N][4][n]OFF, in this order (Geomview's OFF specification).
  const auto [header, header_line] = take("the OFF header");
  bool has_colours = false, has_normals = false, has_texture = false, homogeneous = false, has_dimension = false;
  std::string_view h = header;
  auto prefix = [&](std::string_view p) {
    if (h.substr(0, p.size()) != p) return false;
    h.remove_prefix(p.size());
    return true;
  };
  has_texture = prefix("ST");
  has_colours = prefix("C");
  has_normals = prefix("N");
  homogeneous = prefix("4");
  has_dimension = prefix("n");
  if (h != "OFF") throw InputError(path, header_line, "missing OFF header (found '" + std::string(header.substr(0, 16)) + "')");
  if (has_dimension) {
    const long dimension = count("vertex dimension");
    if (dimension != 3)
      throw InputError(path, tokens[next - 1].second, "nOFF with vertex dimension " + std::to_string(dimension) +
                                                          ": only 3-dimensional vertices are read");
  }
  const long nv = count("vertex count");
  const long nf = count("face count");
  count("edge count");
  const std::size_t counts_line = tokens[next - 1].second;
  // Check the counts against the values there are before anything is allocated: a vertex takes
  // at least its coordinates, normal and texture coordinates (colours may be skipped), a face
  // at least a corner count and three corners.
  {
    const std::size_t per_vertex = (homogeneous ? 4 : 3) + (has_normals ? 3 : 0) + (has_texture && !has_colours ? 2 : 0);
    const std::size_t per_face = 4;
    std::size_t left = tokens.size() - next;
    const auto nv_u = static_cast<std::size_t>(nv), nf_u = static_cast<std::size_t>(nf);
    const bool fits = nv_u <= left / per_vertex && nf_u <= (left - nv_u * per_vertex) / per_face;
    if (!fits)
      throw InputError(path, counts_line, "the header promises " + std::to_string(nv) + " vertices and " +
                                              std::to_string(nf) + " faces, but only " + std::to_string(left) +
                                              " values follow (truncated file or wrong counts)");
    if (nv > std::numeric_limits<int>::max()) throw InputError(path, counts_line, "too many vertices");
  }
  std::vector<double> xyz;
  std::vector<int> tri;
  xyz.reserve(static_cast<std::size_t>(nv) * 3);
  for (long i = 0; i < nv; ++i) {
    double p[3];
    p[0] = number("x coordinate");
    p[1] = number("y coordinate");
    p[2] = number("z coordinate");
    if (homogeneous) {
      const double w = number("homogeneous coordinate w");
      const std::size_t line = tokens[next - 1].second;
      if (w == 0.0) throw InputError(path, line, "homogeneous coordinate w = 0 (a point at infinity)");
      for (double& c : p) {
        c /= w;
        if (!std::isfinite(c)) throw InputError(path, line, "vertex coordinate overflows when divided by w");
      }
    }
    xyz.insert(xyz.end(), p, p + 3);
    if (has_normals) for (int k = 0; k < 3; ++k) number("normal component");
    if (has_colours) {
      // Colours take 1, 3 or 4 values and texture coordinates may follow; the next vertex starts
      // on a new line, so skip the rest of this one.
      const std::size_t line = tokens[next - 1].second;
      while (next < tokens.size() && tokens[next].second == line) ++next;
    } else if (has_texture) {
      for (int k = 0; k < 2; ++k) number("texture coordinate");
    }
  }
  MeshReadStats stats;
  std::vector<int> face;
  for (long f = 0; f < nf; ++f) {
    const long corners = count("face corner count");
    const std::size_t line = tokens[next - 1].second;
    if (corners < 3)
      throw InputError(path, line, "face with " + std::to_string(corners) + " corners, at least 3 needed");
    if (static_cast<std::size_t>(corners) > tokens.size() - next)
      throw InputError(path, line, "face with " + std::to_string(corners) + " corners, but only " +
                                       std::to_string(tokens.size() - next) + " values follow (truncated file?)");
    face.clear();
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
  finish_loaded_mesh(loaded, path);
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

void drop_unreferenced_vertices(TriangleSoup& mesh, MeshReadStats& stats) {
  std::vector<char> used(static_cast<std::size_t>(mesh.V.rows()), 0);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[static_cast<std::size_t>(mesh.F(f, k))] = 1;
  const auto kept = static_cast<Eigen::Index>(std::count(used.begin(), used.end(), 1));
  stats.unreferenced_vertices_dropped = static_cast<std::size_t>(mesh.V.rows() - kept);
  if (kept == mesh.V.rows()) return;
  std::vector<int> new_index(used.size(), -1);
  Vertices V(kept, 3);
  Eigen::Index row = 0;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v]) {
      new_index[v] = static_cast<int>(row);
      V.row(row++) = mesh.V.row(static_cast<Eigen::Index>(v));
    }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) mesh.F(f, k) = new_index[static_cast<std::size_t>(mesh.F(f, k))];
  mesh.V = std::move(V);
}

void finish_loaded_mesh(LoadedMesh& loaded, const std::string& path) {
  // Unreferenced vertices go first, judged by the faces as written: a vertex left unused only by a
  // dropped degenerate face stays, so frames of one capture keep the same vertices.
  drop_unreferenced_vertices(loaded.mesh, loaded.stats);
  drop_degenerate_and_duplicate_faces(loaded.mesh, loaded.stats);
  if (loaded.mesh.F.rows() == 0) throw InputError(path, 0, "every face is degenerate (zero area)");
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
