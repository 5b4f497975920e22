// End-to-end: options and run directories that used to crash, hang or fail late. Each case
// must end in a clear error before the first frame is read (or be accepted), never a crash.

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/io/obj_writer.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string fast = " -q -d d2 --param d2.samples=20000";

/// Four frames of a breathing ellipsoid and a finished run of them (d2 only).
struct SmallRun {
  std::string frames;
  std::string out;
};

SmallRun small_run(const std::string& name) {
  SmallRun run{test::fresh_directory(name + "-frames"), test::fresh_directory(name + "-out")};
  test::write_breathing_sequence(run.frames, 8);
  std::string log;
  REQUIRE(test::run_cli(run.frames + " -o " + run.out + fast, &log) == 0);
  return run;
}

/// \p csv with the field of \p column in data row \p row (1 = the first after the header)
/// replaced; for frames.csv files whose fields hold no commas or quotes.
std::string with_field(const std::string& csv, std::size_t row, const std::string& column, const std::string& value) {
  std::vector<std::vector<std::string>> table;
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> fields;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    table.push_back(fields);
  }
  const auto at = std::find(table.front().begin(), table.front().end(), column);
  REQUIRE(at != table.front().end());
  table.at(row).at(static_cast<std::size_t>(at - table.front().begin())) = value;
  std::string out;
  for (const auto& fields : table) {
    for (std::size_t k = 0; k < fields.size(); ++k) out += (k ? "," : "") + fields[k];
    out += "\n";
  }
  return out;
}

/// Runs the CLI and returns its exit status and output; the caller checks both.
int cli(const std::string& arguments, std::string& log) {
  log.clear();
  return test::run_cli(arguments, &log);
}

}  // namespace

TEST_CASE("number options outside their range are refused before any frame is read") {
  const std::string frames = test::fresh_directory("range-frames");
  test::write_breathing_sequence(frames, 3);
  const std::string out = test::fresh_directory("range-out") + "/out";
  std::string log;
  // Each of these used to hang, crash or fail only after the whole computation.
  for (const char* option : {"--threads 1073741824", "--threads -1", "--max-in-flight 1000000000", "--fps 0",
                             "--fps nan", "--fps 1e9", "--fps -3", "--window 1e7", "--window -1", "--min-gap inf",
                             "--transition-factor 0", "--transition-threshold -1", "--refine-frames 101",
                             "--transition-descriptor no-such-descriptor", "--transition-descriptor d2:-1",
                             "--transition-descriptor d2:0", "-p d2.range=inf", "-p d2.range=nan",
                             "-p d2.range=1e-320", "-p d2.range=-1"}) {
    INFO(option);
    CHECK(cli(frames + " -o " + out + fast + " " + option, log) == 2);
    CHECK_THAT(log, Contains("seqsim: "));
    CHECK_FALSE(fs::exists(out + "/frames.csv"));
  }
  // The message names the option and its range.
  CHECK(cli(frames + " -o " + out + fast + " --fps 1e9", log) == 2);
  CHECK_THAT(log, Contains("--fps must be in (0, 1000]"));
  CHECK(cli(frames + " -o " + out + fast + " --transition-descriptor d1", log) == 2);
  CHECK_THAT(log, Contains("not among the descriptors of this run"));
}

TEST_CASE("an output path that is a file, or cannot be created, is refused before the run") {
  const std::string frames = test::fresh_directory("output-frames");
  test::write_breathing_sequence(frames, 3);
  const std::string file = test::fresh_directory("output-file") + "/plain.txt";
  test::write_text(file, "not a directory\n");
  std::string log;
  CHECK(cli(frames + " -o " + file + fast, log) == 1);
  CHECK_THAT(log, Contains(file));
  CHECK_THAT(log, Contains("is an existing file, not a directory"));
  CHECK(test::read_text(file) == "not a directory\n");
  // Below a file: the directory cannot be created.
  CHECK(cli(frames + " -o " + file + "/out" + fast, log) == 1);
  CHECK_THAT(log, Contains("cannot create output directory"));
}

TEST_CASE("a frame scaled by 1e9 next to a unit frame is described without a crash") {
  const std::string frames = test::fresh_directory("huge-frames");
  const TriangleSoup sphere = icosphere(2, 1.0);
  write_obj(frames + "/0.obj", sphere);
  TriangleSoup huge = sphere;
  huge.V *= 1e9;
  write_obj(frames + "/1.obj", huge);
  TriangleSoup far = sphere;
  far.V.col(0).array() += 1e9;
  write_obj(frames + "/2.obj", far);
  const std::string out = test::fresh_directory("huge-out");
  std::string log;
  // d2 bins it (all pairs beyond the range land in the last bin); the volume family cannot
  // describe the far frames (voxels it cannot address) and says so, and the run goes on.
  REQUIRE(cli(frames + " -o " + out + fast, log) == 0);
  REQUIRE(cli(frames + " -o " + out + " -d d2,volume-shell --param d2.samples=20000", log) == 0);
  CHECK_THAT(log, Contains("volume-shell could not describe 2 of 3 frames"));
  CHECK_THAT(log, Contains("0 failed"));
  const std::string frames_csv = test::read_text(out + "/frames.csv");
  CHECK_THAT(frames_csv, Contains("failed_descriptors"));
  CHECK_THAT(frames_csv, Contains("more than 2^28 voxels from the origin"));
  const auto run_json = nlohmann::json::parse(test::read_text(out + "/run.json"));
  CHECK(run_json["descriptor_failures"].size() == 2);
  CHECK(run_json["descriptors"][1]["failed_frames"] == 2);
  CHECK(run_json["descriptor_failures"][1]["index"] == 2);
  // Transitions and eval leave the missing pairs out and say how many.
  CHECK_THAT(log, Contains("transitions by"));
  REQUIRE(cli("eval " + out, log) == 0);
  CHECK_THAT(log, Contains("(3 pairs left out: NaN)"));  // frames 1 and 2 each pair with all
}

TEST_CASE("transitions and path refuse malformed run files with the file's name") {
  const SmallRun run = small_run("malformed-run");
  std::string log;
  const std::string frames_csv = run.out + "/frames.csv";
  const std::string original = test::read_text(frames_csv);

  SECTION("a matrix_row that is not an integer") {
    test::write_text(frames_csv, with_field(original, 1, "matrix_row", "zero"));
    for (const char* command : {"transitions ", "path ", "eval "}) {
      INFO(command);
      const std::string extra = std::string(command) == "path " ? " --walk 10" : "";
      CHECK(cli(command + run.out + extra + " -q", log) == 1);
      CHECK_THAT(log, Contains("frames.csv"));
      CHECK_THAT(log, Contains("frames.csv:2: matrix_row 'zero' is not an integer"));
    }
  }
  SECTION("an unknown status") {
    test::write_text(frames_csv, with_field(original, 1, "status", "fine"));
    CHECK(cli("transitions " + run.out + " -q", log) == 1);
    CHECK_THAT(log, Contains("status 'fine' is not ok or failed"));
  }
  SECTION("an NPY header promising a huge shape") {
    std::string npy = test::read_text(run.out + "/d2.npy");
    const std::string shape = "(8, 8)", huge = "(999999999999, 999999999999)";
    const auto at = npy.find(shape);
    REQUIRE(at != std::string::npos);
    npy.replace(at, shape.size(), huge);
    npy.erase(npy.find('\n', at) - (huge.size() - shape.size()), huge.size() - shape.size());  // keep the padding
    test::write_text(run.out + "/d2.npy", npy);
    CHECK(cli("transitions " + run.out + " -q", log) == 1);
    CHECK_THAT(log, Contains("d2.npy"));
  }
  SECTION("a negative distance") {
    std::string npy = test::read_text(run.out + "/d2.npy");
    const float negative = -1.0f;
    npy.replace(npy.size() - 8, 4, reinterpret_cast<const char*>(&negative), 4);
    test::write_text(run.out + "/d2.npy", npy);
    CHECK(cli("transitions " + run.out + " -q", log) == 1);
    CHECK_THAT(log, Contains("d2.npy"));
    CHECK_THAT(log, Contains("not a distance"));
  }
  SECTION("transitions.json with a huge neighbourhood or a field of the wrong type") {
    auto saved = nlohmann::json::parse(test::read_text(run.out + "/transitions.json"));
    saved["parameters"]["neighbourhood_frames"] = 2000000000;
    test::write_text(run.out + "/transitions.json", saved.dump());
    CHECK(cli("path " + run.out + " --walk 10 -q", log) == 1);
    CHECK_THAT(log, Contains("transitions.json"));
    saved["parameters"]["neighbourhood_frames"] = 1000000;  // in range: accepted, and quick
    saved["parameters"]["refine_frames"] = -2;
    test::write_text(run.out + "/transitions.json", saved.dump());
    CHECK(cli("path " + run.out + " --walk 10 -q", log) == 1);
    CHECK_THAT(log, Contains("parameters.refine_frames is not a frame count"));
    saved["parameters"]["refine_frames"] = 2;
    saved["parameters"]["fps"] = "fast";
    test::write_text(run.out + "/transitions.json", saved.dump());
    CHECK(cli("path " + run.out + " --walk 10 -q", log) == 1);
    CHECK_THAT(log, Contains("parameters.fps is not a number"));
  }
}

TEST_CASE("a window far longer than the run finishes and equals the longest meaningful one") {
  const SmallRun run = small_run("long-window");
  std::string log;
  const auto start = std::chrono::steady_clock::now();
  REQUIRE(cli("transitions " + run.out + " -q --fps 1000 --window 3600 --transition-factor 100", log) == 0);
  const auto wide = nlohmann::json::parse(test::read_text(run.out + "/transitions.json"));
  // 8 frames: any half-window of 8 or more compares exactly the same frame pairs.
  REQUIRE(cli("transitions " + run.out + " -q --fps 1000 --window 0.016 --transition-factor 100", log) == 0);
  const auto narrow = nlohmann::json::parse(test::read_text(run.out + "/transitions.json"));
  CHECK(wide["half_window_frames"].get<int>() == 1800000);
  CHECK(narrow["half_window_frames"].get<int>() == 8);
  REQUIRE(wide["transitions"].size() == narrow["transitions"].size());
  for (std::size_t k = 0; k < wide["transitions"].size(); ++k) {
    CHECK(wide["transitions"][k]["from_row"] == narrow["transitions"][k]["from_row"]);
    CHECK(wide["transitions"][k]["to_row"] == narrow["transitions"][k]["to_row"]);
  }
  // Not a timing test: a hang would not return at all; this only bounds a pathological case.
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::minutes(2));
}

TEST_CASE("eval and path resolve relative frame paths from any directory") {
  const std::string base = test::fresh_directory("relative");
  fs::create_directories(base + "/capture");
  test::write_breathing_sequence(base + "/capture", 4);
  std::string log;
  // The run is started in base with relative paths; eval runs from elsewhere.
  const std::string cli_path = SEQSIM_CLI_PATH;
  const std::string run = "cd " + base + " && " + cli_path + " capture -o out" + fast + " > /dev/null 2>&1";
  REQUIRE(std::system(run.c_str()) == 0);
  const auto frames = test::read_text(base + "/out/frames.csv");
  CHECK_THAT(frames, Contains("capture/frame_0.obj"));
  CHECK(nlohmann::json::parse(test::read_text(base + "/out/run.json"))["working_directory"] ==
        fs::canonical(base).string());
  CHECK(cli("eval " + base + "/out", log) == 0);
  CHECK(fs::exists(base + "/out/eval.json"));
}

namespace {

/// A small tmpfs mounted for one test (root only; the test skips where mounting is refused).
struct SmallFileSystem {
  std::string path;
  bool mounted = false;
  SmallFileSystem(const std::string& where, const char* size, bool read_only = false) : path(where) {
    const std::string command = "mount -t tmpfs -o " + std::string(read_only ? "ro," : "") + "size=" + size + " tmpfs " +
                                path + " 2>/dev/null";
    mounted = std::system(command.c_str()) == 0;
  }
  ~SmallFileSystem() {
    if (mounted) std::system(("umount " + path + " 2>/dev/null").c_str());
  }
};

}  // namespace

TEST_CASE("a full disk gives a clear error and leaves no torn file under a final name") {
  const std::string frames = test::fresh_directory("full-disk-frames");
  test::write_breathing_sequence(frames, 30);
  const std::string mount_point = test::fresh_directory("full-disk");
  const SmallFileSystem disk(mount_point, "24k");
  if (!disk.mounted) {
    WARN("cannot mount a tmpfs here (not root?): full-disk case not run");
    return;
  }
  std::string log;
  // 30 frames of d2 and d1: two 3.7 kB matrices and two 7.8 kB feature tables, more than 24 kB.
  const int status = cli(frames + " -o " + mount_point + "/out -q -d d2,d1 --param d2.samples=20000,d1.samples=20000", log);
  CHECK(status == 1);
  CHECK_THAT(log, Contains("No space left on device"));
  CHECK_THAT(log, Contains(mount_point + "/out"));
  // What is there under a final name is complete (it loads with its full shape); no temporary
  // file is left behind.
  for (const auto& entry : fs::directory_iterator(mount_point + "/out")) {
    const std::string name = entry.path().filename().string();
    INFO(name);
    CHECK(name.find(".tmp.") == std::string::npos);
    if (entry.path().extension() == ".npy") {
      std::string text = test::read_text(entry.path().string());
      CHECK(text.size() > 128);
      CHECK((text.find("(30, 30)") != std::string::npos || text.find("(30, 64)") != std::string::npos));
    }
  }
}

TEST_CASE("a continued run that fills the disk leaves the earlier run as it was") {
  const std::string frames = test::fresh_directory("full-disk-append-frames");
  const auto paths = test::write_breathing_sequence(frames, 60);
  const std::string mount_point = test::fresh_directory("full-disk-append");
  const SmallFileSystem disk(mount_point, "64k");
  if (!disk.mounted) {
    WARN("cannot mount a tmpfs here (not root?): full-disk case not run");
    return;
  }
  std::string first, rest, log;
  for (std::size_t k = 0; k < paths.size(); ++k) (k < 10 ? first : rest) += " " + paths[k];
  const std::string options = " -q -d d2,d1 --param d2.samples=20000,d1.samples=20000";
  const std::string run = mount_point + "/out";
  REQUIRE(cli(first + " -o " + run + options, log) == 0);  // 9 files, a 4 kB page each
  const std::string before = test::read_text(run + "/run.json");
  std::vector<std::string> names_before;
  for (const auto& entry : fs::directory_iterator(run)) names_before.push_back(entry.path().filename().string());
  // 60 frames' tables and matrices (about 60 kB, 16 pages) and the rest do not fit beside them.
  CHECK(cli(rest + " -o " + run + options + " --append", log) == 1);
  CHECK_THAT(log, Contains("No space left on device"));
  CHECK(test::read_text(run + "/run.json") == before);
  std::vector<std::string> names_after;
  for (const auto& entry : fs::directory_iterator(run)) names_after.push_back(entry.path().filename().string());
  std::sort(names_before.begin(), names_before.end());
  std::sort(names_after.begin(), names_after.end());
  CHECK(names_after == names_before);  // no temporary, no staging folder left
  CHECK(read_npy(run + "/d2.npy").rows() == 10);
  CHECK(read_npy(run + "/d2.features.npy").rows() == 10);
}

TEST_CASE("a read-only output place is refused before any frame is read, naming it") {
  // Permissions do not stop root (the tests run as root here), a read-only file system does.
  const std::string frames = test::fresh_directory("read-only-frames");
  test::write_breathing_sequence(frames, 4);
  const std::string mount_point = test::fresh_directory("read-only");
  const SmallFileSystem disk(mount_point, "64k", true);
  if (!disk.mounted) {
    WARN("cannot mount a tmpfs here (not root?): read-only case not run");
    return;
  }
  std::string log;
  CHECK(cli(frames + " -o " + mount_point + " -d d2", log) == 1);
  CHECK_THAT(log, Contains("cannot write into output directory " + mount_point) && Contains("Read-only file system"));
  CHECK_THAT(log, !Contains("frames,"));  // refused before the run: no summary line
  CHECK(cli(frames + " -o " + mount_point + "/out -d d2", log) == 1);
  CHECK_THAT(log, Contains("cannot create output directory " + mount_point + "/out") && Contains("Read-only file system"));
}

TEST_CASE("a run into another run's directory never leaves the two mixed") {
  const std::string long_frames = test::fresh_directory("mixed-long");
  test::write_breathing_sequence(long_frames, 12);
  const std::string short_frames = test::fresh_directory("mixed-short");
  test::write_breathing_sequence(short_frames, 4);
  const std::string out = test::fresh_directory("mixed-out");
  std::string log;
  REQUIRE(cli(long_frames + " -o " + out + " -q -d d2,d1 --param d2.samples=20000,d1.samples=20000", log) == 0);
  REQUIRE(cli("eval " + out, log) == 0);
  test::write_text(out + "/notes.txt", "mine\n");
  // The new run has other descriptors: the old run's d1 files must not survive beside it.
  REQUIRE(cli(short_frames + " -o " + out + " -q -d d2 --param d2.samples=20000", log) == 0);
  CHECK_THAT(log, Contains("removed the outputs of an earlier run in " + out));
  CHECK_FALSE(fs::exists(out + "/d1.npy"));
  CHECK_FALSE(fs::exists(out + "/d1.features.npy"));
  CHECK_FALSE(fs::exists(out + "/eval.json"));
  CHECK_FALSE(fs::exists(out + "/roc"));
  CHECK(test::read_text(out + "/notes.txt") == "mine\n");  // not an output: left alone
  CHECK(nlohmann::json::parse(test::read_text(out + "/run.json"))["frames_total"] == 4);
  // A new run that fails before writing (no frame can be read) leaves no half of the old one.
  const std::string bad = test::fresh_directory("mixed-bad");
  test::write_text(bad + "/0.obj", "v 0 0 0\nf 1 2\n");
  CHECK(cli(bad + " -o " + out + " -q -d d2", log) == 1);
  // What is there is the failed run, whole: its frames.csv, its empty matrix, its run.json.
  REQUIRE(fs::exists(out + "/run.json"));
  CHECK(nlohmann::json::parse(test::read_text(out + "/run.json"))["frames_total"] == 1);
  CHECK_THAT(test::read_text(out + "/d2.npy"), Contains("(0, 0)"));
}

TEST_CASE("a run removes what killed runs left: their temporary files and matrices no run.json names") {
  const std::string frames = test::fresh_directory("leftover-frames");
  test::write_breathing_sequence(frames, 4);
  const std::string out = test::fresh_directory("leftover-out");
  // A process that has exited: its pid names the temporaries of a "killed" run.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  REQUIRE(child > 0);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  const std::string dead = std::to_string(child), alive = std::to_string(::getpid());
  for (const std::string& name : std::vector<std::string>{".d2.npy.tmp." + dead, ".seqsim-write-probe.tmp." + dead, ".frames.csv.tmp." + alive,
                                  "d1.npy", "d1.features.npy", "notes.txt", ".notes.tmp.x"})
    test::write_text(out + "/" + name, "left\n");
  // A killed run's staging folder, with a file it had written, and a live process's.
  fs::create_directory(out + "/.staging.tmp." + dead);
  test::write_text(out + "/.staging.tmp." + dead + "/d2.npy", "left\n");
  fs::create_directory(out + "/.staging.tmp." + alive);
  std::string log;
  REQUIRE(cli(frames + " -o " + out + " -q -d d2 --param d2.samples=20000", log) == 0);
  CHECK_FALSE(fs::exists(out + "/.staging.tmp." + dead));
  CHECK(fs::is_directory(out + "/.staging.tmp." + alive));
  CHECK_FALSE(fs::exists(out + "/.d2.npy.tmp." + dead));
  CHECK_FALSE(fs::exists(out + "/.seqsim-write-probe.tmp." + dead));
  CHECK_FALSE(fs::exists(out + "/d1.npy"));  // a descriptor's output name, and no run.json names it
  CHECK_FALSE(fs::exists(out + "/d1.features.npy"));
  CHECK(fs::exists(out + "/.frames.csv.tmp." + alive));  // a live process's: in use, kept
  CHECK(test::read_text(out + "/notes.txt") == "left\n");  // not seqsim's: kept
  CHECK(fs::exists(out + "/.notes.tmp.x"));
  CHECK_THAT(log, Contains("removed the outputs of an earlier run"));
}
