// `seqsim --fill-holes EDGES --smooth N`: frames repaired as they are read, before any descriptor.

#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "seqsim/io/csv_table.hpp"
#include "seqsim/io/npy.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

TEST_CASE("seqsim --fill-holes closes the holes of 3D-video frames so that the volume family describes them") {
  const std::string source = test::fresh_directory("repair-source");
  test::write_breathing_sequence(source, 4);
  const std::string holed = test::fresh_directory("repair-holed");
  REQUIRE(test::run_cli("perturb " + source + " " + holed + " -q --holes 0.02 --seed 2") == 0);
  const std::string descriptors = " -q --no-transitions -d volume-shell,d2 -p d2.samples=20000";

  // Without repair the open frames have no interior: NaN rows, the run says so.
  const std::string open = test::fresh_directory("repair-open-run");
  std::string log;
  REQUIRE(test::run_cli(holed + " -o " + open + descriptors, &log) == 0);
  CHECK_THAT(log, Contains("volume-shell could not describe"));
  CHECK(std::isnan(read_npy(open + "/volume-shell.npy")(0, 1)));

  const std::string closed = test::fresh_directory("repair-closed-run");
  REQUIRE(test::run_cli(holed + " -o " + closed + descriptors + " --fill-holes 1000 --smooth 2", &log) == 0);
  INFO(log);
  const MatrixXfRowMajor distances = read_npy(closed + "/volume-shell.npy");
  CHECK(distances.allFinite());
  const CsvTable frames = read_csv(closed + "/frames.csv");
  REQUIRE(frames.records.size() == 4);
  for (std::size_t row = 0; row < frames.records.size(); ++row)
    CHECK(std::stoi(frames.records[row].fields[frames.required_column("holes_filled")]) > 0);
  const auto run = nlohmann::json::parse(test::read_text(closed + "/run.json"));
  CHECK(run["repair"]["fill_holes_max_edges"] == 1000);
  CHECK(run["repair"]["smoothing_iterations"] == 2);
  // d2 is computed on the repaired frames too: its distances change with the repair.
  CHECK(read_npy(closed + "/d2.npy") != read_npy(open + "/d2.npy"));

  // A bound below the holes' perimeter closes none of them.
  const std::string small = test::fresh_directory("repair-small-run");
  REQUIRE(test::run_cli(holed + " -o " + small + descriptors + " --fill-holes 3", &log) == 0);
  const CsvTable small_frames = read_csv(small + "/frames.csv");
  for (std::size_t row = 0; row < small_frames.records.size(); ++row)
    CHECK(small_frames.records[row].fields[small_frames.required_column("holes_filled")] == "0");

  CHECK(test::run_cli(holed + " -o " + small + descriptors + " --fill-holes -1", &log) == 2);
  CHECK_THAT(log, Contains("--fill-holes must be in [0,"));
  CHECK(test::run_cli(holed + " -o " + small + descriptors + " --smooth 20000", &log) == 2);
  CHECK_THAT(log, Contains("--smooth must be in [0, 10000]"));
}
