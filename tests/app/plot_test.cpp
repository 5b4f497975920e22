// `seqsim plot`: PNG files of the expected size, and a clear message without matplotlib.

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {
/// Width and height from a PNG's IHDR chunk; zeros when the file is not a PNG.
std::pair<int, int> png_size(const std::string& path) {
  const std::string bytes = test::read_text(path);
  if (bytes.size() < 24 || bytes.compare(1, 3, "PNG") != 0 || bytes.compare(12, 4, "IHDR") != 0) return {0, 0};
  auto big_endian = [&](std::size_t at) {
    return (static_cast<unsigned char>(bytes[at]) << 24) | (static_cast<unsigned char>(bytes[at + 1]) << 16) |
           (static_cast<unsigned char>(bytes[at + 2]) << 8) | static_cast<unsigned char>(bytes[at + 3]);
  };
  return {static_cast<int>(big_endian(16)), static_cast<int>(big_endian(20))};
}
}  // namespace

TEST_CASE("seqsim plot draws similarity curves and matrices as 800 x 600 PNG files") {
  const std::string frames = test::fresh_directory("plot-frames");
  test::write_breathing_sequence(frames, 30);
  const std::string out = test::fresh_directory("plot-out");
  std::string log;
  REQUIRE(test::run_cli(frames + " -o " + out + " -q -d d2,d1 --param d2.samples=20000,d1.samples=20000", &log) == 0);
  REQUIRE(test::run_cli("plot " + out + " --frame 3", &log) == 0);
  for (const char* name : {"similarity_d2_frame3.png", "similarity_d1_frame3.png", "matrix_d2.png", "matrix_d1.png"}) {
    INFO(name << "\n" << log);
    const std::string path = out + "/plots/" + name;
    REQUIRE(std::filesystem::exists(path));
    CHECK(std::filesystem::file_size(path) > 10000);
    CHECK(png_size(path) == std::make_pair(800, 600));
  }
  CHECK_FALSE(std::filesystem::exists(out + "/plots/roc.png"));  // no evaluation yet
  CHECK(test::run_cli("plot " + out + " --frame 99", &log) == 2);
  CHECK_THAT(log, Contains("--frame 99 is outside 0..29"));
  CHECK(test::run_cli("plot " + out + " --descriptor nope", &log) == 2);
}

TEST_CASE("seqsim plot says what to install when python or matplotlib is missing") {
  std::string log;
  CHECK(test::run_cli("plot /tmp", &log) == 1);  // not a run directory
  CHECK_THAT(log, Contains("cannot read the run"));
  const std::string missing = "SEQSIM_PYTHON=/nonexistent/python3 " + std::string(SEQSIM_CLI_PATH) + " plot /tmp 2>&1";
  FILE* pipe = ::popen(missing.c_str(), "r");
  REQUIRE(pipe);
  char buffer[512] = {0};
  const std::size_t n = std::fread(buffer, 1, sizeof buffer - 1, pipe);
  const int status = ::pclose(pipe);
  CHECK(WEXITSTATUS(status) == 1);
  CHECK_THAT(std::string(buffer, n), Contains("install python3 and python3-matplotlib"));
  // -S hides site packages: the script must name the missing module and exit 3.
  const std::string bare = "/usr/bin/python3 -S " + std::string(SEQSIM_SOURCE_DIR) + "/viz/plot.py /tmp 2>&1";
  pipe = ::popen(bare.c_str(), "r");
  REQUIRE(pipe);
  const std::size_t m = std::fread(buffer, 1, sizeof buffer - 1, pipe);
  CHECK(WEXITSTATUS(::pclose(pipe)) == 3);
  CHECK_THAT(std::string(buffer, m), Contains("apt-get install python3-matplotlib"));
}

TEST_CASE("seqsim plot names the best ROC curves of many descriptors and draws a neighbour run from its features") {
  const std::string frames = test::fresh_directory("plot-many-frames");
  test::write_breathing_sequence(frames, 12);
  const std::string out = test::fresh_directory("plot-many-out");
  const std::string nine =
      " -q -d d1,d2,surface-shell,surface-spherical-pca,surface-spherical-rotation,spin-image,volume-shell,"
      "volume-spherical-pca,spherical-harmonics --param d1.samples=20000,d2.samples=20000,surface-shell.samples=20000,"
      "surface-spherical-pca.samples=20000,surface-spherical-rotation.samples=20000,spin-image.samples=20000";
  std::string log;
  REQUIRE(test::run_cli(frames + " -o " + out + nine, &log) == 0);
  REQUIRE(test::run_cli("eval -q " + out, &log) == 0);
  REQUIRE(test::run_cli("plot " + out + " --descriptor d2", &log) == 0);
  INFO(log);
  CHECK(png_size(out + "/plots/roc.png") == std::make_pair(800, 600));
  const std::string sparse = test::fresh_directory("plot-neighbours-out");
  REQUIRE(test::run_cli(frames + " -o " + sparse + " -q -d d2 --param d2.samples=20000 --neighbors 3 --no-transitions") == 0);
  // A neighbour run: the curve and the lists, from the feature tables; the temporary file is gone.
  REQUIRE(test::run_cli("plot " + sparse + " --frame 3", &log) == 0);
  CHECK(png_size(sparse + "/plots/similarity_d2_frame3.png") == std::make_pair(800, 600));
  CHECK(png_size(sparse + "/plots/neighbors_d2.png") == std::make_pair(800, 600));
  CHECK_FALSE(std::filesystem::exists(sparse + "/plots/matrix_d2.png"));
  for (const auto& entry : std::filesystem::directory_iterator(sparse)) CHECK(entry.path().filename().string()[0] != '.');
  CHECK(test::run_cli("plot " + sparse + " --frame 12", &log) == 2);
  CHECK_THAT(log, Contains("outside 0..11"));
}
