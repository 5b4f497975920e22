// seqsim run --dictionary: the GMM dictionary of the spectral FV / SV descriptors fitted on given
// mesh files instead of the run's first frame.

#include <catch2/catch.hpp>
#include <string>

#include "seqsim/io/npy.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

const std::string spectral =
    " -q -d lbo-hks-fv,klbo-wks-sv,lbo-hks-moments"
    " -p lbo-hks-fv.eigenpairs=20,lbo-hks-fv.components=4,lbo-hks-fv.em_iterations=20"
    " -p klbo-wks-sv.eigenpairs=20,klbo-wks-sv.components=4,klbo-wks-sv.em_iterations=20"
    " -p lbo-hks-moments.eigenpairs=20";

MatrixXfRowMajor features(const std::string& out, const std::string& name) {
  return read_npy(out + "/" + name + ".features.npy");
}

}  // namespace

TEST_CASE("run with a dictionary option fits the FV and SV dictionaries on the given files") {
  const std::string frames = test::fresh_directory("dictionary-frames");
  const auto paths = test::write_breathing_sequence(frames, 5);
  // Another set of shapes (the same ellipsoids, later in the breathing cycle).
  const std::string others = test::fresh_directory("dictionary-others");
  const auto other_paths = test::write_breathing_sequence(others, 9);
  std::string log;

  const std::string by_default = test::fresh_directory("dictionary-default");
  REQUIRE(test::run_cli(frames + " -o " + by_default + spectral, &log) == 0);
  // The run's own first frame as an explicit dictionary: the same vectors as the default.
  const std::string own_first = test::fresh_directory("dictionary-first");
  REQUIRE(test::run_cli(frames + " -o " + own_first + spectral + " --dictionary " + paths[0], &log) == 0);
  // A dictionary from other files (comma-separated, and the option repeated).
  const std::string explicit_set = test::fresh_directory("dictionary-explicit");
  REQUIRE(test::run_cli(frames + " -o " + explicit_set + spectral + " --dictionary " + other_paths[6] + "," +
                            other_paths[7] + " --dictionary " + other_paths[8],
                        &log) == 0);

  for (const std::string name : {"lbo-hks-fv", "klbo-wks-sv", "lbo-hks-moments"}) {
    INFO(name);
    const MatrixXfRowMajor a = features(by_default, name), b = features(own_first, name),
                           c = features(explicit_set, name);
    REQUIRE(a.rows() == 5);
    CHECK((a - b).norm() <= 1e-6 * a.norm());
    if (name == "lbo-hks-moments")
      CHECK(a == c);  // no dictionary: unchanged
    else
      CHECK((a - c).norm() > 1e-3 * a.norm());
  }
}

TEST_CASE("run with a dictionary option of unreadable files fails with the file name before the run") {
  const std::string frames = test::fresh_directory("dictionary-bad-frames");
  test::write_breathing_sequence(frames, 3);
  const std::string out = test::fresh_directory("dictionary-bad-out");
  std::string log;
  CHECK(test::run_cli(frames + " -o " + out + spectral + " --dictionary /no/such/dictionary.obj", &log) == 1);
  CHECK_THAT(log, Contains("--dictionary") && Contains("/no/such/dictionary.obj"));
  const std::string bad = frames + "/../dictionary-garbage.obj";
  test::write_text(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 nan\n");
  CHECK(test::run_cli(frames + " -o " + out + spectral + " --dictionary " + bad, &log) == 1);
  CHECK_THAT(log, Contains("--dictionary") && Contains("dictionary-garbage.obj"));
  const std::string empty = test::fresh_directory("dictionary-empty");
  CHECK(test::run_cli(frames + " -o " + out + spectral + " --dictionary " + empty, &log) == 1);
  CHECK_THAT(log, Contains("--dictionary"));
  CHECK(test::run_cli(frames + " -o " + out + spectral + " --dictionary ,", &log) == 2);
  CHECK_THAT(log, Contains("--dictionary ,: an empty item in the comma-separated list"));
  // Descriptors without a dictionary: the option is ignored with a note, the files are not read.
  CHECK(test::run_cli(frames + " -o " + out + " -q -d lbo-hks-moments --dictionary /no/such/dictionary.obj", &log) ==
        0);
  CHECK_THAT(log, Contains("--dictionary ignored"));
}
