// The command-line program: help, version, and one-line errors with status 2.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_util.hpp"
#include "vantage/version.hpp"

using vantage::test::lineCount;
using vantage::test::runCli;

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
    CHECK(lineCount(r.err) == 1);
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

#ifdef VANTAGE_CLI_PATH
TEST_CASE("vantage simulate: SIGINT ends the mission after the scan in progress, outputs whole, status 130",
          "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-sigint");
  const std::string out = (dir / "run").string();
  int pipe_fd[2];
  REQUIRE(::pipe(pipe_fd) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::dup2(pipe_fd[1], 1);
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    ::execl(VANTAGE_CLI_PATH, VANTAGE_CLI_PATH, "simulate", "--scene", "car", "--max-scans", "30", "--threads",
            "1", "--out", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(pipe_fd[1]);
  // Read until the second scan's line, then interrupt.
  std::string seen;
  char buf[4096];
  bool sent = false;
  for (;;) {
    const ssize_t n = ::read(pipe_fd[0], buf, sizeof buf);
    if (n <= 0) break;
    seen.append(buf, static_cast<std::size_t>(n));
    if (!sent && seen.find("scan  2 ") != std::string::npos) {
      REQUIRE(::kill(pid, SIGINT) == 0);
      sent = true;
    }
  }
  ::close(pipe_fd[0]);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  INFO(seen);
  REQUIRE(sent);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK_THAT(seen, Catch::Contains("ended by interrupted"));
  // Every output is there and whole: the report parses and stops where the run did.
  const auto m = nlohmann::json::parse(vantage::test::readFile(std::filesystem::path(out) / "metrics.json"));
  CHECK(m["terminated_by"] == "interrupted");
  CHECK(m["scans"].get<int>() >= 2);
  CHECK(m["scans"].get<int>() < 30);
  for (const char* f : {"scans.csv", "path.csv", "map.ot", "map.bt", "cloud.ply", "report.html", "config.yaml"})
    CHECK(std::filesystem::file_size(std::filesystem::path(out) / f) > 0);
  for (const auto& e : std::filesystem::directory_iterator(out))  // no temporary left behind
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
}
#endif
