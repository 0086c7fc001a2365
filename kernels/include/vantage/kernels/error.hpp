// Error types shared by every layer. Misuse (bad input, a missing file, a NaN pose) raises one of
// these at the API boundary; outcomes a caller should expect (a planner that finds nothing) are
// values, not exceptions.
#pragma once

#include <stdexcept>
#include <string>

namespace vantage {

/// Invalid argument or malformed input supplied by the caller (bad option, NaN, inverted box, corrupt file).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file could not be opened, read or written.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace vantage
