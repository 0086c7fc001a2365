// Candidates CSV reader: valid files and every kind of bad input.
#include <catch2/catch.hpp>

#include <cstdlib>

#include "test_util.hpp"
#include "vantage/io/candidates_csv.hpp"
#include "vantage/kernels/error.hpp"

using vantage::io::readCandidatesCsv;

TEST_CASE("candidates CSV is read in order", "[unit]") {
  const auto dir = vantage::test::scratchDir("csv-ok");
  vantage::test::writeFile(dir / "c.csv", "x,y,z,yaw\r\n1,2,0.7,0.5\n\n-3.25, 4e-1 ,1,-3.14159\n");
  const auto rows = readCandidatesCsv((dir / "c.csv").string());
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].x == 1.0);
  CHECK(rows[0].z == 0.7);
  CHECK(rows[1].x == -3.25);
  CHECK(rows[1].y == 0.4);
  CHECK(rows[1].yaw == -3.14159);
}

TEST_CASE("candidates CSV rejects bad input with the line number", "[unit]") {
  const auto dir = vantage::test::scratchDir("csv-bad");
  auto expectError = [&](const std::string& text, const std::string& fragment) {
    vantage::test::writeFile(dir / "c.csv", text);
    try {
      (void)readCandidatesCsv((dir / "c.csv").string());
      FAIL("no error for: " << text);
    } catch (const vantage::InputError& e) {
      CHECK_THAT(e.what(), Catch::Contains(fragment));
    }
  };
  expectError("", "empty file");
  expectError("x,y,yaw\n1,2,3\n", "header");
  expectError("x,y,z,yaw\n", "no candidate rows");
  expectError("x,y,z,yaw\n1,2,3\n", ":2: expected 4 fields");
  expectError("x,y,z,yaw\n1,2,3,4\n1,2,3,4,5\n", ":3: expected 4 fields");
  expectError("x,y,z,yaw\n1,nan,3,4\n", "not finite");
  expectError("x,y,z,yaw\n1,inf,3,4\n", "not finite");
  expectError("x,y,z,yaw\n1,abc,3,4\n", "'abc' is not a number");
  expectError("x,y,z,yaw\n1,2,,4\n", "empty field");
  expectError("x,y,z,yaw\n1,2,3,\n", "empty field");
  CHECK_THROWS_AS(readCandidatesCsv((dir / "missing.csv").string()), vantage::FileError);
}

TEST_CASE("round-trip formatting keeps every bit", "[unit]") {
  for (double v : {0.1, 1.0 / 3.0, 6.02214076e23, -2.5e-310, 0.0}) {
    CHECK(std::strtod(vantage::io::formatRoundTrip(v).c_str(), nullptr) == v);
  }
}
