// libFuzzer target for io::readPointCloud. Built once per format (tests/fuzz/CMakeLists.txt), each
// with its own file extension and seed corpus: PCD (ascii, binary, binary_compressed), PLY (ascii,
// binary_little_endian), x y z text, and bzip2 (.bz2).
#include <bzlib.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "fuzz_input.hpp"
#include "vantage/io/point_cloud_io.hpp"

#ifndef VANTAGE_FUZZ_EXTENSION
#error "VANTAGE_FUZZ_EXTENSION (the file name's extension, e.g. \".pcd\") must be defined"
#endif

namespace {

void load(const std::string& path) {
  vantage::fuzz::loadExpectingCleanErrors([&] {
    const auto cloud = vantage::io::readPointCloud(path);
    // The reader promises finite, non-zero points and never an empty cloud.
    if (cloud.empty()) __builtin_trap();
    for (const auto& p : cloud)
      if (!p.allFinite() || p.isZero(0.0f)) __builtin_trap();
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string ext = VANTAGE_FUZZ_EXTENSION;
#ifdef VANTAGE_FUZZ_COMPRESS
  // .bz2: an input whose first byte is odd is compressed here first, so that the fuzzer reaches
  // the formats behind a valid bzip2 stream; the others go to the reader as they are, to fuzz the
  // decompressor's handling of corrupt streams.
  if (size > 0 && (data[0] & 1u)) {
    unsigned int packed_size = static_cast<unsigned int>(size + size / 100 + 600);  // libbz2's bound
    std::vector<char> packed(packed_size);
    std::vector<char> plain(data + 1, data + size);
    if (BZ2_bzBuffToBuffCompress(packed.data(), &packed_size, plain.data(),
                                 static_cast<unsigned int>(plain.size()), 1, 0, 0) != BZ_OK)
      return 0;
    load(vantage::fuzz::writeInput(reinterpret_cast<const std::uint8_t*>(packed.data()), packed_size,
                                   "input" + ext));
    return 0;
  }
#endif
  load(vantage::fuzz::writeInput(data, size, "input" + ext));
  return 0;
}
