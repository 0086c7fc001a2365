// libFuzzer target for OccupancyMap::load: OctoMap's .bt (compact) and .ot (full) files, built once
// per extension (tests/fuzz/CMakeLists.txt) with its own seed corpus.
#include <cstdint>

#include "fuzz_input.hpp"
#include "vantage/engine/occupancy_map.hpp"

#ifndef VANTAGE_FUZZ_EXTENSION
#error "VANTAGE_FUZZ_EXTENSION (\".bt\" or \".ot\") must be defined"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path =
      vantage::fuzz::writeInput(data, size, std::string("input") + VANTAGE_FUZZ_EXTENSION);
  vantage::fuzz::loadExpectingCleanErrors([&] {
    const auto map = vantage::OccupancyMap::load(path);
    // What every caller does next: walk the leaves and ask for the bounds and a probability.
    (void)map.leafCount();
    (void)map.occupiedLeafCount();
    if (const auto box = map.knownBounds()) (void)map.probability(box->center());
  });
  return 0;
}
