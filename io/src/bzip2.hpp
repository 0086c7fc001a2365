// bzip2 decompression of a whole file's bytes, for the readers that accept `.bz2` files.
#pragma once

#include <string>

namespace vantage::io::detail {

/// True when `data` begins with bzip2's stream signature ("BZh").
[[nodiscard]] bool isBzip2(const std::string& data) noexcept;

/// The decompressed bytes of one bzip2 stream. Throws vantage::InputError("<what>: corrupt or
/// truncated bzip2 data") when the stream is damaged or ends early, vantage::FileError when libbz2
/// cannot be initialised.
[[nodiscard]] std::string bunzip(const std::string& packed, const std::string& what);

}  // namespace vantage::io::detail
