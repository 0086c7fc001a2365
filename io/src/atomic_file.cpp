// Temporary-and-rename output files.
#include "vantage/io/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <system_error>

#include "vantage/kernels/error.hpp"

namespace vantage::io {
namespace {
std::atomic<unsigned long> g_counter{0};
}

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)),
      temp_(path_ + ".tmp-" + std::to_string(static_cast<long>(::getpid())) + "-" +
            std::to_string(g_counter.fetch_add(1))) {
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw FileError("cannot write '" + path_ + "'");
}

AtomicFile::~AtomicFile() {
  if (done_) return;
  out_.close();
  std::remove(temp_.c_str());
}

void AtomicFile::commit() {
  out_.flush();
  const bool written = static_cast<bool>(out_);
  out_.close();
  done_ = true;
  if (!written || out_.fail()) {
    std::remove(temp_.c_str());
    throw FileError("cannot write '" + path_ + "'");
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const std::error_code ec(errno, std::generic_category());
    std::remove(temp_.c_str());
    throw FileError("cannot write '" + path_ + "': " + ec.message());
  }
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

std::string readFile(const std::string& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw FileError("cannot open '" + path + "'");
  const std::streamoff size = in.tellg();
  if (size < 0) throw FileError("cannot read '" + path + "'");
  if (static_cast<std::uint64_t>(size) > max_bytes)
    throw InputError("'" + path + "' is " + std::to_string(size) + " bytes, more than the " +
                     std::to_string(max_bytes) + " it may hold");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (size > 0 && !in.read(text.data(), size)) throw FileError("cannot read '" + path + "'");
  return text;
}

}  // namespace vantage::io
