#include "seqsim/io/ply_reader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

// PLY 1.0 as described by Greg Turk, "The PLY Polygon File Format" (1994), with the sized
// type names (int8 ... float64) that later writers (VTK, MeshLab, Open3D) use.

enum class Format { ascii, binary_little_endian, binary_big_endian };
enum class Scalar { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

struct TypeName {
  std::string_view name;
  Scalar type;
};
constexpr std::array<TypeName, 16> type_names = {{{"char", Scalar::int8},     {"int8", Scalar::int8},
                                                  {"uchar", Scalar::uint8},   {"uint8", Scalar::uint8},
                                                  {"short", Scalar::int16},   {"int16", Scalar::int16},
                                                  {"ushort", Scalar::uint16}, {"uint16", Scalar::uint16},
                                                  {"int", Scalar::int32},     {"int32", Scalar::int32},
                                                  {"uint", Scalar::uint32},   {"uint32", Scalar::uint32},
                                                  {"float", Scalar::float32}, {"float32", Scalar::float32},
                                                  {"double", Scalar::float64}, {"float64", Scalar::float64}}};

std::size_t size_of(Scalar t) {
  switch (t) {
    case Scalar::int8:
    case Scalar::uint8: return 1;
    case Scalar::int16:
    case Scalar::uint16: return 2;
    case Scalar::int32:
    case Scalar::uint32:
    case Scalar::float32: return 4;
    case Scalar::float64: return 8;
  }
  return 8;
}

bool is_integer(Scalar t) { return t != Scalar::float32 && t != Scalar::float64; }

struct Property {
  std::string name;
  Scalar type = Scalar::float32;  ///< the item type for a list
  bool is_list = false;
  Scalar count_type = Scalar::uint8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::size_t line = 0;  ///< header line that declares it
  std::vector<Property> properties;
};

struct Header {
  Format format = Format::ascii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;  ///< first byte after the end_header line
  std::size_t lines = 0;        ///< lines up to and including end_header
};

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/// Whitespace-separated words of one line.
class Words {
 public:
  explicit Words(std::string_view line) : pos_(line.data()), end_(line.data() + line.size()) {}
  /// The next word, empty at the end of the line.
  std::string_view next() {
    while (pos_ < end_ && is_blank(*pos_)) ++pos_;
    const char* start = pos_;
    while (pos_ < end_ && !is_blank(*pos_)) ++pos_;
    return {start, static_cast<std::size_t>(pos_ - start)};
  }
  bool at_end() {
    while (pos_ < end_ && is_blank(*pos_)) ++pos_;
    return pos_ >= end_;
  }

 private:
  const char* pos_;
  const char* end_;
};

/// "1 line", "2 lines"; \p plural defaults to the noun with an s.
std::string counted(std::uint64_t n, const std::string& noun, const std::string& plural = "") {
  return std::to_string(n) + " " + (n == 1 ? noun : plural.empty() ? noun + "s" : plural);
}

/// \p word in quotes for a message: at most 40 bytes, control characters shown as '?'.
std::string quoted(std::string_view word) {
  std::string text(word.substr(0, 40));
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return "'" + text + "'";
}

std::optional<Scalar> scalar_type(std::string_view name) {
  for (const TypeName& t : type_names)
    if (t.name == name) return t.type;
  return std::nullopt;
}

std::optional<std::uint64_t> parse_unsigned(std::string_view word) {
  std::uint64_t value = 0;
  const char* first = word.data();
  if (!word.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, word.data() + word.size(), value);
  if (word.empty() || ec != std::errc() || ptr != word.data() + word.size()) return std::nullopt;
  return value;
}

std::optional<double> parse_real(std::string_view word) {
  double value = 0.0;
  const char* first = word.data();
  if (!word.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, word.data() + word.size(), value);
  if (word.empty() || ec != std::errc() || ptr != word.data() + word.size()) return std::nullopt;
  return value;
}

Header parse_header(std::string_view bytes, const std::string& path) {
  const bool magic = bytes.size() >= 4 && bytes.substr(0, 3) == "ply" && (bytes[3] == '\n' || bytes[3] == '\r');
  if (!magic) throw InputError(path, 1, "missing 'ply' header: not a PLY file");
  Header header;
  bool have_format = false;
  std::size_t pos = 0;
  // Each pass consumes one line, so the scan ends at the end of the bytes at the latest.
  while (pos < bytes.size()) {
    const std::size_t newline = bytes.find('\n', pos);
    const std::size_t line_end = newline == std::string_view::npos ? bytes.size() : newline;
    std::string_view text = bytes.substr(pos, line_end - pos);
    pos = newline == std::string_view::npos ? bytes.size() : newline + 1;
    const std::size_t line = ++header.lines;
    auto fail = [&](const std::string& what) { throw InputError(path, line, what); };
    if (line == 1) {
      if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
      if (text != "ply") fail("missing 'ply' header: not a PLY file");
      continue;
    }
    Words words(text);
    const std::string_view keyword = words.next();
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    std::vector<std::string_view> args;
    while (!words.at_end() && args.size() < 8) args.push_back(words.next());
    if (keyword == "format") {
      if (have_format) fail("second format line");
      if (args.size() != 2) fail("format line needs a format and a version, as in 'format ascii 1.0'");
      if (args[0] == "ascii") header.format = Format::ascii;
      else if (args[0] == "binary_little_endian") header.format = Format::binary_little_endian;
      else if (args[0] == "binary_big_endian") header.format = Format::binary_big_endian;
      else fail("unknown format " + quoted(args[0]) + " (ascii, binary_little_endian or binary_big_endian)");
      if (args[1] != "1.0") fail("unsupported PLY version " + quoted(args[1]) + " (1.0 is read)");
      have_format = true;
    } else if (keyword == "element") {
      if (!have_format) fail("element before the format line");
      if (args.size() != 2) fail("element line needs a name and a count, as in 'element vertex 8'");
      const std::optional<std::uint64_t> count = parse_unsigned(args[1]);
      if (!count) fail("malformed count " + quoted(args[1]) + " of element " + quoted(args[0]));
      for (const Element& e : header.elements)
        if (e.name == args[0] && (e.name == "vertex" || e.name == "face")) fail("second element " + quoted(args[0]));
      header.elements.push_back(Element{std::string(args[0]), *count, line, {}});
    } else if (keyword == "property") {
      if (header.elements.empty()) fail("property line before any element line");
      Property property;
      if (!args.empty() && args[0] == "list") {
        if (args.size() != 4) fail("list property needs a count type, an item type and a name");
        const std::optional<Scalar> count_type = scalar_type(args[1]);
        const std::optional<Scalar> item_type = scalar_type(args[2]);
        if (!count_type) fail("unknown property type " + quoted(args[1]));
        if (!item_type) fail("unknown property type " + quoted(args[2]));
        if (!is_integer(*count_type)) fail("list count type " + quoted(args[1]) + " is not an integer type");
        property = Property{std::string(args[3]), *item_type, true, *count_type};
      } else {
        if (args.size() != 2) fail("property line needs a type and a name, as in 'property float x'");
        const std::optional<Scalar> type = scalar_type(args[0]);
        if (!type) fail("unknown property type " + quoted(args[0]));
        property = Property{std::string(args[1]), *type, false, Scalar::uint8};
      }
      Element& element = header.elements.back();
      for (const Property& p : element.properties)
        if (p.name == property.name) fail("property " + quoted(p.name) + " declared twice in element " + quoted(element.name));
      element.properties.push_back(std::move(property));
    } else if (keyword == "end_header") {
      if (!args.empty()) fail("end_header followed by " + quoted(args[0]) + " on its line");
      if (!have_format) fail("no format line before end_header");
      header.data_offset = pos;
      return header;
    } else {
      fail("unknown header keyword " + quoted(keyword));
    }
  }
  throw InputError(path, 0, "the header has no end_header line (truncated, or not a PLY file)");
}

/// Where the reader finds the geometry in the header.
struct Layout {
  std::size_t vertex_element = 0;
  std::array<std::size_t, 3> xyz{};  ///< property indices of x, y, z
  std::size_t face_element = 0;
  std::size_t indices = 0;  ///< property index of the face corner list
};

Layout find_layout(const Header& header, const std::string& path) {
  Layout layout;
  const auto element_named = [&](std::string_view name) -> std::optional<std::size_t> {
    for (std::size_t e = 0; e < header.elements.size(); ++e)
      if (header.elements[e].name == name) return e;
    return std::nullopt;
  };
  const std::optional<std::size_t> vertex = element_named("vertex");
  if (!vertex) throw InputError(path, 0, "no 'vertex' element in the header");
  layout.vertex_element = *vertex;
  const Element& v = header.elements[*vertex];
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const char* name = axis == 0 ? "x" : axis == 1 ? "y" : "z";
    const auto it = std::find_if(v.properties.begin(), v.properties.end(),
                                 [&](const Property& p) { return p.name == name; });
    if (it == v.properties.end()) throw InputError(path, v.line, std::string("element 'vertex' has no property '") + name + "'");
    if (it->is_list) throw InputError(path, v.line, std::string("vertex property '") + name + "' is a list, not a number");
    layout.xyz[axis] = static_cast<std::size_t>(it - v.properties.begin());
  }

  const std::optional<std::size_t> face = element_named("face");
  if (!face) throw InputError(path, 0, "no 'face' element in the header (a point cloud?)");
  layout.face_element = *face;
  const Element& f = header.elements[*face];
  std::optional<std::size_t> indices;
  for (std::size_t k = 0; k < f.properties.size(); ++k) {
    if (f.properties[k].name != "vertex_indices" && f.properties[k].name != "vertex_index") continue;
    if (indices) throw InputError(path, f.line, "element 'face' has both vertex_indices and vertex_index");
    indices = k;
  }
  if (!indices) throw InputError(path, f.line, "element 'face' has no list property 'vertex_indices' or 'vertex_index'");
  const Property& list = f.properties[*indices];
  if (!list.is_list) throw InputError(path, f.line, "face property '" + list.name + "' is not a list");
  if (!is_integer(list.type)) throw InputError(path, f.line, "face property '" + list.name + "' has a non-integer item type");
  layout.indices = *indices;

  for (const Element& e : header.elements)
    if (e.count > 0 && e.properties.empty())
      throw InputError(path, e.line, "element " + quoted(e.name) + " has " + std::to_string(e.count) + " entries but no properties");
  return layout;
}

/// Faces index vertices by int. Checked after the counts are held against the data, which
/// refuses every count a file too small for it promises.
void check_vertex_count(const Element& vertex, const std::string& path) {
  if (vertex.count > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
    throw InputError(path, vertex.line, "too many vertices (" + std::to_string(vertex.count) + ") for int indices");
}

/// Collects the corners of one face and appends its fan triangles.
class FaceSink {
 public:
  FaceSink(const std::string& path, std::int64_t vertex_count) : path_(path), vertex_count_(vertex_count) {}
  void begin() { corners_.clear(); }
  /// \p where names the face for messages ("face 3" or the line).
  void corner(std::int64_t index, std::size_t line, const std::string& where) {
    if (index < 0 || index >= vertex_count_)
      throw InputError(path_, line, where + ": vertex index " + std::to_string(index) + " out of range (the file has " +
                                        std::to_string(vertex_count_) + " vertices)");
    corners_.push_back(static_cast<int>(index));
  }
  void end(MeshReadStats& stats, std::vector<int>& tri) {
    if (corners_.size() > 3) ++stats.polygons_triangulated;
    for (std::size_t k = 1; k + 1 < corners_.size(); ++k) tri.insert(tri.end(), {corners_[0], corners_[k], corners_[k + 1]});
  }

 private:
  const std::string& path_;
  std::int64_t vertex_count_;
  std::vector<int> corners_;
};

std::string corner_count_message(const std::string& where, std::uint64_t corners) {
  return where + ": face with " + std::to_string(corners) + " corner" + (corners == 1 ? "" : "s") + ", at least 3 needed";
}

/// Sizes V and tri for the header's vertex and face counts (checked against the data before)
/// and returns the sink that checks and collects the faces.
FaceSink start_mesh(const Header& header, const Layout& layout, const std::string& path, Vertices& V,
                    std::vector<int>& tri) {
  const Element& vertex = header.elements[layout.vertex_element];
  const Element& face = header.elements[layout.face_element];
  check_vertex_count(vertex, path);
  V.resize(static_cast<Eigen::Index>(vertex.count), 3);
  tri.reserve(static_cast<std::size_t>(face.count) * 3);
  return FaceSink(path, static_cast<std::int64_t>(vertex.count));
}

/// Reads the data section of an ascii file: one element entry per line, blank lines skipped.
void read_ascii(std::string_view data, const Header& header, const Layout& layout, const std::string& path,
                Vertices& V, std::vector<int>& tri, MeshReadStats& stats) {
  // Check the counts against the lines there are before anything is allocated.
  std::uint64_t lines_left = 0;
  for (std::size_t pos = 0; pos < data.size();) {
    std::size_t end = data.find('\n', pos);
    if (end == std::string_view::npos) end = data.size();
    if (!Words(data.substr(pos, end - pos)).at_end()) ++lines_left;
    pos = end + 1;
  }
  for (const Element& e : header.elements) {
    if (e.count > lines_left)
      throw InputError(path, e.line, "element " + quoted(e.name) + " promises " + counted(e.count, "line") +
                                         ", but the data holds only " + counted(lines_left, "more line") +
                                         " (truncated file or wrong count)");
    lines_left -= e.count;
  }
  FaceSink sink = start_mesh(header, layout, path, V, tri);

  std::size_t pos = 0;
  std::size_t line = header.lines;
  // The next non-blank line, if any.
  auto next_nonblank = [&]() -> std::optional<std::string_view> {
    while (pos < data.size()) {
      std::size_t end = data.find('\n', pos);
      if (end == std::string_view::npos) end = data.size();
      const std::string_view text = data.substr(pos, end - pos);
      pos = end + 1;
      ++line;
      if (!Words(text).at_end()) return text;
    }
    return std::nullopt;
  };
  // The check above guarantees there is one.
  auto next_line = [&]() -> std::string_view {
    if (const auto text = next_nonblank()) return *text;
    throw InputError(path, line, "unexpected end of data");
  };
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const Element& element = header.elements[e];
    const bool is_vertex = e == layout.vertex_element, is_face = e == layout.face_element;
    for (std::uint64_t i = 0; i < element.count; ++i) {
      Words words(next_line());
      auto fail = [&](const std::string& what) { throw InputError(path, line, what); };
      auto word = [&](const Property& p) {
        const std::string_view w = words.next();
        if (w.empty())
          fail(element.name + " " + std::to_string(i) + ": the line ends before property " + quoted(p.name) +
               " (element " + quoted(element.name) + " declares " + std::to_string(element.properties.size()) +
               " properties)");
        return w;
      };
      if (is_face) sink.begin();
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const Property& p = element.properties[k];
        if (!p.is_list) {
          const std::string_view w = word(p);
          const std::optional<double> value = parse_real(w);
          if (!value) fail("malformed number " + quoted(w) + " for property " + quoted(p.name));
          if (is_vertex) {
            for (int axis = 0; axis < 3; ++axis) {
              if (layout.xyz[static_cast<std::size_t>(axis)] != k) continue;
              if (!std::isfinite(*value)) fail("non-finite vertex coordinate " + quoted(w));
              V(static_cast<Eigen::Index>(i), axis) = *value;
            }
          }
          continue;
        }
        const std::string_view count_word = word(p);
        const std::optional<std::uint64_t> count = parse_unsigned(count_word);
        if (!count) fail("malformed list length " + quoted(count_word) + " for property " + quoted(p.name));
        const bool corners = is_face && k == layout.indices;
        const std::string where = "face " + std::to_string(i);
        if (corners && *count < 3) fail(corner_count_message(where, *count));
        // Items are taken until the count is reached or the line ends, so a huge count costs nothing.
        for (std::uint64_t item = 0; item < *count; ++item) {
          const std::string_view w = words.next();
          if (w.empty())
            fail("list " + quoted(p.name) + " promises " + std::to_string(*count) + " values, the line holds " +
                 std::to_string(item));
          if (corners) {
            std::int64_t index = 0;
            const auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), index);
            if (ec != std::errc() || ptr != w.data() + w.size()) fail("malformed vertex index " + quoted(w));
            sink.corner(index, line, where);
          } else if (!parse_real(w)) {
            fail("malformed number " + quoted(w) + " in list " + quoted(p.name));
          }
        }
      }
      if (!words.at_end())
        fail("more values than element " + quoted(element.name) + " declares (" + quoted(words.next()) + " and after)");
      if (is_face) sink.end(stats, tri);
    }
  }
  if (next_nonblank())
    throw InputError(path, line, "data after the last element (the header's counts do not match the data)");
}

constexpr bool host_is_big_endian() {
#if defined(__BYTE_ORDER__) && defined(__ORDER_BIG_ENDIAN__)
  return __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;
#else
  return false;
#endif
}

template <class T>
T load(const char* p, bool swap) {
  std::array<char, sizeof(T)> raw;
  std::memcpy(raw.data(), p, sizeof(T));
  if (swap) std::reverse(raw.begin(), raw.end());
  T value;
  std::memcpy(&value, raw.data(), sizeof(T));
  return value;
}

/// Calls \p use with the scalar of type \p t stored at \p p, as its own C++ type.
template <class Use>
auto with_scalar(Scalar t, const char* p, bool swap, Use use) {
  switch (t) {
    case Scalar::int8: return use(load<std::int8_t>(p, swap));
    case Scalar::uint8: return use(load<std::uint8_t>(p, swap));
    case Scalar::int16: return use(load<std::int16_t>(p, swap));
    case Scalar::uint16: return use(load<std::uint16_t>(p, swap));
    case Scalar::int32: return use(load<std::int32_t>(p, swap));
    case Scalar::uint32: return use(load<std::uint32_t>(p, swap));
    case Scalar::float32: return use(load<float>(p, swap));
    case Scalar::float64: return use(load<double>(p, swap));
  }
  return use(0);
}

double load_real(Scalar t, const char* p, bool swap) {
  return with_scalar(t, p, swap, [](auto value) { return static_cast<double>(value); });
}

/// \pre is_integer(t)
std::int64_t load_integer(Scalar t, const char* p, bool swap) {
  return with_scalar(t, p, swap, [](auto value) -> std::int64_t {
    if constexpr (std::is_integral_v<decltype(value)>)
      return value;
    else
      return 0;
  });
}

/// Reads the data section of a binary file.
void read_binary(std::string_view data, const Header& header, const Layout& layout, const std::string& path,
                 Vertices& V, std::vector<int>& tri, MeshReadStats& stats) {
  const bool swap = (header.format == Format::binary_big_endian) != host_is_big_endian();
  // Check the counts against the bytes there are before anything is allocated: an entry takes
  // at least its scalars and list lengths, a face at least three corners.
  std::vector<std::uint64_t> fixed_size(header.elements.size(), 0);
  std::uint64_t bytes_left = data.size();
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const Element& element = header.elements[e];
    std::uint64_t least = 0;
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
      const Property& p = element.properties[k];
      least += p.is_list ? size_of(p.count_type) : size_of(p.type);
      if (!p.is_list) fixed_size[e] += size_of(p.type);
      if (p.is_list && e == layout.face_element && k == layout.indices) least += 3 * size_of(p.type);
    }
    if (element.count > 0 && element.count > bytes_left / least)
      throw InputError(path, element.line, "element " + quoted(element.name) + " promises " +
                                               counted(element.count, "entry", "entries") + " of at least " + counted(least, "byte") +
                                               ", but the data holds only " + counted(bytes_left, "more byte") +
                                               " (truncated file or wrong count)");
    bytes_left -= element.count * least;
  }
  FaceSink sink = start_mesh(header, layout, path, V, tri);

  const char* pos = data.data();
  const char* const end = data.data() + data.size();
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const Element& element = header.elements[e];
    const bool is_vertex = e == layout.vertex_element, is_face = e == layout.face_element;
    const bool all_scalar = std::none_of(element.properties.begin(), element.properties.end(),
                                         [](const Property& p) { return p.is_list; });
    if (!is_vertex && !is_face && all_scalar) {
      // The check above held every list at its shortest; longer lists before may leave less.
      const std::uint64_t skip = element.count * fixed_size[e];  // no overflow: checked above
      if (skip > static_cast<std::uint64_t>(end - pos))
        throw InputError(path, 0, "element " + quoted(element.name) + ": the data ends " +
                                      counted(skip - static_cast<std::uint64_t>(end - pos), "byte") +
                                      " early (truncated file)");
      pos += skip;
      continue;
    }
    for (std::uint64_t i = 0; i < element.count; ++i) {
      const std::string where = element.name + " " + std::to_string(i);
      auto need = [&](std::uint64_t bytes, const Property& p) {
        if (bytes > static_cast<std::uint64_t>(end - pos))
          throw InputError(path, 0, where + ", property " + quoted(p.name) + ": the data ends " +
                                        std::to_string(bytes - static_cast<std::uint64_t>(end - pos)) +
                                        " bytes early (truncated file)");
      };
      if (is_face) sink.begin();
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const Property& p = element.properties[k];
        if (!p.is_list) {
          need(size_of(p.type), p);
          if (is_vertex) {
            for (int axis = 0; axis < 3; ++axis) {
              if (layout.xyz[static_cast<std::size_t>(axis)] != k) continue;
              const double value = load_real(p.type, pos, swap);
              if (!std::isfinite(value)) throw InputError(path, 0, where + ": non-finite vertex coordinate");
              V(static_cast<Eigen::Index>(i), axis) = value;
            }
          }
          pos += size_of(p.type);
          continue;
        }
        need(size_of(p.count_type), p);
        const std::int64_t count = load_integer(p.count_type, pos, swap);
        pos += size_of(p.count_type);
        if (count < 0) throw InputError(path, 0, where + ": negative list length " + std::to_string(count) + " of " + quoted(p.name));
        const auto items = static_cast<std::uint64_t>(count);
        const bool corners = is_face && k == layout.indices;
        if (corners && items < 3) throw InputError(path, 0, corner_count_message(where, items));
        need(items * size_of(p.type), p);  // items < 2^32 and sizes <= 8: no overflow
        if (corners)
          for (std::uint64_t item = 0; item < items; ++item)
            sink.corner(load_integer(p.type, pos + item * size_of(p.type), swap), 0, where);
        pos += items * size_of(p.type);
      }
      if (is_face) sink.end(stats, tri);
    }
  }
  if (pos != end)
    throw InputError(path, 0, std::to_string(end - pos) +
                                  " bytes of data after the last element (the header does not describe the data)");
}

}  // namespace

LoadedMesh parse_ply(std::string_view bytes, const std::string& path) {
  const Header header = parse_header(bytes, path);
  const Layout layout = find_layout(header, path);
  const std::string_view data = bytes.substr(header.data_offset);
  LoadedMesh loaded;
  std::vector<int> tri;
  if (header.format == Format::ascii)
    read_ascii(data, header, layout, path, loaded.mesh.V, tri, loaded.stats);
  else
    read_binary(data, header, layout, path, loaded.mesh.V, tri, loaded.stats);
  if (tri.empty()) throw InputError(path, 0, "no faces");
  loaded.mesh.F = Eigen::Map<const Faces>(tri.data(), static_cast<Eigen::Index>(tri.size() / 3), 3);
  finish_loaded_mesh(loaded, path);
  return loaded;
}

}  // namespace seqsim
