// libFuzzer target for io::readCandidatesCsv (the input of `vantage score`).
#include <cmath>
#include <cstdint>

#include "fuzz_input.hpp"
#include "vantage/io/candidates_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vantage::fuzz::writeInput(data, size, "candidates.csv");
  vantage::fuzz::loadExpectingCleanErrors([&] {
    const auto rows = vantage::io::readCandidatesCsv(path);
    if (rows.empty()) __builtin_trap();  // promised: at least one row, every field finite
    for (const auto& r : rows)
      if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z) || !std::isfinite(r.yaw))
        __builtin_trap();
  });
  return 0;
}
