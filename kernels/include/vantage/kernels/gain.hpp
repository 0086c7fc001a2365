// Information-gain formulations of SPEC §2 (paper Sec. III-A, Eqs. 2–7) and the per-ray
// accumulator every kernel feeds, so the ray semantics (visibility with factor 1 − P_o, unknown
// band, occupied endpoint, void rays, visibility cutoff) live in exactly one place. The accumulator
// consumes runs of k identical voxels in closed form (entropy.hpp), which is what lets a kernel
// integrate a homogeneous octree leaf or an unknown gap in O(1).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "vantage/kernels/entropy.hpp"

namespace vantage::kernels {

/// Per-voxel information formulation (`ig.gain`).
enum class GainKind {
  OcclusionAware,   ///< "oa", Eq. 4: I(v) = P_v(v) · H(v) for every voxel of V_r, the endpoint included
  RearSideEntropy,  ///< "rse", Eq. 7: I_OA of the unknown run right before an occupied endpoint
  /// "uv", Isler et al.'s Unobserved Voxel: I(v) = P_v(v) · [v unknown] over V_r, the endpoint included
  /// (OA with the entropy replaced by the unknown indicator: known space adds nothing).
  UnobservedVoxel,
  /// "rsv", Isler et al.'s Rear Side Voxel: P_v(v) for each voxel of the unknown run right before an
  /// occupied endpoint (RSE with the entropy replaced by 1).
  RearSideVoxel,
};

/// How observed free space enters the ray semantics (`ig.model`).
enum class GainModel {
  /// "paper": SPEC §2 exactly. Every voxel attenuates visibility by (1 − P_o) and adds its information,
  /// observed free space included: what reproduces the paper and Isler et al.
  Paper,
  /// "transparent": SPEC §2b. A voxel with P_o below the unknown band (observed free) lets visibility
  /// through unchanged and adds nothing; for the rear-side kinds it breaks the unknown run like any
  /// known voxel. Unknown and occupied voxels are as in the paper model. G_c then measures the unknown
  /// frontier a candidate sees through known free space, not the air around it.
  Transparent,
};

/// Parses "oa", "rse", "uv" or "rsv" (as the CLI and configuration spell them). Throws
/// vantage::InputError otherwise.
[[nodiscard]] GainKind parseGainKind(const std::string& name);
/// The short name parseGainKind() accepts.
[[nodiscard]] const char* gainKindName(GainKind kind) noexcept;
/// Parses "paper" or "transparent". Throws vantage::InputError otherwise.
[[nodiscard]] GainModel parseGainModel(const std::string& name);
/// The name parseGainModel() accepts.
[[nodiscard]] const char* gainModelName(GainModel model) noexcept;
/// Whether a kind counts every voxel of the ray (OA, UV) rather than only the rear-side run (RSE, RSV).
[[nodiscard]] constexpr bool countsWholeRay(GainKind kind) noexcept {
  return kind == GainKind::OcclusionAware || kind == GainKind::UnobservedVoxel;
}

/// Parameters of the per-ray semantics. Defaults are SPEC §2's.
struct GainParams {
  GainKind kind = GainKind::OcclusionAware;  ///< `ig.gain` (SPEC §2; the paper evaluates both)
  double min_visibility = 1e-4;        ///< `ig.min_visibility` (SPEC §2 default; 0 disables the cutoff)
  double unknown_low = 0.2;            ///< `ig.unknown_band` lower end (Isler et al.'s reference code)
  double unknown_high = 0.8;           ///< `ig.unknown_band` upper end (Isler et al.'s reference code)
  double occupied_threshold = 0.5;     ///< P_o above this is occupied (OctoMap's default threshold)
  GainModel model = GainModel::Paper;  ///< `ig.model` (SPEC §2b); the library default is set by ScoreOptions
  /// Frontier range weighting (`ig.frontier_weight.*`, SPEC §2b "other models"): a ray's gain is
  /// multiplied by w = (clamp(r_f, near, far) / far)², r_f the distance from the origin at which the ray
  /// enters its first voxel that is not observed free space (its frontier: unknown, band or occupied).
  /// A ray of the fixed angular pattern stands for about r²·Ω of surface at range r, up to the range where
  /// the real sweep still samples a surface densely; without the weight a close candidate always wins.
  /// far <= 0 disables it (w = 1).
  double weight_near = 0.0;
  double weight_far = 0.0;
  /// `ig.frontier_weight.dense`, m: the range up to which one sweep samples a surface densely enough
  /// to cover it. Beyond it the sweep's rows are farther apart than the coverage tolerance, so a ray
  /// stands for r·dense·Ω of covered surface, not r²·Ω: w = g(clamp(r_f, near, far)) / g(far) with
  /// g(r) = r² up to dense and dense·r beyond. dense <= 0 or >= far: the plain r² rule.
  double weight_dense = 0.0;
  /// `ig.frontier_weight.incidence` (SPEC §2b "other models"): the weight also follows the angle at which
  /// the ray meets its frontier. With c the cosine between the ray and the normal of the voxel face it
  /// enters its frontier voxel through (kernels::entryCosine), a ray stands for r²·Ω/c of that
  /// surface, and the sweep's samples on it lie r·Δ/c apart in the plane of incidence (r·Δ across):
  /// all of it is covered up to far·c, beyond that a share far·c/r of it. So
  /// w = min(g(r) / (g(far)·c), r / far) with g as above and r = clamp(r_f, near, far): a surface
  /// met head-on (c = 1) weighs as without it; one met at a grazing angle (the underside of a body, a
  /// wall seen along its length) weighs more from near than the plain rule says, as much from far.
  bool weight_incidence = false;
  /// `ig.endpoint_information`: whether the occupied endpoint adds its information (SPEC §2: it does,
  /// V·H(P_o), so a surface hit once, P_o = 0.7, pays 0.61 nats on every later ray). false: a ray adds
  /// only the unknown voxels before the surface it ends on, so a seen surface pays nothing however
  /// uncertain its occupancy still is (SPEC §2b, "other models").
  bool endpoint_information = true;
  /// `ig.unknown_transmittance` (transparent model only, SPEC §2b "other models"): the visibility an
  /// unknown voxel lets through, instead of 1 − P_o (0.5 for a voxel no scan has reached). Most unknown
  /// space is air: with 0.5 a ray sees two or three unknown voxels past its frontier, so a region no
  /// scan has reached looks as small from 10 m as a rim of a few voxels. In (0, 1); 0 disables (1 − P_o).
  double unknown_transmittance = 0.0;
};

/// Validates params; throws vantage::InputError for a negative or non-finite cutoff or an empty band.
void validate(const GainParams& params);

/// The per-voxel information the gain weighs by visibility: the entropy H(p) (Eq. 3) for OA and RSE,
/// the unknown indicator (1 inside the unknown band, else 0) for UV and RSV.
[[nodiscard]] inline double voxelInformation(const GainParams& params, double p) noexcept {
  if (params.kind == GainKind::OcclusionAware || params.kind == GainKind::RearSideEntropy) return entropy(p);
  return p >= params.unknown_low && p <= params.unknown_high ? 1.0 : 0.0;
}

/// Accumulates the gain of one ray from the runs of voxels it crosses, in order.
/// Usage: for each run of k voxels that share probability p, call add(p, k) while it returns true;
/// then read gain(). A run of voxels without a node (unknown) is add(0.5, k).
/// \note Threading guarantees: a plain value type; one instance per ray per thread.
class RayGainAccumulator {
 public:
  explicit RayGainAccumulator(const GainParams& params) noexcept
      : whole_ray_(countsWholeRay(params.kind)),
        indicator_(params.kind == GainKind::UnobservedVoxel || params.kind == GainKind::RearSideVoxel),
        transparent_(params.model == GainModel::Transparent),
        endpoint_(params.endpoint_information),
        tau_(params.model == GainModel::Transparent ? params.unknown_transmittance : 0.0),
        log_tau_(tau_ > 0.0 ? std::log(tau_) : 0.0),
        cutoff_(params.min_visibility),
        low_(params.unknown_low),
        high_(params.unknown_high),
        occ_(params.occupied_threshold),
        near_(params.weight_near),
        far_(params.weight_far),
        dense_(params.weight_dense > 0.0 && params.weight_dense < params.weight_far ? params.weight_dense
                                                                                    : params.weight_far),
        incidence_(params.weight_incidence && params.weight_far > 0.0) {}

  /// Consumes k voxels of probability p (entropy h = entropy(p), passed in so a kernel can cache it).
  /// Returns false when nothing later on this ray can change the result: the occupied endpoint was
  /// reached, or the visibility cutoff applies (SPEC §2, "Visibility cutoff").
  bool add(double p, double h, std::int64_t k) noexcept { return add(p, h, k, k > 1 ? std::log1p(-p) : 0.0); }

  /// Whether a run of probability p is transparent: observed free space under the transparent model.
  [[nodiscard]] bool isTransparent(double p) const noexcept { return transparent_ && p < low_; }
  /// Whether the frontier distance is still to be set: the kernel passes the entry distance of a run
  /// to add(p, h, k, log_q, t_entry) only when this is true (and the weighting is on).
  [[nodiscard]] bool needsFrontier() const noexcept { return far_ > 0.0 && !frontier_set_; }
  /// Whether the kernel is to pass the entry cosine of the run's first voxel too
  /// (add(p, h, k, log_q, t_entry, cos_entry)): the incidence weighting is on and the frontier unset.
  [[nodiscard]] bool needsIncidence() const noexcept { return incidence_ && !frontier_set_; }

  /// As add(p, h, k, log_q, t_entry), with the cosine at which the ray enters the run's first voxel
  /// (kernels::entryCosine; see GainParams::weight_incidence).
  bool add(double p, double h, std::int64_t k, double log_q, double t_entry, double cos_entry) noexcept {
    if (k > 0 && !frontier_set_ && !isTransparent(p)) cos_ = cos_entry;
    return add(p, h, k, log_q, t_entry);
  }

  /// As add(p, h, k, log_q), telling the accumulator the distance t_entry from the origin at which the
  /// ray enters the run's first voxel (for the frontier weighting; see GainParams::weight_far).
  bool add(double p, double h, std::int64_t k, double log_q, double t_entry) noexcept {
    if (k > 0 && !frontier_set_ && !isTransparent(p)) {
      frontier_set_ = true;
      frontier_ = t_entry;
    }
    return add(p, h, k, log_q);
  }

  /// As add(p, h, k) with log_q = ln(1 − p) supplied (a kernel caches it per box: exp is cheaper than pow).
  bool add(double p, double h, std::int64_t k, double log_q) noexcept {
    if (k <= 0) return !done_;
    if (transparent_ && p < low_) {
      // Observed free space (SPEC §2b): visibility passes unchanged and nothing is added; for the
      // rear-side kinds it is a known voxel, so it breaks the current unknown run.
      pending_ = 0.0;
      in_unknown_run_ = false;
      if (visibility_ < cutoff_) {  // RSE below the cutoff: the run is now empty, nothing can be added
        done_ = true;
        return false;
      }
      return true;
    }
    if (p > occ_) {  // the ray's endpoint: the first voxel of this run, included in V_r
      if (visibility_ >= cutoff_) {
        const double i = visibility_ * h;
        if (whole_ray_ && endpoint_) gain_ += i;
        // Rear Side Entropy: the occupied endpoint itself does not count; the run before it does.
      }
      if (!whole_ray_) gain_ += pending_;
      pending_ = 0.0;
      ended_on_occupied_ = true;
      done_ = true;
      return false;
    }
    const bool unknown = p >= low_ && p <= high_;
    const bool tau = tau_ > 0.0 && unknown;  // ig.unknown_transmittance
    const double q = tau ? tau_ : 1.0 - p;
    if (tau) log_q = log_tau_;
    // Voxels i = 0..k-1 of the run have visibility V q^i; those below the cutoff add nothing.
    double part, after;
    if (k == 1) {  // the common case of a walk: no pow, no log
      part = visibility_ >= cutoff_ ? visibility_ * h : 0.0;
      after = visibility_ * q;
    } else {
      const double qk1 = std::exp(static_cast<double>(k - 1) * log_q);
      after = visibility_ * qk1 * q;
      if (visibility_ * qk1 >= cutoff_) {  // the whole run is above the cutoff (closed form, one pow)
        part = (tau ? q < 1.0 : p > 0.0) ? visibility_ * h * (1.0 - qk1 * q) / (tau ? 1.0 - q : p) : 0.0;
      } else {
        const std::int64_t m = countAboveCutoff(q, k);
        part = m > 0 ? integrateRunQ(visibility_, q, tau ? 1.0 - q : p, h, m).gain : 0.0;
      }
    }
    if (whole_ray_) {
      gain_ += part;
    } else if (unknown) {
      pending_ += part;
      in_unknown_run_ = true;
    } else {
      pending_ = 0.0;  // a known voxel outside the band breaks the run of unknown voxels
      in_unknown_run_ = false;
    }
    visibility_ = after;
    if (visibility_ < cutoff_) {
      // OA: nothing more can be added. RSE: the run already walked still counts if the ray goes on
      // to end on an occupied voxel, so stop only once that run is empty.
      // (pending_ is 0 outside an unknown run; an unknown run that added nothing can be dropped.)
      if (whole_ray_ || pending_ == 0.0) {
        done_ = true;
        return false;
      }
    }
    return true;
  }

  /// Convenience: add(p, voxelInformation(params, p), k).
  bool add(double p, std::int64_t k) noexcept {
    return add(p, indicator_ ? (p >= low_ && p <= high_ ? 1.0 : 0.0) : entropy(p), k);
  }

  /// G for this ray (Eq. 2's inner sum), times the frontier weight when it is on. A void ray (no
  /// occupied endpoint) gives 0 for RSE.
  [[nodiscard]] double gain() const noexcept {
    if (far_ <= 0.0 || gain_ == 0.0) return gain_;
    const double r = std::clamp(frontier_, near_, far_);
    const auto g = [this](double x) { return x <= dense_ ? x * x : dense_ * x; };
    if (incidence_) return cos_ > 0.0 ? gain_ * std::min(g(r) / (g(far_) * cos_), r / far_) : 0.0;
    return gain_ * (g(r) / g(far_));
  }
  /// The frontier distance (see add(..., t_entry)); NaN when the ray has none or weighting is off.
  [[nodiscard]] double frontier() const noexcept {
    return frontier_set_ ? frontier_ : std::numeric_limits<double>::quiet_NaN();
  }
  [[nodiscard]] double visibility() const noexcept { return visibility_; }
  [[nodiscard]] bool done() const noexcept { return done_; }
  /// RSE only: the visibility is below the cutoff inside a non-empty unknown run, so the only thing
  /// that can still change the result is how the run ends (occupied: it counts; else it does not).
  /// A kernel may then jump to the first voxel outside the band and add just that one.
  [[nodiscard]] bool belowCutoffInUnknownRun() const noexcept {
    return !whole_ray_ && !done_ && visibility_ < cutoff_ && pending_ > 0.0;
  }
  [[nodiscard]] bool endedOnOccupied() const noexcept { return ended_on_occupied_; }

 private:
  // Number of leading voxels of a run whose visibility V q^i is >= the cutoff, capped at k.
  [[nodiscard]] std::int64_t countAboveCutoff(double q, std::int64_t k) const noexcept {
    if (cutoff_ <= 0.0) return k;
    if (visibility_ < cutoff_) return 0;
    if (k == 1 || q >= 1.0) return k;  // visibility_ >= cutoff_ already checked for the first voxel
    if (q <= 0.0) return 1;
    // Largest i with V q^i >= c is floor(ln(c/V) / ln q); checked against the product form so a
    // rounding at the boundary cannot drop or add a voxel compared with a per-voxel walk.
    double li = std::floor(std::log(cutoff_ / visibility_) / std::log(q));
    if (li < 0.0) li = 0.0;
    std::int64_t i = li >= static_cast<double>(k) ? k - 1 : static_cast<std::int64_t>(li);
    while (i + 1 < k && visibility_ * std::pow(q, static_cast<double>(i + 1)) >= cutoff_) ++i;
    while (i > 0 && visibility_ * std::pow(q, static_cast<double>(i)) < cutoff_) --i;
    return i + 1;
  }

  bool whole_ray_;    // OA, UV: every voxel; RSE, RSV: the rear-side run only
  bool indicator_;    // UV, RSV: the information of a voxel is the unknown indicator, not its entropy
  bool transparent_;  // GainModel::Transparent: observed free space is transparent
  bool endpoint_;     // the occupied endpoint adds its information (OA, UV)
  double tau_;        // ig.unknown_transmittance (0: 1 − P_o) and its log
  double log_tau_;
  double cutoff_, low_, high_, occ_;
  double near_, far_;  // frontier weighting (far_ <= 0: off)
  double dense_;       // r² up to here, linear beyond (dense_ == far_: r² throughout)
  bool incidence_;     // the weight follows the frontier's entry cosine too
  double frontier_ = 0.0;
  double cos_ = 1.0;  // the entry cosine of the frontier voxel (1 until a kernel passes one)
  bool frontier_set_ = false;
  double visibility_ = 1.0;
  double gain_ = 0.0;
  double pending_ = 0.0;  // RSE: I_OA of the current unbroken unknown run
  bool in_unknown_run_ = false;
  bool done_ = false;
  bool ended_on_occupied_ = false;
};

}  // namespace vantage::kernels
