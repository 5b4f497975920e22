#include <catch2/catch.hpp>
#include <string>

#include "seqsim/core/error.hpp"
#include "seqsim/sequences/body_file.hpp"
#include "seqsim/sequences/humanoid.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

const std::string all_fields =
    "leg_length = 1\narm_length = 1\ntrunk_length = 1\ntrunk_width = 1\ntrunk_thickness = 1\n"
    "limb_thickness = 1\nshoulder_width = 1\nhead_size = 1\nbelly = 0\n";

std::string error_of(const std::string& text) {
  try {
    parse_body_file({"test", "test.body", text, false});
  } catch (const InputError& error) {
    CHECK(error.path() == "test.body");
    return error.what();
  }
  FAIL("no InputError for:\n" << text);
  return {};
}

}  // namespace

TEST_CASE("The built-in body files hold the proportions the C++ table had") {
  CHECK(body_names() == std::vector<std::string>{"default", "stocky", "slender"});
  const auto proportions = [](const std::string& name) {
    return parse_body_file(find_sequence_file(name, SequenceKind::body)).proportions;
  };
  const BodyProportions standard = proportions("default"), stocky = proportions("stocky"),
                        slender = proportions("slender");
  const BodyProportions defaults;
  CHECK(standard.leg_length == defaults.leg_length);
  CHECK(standard.head_size == defaults.head_size);
  CHECK(standard.belly == defaults.belly);
  // The former table: {0.88, 0.93, 1.0, 1.12, 1.12, 1.28, 1.08, 1.04, 0.07} and
  // {1.06, 1.04, 1.0, 0.9, 0.88, 0.85, 0.96, 0.97, 0.0}, read exactly as the C++ literals were.
  CHECK(stocky.leg_length == 0.88);
  CHECK(stocky.arm_length == 0.93);
  CHECK(stocky.trunk_length == 1.0);
  CHECK(stocky.trunk_width == 1.12);
  CHECK(stocky.trunk_thickness == 1.12);
  CHECK(stocky.limb_thickness == 1.28);
  CHECK(stocky.shoulder_width == 1.08);
  CHECK(stocky.head_size == 1.04);
  CHECK(stocky.belly == 0.07);
  CHECK(slender.leg_length == 1.06);
  CHECK(slender.limb_thickness == 0.85);
  CHECK(slender.belly == 0.0);
  for (const std::string& name : body_names()) {
    INFO(name);
    CHECK(body_description(name).size() > 10);
    CHECK(find_sequence_file(name, SequenceKind::body).text ==
          test::read_text(std::string(SEQSIM_SOURCE_DIR) + "/sequences/bodies/" + name + ".body"));
  }
}

TEST_CASE("A user's body file is used by name of its path") {
  const std::string dir = test::fresh_directory("body-file");
  std::string text = all_fields;
  text.replace(text.find("leg_length = 1"), 14, "leg_length = 1.2");
  test::write_text(dir + "/long-legs.body", "description legs 1.2\n" + text);
  const HumanoidModel tall_legs = make_humanoid(dir + "/long-legs.body", 1.7), standard = make_humanoid("default", 1.7);
  CHECK(tall_legs.body == "long-legs");
  CHECK(body_description(dir + "/long-legs.body") == "legs 1.2");
  CHECK(tall_legs.joints[index(Joint::left_hip)].y() > 1.05 * standard.joints[index(Joint::left_hip)].y());
  // A copy of a built-in file is that body.
  test::write_text(dir + "/copy.body", find_sequence_file("stocky", SequenceKind::body).text);
  const HumanoidModel copy = make_humanoid(dir + "/copy.body", 1.7), stocky = make_humanoid("stocky", 1.7);
  REQUIRE(copy.parts.size() == stocky.parts.size());
  for (std::size_t k = 0; k < copy.parts.size(); ++k) {
    CHECK(copy.parts[k].shape.a == stocky.parts[k].shape.a);
    CHECK(copy.parts[k].shape.radius_b == stocky.parts[k].shape.radius_b);
  }
  CHECK_THROWS_AS(make_humanoid(dir + "/missing.body", 1.7), InputError);
  CHECK_THROWS_WITH(make_humanoid("giant", 1.7), Contains("default, stocky, slender, or a .body file"));
}

TEST_CASE("Body file errors name the file, the line and what is wrong") {
  CHECK_NOTHROW(parse_body_file({"test", "test.body", all_fields, false}));
  CHECK_THAT(error_of("neck_length = 1\n" + all_fields), Contains("test.body:1: unknown field 'neck_length'"));
  CHECK_THAT(error_of(all_fields + "belly = 0.1\n"), Contains("test.body:10: belly is set twice (first on line 9)"));
  CHECK_THAT(error_of("leg_length 1\n"), Contains("test.body:1: expected '=' after 'leg_length'"));
  CHECK_THAT(error_of("leg_length = 1 +\n"), Contains("test.body:1: expected a number"));
  CHECK_THAT(error_of("leg_length = arm_length\n" + all_fields),
             Contains("test.body:1: unknown variable 'arm_length'"));
  CHECK_THAT(error_of("leg_length = -1\n"), Contains("test.body:1: leg_length is -1; it must be more than 0"));
  CHECK_THAT(error_of("belly = -0.1\n"), Contains("test.body:1: belly is -0.1; it must be 0 or more"));
  CHECK_THAT(error_of("trunk_width = 0\n"), Contains("must be more than 0"));
  CHECK_THAT(error_of("leg_length = 1\n"), Contains("test.body: missing field 'arm_length'"));
  CHECK_THAT(error_of("= 1\n"), Contains("test.body:1: expected 'FIELD = VALUE'"));
  // Earlier fields and pi can be used.
  std::string derived = all_fields;
  derived.replace(derived.find("arm_length = 1"), 14, "arm_length = leg_length * 0.5");
  CHECK(parse_body_file({"test", "test.body", derived, false}).proportions.arm_length == 0.5);
}
