// bzip2 decompression (libbz2's streaming API, 64 KB of output at a time).
#include "bzip2.hpp"

#include <bzlib.h>

#include <vector>

#include "vantage/kernels/error.hpp"

namespace vantage::io::detail {

bool isBzip2(const std::string& data) noexcept { return data.compare(0, 3, "BZh") == 0; }

std::string bunzip(const std::string& packed, const std::string& what) {
  bz_stream s{};
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) throw FileError(what + ": cannot initialise bzip2");
  std::string out;
  std::vector<char> buf(1 << 16);  // a chunk of output at a time; `out` grows by what the stream really holds
  s.next_in = const_cast<char*>(packed.data());  // libbz2's API is not const-correct; it does not write here
  s.avail_in = static_cast<unsigned>(packed.size());
  int rc = BZ_OK;
  while (rc == BZ_OK) {
    s.next_out = buf.data();
    s.avail_out = static_cast<unsigned>(buf.size());
    rc = BZ2_bzDecompress(&s);
    out.append(buf.data(), buf.size() - s.avail_out);
    if (rc == BZ_OK && s.avail_in == 0 && s.avail_out != 0) break;  // input exhausted before the stream end
  }
  BZ2_bzDecompressEnd(&s);
  if (rc != BZ_STREAM_END) throw InputError(what + ": corrupt or truncated bzip2 data");
  return out;
}

}  // namespace vantage::io::detail
