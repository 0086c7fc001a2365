// The command-line program: help, version, and one-line errors with status 2.
#include <catch2/catch.hpp>

#include <algorithm>

#include "test_util.hpp"
#include "vantage/version.hpp"

using vantage::test::runCli;

namespace {
std::size_t lines(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}
}  // namespace

TEST_CASE("vantage --version and --help", "[integration]") {
  auto r = runCli("--version", "version");
  CHECK(r.status == 0);
  CHECK(r.out == std::string("vantage ") + VANTAGE_VERSION_STRING + "\n");
  r = runCli("--help", "help");
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("Subcommands:"));
  CHECK_THAT(r.out, Catch::Contains("info"));
}

TEST_CASE("vantage usage errors are one line with status 2", "[integration]") {
  for (const std::string args : {"frobnicate", "--no-such-flag", "info --bogus", ""}) {
    const auto r = runCli(args, "usage-error");
    INFO("args: " << args << " stderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Catch::StartsWith("vantage: error: "));
  }
  CHECK_THAT(runCli("frobnicate", "unknown").err, Catch::Contains("frobnicate"));
  CHECK_THAT(runCli("--no-such-flag", "badflag").err, Catch::Contains("--no-such-flag"));
}

TEST_CASE("vantage info reports the default ray pattern", "[integration]") {
  const auto r = runCli("info", "info");
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("\"rays\": 39600"));
}
