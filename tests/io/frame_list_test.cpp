#include <catch2/catch.hpp>
#include <algorithm>
#include <filesystem>
#include <sys/stat.h>

#include "seqsim/core/error.hpp"
#include "seqsim/io/frame_list.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

/// The message of the InputError \p call throws, or "" when it throws none.
template <class Call>
std::string input_error(Call call) {
  try {
    call();
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

}  // namespace

TEST_CASE("natural order compares digit runs as numbers") {
  std::vector<std::string> names = {"10.obj", "2.obj", "1.obj", "run.obj.10", "run.obj.9", "a/frame_100.obj",
                                    "a/frame_20.obj", "a/frame_3.obj"};
  std::sort(names.begin(), names.end(), natural_less);
  CHECK(names == std::vector<std::string>{"1.obj", "2.obj", "10.obj", "a/frame_3.obj", "a/frame_20.obj",
                                          "a/frame_100.obj", "run.obj.9", "run.obj.10"});
  CHECK(natural_less("frame_0009.obj", "frame_0010.obj"));
  CHECK_FALSE(natural_less("frame_0010.obj", "frame_0009.obj"));
  // Leading zeros: equal numbers, still a strict weak order.
  CHECK(natural_less("01.obj", "1.obj") != natural_less("1.obj", "01.obj"));
  CHECK_FALSE(natural_less("7.obj", "7.obj"));
}

TEST_CASE("collect_frame_paths expands directories in natural order and keeps order on request") {
  const std::string dir = test::fresh_directory("frame-list");
  for (const char* name : {"1.obj", "10.obj", "2.obj", "notes.txt", "3.PLY"}) test::write_text(dir + "/" + name, "");
  const auto paths = collect_frame_paths({dir}, false);
  CHECK(paths == std::vector<std::string>{dir + "/1.obj", dir + "/2.obj", dir + "/3.PLY", dir + "/10.obj"});
  const auto given = collect_frame_paths({dir + "/10.obj", dir + "/2.obj"}, true);
  CHECK(given == std::vector<std::string>{dir + "/10.obj", dir + "/2.obj"});
  const auto sorted = collect_frame_paths({dir + "/10.obj", dir + "/2.obj"}, false);
  CHECK(sorted == std::vector<std::string>{dir + "/2.obj", dir + "/10.obj"});
  const std::string empty = test::fresh_directory("frame-list-empty");
  CHECK_THROWS_AS(collect_frame_paths({empty}, false), InputError);
}

TEST_CASE("collect_frame_paths skips hidden files and macOS AppleDouble companions") {
  const std::string dir = test::fresh_directory("frame-list-hidden");
  for (const char* name : {"1.obj", "2.obj", "._1.obj", "._2.obj", ".hidden.ply"}) test::write_text(dir + "/" + name, "");
  CHECK(collect_frame_paths({dir}, false) == std::vector<std::string>{dir + "/1.obj", dir + "/2.obj"});
  CHECK(expand_clip_pattern(dir) == std::vector<std::string>{dir + "/1.obj", dir + "/2.obj"});
  CHECK(expand_clip_pattern(dir + "/*.obj") == std::vector<std::string>{dir + "/1.obj", dir + "/2.obj"});
}

TEST_CASE("a frame that is a directory named like a mesh file is refused by name") {
  const std::string dir = test::fresh_directory("frame-list-directory");
  test::write_text(dir + "/1.obj", "");
  std::filesystem::create_directory(dir + "/2.obj");
  const std::string named = dir + "/2.obj";
  CHECK_THAT(input_error([&] { collect_frame_paths({named}, false); }), Contains(named) && Contains("not a regular file"));
  CHECK_THAT(input_error([&] { collect_frame_paths({dir}, false); }), Contains(named) && Contains("not a regular file"));
  CHECK_THAT(input_error([&] { expand_clip_pattern(dir + "/*.obj"); }), Contains(named) && Contains("not a regular file"));
  CHECK_THAT(input_error([&] { expand_clip_pattern(named); }), Contains(named) && Contains("not a regular file"));
  CHECK_THAT(input_error([&] { read_mesh(named); }), Contains(named) && Contains("not a regular file"));
}

TEST_CASE("a frame that is a FIFO or a device is refused without waiting on it") {
  const std::string dir = test::fresh_directory("frame-list-fifo");
  const std::string fifo = dir + "/frame_0001.obj";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THAT(input_error([&] { collect_frame_paths({fifo}, true); }), Contains(fifo) && Contains("not a regular file"));
  CHECK_THAT(input_error([&] { collect_frame_paths({dir}, false); }), Contains(fifo) && Contains("not a regular file"));
  CHECK_THAT(input_error([&] { expand_clip_pattern(dir + "/*.obj"); }), Contains(fifo) && Contains("not a regular file"));
  // Reading it directly would block forever if the reader opened it blocking.
  CHECK_THAT(input_error([&] { read_mesh(fifo); }), Contains(fifo) && Contains("not a regular file"));
  CHECK_THAT(input_error([] { read_mesh("/dev/null"); }), Contains("/dev/null") && Contains("not a regular file"));
  CHECK_THAT(input_error([] { collect_frame_paths({"/dev/null"}, true); }), Contains("/dev/null") && Contains("not a regular file"));
}

TEST_CASE("collect_frame_paths keeps a missing frame, which then fails by name when read") {
  const std::string missing = test::fresh_directory("frame-list-missing") + "/frame_0003.obj";
  CHECK(collect_frame_paths({missing}, true) == std::vector<std::string>{missing});
  CHECK_THAT(input_error([&] { read_mesh(missing); }), Contains(missing) && Contains("cannot open"));
}

TEST_CASE("read_clip_manifest: one clip a line, patterns relative to the manifest, comments and blanks") {
  const std::string root = test::fresh_directory("manifest");
  std::filesystem::create_directories(root + "/clips");
  std::filesystem::create_directories(root + "/frames/walk#2");
  for (const std::string name : {"10.obj", "2.obj"}) test::write_text(root + "/frames/walk#2/" + name, "");
  test::write_text(root + "/frames/jump.obj", "");
  test::write_text(root + "/clips/list.clips",
                   "# a comment\r\n"
                   "\n"
                   "   walk    ../frames/walk#2/*.obj   # a '#' after a blank starts a comment\n"
                   "jump#1\t../frames/jump.obj\n"
                   "all " + root + "/frames/walk#2\n");  // absolute; a directory
  const std::vector<ManifestClip> clips = read_clip_manifest(root + "/clips/list.clips");
  REQUIRE(clips.size() == 3);
  CHECK(clips[0].name == "walk");
  CHECK(clips[0].line == 3);
  CHECK(clips[0].pattern == root + "/clips/../frames/walk#2/*.obj");
  CHECK(clips[0].frames == std::vector<std::string>{root + "/clips/../frames/walk#2/2.obj",
                                                    root + "/clips/../frames/walk#2/10.obj"});
  CHECK(clips[1].name == "jump#1");
  CHECK(clips[1].frames == std::vector<std::string>{root + "/clips/../frames/jump.obj"});
  CHECK(clips[2].name == "all");
  CHECK(clips[2].line == 5);
  CHECK(clips[2].frames.size() == 2);
}

TEST_CASE("read_clip_manifest errors name the manifest and the line") {
  const std::string root = test::fresh_directory("manifest-errors");
  test::write_text(root + "/frame.obj", "");
  const auto error_of = [&](const std::string& text) {
    test::write_text(root + "/m.clips", text);
    return input_error([&] { read_clip_manifest(root + "/m.clips"); });
  };
  CHECK_THAT(error_of("a frame.obj\nb\n"), Contains(root + "/m.clips:2: clip 'b' has no pattern"));
  CHECK_THAT(error_of("a frame.obj\nb   # only a comment\n"), Contains("m.clips:2: clip 'b' has no pattern"));
  CHECK_THAT(error_of("\n\na none*.obj\n"), Contains("m.clips:3: clip 'a': " + root + "/none*.obj: no frame files match"));
  CHECK_THAT(error_of("# nothing\n"), Contains("m.clips: the clip manifest lists no clip"));
  CHECK_THAT(error_of(""), Contains("lists no clip"));
  CHECK_THAT(input_error([&] { read_clip_manifest(root + "/absent.clips"); }), Contains("absent.clips: cannot open"));
  CHECK_THAT(input_error([&] { read_clip_manifest(root); }), Contains("is a directory, not a clip manifest"));
}
