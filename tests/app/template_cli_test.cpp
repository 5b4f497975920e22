#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <filesystem>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/io/obj_writer.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

TEST_CASE("run --template FILES gives every selected template descriptor those templates") {
  const std::string dir = test::fresh_directory("template-option");
  std::filesystem::create_directories(dir + "/frames");
  test::write_breathing_sequence(dir + "/frames", 4);
  const std::string template_file = dir + "/capsule.obj";
  write_obj(template_file, cylinder(0.4, 1.5, 24, 8));
  std::string output;

  // --template on two descriptors equals -p NAME.template=FILE on each.
  REQUIRE(test::run_cli(dir + "/frames -q --no-transitions -o " + dir + "/option -d " +
                            "template-sphere-projection,template-frame-shepard --template " + template_file,
                        &output) == 0);
  INFO(output);
  REQUIRE(test::run_cli(dir + "/frames -q --no-transitions -o " + dir + "/param -d " +
                            "template-sphere-projection,template-frame-shepard -p template-sphere-projection.template=" +
                            template_file + " -p template-frame-shepard.template=" + template_file,
                        &output) == 0);
  for (const char* name : {"template-sphere-projection", "template-frame-shepard"}) {
    INFO(name);
    const std::string features = std::string("/") + name + ".features.npy";
    const MatrixXfRowMajor by_option = read_npy(dir + "/option" + features);
    const MatrixXfRowMajor by_param = read_npy(dir + "/param" + features);
    REQUIRE(by_option.rows() == 4);
    REQUIRE(by_option.cols() == 20);
    REQUIRE(by_param.rows() == 4);
    REQUIRE(by_param.cols() == 20);
    // Not bit for bit: Embree's BVH build may order ties differently from run to run, and rays
    // through the template's vertices can graze edges of the frame (float32 outputs).
    const double difference = (by_option - by_param).cwiseAbs().maxCoeff();
    INFO("max difference " << difference);
    CHECK(difference <= 1e-5 * by_param.cwiseAbs().maxCoeff());
  }
  const std::string run_json = test::read_text(dir + "/option/run.json");
  CHECK(run_json.find("\"template\": [\n") != std::string::npos);
  CHECK(run_json.find("\"" + template_file + "\"") != std::string::npos);

  // Repeated and ',' separated: concatenated in the order given (two templates, 2 x 20 values).
  REQUIRE(test::run_cli(dir + "/frames -q --no-transitions -o " + dir + "/two -d template-sphere-projection " +
                            "--template sphere --template " + template_file,
                        &output) == 0);
  const auto two = nlohmann::json::parse(test::read_text(dir + "/two/run.json"));
  CHECK(two["descriptors"][0]["parameters"]["template"] == nlohmann::json::array({"sphere", template_file}));
  CHECK(test::read_text(dir + "/two/run.json").find("\"feature_dimension\": 40") != std::string::npos);

  // A template that cannot be read fails the run naming it; no template descriptor: a note.
  CHECK(test::run_cli(dir + "/frames -q -o " + dir + "/missing -d template-sphere-mvc --template " + dir +
                          "/missing.obj",
                      &output) != 0);
  CHECK_THAT(output, Contains(dir + "/missing.obj"));
  CHECK(test::run_cli(dir + "/frames -o " + dir + "/none -d d1 -p d1.samples=1000 --template " + template_file,
                      &output) == 0);
  CHECK_THAT(output, Contains("--template ignored"));
}
