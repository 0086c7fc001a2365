// Helpers shared by the tests: fixture paths, scratch directories, running the CLI.
#pragma once

#include <sys/wait.h>

#include <array>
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
