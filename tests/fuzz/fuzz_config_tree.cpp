// libFuzzer target for io::ConfigTree (--config files): parses the file, then reads every key as
// each type the mission configuration asks for.
#include <cstdint>

#include "fuzz_input.hpp"
#include "vantage/io/config_tree.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vantage::fuzz::writeInput(data, size, "config.yaml");
  vantage::fuzz::loadExpectingCleanErrors([&] {
    const auto tree = vantage::io::ConfigTree::fromFile(path);
    for (const auto& key : tree.keys()) {
      vantage::fuzz::loadExpectingCleanErrors([&] { (void)tree.getDouble(key); });
      vantage::fuzz::loadExpectingCleanErrors([&] { (void)tree.getInt(key); });
      vantage::fuzz::loadExpectingCleanErrors([&] { (void)tree.getBool(key); });
      vantage::fuzz::loadExpectingCleanErrors([&] { (void)tree.getDoubles(key); });
    }
    (void)tree.unknownKeys();
  });
  return 0;
}
