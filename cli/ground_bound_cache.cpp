// The ground-visible bound's JSON and its cache files.
#include "ground_bound_cache.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "vantage/io/atomic_file.hpp"

namespace vantage::cli {
namespace {
namespace fs = std::filesystem;

std::string hexKey(std::uint64_t key) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(key));
  return buf;
}

nlohmann::json toJson(const Scene& scene, const GroundBound& b, const GroundBoundOptions& o, std::uint64_t key) {
  nlohmann::json j;
  j["scene"] = scene.name();
  j["bound"] = b.bound;
  j["samples"] = b.samples;
  j["seen"] = b.seen;
  j["ground_truth_samples"] = b.ground_truth;
  j["stride"] = b.stride;
  j["standard_error"] = b.standard_error;
  nlohmann::json facing = nlohmann::json::object();
  for (std::size_t f = 0; f < kFacings; ++f) {
    const auto& c = b.by_facing[f];
    facing[facingName(static_cast<Facing>(f))] = {
        {"samples", c.ground_truth},
        {"seen", c.observed},
        {"bound", c.ground_truth == 0 ? 0.0 : static_cast<double>(c.observed) / static_cast<double>(c.ground_truth)}};
  }
  j["by_facing"] = facing;
  j["poses"] = {{"grid_nodes", b.grid_nodes}, {"walkable", b.walkable}, {"reachable", b.poses}};
  j["rays"] = b.rays;
  j["parameters"] = {{"grid_m", o.grid},
                     {"reach_m", b.reach},
                     {"mount_height_m", o.mount_height},
                     {"elevation_deg", {o.min_elevation_deg - o.roll_deg, o.max_elevation_deg + o.roll_deg}},
                     {"max_range_m", o.max_range},
                     {"footprint_radius_m", o.footprint_radius},
                     {"step_height_m", o.step_height},
                     {"clearance_m", o.clearance},
                     {"sample_spacing_m", o.coverage.sample_spacing},
                     {"radius_m", o.coverage.radius},
                     {"noise_margin_m", o.noise_margin},
                     {"sample_seed", o.coverage.seed},
                     {"max_samples", o.max_samples}};
  j["key"] = hexKey(key);
  return j;
}

}  // namespace

std::string cacheDirectory() {
  if (const char* d = std::getenv("VANTAGE_CACHE_DIR"); d != nullptr && *d != '\0') return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d != nullptr && *d != '\0') return (fs::path(d) / "vantage").string();
  if (const char* d = std::getenv("HOME"); d != nullptr && *d != '\0') return (fs::path(d) / ".cache" / "vantage").string();
  return {};
}

nlohmann::json groundBoundJson(const Scene& scene, const GroundBoundOptions& options, bool use_cache) {
  const std::uint64_t key = groundBoundKey(scene, options);
  const std::string dir = use_cache ? cacheDirectory() : std::string();
  const fs::path file = dir.empty() ? fs::path() : fs::path(dir) / "bounds" / (hexKey(key) + ".json");
  std::error_code ec;
  if (!file.empty() && fs::is_regular_file(file, ec)) {
    std::ifstream in(file);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && j.value("key", "") == hexKey(key) && j.contains("bound")) return j;
  }
  std::cerr << "ground-visible bound of '" << scene.name() << "': computing (cached by key " << hexKey(key)
            << ")" << std::endl;
  const auto t0 = std::chrono::steady_clock::now();
  const GroundBound b = groundVisibleBound(scene, options);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << "ground-visible bound of '" << scene.name() << "': " << b.bound * 100.0 << " % of " << b.samples
            << " samples from " << b.poses << " poses, " << b.rays << " rays, " << secs << " s" << std::endl;
  nlohmann::json j = toJson(scene, b, options, key);
  if (!file.empty()) {
    fs::create_directories(file.parent_path(), ec);
    if (!ec) {
      try {
        io::writeFileAtomically(file.string(), j.dump(2) + "\n");
      } catch (const std::exception& e) {
        std::cerr << "warning: " << e.what() << " (the bound is not cached)" << std::endl;
      }
    }
  }
  return j;
}

}  // namespace vantage::cli
