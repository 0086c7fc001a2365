// Per-voxel information quantities of the paper (Sec. III-A): Shannon entropy of an occupancy
// probability (Eq. 3) and the closed-form contribution of a run of identical voxels on one ray
// (SPEC §2, "Exactness"). Header-only: these sit in the innermost loops of every kernel.
#pragma once

#include <cmath>
#include <cstdint>

namespace vantage::kernels {

/// Entropy of a binary occupancy variable, in nats (Eq. 3): H = -P ln P - (1-P) ln(1-P).
/// Defined as 0 at P = 0 and P = 1 (the limit).
[[nodiscard]] inline double entropy(double p) noexcept {
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -p * std::log(p) - (1.0 - p) * std::log1p(-p);
}

/// Result of integrating a run of k voxels that share one occupancy probability.
struct SegmentIntegral {
  double gain = 0.0;        ///< sum over the run of P_v(v) * H(v)  (Eq. 4 summed)
  double visibility = 1.0;  ///< visibility after the run, V * q^k
};

/// Closed form of k identical voxels (probability p, entropy h) entered with visibility v:
/// sum_{i<k} v q^i h = v h (1 - q^k) / (1 - q), q = 1 - p, leaving visibility v q^k (Eq. 5).
[[nodiscard]] inline SegmentIntegral integrateRun(double v, double p, double h, std::int64_t k) noexcept {
  SegmentIntegral out;
  if (k <= 0) {
    out.visibility = v;
    return out;
  }
  const double q = 1.0 - p;
  if (k == 1) {  // the common case in a walk: no pow
    out.gain = v * h;
    out.visibility = v * q;
    return out;
  }
  const double qk = std::pow(q, static_cast<double>(k));
  // p == 0 gives h == 0 as well, so the geometric series degenerates to k * v * h == 0.
  out.gain = (p > 0.0) ? v * h * (1.0 - qk) / p : 0.0;
  out.visibility = v * qk;
  return out;
}

/// As integrateRun with the per-voxel visibility factor q given apart from p (and 1 − q passed as
/// `one_minus_q`, exact for q = 1 − p): sum_{i<k} v q^i h = v h (1 - q^k) / (1 - q).
[[nodiscard]] inline SegmentIntegral integrateRunQ(double v, double q, double one_minus_q, double h,
                                                   std::int64_t k) noexcept {
  SegmentIntegral out;
  if (k <= 0) {
    out.visibility = v;
    return out;
  }
  if (k == 1) {
    out.gain = v * h;
    out.visibility = v * q;
    return out;
  }
  const double qk = std::pow(q, static_cast<double>(k));
  out.gain = (one_minus_q > 0.0) ? v * h * (1.0 - qk) / one_minus_q : 0.0;
  out.visibility = v * qk;
  return out;
}

}  // namespace vantage::kernels
