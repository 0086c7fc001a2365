// The command-line program: help, version, and one-line errors with status 2.
#include <catch2/catch.hpp>

#include <signal.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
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

#ifdef VANTAGE_CLI_PATH
namespace {

namespace fs = std::filesystem;

// scans.csv without its measured-time columns (t_nbv, t_planning: the last two).
std::string scansWithoutTimes(const fs::path& file) {
  std::istringstream in(vantage::test::readFile(file));
  std::string line, out;
  while (std::getline(in, line)) {
    for (int k = 0; k < 2; ++k) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

// metrics.json without its measured times (the keys ending in "_s").
nlohmann::json metricsWithoutTimes(const fs::path& file) {
  nlohmann::json m = nlohmann::json::parse(vantage::test::readFile(file));
  for (auto it = m.begin(); it != m.end();) {
    const std::string key = it.key();
    it = key.size() > 2 && key.compare(key.size() - 2, 2, "_s") == 0 ? m.erase(it) : std::next(it);
  }
  return m;
}

}  // namespace

TEST_CASE("vantage simulate --resume: a run killed after scan 3 (SIGKILL or SIGINT) resumes to the same outputs",
          "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-resume");
  const fs::path ref = dir / "uninterrupted";
  const std::string args = "simulate --scene car --max-scans 5 --threads 2 --quiet";
  REQUIRE(vantage::test::runCli(args + " --out " + ref.string(), "resume-ref").status == 0);
  {
    // The run's cloud.ply, scored by `vantage coverage` with the run's seed, gives its coverage exactly.
    const auto m = nlohmann::json::parse(vantage::test::readFile(ref / "metrics.json"));
    const auto c = vantage::test::runCli("coverage --scene car --json --threads 2 --seed " +
                                             std::to_string(m.at("seed").get<std::uint64_t>()) + " --cloud " +
                                             (ref / "cloud.ply").string(),
                                         "resume-coverage");
    INFO(c.err);
    REQUIRE(c.status == 0);
    CHECK(nlohmann::json::parse(c.out).at("coverage").get<double>() == m.at("coverage").get<double>());
  }
  for (const int sig : {SIGKILL, SIGINT}) {
    const fs::path out = dir / (sig == SIGKILL ? "killed" : "interrupted");
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, 1);
      ::execl(VANTAGE_CLI_PATH, VANTAGE_CLI_PATH, "simulate", "--scene", "car", "--max-scans", "5", "--threads", "2",
              "--quiet", "--out", out.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // Read the checkpoint as often as it can be read while the run writes it: it is always whole.
    std::size_t reads = 0, scans = 0;
    bool sent = false;
    for (int k = 0; k < 60000 && !sent; ++k) {
      std::error_code ec;
      if (fs::exists(out / "checkpoint.json", ec)) {
        const auto cp = nlohmann::json::parse(vantage::test::readFile(out / "checkpoint.json"));  // throws if torn
        ++reads;
        scans = cp.at("scans").size();
        if (scans >= 3) {
          REQUIRE(::kill(pid, sig) == 0);
          sent = true;
        }
      }
      if (!sent) ::usleep(10000);
    }
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    INFO("signal " << sig << ", checkpoint read " << reads << " times");
    REQUIRE(sent);
    if (sig == SIGKILL) {
      CHECK(WIFSIGNALED(status));
    } else {
      REQUIRE(WIFEXITED(status));
      CHECK(WEXITSTATUS(status) == 130);
    }
    const auto resumed = vantage::test::runCli("simulate --resume " + out.string() + " --threads 1 --quiet",
                                               sig == SIGKILL ? "resume-kill" : "resume-int");
    INFO(resumed.err);
    REQUIRE(resumed.status == 0);
    CHECK_THAT(resumed.out, Catch::Contains("resuming"));
    for (const char* f : {"path.csv", "map.bt", "map.ot", "cloud.ply"})
      CHECK(vantage::test::readFile(out / f) == vantage::test::readFile(ref / f));
    CHECK(scansWithoutTimes(out / "scans.csv") == scansWithoutTimes(ref / "scans.csv"));
    CHECK(metricsWithoutTimes(out / "metrics.json") == metricsWithoutTimes(ref / "metrics.json"));
    for (const auto& e : fs::directory_iterator(out))  // no temporary left behind by the resumed run
      CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
  }
}

TEST_CASE("vantage simulate --resume: a missing or broken checkpoint is a one-line error", "[integration]") {
  const auto dir = vantage::test::scratchDir("cli-resume-bad");
  auto r = vantage::test::runCli("simulate --resume " + (dir / "nothing").string(), "resume-none");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::StartsWith("vantage: error: ") && Catch::Contains("checkpoint.json"));
  fs::create_directories(dir / "torn");
  {
    std::ofstream(dir / "torn" / "checkpoint.json") << "{\"format\": \"vantage-simulation-checkpoint\", \"vers";
  }
  r = vantage::test::runCli("simulate --resume " + (dir / "torn").string(), "resume-torn");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("not a simulation checkpoint"));
  {
    std::ofstream(dir / "torn" / "checkpoint.json") << "{\"format\": \"something else\", \"version\": 1}";
  }
  r = vantage::test::runCli("simulate --resume " + (dir / "torn").string(), "resume-other");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("format"));
  r = vantage::test::runCli("simulate --resume " + (dir / "torn").string() + " --seed 3", "resume-flags");
  CHECK(r.status == 2);
}
#endif
