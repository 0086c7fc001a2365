// Candidate ray pattern generation (SPEC §2).
#include "vantage/kernels/ray_pattern.hpp"

#include <cmath>
#include <string>

#include "vantage/kernels/error.hpp"

namespace vantage::kernels {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

// Number of whole steps of `step` that fit in `span`, tolerant to the rounding of e.g. 110 / 0.1.
std::size_t stepsIn(double span, double step) {
  return static_cast<std::size_t>(std::floor(span / step + 1e-9));
}
}  // namespace

bool rollScanCovers(double x, double y, double z, double beam_min_deg, double beam_max_deg,
                    double roll_min_deg, double roll_max_deg) noexcept {
  (void)x;  // rolling about x keeps it; the band is a condition on the other two components
  // −y·sin ρ + z·cos ρ = s·sin(ψ − ρ) with y = s·cos ψ, z = s·sin ψ; over ρ in [roll_min, roll_max],
  // u = ψ − ρ sweeps [ψ − roll_max, ψ − roll_min], and sin u takes every value between its extremes.
  const double s = std::hypot(y, z);
  const double lo = std::sin(beam_min_deg * kDegToRad), hi = std::sin(beam_max_deg * kDegToRad);
  if (s == 0.0) return lo <= 0.0 && 0.0 <= hi;  // along the roll axis
  const double psi = std::atan2(z, y);
  const double u0 = psi - roll_max_deg * kDegToRad, u1 = psi - roll_min_deg * kDegToRad;
  double fmin = std::min(std::sin(u0), std::sin(u1)), fmax = std::max(std::sin(u0), std::sin(u1));
  // an interior extremum of sin: u = π/2 + 2kπ (max) or −π/2 + 2kπ (min) inside [u0, u1]
  const auto contains = [&](double c) { return std::ceil((u0 - c) / (2.0 * kPi)) <= std::floor((u1 - c) / (2.0 * kPi)); };
  if (contains(kPi / 2)) fmax = 1.0;
  if (contains(-kPi / 2)) fmin = -1.0;
  return s * fmax >= lo && s * fmin <= hi;
}

RayPattern::RayPattern(const RayPatternOptions& options) : options_(options) {
  const double step = options.angular_step_deg;
  if (!std::isfinite(step) || step <= 0.0)
    throw InputError("angular step must be a positive number of degrees, got " + std::to_string(step));
  if (!std::isfinite(options.min_elevation_deg) || !std::isfinite(options.max_elevation_deg) ||
      options.max_elevation_deg <= options.min_elevation_deg || options.min_elevation_deg < -90.0 ||
      options.max_elevation_deg > 90.0)
    throw InputError("elevation range must satisfy -90 <= min < max <= 90 degrees");
  if (!std::isfinite(options.max_range) || options.max_range <= 0.0)
    throw InputError("max range must be a positive number of metres, got " +
                     std::to_string(options.max_range));

  n_elevation_ = stepsIn(options.max_elevation_deg - options.min_elevation_deg, step);
  n_azimuth_ = stepsIn(360.0, step);
  if (n_elevation_ == 0 || n_azimuth_ == 0)
    throw InputError("angular step " + std::to_string(step) + " deg is larger than the field of view");

  if (options.roll_scan) {
    for (double v : {options.beam_min_deg, options.beam_max_deg, options.roll_min_deg, options.roll_max_deg})
      if (!std::isfinite(v)) throw InputError("roll-scan field of view: beam and roll ranges must be finite");
    if (options.beam_min_deg > options.beam_max_deg || options.roll_min_deg > options.roll_max_deg ||
        options.beam_min_deg < -90.0 || options.beam_max_deg > 90.0)
      throw InputError("roll-scan field of view: needs -90 <= beam_min <= beam_max <= 90 and roll_min <= roll_max");
  }
  const std::size_t n = n_elevation_ * n_azimuth_;
  dx_.reserve(n);
  dy_.reserve(n);
  dz_.reserve(n);
  for (std::size_t i = 0; i < n_elevation_; ++i) {
    const double el = (options.min_elevation_deg + (static_cast<double>(i) + 0.5) * step) * kDegToRad;
    const double ce = std::cos(el), se = std::sin(el);
    for (std::size_t j = 0; j < n_azimuth_; ++j) {
      const double az = (static_cast<double>(j) + 0.5) * step * kDegToRad;
      const double x = ce * std::cos(az), y = ce * std::sin(az), z = se;
      if (options.roll_scan && !rollScanCovers(x, y, z, options.beam_min_deg, options.beam_max_deg,
                                               options.roll_min_deg, options.roll_max_deg))
        continue;
      dx_.push_back(x);
      dy_.push_back(y);
      dz_.push_back(z);
    }
  }
  if (dx_.empty()) throw InputError("roll-scan field of view leaves no ray of the pattern");
}

}  // namespace vantage::kernels
