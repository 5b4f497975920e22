// The animation exporters against their formats' specifications, read back here by readers
// written from the specifications (not by the exporters' code).

#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "seqsim/core/error.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/output/animation_export.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

std::vector<TriangleSoup> breathing(int frames, int subdivisions = 2) {
  std::vector<TriangleSoup> out;
  for (int k = 0; k < frames; ++k) {
    TriangleSoup f = icosphere(subdivisions, 0.5);
    f.V.col(0) *= 1.0 + 0.3 * std::sin(0.7 * k);
    f.V.col(1).array() += 0.01 * k + 1.0;
    out.push_back(f);
  }
  return out;
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::uint32_t u32(const std::string& b, std::size_t at, bool big = false) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) {
    const auto byte = static_cast<std::uint32_t>(static_cast<unsigned char>(b.at(at + static_cast<std::size_t>(k))));
    v |= byte << (big ? 8 * (3 - k) : 8 * k);
  }
  return v;
}

float f32(const std::string& b, std::size_t at, bool big = false) {
  const std::uint32_t bits = u32(b, at, big);
  float v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

void write_all(const std::string& path, const std::vector<TriangleSoup>& frames, AnimationSettings settings = {}) {
  const auto writer = open_animation(path, frames.size(), settings);
  for (const auto& f : frames) writer->add(f);
  writer->finish();
}

/// No temporary file left beside the outputs.
void check_no_temporaries(const std::string& directory) {
  for (const auto& entry : std::filesystem::directory_iterator(directory))
    CHECK_FALSE(entry.path().filename().string().find(".tmp.") != std::string::npos);
}

struct Glb {
  nlohmann::json json;
  std::string bin;
};

Glb read_glb(const std::string& path) {
  const std::string b = bytes_of(path);
  REQUIRE(b.size() >= 28);
  CHECK(b.substr(0, 4) == "glTF");
  CHECK(u32(b, 4) == 2);
  CHECK(u32(b, 8) == b.size());
  const std::uint32_t json_length = u32(b, 12);
  CHECK(json_length % 4 == 0);
  CHECK(b.substr(16, 4) == "JSON");
  Glb glb;
  glb.json = nlohmann::json::parse(b.substr(20, json_length));
  const std::size_t bin_at = 20 + json_length;
  const std::uint32_t bin_length = u32(b, bin_at);
  CHECK(bin_length % 4 == 0);
  CHECK(b.substr(bin_at + 4, 4) == std::string("BIN\0", 4));
  CHECK(bin_at + 8 + bin_length == b.size());
  glb.bin = b.substr(bin_at + 8, bin_length);
  CHECK(glb.json["buffers"][0]["byteLength"].get<std::size_t>() == bin_length);
  return glb;
}

/// The float values of accessor \p a (dense or sparse over zeros).
std::vector<float> accessor_floats(const Glb& glb, int a) {
  const auto& acc = glb.json["accessors"][static_cast<std::size_t>(a)];
  REQUIRE(acc["componentType"] == 5126);
  const std::size_t width = acc["type"] == "VEC3" ? 3 : 1;
  std::vector<float> values(acc["count"].get<std::size_t>() * width, 0.0f);
  auto view_offset = [&](int v) {
    const auto& view = glb.json["bufferViews"][static_cast<std::size_t>(v)];
    return view.value("byteOffset", std::size_t{0});
  };
  if (acc.contains("bufferView")) {
    const std::size_t at = view_offset(acc["bufferView"]) + acc.value("byteOffset", std::size_t{0});
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = f32(glb.bin, at + 4 * i);
  }
  if (acc.contains("sparse")) {
    const auto& sparse = acc["sparse"];
    REQUIRE(sparse["indices"]["componentType"] == 5125);
    const std::size_t ia = view_offset(sparse["indices"]["bufferView"]), va = view_offset(sparse["values"]["bufferView"]);
    for (std::size_t k = 0; k < sparse["count"].get<std::size_t>(); ++k) {
      const std::uint32_t index = u32(glb.bin, ia + 4 * k);
      for (std::size_t c = 0; c < width; ++c) values.at(index * width + c) = f32(glb.bin, va + 4 * (k * width + c));
    }
  }
  if (acc.contains("min")) {  // bounds, as the specification requires for positions
    for (std::size_t c = 0; c < width; ++c) {
      float lo = std::numeric_limits<float>::infinity(), hi = -lo;
      for (std::size_t i = c; i < values.size(); i += width) lo = std::min(lo, values[i]), hi = std::max(hi, values[i]);
      CHECK(acc["min"][c].get<float>() == lo);
      CHECK(acc["max"][c].get<float>() == hi);
    }
  }
  return values;
}

}  // namespace

TEST_CASE("animation formats follow the file name") {
  CHECK(animation_format_of("a/b.pc2") == AnimationFormat::pc2);
  CHECK(animation_format_of("b.MDD") == AnimationFormat::mdd);
  CHECK(animation_format_of("b.glb") == AnimationFormat::glb);
  CHECK(animation_format_of("frames") == AnimationFormat::obj_directory);
  CHECK(animation_format_of("frames/") == AnimationFormat::obj_directory);
}

TEST_CASE("PC2: header fields, size, and positions to float precision, with the base mesh beside it") {
  const std::string dir = test::fresh_directory("pc2");
  const auto frames = breathing(7);
  write_all(dir + "/a.pc2", frames);
  const std::string b = bytes_of(dir + "/a.pc2");
  const std::size_t points = static_cast<std::size_t>(frames[0].V.rows());
  CHECK(b.substr(0, 12) == std::string("POINTCACHE2\0", 12));
  CHECK(u32(b, 12) == 1);       // version
  CHECK(u32(b, 16) == points);  // points
  CHECK(f32(b, 20) == 0.0f);    // start frame
  CHECK(f32(b, 24) == 1.0f);    // sampling
  CHECK(u32(b, 28) == 7);       // samples
  REQUIRE(b.size() == 32 + 7 * points * 12);
  for (std::size_t k = 0; k < 7; ++k)
    for (std::size_t i = 0; i < points; ++i)
      for (std::size_t c = 0; c < 3; ++c)
        CHECK(std::abs(f32(b, 32 + 12 * (k * points + i) + 4 * c) - frames[k].V(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c))) < 1e-6);
  const TriangleSoup base = read_mesh(dir + "/a.obj").mesh;
  CHECK(base.F == frames[0].F);
  CHECK((base.V - frames[0].V).cwiseAbs().maxCoeff() < 1e-6);
  check_no_temporaries(dir);
}

TEST_CASE("MDD: big-endian header, one time per frame in seconds, positions") {
  const std::string dir = test::fresh_directory("mdd");
  const auto frames = breathing(5);
  write_all(dir + "/a.mdd", frames, {20.0, Axis::Y});
  const std::string b = bytes_of(dir + "/a.mdd");
  const std::size_t points = static_cast<std::size_t>(frames[0].V.rows());
  CHECK(u32(b, 0, true) == 5);
  CHECK(u32(b, 4, true) == points);
  for (std::size_t k = 0; k < 5; ++k) CHECK(f32(b, 8 + 4 * k, true) == Approx(k / 20.0));
  const std::size_t data = 8 + 4 * 5;
  REQUIRE(b.size() == data + 5 * points * 12);
  for (std::size_t k = 0; k < 5; ++k)
    for (std::size_t i = 0; i < points; i += 7)
      for (std::size_t c = 0; c < 3; ++c)
        CHECK(std::abs(f32(b, data + 12 * (k * points + i) + 4 * c, true) -
                       frames[k].V(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c))) < 1e-6);
  CHECK(std::filesystem::exists(dir + "/a.obj"));
}

TEST_CASE("a point cache refuses a frame with another vertex count and leaves no file") {
  const std::string dir = test::fresh_directory("pc2-topology");
  std::vector<TriangleSoup> frames = breathing(3);
  frames.push_back(icosphere(1, 0.5));
  for (const char* name : {"/a.pc2", "/a.mdd"}) {
    const auto writer = open_animation(dir + name, frames.size(), {});
    for (std::size_t k = 0; k + 1 < frames.size(); ++k) writer->add(frames[k]);
    try {
      writer->add(frames.back());
      FAIL("accepted a frame with another vertex count");
    } catch (const Error& error) {
      CHECK_THAT(error.what(), Contains(dir + name) && Contains("output frame 3") && Contains("vertices"));
    }
  }
  CHECK_FALSE(std::filesystem::exists(dir + "/a.pc2"));
  CHECK_FALSE(std::filesystem::exists(dir + "/a.mdd"));
  check_no_temporaries(dir);
}

TEST_CASE("glTF with shared faces: one mesh, a morph target per later frame, weights keyed per frame") {
  const std::string dir = test::fresh_directory("glb-morph");
  const auto frames = breathing(6);
  write_all(dir + "/a.glb", frames, {30.0, Axis::Y});
  const Glb glb = read_glb(dir + "/a.glb");
  CHECK(glb.json["asset"]["version"] == "2.0");
  REQUIRE(glb.json["meshes"].size() == 1);
  const auto& primitive = glb.json["meshes"][0]["primitives"][0];
  CHECK(primitive["mode"] == 4);
  REQUIRE(primitive["targets"].size() == 5);
  const std::vector<float> base = accessor_floats(glb, primitive["attributes"]["POSITION"]);
  std::vector<std::vector<float>> targets;
  for (const auto& t : primitive["targets"]) targets.push_back(accessor_floats(glb, t["POSITION"]));
  // Faces.
  const auto& indices = glb.json["accessors"][primitive["indices"].get<std::size_t>()];
  CHECK(indices["componentType"] == 5125);
  REQUIRE(indices["count"].get<Eigen::Index>() == frames[0].F.size());
  const std::size_t at = glb.json["bufferViews"][indices["bufferView"].get<std::size_t>()].value("byteOffset", std::size_t{0});
  for (Eigen::Index f = 0; f < frames[0].F.rows(); ++f)
    for (int c = 0; c < 3; ++c) CHECK(u32(glb.bin, at + 4 * static_cast<std::size_t>(3 * f + c)) == static_cast<std::uint32_t>(frames[0].F(f, c)));
  // The animation: times k / fps, and at time k the weights select frame k.
  const auto& animation = glb.json["animations"][0];
  REQUIRE(animation["channels"].size() == 1);
  CHECK(animation["channels"][0]["target"]["path"] == "weights");
  const auto& sampler = animation["samplers"][animation["channels"][0]["sampler"].get<std::size_t>()];
  const std::vector<float> times = accessor_floats(glb, sampler["input"]);
  const std::vector<float> weights = accessor_floats(glb, sampler["output"]);
  REQUIRE(times.size() == 6);
  REQUIRE(weights.size() == 6 * 5);
  for (std::size_t k = 0; k < 6; ++k) {
    CHECK(times[k] == Approx(k / 30.0));
    double worst = 0.0;
    for (Eigen::Index i = 0; i < frames[k].V.rows(); ++i)
      for (int c = 0; c < 3; ++c) {
        double p = base[static_cast<std::size_t>(3 * i + c)];
        for (std::size_t t = 0; t < 5; ++t) p += weights[k * 5 + t] * targets[t][static_cast<std::size_t>(3 * i + c)];
        worst = std::max(worst, std::abs(p - frames[k].V(i, c)));
      }
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("glTF turns frames of another up axis to +Y up") {
  const std::string dir = test::fresh_directory("glb-up");
  std::vector<TriangleSoup> frames = breathing(1);
  write_all(dir + "/z.glb", frames, {25.0, Axis::Z});
  const Glb glb = read_glb(dir + "/z.glb");
  CHECK_FALSE(glb.json.contains("animations"));
  const std::vector<float> p = accessor_floats(glb, glb.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"]);
  for (Eigen::Index i = 0; i < frames[0].V.rows(); ++i) {
    CHECK(std::abs(p[static_cast<std::size_t>(3 * i)] - frames[0].V(i, 0)) < 1e-6);
    CHECK(std::abs(p[static_cast<std::size_t>(3 * i + 1)] - frames[0].V(i, 2)) < 1e-6);   // up
    CHECK(std::abs(p[static_cast<std::size_t>(3 * i + 2)] + frames[0].V(i, 1)) < 1e-6);
  }
}

TEST_CASE("glTF with changing faces: one node per frame, shown only during its frame") {
  const std::string dir = test::fresh_directory("glb-nodes");
  std::vector<TriangleSoup> frames;
  for (int k = 0; k < 4; ++k) frames.push_back(breathing(1, k % 2 ? 1 : 2)[0]);
  write_all(dir + "/a.glb", frames, {10.0, Axis::Y});
  const Glb glb = read_glb(dir + "/a.glb");
  REQUIRE(glb.json["nodes"].size() == 4);
  REQUIRE(glb.json["scenes"][0]["nodes"].size() == 4);
  const auto& animation = glb.json["animations"][0];
  REQUIRE(animation["channels"].size() == 4);
  for (std::size_t node = 0; node < 4; ++node) {
    const std::size_t mesh = glb.json["nodes"][node]["mesh"];
    const std::vector<float> p = accessor_floats(glb, glb.json["meshes"][mesh]["primitives"][0]["attributes"]["POSITION"]);
    REQUIRE(p.size() == static_cast<std::size_t>(frames[node].V.size()));
    const auto& channel = animation["channels"][node];
    CHECK(channel["target"]["node"] == node);
    CHECK(channel["target"]["path"] == "scale");
    const auto& sampler = animation["samplers"][channel["sampler"].get<std::size_t>()];
    CHECK(sampler["interpolation"] == "STEP");
    const std::vector<float> times = accessor_floats(glb, sampler["input"]);
    const std::vector<float> scales = accessor_floats(glb, sampler["output"]);
    // STEP: a key holds until the next. The node is at scale 1 exactly from node / fps on, for one frame.
    for (int frame = 0; frame < 4; ++frame) {
      const float t = static_cast<float>(frame / 10.0);
      float scale = glb.json["nodes"][node].contains("scale") ? glb.json["nodes"][node]["scale"][0].get<float>() : 1.0f;
      for (std::size_t key = 0; key < times.size(); ++key)
        if (times[key] <= t + 1e-7f) scale = scales[3 * key];
      CHECK(scale == (static_cast<std::size_t>(frame) == node ? 1.0f : 0.0f));
    }
  }
}

TEST_CASE("an OBJ directory holds one frame per file and loses the frames of a longer earlier export") {
  const std::string dir = test::fresh_directory("obj-export") + "/frames";
  write_all(dir, breathing(5));
  const auto frames = breathing(3);
  write_all(dir, frames);
  std::size_t count = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++count;
  CHECK(count == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    const TriangleSoup back = read_mesh(dir + "/frame_000" + std::to_string(k) + ".obj").mesh;
    CHECK((back.V - frames[k].V).cwiseAbs().maxCoeff() < 1e-6);
  }
}
