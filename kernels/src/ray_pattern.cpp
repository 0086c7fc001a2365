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

  const std::size_t n = n_elevation_ * n_azimuth_;
  dx_.resize(n);
  dy_.resize(n);
  dz_.resize(n);
  for (std::size_t i = 0; i < n_elevation_; ++i) {
    const double el = (options.min_elevation_deg + (static_cast<double>(i) + 0.5) * step) * kDegToRad;
    const double ce = std::cos(el), se = std::sin(el);
    for (std::size_t j = 0; j < n_azimuth_; ++j) {
      const double az = (static_cast<double>(j) + 0.5) * step * kDegToRad;
      const std::size_t r = i * n_azimuth_ + j;
      dx_[r] = ce * std::cos(az);
      dy_[r] = ce * std::sin(az);
      dz_[r] = se;
    }
  }
}

}  // namespace vantage::kernels
