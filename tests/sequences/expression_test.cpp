#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <string>

#include "seqsim/core/error.hpp"
#include "seqsim/sequences/expression.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

// Variables x = 0.3, y = -2, z = 5 at slots 0, 1, 2.
const double values[] = {0.3, -2.0, 5.0};

int lookup(std::string_view name, std::string&) {
  static const std::map<std::string, int, std::less<>> slots = {{"x", 0}, {"y", 1}, {"z", 2}};
  const auto it = slots.find(name);
  return it == slots.end() ? -1 : it->second;
}

double eval(const std::string& text) { return Expression::parse(text, lookup, {"test.motion", 7, 1}).evaluate(values); }

/// The message of the InputError that parsing \p text throws.
std::string error_of(const std::string& text, std::size_t column = 1) {
  try {
    Expression::parse(text, lookup, {"test.motion", 7, column});
  } catch (const InputError& error) {
    CHECK(error.path() == "test.motion");
    CHECK(error.line() == 7);
    return error.what();
  }
  FAIL("no InputError for '" << text << "'");
  return {};
}

}  // namespace

TEST_CASE("Expressions: numbers, variables and closed forms") {
  CHECK(eval("8") == 8.0);
  CHECK(eval("0.5") == 0.5);
  CHECK(eval(".25") == 0.25);
  CHECK(eval("1e-3") == 1e-3);
  CHECK(eval("2.5E+2") == 250.0);
  CHECK(eval("3.14159265358979323846") == 3.14159265358979323846);  // correctly rounded like the literal
  CHECK(eval("0.1") == 0.1);
  CHECK(eval("x") == 0.3);
  CHECK(eval("  y  ") == -2.0);
  CHECK(eval("sin(0)") == 0.0);
  CHECK(eval("cos(0)") == 1.0);
  CHECK(eval("sin(x) * sin(x) + cos(x) * cos(x)") == Approx(1.0).epsilon(1e-15));
  CHECK(eval("pow(2, 10)") == 1024.0);
  CHECK(eval("pow(z, 0.5)") == Approx(std::sqrt(5.0)));
  CHECK(eval("max(x, y)") == 0.3);
  CHECK(eval("min(x, y)") == -2.0);
  CHECK(eval("floor(-0.5)") == -1.0);
  CHECK(eval("floor(z / 2)") == 2.0);
  CHECK(eval("positive(y)") == 0.0);
  CHECK(eval("positive(x)") == 0.3);
  CHECK(eval("select(1, 2, 3)") == 2.0);
  CHECK(eval("select(0, 2, 3)") == 3.0);
  CHECK(eval("select(x < 0, 10, select(x < 1, 20, 30))") == 20.0);
}

TEST_CASE("Expressions: precedence and left-to-right order") {
  CHECK(eval("1 + 2 * 3") == 7.0);
  CHECK(eval("(1 + 2) * 3") == 9.0);
  CHECK(eval("8 / 4 / 2") == 1.0);  // (8 / 4) / 2
  CHECK(eval("8 - 4 - 2") == 2.0);  // (8 - 4) - 2
  CHECK(eval("2 * 3 / 4") == 1.5);
  CHECK(eval("-2 * 3") == -6.0);
  CHECK(eval("- -3") == 3.0);
  CHECK(eval("2 - -3") == 5.0);
  CHECK(eval("-y") == 2.0);
  CHECK(eval("-z + 1") == -4.0);    // unary minus binds tighter than +
  CHECK(eval("1 + 2 < 4") == 1.0);  // comparisons bind loosest
  CHECK(eval("z <= 5") == 1.0);
  CHECK(eval("z < 5") == 0.0);
  CHECK(eval("z >= 6") == 0.0);
  CHECK(eval("z > y") == 1.0);
  CHECK(eval("z == 5") == 1.0);
  CHECK(eval("z != 5") == 0.0);
  // Left to right, as C++ evaluates it: not reassociated (0.1 + 0.2) + 0.3 != 0.1 + (0.2 + 0.3).
  CHECK(eval("0.1 + 0.2 + 0.3") == (0.1 + 0.2) + 0.3);
  CHECK(eval("0.1 + (0.2 + 0.3)") == 0.1 + (0.2 + 0.3));
  CHECK(eval("0.1 + 0.2 + 0.3") != eval("0.1 + (0.2 + 0.3)"));
  const double x = 0.3, z = 5.0;
  CHECK(eval("2.0 * 3.14159265358979323846 * z * x + 0.7") == 2.0 * 3.14159265358979323846 * z * x + 0.7);
  CHECK(eval("pow(positive(cos(x + 0.5)), 1.5)") == std::pow(std::max(std::cos(x + 0.5), 0.0), 1.5));
  CHECK(eval("pow(x, 2)") == x * x);
}

TEST_CASE("Expressions: the variables read are reported once each") {
  const Expression e = Expression::parse("z * x + x - sin(z)", lookup, {"test.motion", 1, 1});
  CHECK(e.variables() == std::vector<int>{0, 2});
  CHECK(Expression::parse("1 + 2", lookup, {"test.motion", 1, 1}).variables().empty());
}

TEST_CASE("Expressions: deep nesting is evaluated, too deep is an error") {
  std::string nested = "x";
  for (int k = 0; k < 60; ++k) nested = "(1 + " + nested + ")";
  CHECK(eval(nested) == Approx(60.3));
  std::string hostile(100000, '(');
  CHECK_THAT(error_of(hostile), Contains("nested too deeply"));
}

TEST_CASE("Expression errors name the file, line, column and what is wrong") {
  CHECK_THAT(error_of("x + w"), Contains("test.motion:7: unknown variable 'w' (column 5)"));
  CHECK_THAT(error_of("x + w", 20), Contains("(column 24)"));  // columns count from where the text starts
  CHECK_THAT(error_of("tan(x)"), Contains("unknown function 'tan'"));
  CHECK_THAT(error_of("tan(x)"), Contains("sin, cos, pow, max, min, floor, positive, select"));
  CHECK_THAT(error_of("sin"), Contains("'sin' is a function"));
  CHECK_THAT(error_of("sin(x, y)"), Contains("sin takes 1 argument, not 2"));
  CHECK_THAT(error_of("pow(x)"), Contains("pow takes 2 arguments, not 1"));
  CHECK_THAT(error_of("select(x, y)"), Contains("select takes 3 arguments, not 2"));
  CHECK_THAT(error_of("max()"), Contains("max takes 2 arguments, not 0"));
  CHECK_THAT(error_of("(x + 1"), Contains("missing ')'"));
  CHECK_THAT(error_of("x + 1)"), Contains("unexpected ')'"));
  CHECK_THAT(error_of("x +"), Contains("expected a number, a name or '('"));
  CHECK_THAT(error_of("x y"), Contains("unexpected 'y' (column 3)"));
  CHECK_THAT(error_of(""), Contains("expected an expression"));
  CHECK_THAT(error_of("2pi"), Contains("malformed number '2pi'"));
  CHECK_THAT(error_of("1.2.3"), Contains("malformed number"));
  CHECK_THAT(error_of("1e999"), Contains("out of range"));
  CHECK_THAT(error_of("x < y < z"), Contains("comparisons do not chain"));
  CHECK_THAT(error_of("x = y"), Contains("unexpected '='"));
  CHECK_THAT(error_of("x ^ 2"), Contains("unexpected '^'"));
  CHECK_THAT(error_of("x && y"), Contains("unexpected '&'"));
}

TEST_CASE("Expression lookups can explain why a name is unknown") {
  const Expression::Lookup explaining = [](std::string_view name, std::string& why) {
    if (name == "phase") why = "phase is defined by a 'cycles = N' line before this one";
    return -1;
  };
  try {
    Expression::parse("sin(phase)", explaining, {"walk.motion", 3, 15});
    FAIL("no exception");
  } catch (const InputError& error) {
    CHECK_THAT(
        std::string(error.what()),
        Contains("walk.motion:3: unknown variable 'phase': phase is defined by a 'cycles = N' line before this one "
                 "(column 19)"));
  }
}
