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

GainModel parseGainModel(const std::string& name) {
  if (name == "paper") return GainModel::Paper;
  if (name == "transparent") return GainModel::Transparent;
  throw InputError("unknown gain model '" + name + "' (expected paper or transparent)");
}

const char* gainModelName(GainModel model) noexcept {
  switch (model) {
    case GainModel::Paper:
      return "paper";
    case GainModel::Transparent:
      return "transparent";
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
  if (params.model == GainModel::Transparent && params.unknown_low > params.occupied_threshold)
    throw InputError(
        "the transparent model needs the unknown band's lower end at or below the occupancy "
        "threshold");
  if (!std::isfinite(params.weight_near) || !std::isfinite(params.weight_far) || params.weight_near < 0.0 ||
      (params.weight_far > 0.0 && params.weight_near > params.weight_far))
    throw InputError("frontier weight ranges must satisfy 0 <= near <= far (far <= 0 disables the weight)");
  if (!std::isfinite(params.weight_dense))
    throw InputError("frontier weight's dense range must be a finite number of metres");
  if (!(params.unknown_transmittance >= 0.0 && params.unknown_transmittance < 1.0))
    throw InputError("unknown transmittance must lie in [0, 1) (0: 1 - P_o)");
}

}  // namespace vantage::kernels
