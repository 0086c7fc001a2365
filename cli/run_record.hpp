// A finished run of `experiments compare` as its directory keeps it for `--resume`: the record of
// what runs.csv keeps, behind a fingerprint of everything the run's outputs depend on (the program's
// own bytes, the scene's content, the mission configuration). A record whose fingerprint differs is
// never reused.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "vantage/engine/mission_config.hpp"
#include "vantage/engine/scene.hpp"

namespace vantage::cli {

/// FNV-1a of the running program's file (/proc/self/exe), computed once; 0 where it cannot be read
/// (then no record is reused).
[[nodiscard]] std::uint64_t programFingerprint();

/// The fingerprint of one run: the program's, the scene's content and the configuration it runs with.
[[nodiscard]] std::uint64_t runFingerprint(const Scene& scene, const MissionConfig& config);

/// Writes `record` (opaque bytes) into `dir` under `fingerprint`, atomically.
void writeRunRecord(const std::string& dir, std::uint64_t fingerprint, const std::string& record);

/// The record `dir` holds under `fingerprint`; nullopt when there is none, it is unreadable, or it
/// was written under another fingerprint (or the program's is unknown).
[[nodiscard]] std::optional<std::string> readRunRecord(const std::string& dir, std::uint64_t fingerprint);

}  // namespace vantage::cli
