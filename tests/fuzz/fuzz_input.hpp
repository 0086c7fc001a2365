// Shared by the libFuzzer targets. Every loader takes a path, so each input is written to a file
// with the name (and so the extension) the loader sees in the field, in a directory of its own per
// process; the loader's own errors are the expected answer to bad input, anything else is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "vantage/kernels/error.hpp"

namespace vantage::fuzz {

/// $TMPDIR/vantage-fuzz-<pid>, created on first use and removed at exit.
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    auto d =
        std::filesystem::path(tmp && *tmp ? tmp : "/tmp") / ("vantage-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratchDir(), ec);
    });
    return d;
  }();
  return dir;
}

/// Writes the input to scratchDir()/name and returns that path.
inline std::string writeInput(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const std::string path = (scratchDir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Runs a loader: InputError and FileError are clean rejections; any other exception escapes, and
/// libFuzzer reports it (with ASan's or UBSan's reports) as a crash.
template <class Load>
void loadExpectingCleanErrors(Load&& load) {
  try {
    load();
  } catch (const InputError&) {
  } catch (const FileError&) {
  }
}

}  // namespace vantage::fuzz
