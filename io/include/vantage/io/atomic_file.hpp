// Output files that no reader ever sees half-written: the content goes to a temporary file beside
// the target, which commit() flushes, closes and renames over the target in one step (rename(2) is
// atomic within a file system, and the temporary shares the target's directory). A file left
// uncommitted — an exception, a kill — is a temporary with its own name, never a truncated target.
#pragma once

#include <cstddef>
#include <fstream>
#include <string>

namespace vantage::io {

/// \note Threading guarantees: one instance per file per thread; distinct instances (even for the
/// same target) use distinct temporaries.
class AtomicFile {
 public:
  /// Opens a temporary "<path>.tmp-<pid>-<n>" for binary writing. Throws vantage::FileError when it
  /// cannot be created (the message names path).
  explicit AtomicFile(std::string path);
  /// Without commit(): removes the temporary; the target is left as it was.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  [[nodiscard]] std::ofstream& stream() noexcept { return out_; }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

  /// Flushes and closes the temporary and renames it to the target. Throws vantage::FileError
  /// (naming the target) when a write failed or the rename does; the temporary is then removed.
  void commit();

 private:
  std::string path_, temp_;
  std::ofstream out_;
  bool done_ = false;
};

/// Writes text to path through an AtomicFile. Throws vantage::FileError on failure.
void writeFileAtomically(const std::string& path, const std::string& text);

/// The whole of a file. Throws vantage::FileError when it cannot be read, and vantage::InputError when
/// it is larger than `max_bytes`.
[[nodiscard]] std::string readFile(const std::string& path, std::size_t max_bytes = std::size_t{1} << 30);

}  // namespace vantage::io
