#include <catch2/catch.hpp>
#include <algorithm>

#include "seqsim/core/error.hpp"
#include "seqsim/io/frame_list.hpp"
#include "test_support.hpp"

using namespace seqsim;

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
