// Helpers shared by the tests: fixture paths, scratch directories, running the CLI.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace vantage::test {

inline std::filesystem::path dataDir() {
  return VANTAGE_TEST_DATA_DIR;
}

/// A fresh, empty scratch directory under the build tree, unique per name.
inline std::filesystem::path scratchDir(const std::string& name) {
  const auto dir = std::filesystem::path(VANTAGE_TEST_OUTPUT_DIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A path in double quotes, for a shell command line.
inline std::string quoted(const std::filesystem::path& p) {
  return "\"" + p.string() + "\"";
}

/// How many times `what` occurs in s, counting only those that start before `end`.
inline std::size_t count(const std::string& s, const std::string& what, std::size_t end = std::string::npos) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos && p < end; p = s.find(what, p + 1)) ++n;
  return n;
}

/// The number of newline-terminated lines in s.
inline std::size_t lineCount(const std::string& s) {
  return count(s, "\n");
}

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct CommandResult {
  int status = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

#ifdef VANTAGE_CLI_PATH
/// Runs `vantage <args>` through the shell; args are passed verbatim.
inline CommandResult runCli(const std::string& args, const std::string& tag = "cli") {
  const auto dir = std::filesystem::path(VANTAGE_TEST_OUTPUT_DIR) / "cli-runs";
  std::filesystem::create_directories(dir);
  const auto out = dir / (tag + ".out"), err = dir / (tag + ".err");
  const std::string cmd = std::string("\"") + VANTAGE_CLI_PATH + "\" " + args + " >\"" + out.string() +
                          "\" 2>\"" + err.string() + "\"";
  const int raw = std::system(cmd.c_str());
  CommandResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = readFile(out);
  r.err = readFile(err);
  return r;
}
#endif

}  // namespace vantage::test
