#include "seqsim/io/csv_table.hpp"

#include <catch2/catch.hpp>

#include "seqsim/core/error.hpp"

using namespace seqsim;

TEST_CASE("parse_csv reads RFC 4180 quoting as csv_field writes it") {
  const std::string tricky = "a \"quoted\", multi\nline path.obj";
  const std::string text = "index,path,status\r\n0," + csv_field(tricky) + ",ok\r\n\n1,plain.obj,failed\n";
  const CsvTable table = parse_csv(text, "frames.csv");
  REQUIRE(table.header == std::vector<std::string>{"index", "path", "status"});
  REQUIRE(table.records.size() == 2);
  CHECK(table.records[0].fields[1] == tricky);
  CHECK(table.records[0].line == 2);
  CHECK(table.records[1].fields == std::vector<std::string>{"1", "plain.obj", "failed"});
  CHECK(table.records[1].line == 5);
  CHECK(table.column("status") == std::size_t{2});
  CHECK_FALSE(table.column("clip"));
  CHECK(parse_csv("a,b\n,\n", "x").records[0].fields == std::vector<std::string>{"", ""});
}

TEST_CASE("parse_csv errors name the file and line") {
  const auto line_of = [](const std::string& text) {
    try {
      parse_csv(text, "f.csv");
    } catch (const InputError& error) {
      CHECK(error.path() == "f.csv");
      return error.line();
    }
    FAIL("no error for " << text);
    return std::size_t{0};
  };
  CHECK(line_of("a,b\n1,2\n3\n") == 3);
  CHECK(line_of("a,b\n1,\"open\n") == 2);
  CHECK(line_of("a,b\n1,\"x\"y\n") == 2);
  CHECK(line_of("a,b\n1,x\"y\n") == 2);
  CHECK(line_of("") == 0);
  CHECK_THROWS_AS(parse_csv("a,b\n", "f.csv").required_column("c"), InputError);
}
