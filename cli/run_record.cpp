// Records of finished compare runs (run_record.hpp).
#include "run_record.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "vantage/engine/ground_bound.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::cli {
namespace {

constexpr const char* kRecordFile = "compare_run.bin";
constexpr const char* kMagic = "vantage compare run ";

std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h = 1469598103934665603ull) {
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

std::uint64_t programFingerprint() {
  static const std::uint64_t value = [] {
    std::ifstream in("/proc/self/exe", std::ios::binary);
    if (!in) return std::uint64_t{0};
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return in.bad() || bytes.empty() ? std::uint64_t{0} : fnv1a(bytes);
  }();
  return value;
}

std::uint64_t runFingerprint(const Scene& scene, const MissionConfig& config) {
  const std::uint64_t program = programFingerprint();
  if (program == 0) return 0;
  // The bound's key hashes the scene's content (meshes, ROI, start) with the bound's parameters,
  // which are fixed here.
  MissionConfig normalised = config;
  normalised.mission.threads = 0;  // outputs do not depend on it (SPEC §5)
  const std::string parts =
      hex(program) + hex(groundBoundKey(scene, GroundBoundOptions{})) + describeMissionConfig(normalised);
  return fnv1a(parts) | 1u;  // never 0
}

void writeRunRecord(const std::string& dir, std::uint64_t fingerprint, const std::string& record) {
  if (fingerprint == 0) return;
  io::writeFileAtomically((std::filesystem::path(dir) / kRecordFile).string(),
                          std::string(kMagic) + hex(fingerprint) + "\n" + record);
}

std::optional<std::string> readRunRecord(const std::string& dir, std::uint64_t fingerprint) {
  if (fingerprint == 0) return std::nullopt;
  std::ifstream in(std::filesystem::path(dir) / kRecordFile, std::ios::binary);
  if (!in) return std::nullopt;
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string head = std::string(kMagic) + hex(fingerprint) + "\n";
  if (in.bad() || bytes.compare(0, head.size(), head) != 0) return std::nullopt;
  return bytes.substr(head.size());
}

}  // namespace vantage::cli
