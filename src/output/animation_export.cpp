#include "seqsim/output/animation_export.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/io/atomic_file.hpp"
#include "seqsim/io/obj_writer.hpp"

namespace seqsim {
namespace {

void append_u32(std::string& out, std::uint32_t value, bool big_endian) {
  for (int k = 0; k < 4; ++k) {
    const int shift = big_endian ? 8 * (3 - k) : 8 * k;
    out.push_back(static_cast<char>((value >> shift) & 0xffu));
  }
}

void append_f32(std::string& out, float value, bool big_endian) {
  std::uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  append_u32(out, bits, big_endian);
}

std::uint32_t checked_u32(std::size_t value, const std::string& what, const std::string& path) {
  if (value > std::numeric_limits<std::uint32_t>::max())
    throw Error(path + ": " + what + " (" + std::to_string(value) + ") does not fit the format's 32-bit field");
  return static_cast<std::uint32_t>(value);
}

/// "x.pc2" -> "x.obj".
std::string base_mesh_beside(const std::string& path) {
  return std::filesystem::path(path).replace_extension(".obj").string();
}

class ObjDirectoryWriter final : public AnimationWriter {
 public:
  ObjDirectoryWriter(std::string directory, std::size_t frames) : directory_(std::move(directory)), frames_(frames) {
    std::error_code ec;
    std::filesystem::create_directories(directory_, ec);
    if (ec) throw OutputError("cannot create the export directory " + directory_ + ": " + ec.message());
  }
  void add(const TriangleSoup& frame) override { write_obj(frame_path(written_++), frame); }
  void finish() override {
    if (written_ != frames_)
      throw Error(directory_ + ": " + std::to_string(written_) + " frames written, " + std::to_string(frames_) + " announced");
    // Frame files of a longer earlier export would read as part of this one.
    for (std::size_t k = written_;; ++k) {
      std::error_code ec;
      if (!std::filesystem::remove(frame_path(k), ec)) break;
    }
  }

 private:
  std::string frame_path(std::size_t k) const {
    char name[40];
    std::snprintf(name, sizeof name, "frame_%04zu.obj", k);
    return (std::filesystem::path(directory_) / name).string();
  }
  std::string directory_;
  std::size_t frames_;
  std::size_t written_ = 0;
};

/// PC2 and MDD: the same positions, in other byte orders behind other headers.
class PointCacheWriter final : public AnimationWriter {
 public:
  PointCacheWriter(std::string path, std::size_t frames, AnimationFormat format, double fps)
      : path_(std::move(path)), frames_(frames), format_(format), fps_(fps), file_(path_) {
    checked_u32(frames, "the frame count", path_);
  }
  void add(const TriangleSoup& frame) override {
    const bool big = format_ == AnimationFormat::mdd;
    if (written_ == 0) {
      points_ = static_cast<std::size_t>(frame.V.rows());
      base_ = frame;
      std::string header;
      if (format_ == AnimationFormat::pc2) {
        header.append("POINTCACHE2", 11);
        header.push_back('\0');
        append_u32(header, 1, false);  // file version
        append_u32(header, checked_u32(points_, "the vertex count", path_), false);
        append_f32(header, 0.0f, false);  // start frame
        append_f32(header, 1.0f, false);  // sampling: one sample per frame
        append_u32(header, static_cast<std::uint32_t>(frames_), false);
      } else {
        append_u32(header, static_cast<std::uint32_t>(frames_), true);
        append_u32(header, checked_u32(points_, "the vertex count", path_), true);
        for (std::size_t k = 0; k < frames_; ++k) append_f32(header, static_cast<float>(static_cast<double>(k) / fps_), true);
      }
      file_.stream().write(header.data(), static_cast<std::streamsize>(header.size()));
    } else if (static_cast<std::size_t>(frame.V.rows()) != points_) {
      throw Error("cannot write output frame " + std::to_string(written_) + " to the point cache " + path_ + ": it has " +
                  std::to_string(frame.V.rows()) + " vertices, the first frame " + std::to_string(points_) +
                  " (a point cache needs one vertex count; export to a .glb or an OBJ directory instead)");
    }
    if (written_ >= frames_) throw Error(path_ + ": more frames than the " + std::to_string(frames_) + " announced");
    std::string block;
    block.reserve(points_ * 12);
    for (Eigen::Index i = 0; i < frame.V.rows(); ++i)
      for (int c = 0; c < 3; ++c) append_f32(block, static_cast<float>(frame.V(i, c)), big);
    file_.stream().write(block.data(), static_cast<std::streamsize>(block.size()));
    ++written_;
  }
  void finish() override {
    if (written_ != frames_)
      throw Error(path_ + ": " + std::to_string(written_) + " frames written, " + std::to_string(frames_) + " announced");
    if (frames_ == 0) throw Error(path_ + ": a point cache needs at least one frame");
    write_obj(base_mesh_path(), base_);
    file_.commit();
  }
  std::string base_mesh_path() const override { return base_mesh_beside(path_); }

 private:
  std::string path_;
  std::size_t frames_;
  AnimationFormat format_;
  double fps_;
  AtomicFile file_;
  std::size_t points_ = 0;
  std::size_t written_ = 0;
  TriangleSoup base_;
};

/// glTF 2.0 binary. Frames are kept (as float32, turned to +Y up) until finish(): accessors
/// need their bounds in the JSON, which comes before the binary chunk.
class GlbWriter final : public AnimationWriter {
 public:
  GlbWriter(std::string path, std::size_t frames, const AnimationSettings& settings)
      : path_(std::move(path)), frames_(frames), settings_(settings) {
    positions_.reserve(frames);
    faces_.reserve(frames);
  }
  void add(const TriangleSoup& frame) override {
    if (positions_.size() >= frames_) throw Error(path_ + ": more frames than the " + std::to_string(frames_) + " announced");
    std::vector<float> p(static_cast<std::size_t>(frame.V.rows()) * 3);
    const int up = axis_index(settings_.up);
    for (Eigen::Index i = 0; i < frame.V.rows(); ++i) {
      const double x = frame.V(i, 0), y = frame.V(i, 1), z = frame.V(i, 2);
      // Proper rotations taking the frames' up axis to +Y.
      const std::array<double, 3> q = up == 1 ? std::array<double, 3>{x, y, z}
                                      : up == 2 ? std::array<double, 3>{x, z, -y}
                                                : std::array<double, 3>{-y, x, z};
      for (int c = 0; c < 3; ++c) p[static_cast<std::size_t>(i) * 3 + static_cast<std::size_t>(c)] = static_cast<float>(q[static_cast<std::size_t>(c)]);
    }
    auto f = std::make_shared<std::vector<std::uint32_t>>(static_cast<std::size_t>(frame.F.rows()) * 3);
    for (Eigen::Index t = 0; t < frame.F.rows(); ++t)
      for (int c = 0; c < 3; ++c) (*f)[static_cast<std::size_t>(t) * 3 + static_cast<std::size_t>(c)] = static_cast<std::uint32_t>(frame.F(t, c));
    positions_.push_back(std::move(p));
    // Frames of one topology share one copy of the faces.
    if (!faces_.empty() && *faces_.back() == *f) faces_.push_back(faces_.back());
    else faces_.push_back(std::move(f));
  }
  void finish() override;

 private:
  /// Appends \p bytes to the binary chunk at a 4-byte boundary and adds a buffer view.
  int add_view(const void* bytes, std::size_t size, int target);
  int add_accessor(int view, int component_type, std::size_t count, const char* type, nlohmann::json min = nullptr,
                   nlohmann::json max = nullptr);
  int add_positions(const std::vector<float>& p);

  std::string path_;
  std::size_t frames_;
  AnimationSettings settings_;
  std::vector<std::vector<float>> positions_;
  std::vector<std::shared_ptr<const std::vector<std::uint32_t>>> faces_;
  std::string bin_;
  nlohmann::json views_ = nlohmann::json::array();
  nlohmann::json accessors_ = nlohmann::json::array();
};

constexpr int gl_float = 5126, gl_unsigned_int = 5125;
constexpr int gl_array_buffer = 34962, gl_element_array_buffer = 34963;

int GlbWriter::add_view(const void* bytes, std::size_t size, int target) {
  while (bin_.size() % 4 != 0) bin_.push_back('\0');
  nlohmann::json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", size}};
  if (target != 0) view["target"] = target;
  bin_.append(static_cast<const char*>(bytes), size);
  views_.push_back(view);
  return static_cast<int>(views_.size()) - 1;
}

int GlbWriter::add_accessor(int view, int component_type, std::size_t count, const char* type, nlohmann::json min,
                            nlohmann::json max) {
  nlohmann::json accessor = {{"componentType", component_type}, {"count", count}, {"type", type}};
  if (view >= 0) accessor["bufferView"] = view;
  if (!min.is_null()) accessor["min"] = min;
  if (!max.is_null()) accessor["max"] = max;
  accessors_.push_back(accessor);
  return static_cast<int>(accessors_.size()) - 1;
}

int GlbWriter::add_positions(const std::vector<float>& p) {
  std::array<float, 3> lo{}, hi{};
  lo.fill(std::numeric_limits<float>::infinity());
  hi.fill(-std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], p[i]);
    hi[i % 3] = std::max(hi[i % 3], p[i]);
  }
  if (p.empty()) lo.fill(0.0f), hi.fill(0.0f);
  const int view = add_view(p.data(), p.size() * sizeof(float), gl_array_buffer);
  return add_accessor(view, gl_float, p.size() / 3, "VEC3", lo, hi);
}

void GlbWriter::finish() {
  const std::size_t n = positions_.size();
  if (n != frames_) throw Error(path_ + ": " + std::to_string(n) + " frames written, " + std::to_string(frames_) + " announced");
  if (n == 0) throw Error(path_ + ": a glTF animation needs at least one frame");
  bool one_mesh = true;
  for (std::size_t k = 1; k < n && one_mesh; ++k)
    one_mesh = *faces_[k] == *faces_[0] && positions_[k].size() == positions_[0].size();
  const double fps = settings_.fps;
  nlohmann::json nodes = nlohmann::json::array(), meshes = nlohmann::json::array(), animation_channels = nlohmann::json::array(),
                 animation_samplers = nlohmann::json::array(), scene_nodes = nlohmann::json::array();
  auto add_indices = [&](const std::vector<std::uint32_t>& f, std::size_t vertices) {
    const auto largest = f.empty() ? 0u : *std::max_element(f.begin(), f.end());
    if (!f.empty() && largest >= vertices) throw Error(path_ + ": a face refers to a vertex past the frame's vertices");
    const int view = add_view(f.data(), f.size() * sizeof(std::uint32_t), gl_element_array_buffer);
    return add_accessor(view, gl_unsigned_int, f.size(), "SCALAR", {0}, {largest});
  };
  if (one_mesh) {
    const std::vector<float>& base = positions_[0];
    nlohmann::json primitive = {{"attributes", {{"POSITION", add_positions(base)}}},
                                {"indices", add_indices(*faces_[0], base.size() / 3)},
                                {"mode", 4}};
    nlohmann::json mesh = {{"name", "seqsim animation"}};
    if (n > 1) {
      nlohmann::json targets = nlohmann::json::array(), names = nlohmann::json::array();
      std::vector<float> delta(base.size());
      for (std::size_t k = 1; k < n; ++k) {
        for (std::size_t i = 0; i < base.size(); ++i) delta[i] = positions_[k][i] - base[i];
        targets.push_back({{"POSITION", add_positions(delta)}});
        char name[40];
        std::snprintf(name, sizeof name, "frame_%04zu", k);
        names.push_back(name);
        positions_[k] = {};  // no longer needed: keep the peak at one copy
      }
      primitive["targets"] = targets;
      mesh["weights"] = std::vector<float>(n - 1, 0.0f);
      mesh["extras"] = {{"targetNames", names}};
      // Weights of frame k at time k / fps: target k - 1 at 1, all others 0 (frame 0: all 0).
      // As a sparse accessor: the n x (n - 1) table has only n - 1 ones.
      std::vector<float> times(n);
      for (std::size_t k = 0; k < n; ++k) times[k] = static_cast<float>(static_cast<double>(k) / fps);
      const int input = add_accessor(add_view(times.data(), times.size() * sizeof(float), 0), gl_float, n, "SCALAR",
                                     {times.front()}, {times.back()});
      std::vector<std::uint32_t> indices;
      for (std::size_t k = 1; k < n; ++k) indices.push_back(checked_u32(k * (n - 1) + (k - 1), "the weight table", path_));
      const std::vector<float> ones(n - 1, 1.0f);
      const int index_view = add_view(indices.data(), indices.size() * sizeof(std::uint32_t), 0);
      const int value_view = add_view(ones.data(), ones.size() * sizeof(float), 0);
      const int output = add_accessor(-1, gl_float, n * (n - 1), "SCALAR");
      accessors_[static_cast<std::size_t>(output)]["sparse"] = {
          {"count", n - 1},
          {"indices", {{"bufferView", index_view}, {"componentType", gl_unsigned_int}}},
          {"values", {{"bufferView", value_view}}}};
      animation_samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
      animation_channels.push_back({{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}});
    }
    mesh["primitives"] = nlohmann::json::array({primitive});
    meshes.push_back(mesh);
    nodes.push_back({{"name", "seqsim animation"}, {"mesh", 0}});
    scene_nodes.push_back(0);
  } else {
    // One node per frame, shown (scale 1) from its time to the next frame's, hidden (scale 0)
    // otherwise; step interpolation holds each key until the next.
    for (std::size_t k = 0; k < n; ++k) {
      nlohmann::json primitive = {{"attributes", {{"POSITION", add_positions(positions_[k])}}},
                                  {"indices", add_indices(*faces_[k], positions_[k].size() / 3)},
                                  {"mode", 4}};
      positions_[k] = {};
      faces_[k].reset();
      char name[40];
      std::snprintf(name, sizeof name, "frame_%04zu", k);
      meshes.push_back({{"name", name}, {"primitives", nlohmann::json::array({primitive})}});
      nlohmann::json node = {{"name", name}, {"mesh", k}};
      if (k > 0) node["scale"] = {0.0, 0.0, 0.0};
      nodes.push_back(node);
      scene_nodes.push_back(k);
      if (n == 1) continue;
      std::vector<float> times, scales;
      auto key = [&](std::size_t frame, float scale) {
        times.push_back(static_cast<float>(static_cast<double>(frame) / fps));
        scales.insert(scales.end(), {scale, scale, scale});
      };
      if (k > 0) key(0, 0.0f);
      key(k, 1.0f);
      if (k + 1 < n) key(k + 1, 0.0f);
      const int input = add_accessor(add_view(times.data(), times.size() * sizeof(float), 0), gl_float, times.size(),
                                     "SCALAR", {times.front()}, {times.back()});
      const int output = add_accessor(add_view(scales.data(), scales.size() * sizeof(float), 0), gl_float, times.size(), "VEC3");
      animation_samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "STEP"}});
      animation_channels.push_back({{"sampler", animation_samplers.size() - 1}, {"target", {{"node", k}, {"path", "scale"}}}});
    }
  }
  while (bin_.size() % 4 != 0) bin_.push_back('\0');
  nlohmann::json document = {{"asset", {{"version", "2.0"}, {"generator", "seqsim"}}},
                             {"scene", 0},
                             {"scenes", nlohmann::json::array({{{"nodes", scene_nodes}}})},
                             {"nodes", nodes},
                             {"meshes", meshes},
                             {"buffers", nlohmann::json::array({{{"byteLength", bin_.size()}}})},
                             {"bufferViews", views_},
                             {"accessors", accessors_}};
  if (!animation_channels.empty())
    document["animations"] =
        nlohmann::json::array({{{"name", "seqsim animation"}, {"channels", animation_channels}, {"samplers", animation_samplers}}});
  std::string json = document.dump();
  while (json.size() % 4 != 0) json.push_back(' ');
  const std::size_t total = 12 + 8 + json.size() + 8 + bin_.size();
  std::string header;
  append_u32(header, 0x46546C67u, false);  // "glTF"
  append_u32(header, 2, false);
  append_u32(header, checked_u32(total, "the file size", path_), false);
  append_u32(header, static_cast<std::uint32_t>(json.size()), false);
  append_u32(header, 0x4E4F534Au, false);  // "JSON"
  AtomicFile file(path_);
  file.stream().write(header.data(), static_cast<std::streamsize>(header.size()));
  file.stream().write(json.data(), static_cast<std::streamsize>(json.size()));
  std::string bin_header;
  append_u32(bin_header, static_cast<std::uint32_t>(bin_.size()), false);
  append_u32(bin_header, 0x004E4942u, false);  // "BIN\0"
  file.stream().write(bin_header.data(), static_cast<std::streamsize>(bin_header.size()));
  file.stream().write(bin_.data(), static_cast<std::streamsize>(bin_.size()));
  file.commit();
}

}  // namespace

AnimationFormat animation_format_of(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  if (extension == ".pc2") return AnimationFormat::pc2;
  if (extension == ".mdd") return AnimationFormat::mdd;
  if (extension == ".glb") return AnimationFormat::glb;
  return AnimationFormat::obj_directory;
}

std::string animation_format_name(AnimationFormat format) {
  switch (format) {
    case AnimationFormat::pc2: return "pc2";
    case AnimationFormat::mdd: return "mdd";
    case AnimationFormat::glb: return "glb";
    case AnimationFormat::obj_directory: break;
  }
  return "obj";
}

std::unique_ptr<AnimationWriter> open_animation(const std::string& path, std::size_t frame_count,
                                                const AnimationSettings& settings) {
  if (!(settings.fps > 0.0) || !std::isfinite(settings.fps)) throw Error("the animation frame rate must be positive and finite");
  const AnimationFormat format = animation_format_of(path);
  switch (format) {
    case AnimationFormat::pc2:
    case AnimationFormat::mdd: return std::make_unique<PointCacheWriter>(path, frame_count, format, settings.fps);
    case AnimationFormat::glb: return std::make_unique<GlbWriter>(path, frame_count, settings);
    case AnimationFormat::obj_directory: break;
  }
  return std::make_unique<ObjDirectoryWriter>(path, frame_count);
}

}  // namespace seqsim
