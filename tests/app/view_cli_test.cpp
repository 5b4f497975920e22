// `seqsim view`: what it writes and how it refuses bad runs (the page itself is tested in a
// browser by tests/viewer/viewer_test.py).

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "test_support.hpp"

using namespace seqsim;

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

bool have_three_js() { return fs::exists("/usr/share/javascript/three/build/three.min.js"); }

}  // namespace

TEST_CASE("seqsim view writes a complete page and names the file of a malformed part") {
  if (!have_three_js()) {
    WARN("libjs-three is not installed: seqsim view cannot write a page here");
    return;
  }
  const std::string frames = test::fresh_directory("cli-view-frames");
  test::write_breathing_sequence(frames, 6);
  const std::string out = test::fresh_directory("cli-view-run");
  REQUIRE(test::run_cli(frames + " -o " + out + " -q -d d2 -p d2.samples=20000 --fps 4 --min-gap 1") == 0);
  std::string log;
  REQUIRE(test::run_cli("view " + out + " -q", &log) == 0);
  for (const char* file : {"index.html", "viewer.js", "viewer.css", "lib/three.min.js", "lib/OrbitControls.js",
                           "data/manifest.js", "data/faces.js", "data/frames-0.js", "data/matrix-0-0.js"})
    CHECK(fs::exists(out + "/view/" + file));
  const std::string manifest = test::read_text(out + "/view/data/manifest.js");
  CHECK(manifest.rfind("seqsimManifest(", 0) == 0);

  // A transitions.json whose rows are not this run's: refused naming the file, the page kept.
  const std::string before = test::read_text(out + "/view/data/manifest.js");
  std::ofstream(out + "/transitions.json") << R"({"transitions": [{"from_row": 99, "to_row": 0, "cost": 1.0}]})";
  CHECK(test::run_cli("view " + out + " -q", &log) == 1);
  CHECK_THAT(log, Contains("transitions.json") && Contains("rows and cost of this run"));
  CHECK(test::read_text(out + "/view/data/manifest.js") == before);
  std::ofstream(out + "/transitions.json") << R"({"transitions": [{"from_row": "one"}]})";
  CHECK(test::run_cli("view " + out + " -q", &log) == 1);
  CHECK_THAT(log, Contains("transitions.json"));
  fs::remove(out + "/transitions.json");
  // A playlist frame that is not a row of the run.
  std::ofstream(out + "/bad.json") << R"({"frames": [{"output_frame": 0, "row": -1}]})";
  CHECK(test::run_cli("view " + out + " -q", &log) == 1);
  CHECK_THAT(log, Contains("bad.json") && Contains("not a row of this run"));
  fs::remove(out + "/bad.json");
  // eval.json of the wrong shape.
  std::ofstream(out + "/eval.json") << R"({"descriptors": [{"name": "d2", "roc": [{"clip": null, "auc": 0.5}]}],
                                          "groundtruth": {"available": "yes"}})";
  CHECK(test::run_cli("view " + out + " -q", &log) == 0);  // what it cannot use it leaves out
  std::ofstream(out + "/eval.json") << R"({"descriptors": [{"name": "d2", "roc_curve": 7}], "groundtruth": []})";
  CHECK(test::run_cli("view " + out + " -q", &log) == 0);
  CHECK_FALSE(fs::exists(out + "/view/data/groundtruth-0.js"));
  // No partial folder is left behind.
  for (const auto& entry : fs::directory_iterator(out))
    CHECK(entry.path().filename().string().rfind(".view-partial-", 0) != 0);

  CHECK(test::run_cli("view " + frames + " -q", &log) == 1);
  CHECK_THAT(log, Contains(frames));
  CHECK(test::run_cli("view " + out + " --max-vertices -1", &log) == 2);
  CHECK(test::run_cli("view " + out + " --serve 70000", &log) == 2);
}
