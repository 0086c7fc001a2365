// The ground-visible bound (SPEC §4b) as JSON, computed once per scene and parameters and kept in a
// cache directory: `vantage scene bound` and `experiments compare`'s normalised coverage read it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "vantage/engine/ground_bound.hpp"
#include "vantage/engine/scene.hpp"

namespace vantage::cli {

/// The cache directory: $VANTAGE_CACHE_DIR, else $XDG_CACHE_HOME/vantage, else ~/.cache/vantage;
/// empty when none can be named.
[[nodiscard]] std::string cacheDirectory();

/// B for `scene` as JSON (scene, bound, samples, seen, by_facing, the pose grid and the parameters,
/// the key): read from <cache>/bounds/<key>.json when it is there and names the same key, else
/// computed (with a progress line on stderr) and written there. Without a cache directory, or with
/// use_cache false, it is computed and not written. The JSON holds nothing that depends on the
/// thread count or the time taken.
[[nodiscard]] nlohmann::json groundBoundJson(const Scene& scene, const GroundBoundOptions& options,
                                             bool use_cache = true);

}  // namespace vantage::cli
