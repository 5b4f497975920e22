// `seqsim FRAMES -o RUN --append`: a run continued with more frames equals one run over all.

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "seqsim/io/csv_table.hpp"
#include "seqsim/io/npy.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string descriptors =
    " -q -d d2,surface-spherical-rotation -p d2.samples=20000,surface-spherical-rotation.samples=20000"
    " --transition-descriptor surface-spherical-rotation --fps 4 --min-gap 1";

std::string joined(const std::vector<std::string>& paths, std::size_t from, std::size_t to) {
  std::string text;
  for (std::size_t k = from; k < to; ++k) text += " " + paths[k];
  return text;
}

/// frames.csv without the timing columns, which differ from run to run.
std::vector<std::vector<std::string>> frames_without_timings(const std::string& run) {
  const CsvTable table = read_csv(run + "/frames.csv");
  std::vector<std::vector<std::string>> rows;
  for (const CsvRecord& record : table.records) {
    std::vector<std::string> row;
    for (std::size_t c = 0; c < table.header.size(); ++c)
      if (table.header[c].size() < 3 || table.header[c].compare(table.header[c].size() - 3, 3, "_ms") != 0)
        row.push_back(record.fields[c]);
    rows.push_back(row);
  }
  return rows;
}

bool same_array(const MatrixXfRowMajor& a, const MatrixXfRowMajor& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         ((a.array().isNaN() && b.array().isNaN()) || a.array() == b.array()).all();
}

}  // namespace

TEST_CASE("a run continued with --append is the run over all its frames, dense and with --neighbors") {
  const std::string frames = test::fresh_directory("cli-append-frames");
  auto paths = test::write_breathing_sequence(frames, 10);
  test::write_text(paths[7], "v 0 0 0\nf 1 2 3\n");  // a frame that cannot be read, in the appended part
  // With --max-memory: every vector read back from the feature tables, the earlier run's
  // included (a dense run's matrices of 10 frames still fit in 1e-5 GiB, its vectors do not).
  for (const std::string& mode : {std::string(" --on-error skip"), std::string(" --on-error skip --max-memory 1e-5"),
                                  std::string(" --on-error skip --neighbors 3"),
                                  std::string(" --on-error skip --neighbors 3 --max-memory 1e-12")}) {
    INFO(mode);
    const std::string whole = test::fresh_directory("cli-append-whole"), part = test::fresh_directory("cli-append-part");
    REQUIRE(test::run_cli(joined(paths, 0, 10) + " -o " + whole + descriptors + mode) == 0);
    REQUIRE(test::run_cli(joined(paths, 0, 6) + " -o " + part + descriptors + mode) == 0);
    // All ten frames again: the six the run has are skipped, so this also resumes a run.
    std::string log;
    REQUIRE(test::run_cli(joined(paths, 0, 10) + " -o " + part + descriptors + mode + " --append", &log) == 0);
    CHECK_THAT(log, Contains("6 of the frames given are already in"));
    const bool sparse = mode.find("neighbors") != std::string::npos;
    std::vector<std::string> files = {"d2.features.npy", "surface-spherical-rotation.features.npy"};
    for (const char* name : {"d2", "surface-spherical-rotation"})
      for (const char* suffix : sparse ? std::vector<const char*>{".neighbor_distances.npy"} : std::vector<const char*>{".npy"})
        files.push_back(std::string(name) + suffix);
    for (const std::string& file : files) {
      INFO(file);
      const MatrixXfRowMajor a = read_npy(part + "/" + file), b = read_npy(whole + "/" + file);
      CHECK(a.rows() == 9);  // one frame could not be read
      CHECK(same_array(a, b));
    }
    if (sparse) {
      for (const char* file : {"d2.neighbors.npy", "surface-spherical-rotation.neighbors.npy",
                               "surface-spherical-rotation.transition_candidates.npy"})
        CHECK(read_npy_int32(part + "/" + file) == read_npy_int32(whole + "/" + file));
    }
    CHECK(frames_without_timings(part) == frames_without_timings(whole));
    const std::string transitions = test::read_text(whole + "/transitions.csv");
    CHECK(std::count(transitions.begin(), transitions.end(), '\n') > 1);
    CHECK(test::read_text(part + "/transitions.csv") == transitions);
    const auto a = nlohmann::json::parse(test::read_text(part + "/run.json"));
    const auto b = nlohmann::json::parse(test::read_text(whole + "/run.json"));
    for (const char* key : {"frames_total", "frames_ok", "frames_failed", "failures", "reference_length", "clips"})
      CHECK(a[key] == b[key]);
    CHECK(a["frames_failed"] == 1);
    const int read_back = mode.find("max-memory") != std::string::npos ? 9 : 0;
    for (std::size_t d = 0; d < 2; ++d) {
      if (sparse) {
        CHECK(a["descriptors"][d].at("neighbor_search") == b["descriptors"][d].at("neighbor_search"));
        CHECK(a["descriptors"][d]["neighbor_search"]["rows_read_back"] == read_back);
      } else {
        CHECK(a["descriptors"][d].at("rows_read_back") == read_back);
        CHECK(b["descriptors"][d].at("rows_read_back") == read_back);
      }
    }
  }
}

TEST_CASE("appending refuses other settings, a missing run and a changed first frame, and leaves the run as it was") {
  const std::string frames = test::fresh_directory("cli-append-refused-frames");
  const auto paths = test::write_breathing_sequence(frames, 6);
  const std::string run = test::fresh_directory("cli-append-refused");
  REQUIRE(test::run_cli(joined(paths, 0, 4) + " -o " + run + descriptors) == 0);
  const std::string before = test::read_text(run + "/run.json");
  const std::string more = joined(paths, 4, 6) + " -o " + run + descriptors + " --append";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {" -p d2.samples=30000", "d2.samples = 20000, this run has 30000"},
      {" -m d2=l1", "d2 metric \"l2\", this run has \"l1\""},
      {" --seed 7", "--seed 1, this run has 7"},
      {" --neighbors 2", "--neighbors 0 (dense matrices), this run has 2"},
      {" --smooth 2", "--smooth 0, this run has 2"},
      {" --fill-holes 50", "--fill-holes 0, this run has 50"},
  };
  for (const auto& [extra, expected] : cases) {
    INFO(extra);
    std::string log;
    CHECK(test::run_cli(more + extra, &log) == 2);
    CHECK_THAT(log, Contains(expected));
  }
  std::string log;
  // A run of an earlier seqsim, which drew with a seed per frame, records no "sampling".
  const std::string earlier = test::fresh_directory("cli-append-refused-earlier");
  fs::copy(run, earlier, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  nlohmann::json earlier_json = nlohmann::json::parse(test::read_text(earlier + "/run.json"));
  REQUIRE(earlier_json.contains("sampling"));
  earlier_json.erase("sampling");
  test::write_text(earlier + "/run.json", earlier_json.dump(2));
  CHECK(test::run_cli(joined(paths, 4, 6) + " -o " + earlier + descriptors + " --append", &log) == 2);
  CHECK_THAT(log, Contains("the draws of an earlier seqsim (a seed per frame, random CF sources)"));
  CHECK(test::run_cli(joined(paths, 4, 6) + " -o " + run + " -q -d d2 -p d2.samples=20000 --append", &log) == 2);
  CHECK_THAT(log, Contains("descriptors d2,surface-spherical-rotation, this run has d2"));
  CHECK(test::run_cli(joined(paths, 4, 6) + " -o " + run + "-nowhere" + descriptors + " --append", &log) == 2);
  CHECK_THAT(log, Contains("holds no finished run"));
  // A --neighbors run kept no transition candidates when it ran with --no-transitions.
  const std::string sparse = test::fresh_directory("cli-append-refused-sparse");
  REQUIRE(test::run_cli(joined(paths, 0, 4) + " -o " + sparse + descriptors + " --neighbors 2 --no-transitions") == 0);
  CHECK(test::run_cli(joined(paths, 4, 6) + " -o " + sparse + descriptors + " --neighbors 2 --append", &log) == 2);
  CHECK_THAT(log, Contains("holds no transition candidates for surface-spherical-rotation"));
  // The first frame fixed the run's units: changed since, it is named.
  std::string first = test::read_text(paths[0]), scaled;
  std::istringstream lines(first);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("v ", 0) == 0) {
      double x, y, z;
      std::istringstream(line.substr(2)) >> x >> y >> z;
      std::ostringstream out;
      out << "v " << 2 * x << " " << 2 * y << " " << 2 * z;
      line = out.str();
    }
    scaled += line + "\n";
  }
  test::write_text(paths[0], scaled);
  CHECK(test::run_cli(more, &log) == 1);
  CHECK_THAT(log, Contains(paths[0]));
  CHECK_THAT(log, Contains("the frame that fixed the run's units has changed"));
  CHECK(test::read_text(run + "/run.json") == before);
  CHECK(fs::exists(run + "/d2.npy"));
}

TEST_CASE("a run continued from another directory keeps its clips, and standard input skips what it has") {
  const fs::path home = fs::current_path();
  const std::string base = test::fresh_directory("cli-append-cwd");
  fs::create_directories(base + "/walk");
  const auto paths = test::write_breathing_sequence(base + "/walk", 8);
  std::vector<std::string> relative;
  for (const std::string& path : paths) relative.push_back("walk/" + fs::path(path).filename().string());
  fs::current_path(base);
  const std::string options = descriptors + " --on-error skip";
  REQUIRE(test::run_cli(joined(relative, 0, 8) + " -o whole" + options) == 0);
  REQUIRE(test::run_cli(joined(relative, 0, 5) + " -o part" + options) == 0);
  fs::current_path(home);
  // From elsewhere, with absolute paths: the clip is still "walk", its frames numbered on.
  std::string log;
  REQUIRE(test::run_cli(joined(paths, 5, 8) + " -o " + base + "/part" + options + " --append", &log) == 0);
  const auto part = frames_without_timings(base + "/part"), whole = frames_without_timings(base + "/whole");
  REQUIRE(part.size() == whole.size());
  for (std::size_t k = 0; k < part.size(); ++k) {
    INFO("frame " << k);
    CHECK(part[k][2] == whole[k][2]);  // clip
    CHECK(part[k][3] == whole[k][3]);  // frame_in_clip
    CHECK(fs::path(part[k][1]).filename() == fs::path(whole[k][1]).filename());
  }
  CHECK(same_array(read_npy(base + "/part/d2.npy"), read_npy(base + "/whole/d2.npy")));
  CHECK(test::read_text(base + "/part/transitions.csv") == test::read_text(base + "/whole/transitions.csv"));
  // Paths on standard input that the run has are skipped as well.
  std::string list;
  for (const std::string& path : paths) list += path + "\n";
  test::write_text(base + "/list.txt", list);
  REQUIRE(test::run_cli("- -o " + base + "/part" + options + " --append < " + base + "/list.txt", &log) == 0);
  CHECK_THAT(log, Contains("8 of the frames streamed are already in"));
  CHECK(frames_without_timings(base + "/part").size() == 8);
  for (const auto& entry : fs::directory_iterator(base + "/part")) CHECK(entry.path().filename().string()[0] != '.');
}

TEST_CASE("a run that stopped at a frame it could not read is not continued") {
  const std::string frames = test::fresh_directory("cli-append-stopped-frames");
  auto paths = test::write_breathing_sequence(frames, 5);
  test::write_text(paths[2], "v 0 0 0\nf 1 2 3\n");
  const std::string run = test::fresh_directory("cli-append-stopped");
  std::string log;
  REQUIRE(test::run_cli(joined(paths, 0, 4) + " -o " + run + descriptors, &log) == 1);  // --on-error fail
  CHECK(test::run_cli(joined(paths, 4, 5) + " -o " + run + descriptors + " --append", &log) == 2);
  CHECK_THAT(log, Contains("stopped at a frame that could not be read"));
}
