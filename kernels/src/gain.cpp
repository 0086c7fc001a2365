// Gain names and parameter validation (SPEC §2).
#include "vantage/kernels/gain.hpp"

#include <cmath>

#include "vantage/kernels/error.hpp"

namespace vantage::kernels {

GainKind parseGainKind(const std::string& name) {
  if (name == "oa") return GainKind::OcclusionAware;
  if (name == "rse") return GainKind::RearSideEntropy;
  if (name == "uv") return GainKind::UnobservedVoxel;
  if (name == "rsv") return GainKind::RearSideVoxel;
  throw InputError("unknown gain '" + name + "' (expected oa, rse, uv or rsv)");
}

const char* gainKindName(GainKind kind) noexcept {
  switch (kind) {
    case GainKind::OcclusionAware:
      return "oa";
    case GainKind::RearSideEntropy:
      return "rse";
    case GainKind::UnobservedVoxel:
      return "uv";
    case GainKind::RearSideVoxel:
      return "rsv";
  }
  return "?";
}

void validate(const GainParams& params) {
  if (!std::isfinite(params.min_visibility) || params.min_visibility < 0.0 || params.min_visibility > 1.0)
    throw InputError("minimum visibility must be a number in [0, 1], got " +
                     std::to_string(params.min_visibility));
  if (!std::isfinite(params.unknown_low) || !std::isfinite(params.unknown_high) ||
      params.unknown_low > params.unknown_high || params.unknown_low < 0.0 || params.unknown_high > 1.0)
    throw InputError("unknown band must satisfy 0 <= low <= high <= 1");
  if (!std::isfinite(params.occupied_threshold) || params.occupied_threshold <= 0.0 ||
      params.occupied_threshold >= 1.0)
    throw InputError("occupancy threshold must lie in (0, 1)");
}

}  // namespace vantage::kernels
