// `seqsim --clips FILE`: clip manifests, end to end on generated sequences.

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string fast = " -q -d d1 --param d1.samples=5000 --no-transitions";

}  // namespace

TEST_CASE("seqsim --clips runs the example manifest of sequences/clips on generated motions") {
  // The source tree's layout in miniature: the manifest at sequences/clips/, frames in build/demo/.
  const std::string root = test::fresh_directory("clips-demo");
  fs::create_directories(root + "/sequences/clips");
  fs::copy_file(std::string(SEQSIM_SOURCE_DIR) + "/sequences/clips/demo.clips", root + "/sequences/clips/demo.clips");
  for (const std::string motion : {"run-circle", "walk"})
    REQUIRE(test::run_cli("generate --motion " + motion + " --frames 4 --vertices 1000 -q -o " + root + "/build/demo/" +
                          motion) == 0);
  const std::string out = root + "/out";
  std::string log;
  REQUIRE(test::run_cli("--clips " + root + "/sequences/clips/demo.clips -o " + out + fast, &log) == 0);
  const std::string csv = test::read_text(out + "/frames.csv");
  CHECK(test::csv_column(csv, "clip") == std::vector<std::string>{"run-circle", "run-circle", "run-circle", "run-circle",
                                                            "walk", "walk", "walk", "walk"});
  CHECK(test::csv_column(csv, "frame_in_clip") == std::vector<std::string>{"0", "1", "2", "3", "0", "1", "2", "3"});
  const std::vector<std::string> paths = test::csv_column(csv, "path");
  REQUIRE(paths.size() == 8);
  CHECK(fs::equivalent(paths[0], root + "/build/demo/run-circle/frame_0000.obj"));
  CHECK(fs::equivalent(paths[7], root + "/build/demo/walk/frame_0003.obj"));
  const auto clips = nlohmann::json::parse(test::read_text(out + "/run.json"))["clips"];
  REQUIRE(clips.size() == 2);
  CHECK(clips[0]["name"] == "run-circle");
  CHECK(clips[1]["frames"] == 4);

  // The same as giving each line as --clip, and the manifest works from any directory.
  const std::string by_clip = root + "/by-clip";
  REQUIRE(test::run_cli("--clip run-circle '" + root +
                        "/sequences/clips/../../build/demo/run-circle/*.obj' --clip walk " + root +
                        "/sequences/clips/../../build/demo/walk -o " + by_clip + fast) == 0);
  const std::string csv_by_clip = test::read_text(by_clip + "/frames.csv");
  CHECK(test::csv_column(csv_by_clip, "path") == paths);
  CHECK(test::csv_column(csv_by_clip, "clip") == test::csv_column(csv, "clip"));
  CHECK(test::read_text(by_clip + "/d1.npy") == test::read_text(out + "/d1.npy"));
  const std::string relative = "cd " + root + "/sequences && " + std::string(SEQSIM_CLI_PATH) +
                               " --clips clips/demo.clips -o " + root + "/relative" + fast;
  CHECK(std::system(relative.c_str()) == 0);
  CHECK(test::csv_column(test::read_text(root + "/relative/frames.csv"), "clip") == test::csv_column(csv, "clip"));
}

TEST_CASE("Clip manifests combine with frame arguments and --clip: arguments, then manifests, then --clip") {
  const std::string root = test::fresh_directory("clips-combined");
  fs::create_directories(root + "/a");
  fs::create_directories(root + "/b");
  test::write_breathing_sequence(root + "/a", 2);
  test::write_breathing_sequence(root + "/b", 3);
  test::write_text(root + "/two.clips",
                   "# comment line\n"
                   "\n"
                   "second  b/*.obj   # a comment after the pattern\n"
                   "first   a/frame_0.obj\n"
                   "first   a/frame_1.obj\n");  // a name on several lines is one clip, as with --clip
  const std::string out = root + "/out";
  REQUIRE(test::run_cli(root + "/a/frame_1.obj --clip last " + root + "/b/frame_2.obj --clips " + root +
                        "/two.clips -o " + out + fast) == 0);
  const std::string csv = test::read_text(out + "/frames.csv");
  CHECK(test::csv_column(csv, "clip") ==
        std::vector<std::string>{root + "/a", "second", "second", "second", "first", "first", "last"});
  CHECK(test::csv_column(csv, "frame_in_clip") == std::vector<std::string>{"0", "0", "1", "2", "0", "1", "0"});
  CHECK(nlohmann::json::parse(test::read_text(out + "/run.json"))["clips"].size() == 4);
}

TEST_CASE("Clip manifest errors name the manifest and the line") {
  const std::string root = test::fresh_directory("clips-errors");
  fs::create_directories(root + "/a");
  test::write_breathing_sequence(root + "/a", 2);
  const std::string out = root + "/out";
  std::string log;
  test::write_text(root + "/good.clips", "a a/*.obj\n");
  REQUIRE(test::run_cli("--clips " + root + "/good.clips -o " + out + fast) == 0);
  test::write_text(root + "/no-pattern.clips", "a a/*.obj\nlonely\n");
  CHECK(test::run_cli("--clips " + root + "/no-pattern.clips -o " + out + fast, &log) == 1);
  CHECK_THAT(log, Contains(root + "/no-pattern.clips:2: clip 'lonely' has no pattern"));
  CHECK(fs::exists(out + "/run.json"));  // checked before the output directory is touched
  test::write_text(root + "/nothing.clips", "# header\na a/*.obj\nb nothing/*.obj\n");
  CHECK(test::run_cli("--clips " + root + "/nothing.clips -o " + out + fast, &log) == 1);
  CHECK_THAT(log, Contains(root + "/nothing.clips:3: clip 'b': " + root + "/nothing/*.obj: no frame files match"));
  test::write_text(root + "/empty.clips", "# nothing here\n\n");
  CHECK(test::run_cli("--clips " + root + "/empty.clips -o " + out + fast, &log) == 1);
  CHECK_THAT(log, Contains("empty.clips: the clip manifest lists no clip"));
  CHECK(test::run_cli("--clips " + root + "/missing.clips -o " + out + fast, &log) == 1);
  CHECK_THAT(log, Contains("missing.clips: cannot open clip manifest"));
  CHECK(test::run_cli("--clips -o " + out, &log) == 2);  // no FILE given
}
