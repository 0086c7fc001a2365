// The voxels on a ray, exactly as SPEC §2 defines them: the ray segment o + t·d, t ∈ [0, r_max],
// clipped to the ROI box; voxel index floor(p / res) per axis in double precision; the start voxel
// is the one containing p0 + δ·d and the end voxel the one containing p1 − δ·d (δ = 1e-6 · res);
// the voxels in between in the order the ray enters them (3-D DDA, Amanatides & Woo 1987).
// Every kernel clips and picks start/end voxels with these functions so they all mean the same.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include "vantage/kernels/geometry.hpp"
#include "vantage/kernels/ray_pattern.hpp"

namespace vantage::kernels {

/// Integer voxel index (floor(p / res) per axis).
using VoxelIndex = std::array<std::int64_t, 3>;

/// δ of SPEC §2 as a fraction of the resolution.
inline constexpr double kFaceNudge = 1e-6;

/// Direction components below this are zero: what rounding leaves of cos(90°) (6e-17) would otherwise
/// make a ray that lies in a voxel face cross it after a few metres, at a t each kernel rounds its own
/// way. A 1e-12 tilt moves a 20 m ray by 2e-11 m.
inline constexpr double kZeroComponent = 1e-12;

/// World direction of pattern ray r for a candidate heading (cos yaw, sin yaw): a rotation about z,
/// with components below kZeroComponent set to zero. Every kernel takes its rays from here.
[[nodiscard]] inline Eigen::Vector3d worldDirection(const RayPattern& pattern, std::size_t r, double cos_yaw,
                                                    double sin_yaw) noexcept {
  const double x = pattern.dx()[r], y = pattern.dy()[r];
  Eigen::Vector3d d(cos_yaw * x - sin_yaw * y, sin_yaw * x + cos_yaw * y, pattern.dz()[r]);
  for (int a = 0; a < 3; ++a)
    if (std::abs(d[a]) < kZeroComponent) d[a] = 0.0;
  return d;
}

/// Clips the segment o + t·d, t ∈ [0, max_range], to the closed box (slab method). Returns false
/// when nothing of positive length remains; otherwise sets [t0, t1].
[[nodiscard]] inline bool clipSegment(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range,
                                      const Aabb& box, double& t0, double& t1) noexcept {
  double lo = 0.0, hi = max_range;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < box.min[a] || o[a] > box.max[a]) return false;
      continue;
    }
    const double inv = 1.0 / d[a];
    double ta = (box.min[a] - o[a]) * inv, tb = (box.max[a] - o[a]) * inv;
    if (ta > tb) std::swap(ta, tb);
    if (ta > lo) lo = ta;
    if (tb < hi) hi = tb;
  }
  if (!(lo < hi)) return false;
  t0 = lo;
  t1 = hi;
  return true;
}

/// Voxel containing p.
[[nodiscard]] inline VoxelIndex voxelOf(const Eigen::Vector3d& p, double res) noexcept {
  return {static_cast<std::int64_t>(std::floor(p.x() / res)),
          static_cast<std::int64_t>(std::floor(p.y() / res)),
          static_cast<std::int64_t>(std::floor(p.z() / res))};
}

/// First and last voxel of the clipped segment [t0, t1] (SPEC §2's δ rule). The last voxel is
/// never behind the first along any axis (a segment shorter than 2δ stays in one voxel).
inline void segmentEndVoxels(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0, double t1,
                             double res, VoxelIndex& first, VoxelIndex& last) noexcept {
  const double delta = kFaceNudge * res;
  first = voxelOf(o + (t0 + delta) * d, res);
  last = voxelOf(o + (t1 - delta) * d, res);
  for (int a = 0; a < 3; ++a)
    if ((d[a] > 0.0 && last[a] < first[a]) || (d[a] < 0.0 && last[a] > first[a]) || d[a] == 0.0)
      last[a] = first[a];
}

/// Whether a ray's segment [t0, t1] still holds a voxel once the ground has cut it at t_ground
/// (TerrainHeightfield::clip's result, t1 where the ground does not cut it). The ray ends where it
/// first passes below the terrain and adds nothing from there on (SPEC §2b), so a segment the ground
/// cuts to less than 2δ is empty: the ray is below the terrain where it enters the ROI, up to the
/// rounding of two computations of one crossing (a field that begins at the ROI's face), and the
/// rule that gives a segment shorter than 2δ its middle voxel (a ray through a corner of the ROI)
/// does not apply. Every kernel and the reference walk decide with this one function.
[[nodiscard]] inline bool groundLeavesSegment(double t0, double t1, double t_ground, double res) noexcept {
  return t_ground < t1 ? t_ground - t0 >= 2.0 * kFaceNudge * res : t0 < t1;
}

/// Number of voxels a DDA visits from voxel a to voxel b inclusive (each step changes one axis by 1).
[[nodiscard]] inline std::int64_t voxelsBetween(const VoxelIndex& a, const VoxelIndex& b) noexcept {
  return 1 + std::llabs(b[0] - a[0]) + std::llabs(b[1] - a[1]) + std::llabs(b[2] - a[2]);
}

/// The t at which o + t·d leaves voxel c through its face on axis a (d[a] != 0): the one formula
/// every walk uses, so that rays through a voxel edge or corner exactly break their ties alike.
[[nodiscard]] inline double faceCrossing(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double res,
                                         const VoxelIndex& c, int a) noexcept {
  return (static_cast<double>(c[a] + (d[a] > 0.0 ? 1 : 0)) * res - o[a]) / d[a];
}

/// The cosine between the ray o + t·d (d a unit vector) and the normal of the face of voxel c it enters
/// the voxel through: |d[a]| for the axis a whose near face the ray crosses last (ties: the highest
/// axis). 1 when the ray starts inside the voxel (no near face is crossed at t > 0). A function of
/// the voxel alone, so every kernel that reaches the same voxel gets the same bits.
[[nodiscard]] inline double entryCosine(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double res,
                                        const VoxelIndex& c) noexcept {
  int axis = -1;
  double t = 0.0;
  for (int a = 0; a < 3; ++a)
    if (d[a] != 0.0) {
      const double ta = (static_cast<double>(c[a] + (d[a] > 0.0 ? 0 : 1)) * res - o[a]) / d[a];
      if (ta > 0.0 && (axis < 0 || ta >= t)) {
        axis = a;
        t = ta;
      }
    }
  return axis < 0 ? 1.0 : std::abs(d[axis]);
}

/// The DDA step from voxel c towards voxel `to` (which must differ from c): the axis, among those on
/// which c and `to` differ, whose face the ray crosses first (ties: the lowest axis), with the t of
/// the crossing. walkVoxelsFrom() takes its steps by this rule.
[[nodiscard]] inline int nextAxis(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double res,
                                  const VoxelIndex& c, const VoxelIndex& to, double& t) noexcept {
  int best = -1;
  t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
    if (c[a] != to[a] && d[a] != 0.0) {
      const double ta = faceCrossing(o, d, res, c, a);
      if (best < 0 || ta < t) {
        best = a;
        t = ta;
      }
    }
  return best;
}

/// Amanatides–Woo walk from `first` to `last` along o + t·d: calls visit(VoxelIndex, t_entry) for each
/// voxel in order until it returns false, t_entry the t at which the ray crosses into the voxel (`t0`
/// for the first one). Terminates on the step count, so rounding in the t values can never make it
/// overshoot `last`. Returns the number of voxels visited.
template <class Visit>
std::int64_t walkVoxelsFrom(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double res, double t0,
                            const VoxelIndex& first, const VoxelIndex& last, Visit&& visit) {
  VoxelIndex c = first;
  std::int64_t visited = 1;
  if (!visit(c, t0)) return visited;
  const std::int64_t steps = std::llabs(last[0] - first[0]) + std::llabs(last[1] - first[1]) +
                             std::llabs(last[2] - first[2]);
  for (std::int64_t s = 0; s < steps; ++s) {
    double t = 0.0;
    const int a = nextAxis(o, d, res, c, last, t);
    if (a < 0) break;  // unreachable: last differs from c only along axes the ray moves on
    c[a] += d[a] > 0.0 ? 1 : -1;
    ++visited;
    if (!visit(c, t)) break;
  }
  return visited;
}

/// walkVoxelsFrom() for a visitor that needs only the voxel: visit(VoxelIndex).
template <class Visit>
std::int64_t walkVoxels(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double res,
                        const VoxelIndex& first, const VoxelIndex& last, Visit&& visit) {
  return walkVoxelsFrom(o, d, res, 0.0, first, last,
                        [&visit](const VoxelIndex& c, double) { return visit(c); });
}

}  // namespace vantage::kernels
