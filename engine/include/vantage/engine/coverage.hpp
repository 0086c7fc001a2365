// Coverage c_p (SPEC §4; paper Sec. IV): the share of the object's surface that the accumulated,
// processed cloud has observed. The ground truth is a uniform sampling of the object's mesh (one
// point per 2 cm x 2 cm); a sample counts as observed when a cloud point lies within 4.3 cm of it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "vantage/kernels/geometry.hpp"

namespace vantage {

/// Defaults are SPEC §4's.
struct CoverageOptions {
  double sample_spacing = 0.02;  ///< m: one ground-truth point per spacing² of surface (SPEC §4: 2 cm)
  double radius = 0.043;         ///< m: observed when a cloud point is this close (SPEC §4: √3/2 × 5 cm)
  std::uint64_t seed = 0;        ///< seed of the per-triangle sampling streams
  int threads = 0;               ///< <= 0: all hardware threads; results do not depend on it
};

/// Uniform random samples on a mesh's surface: triangle t receives floor(A_t / s²) points plus one
/// more with probability frac(A_t / s²), placed uniformly (square-root barycentric rule), all drawn
/// from a stream seeded by (seed, t) — so the samples do not depend on the thread count.
/// Throws vantage::InputError for a non-positive spacing or a mesh with out-of-range indices.
/// With `triangles`, it receives the index of the triangle each sample lies on (the same samples).
[[nodiscard]] PointCloud sampleSurface(const TriangleMesh& mesh, double spacing, std::uint64_t seed = 0,
                                       int threads = 0, std::vector<std::uint32_t>* triangles = nullptr);

/// Which way a piece of surface faces: the axis of the largest component of its triangle's normal
/// (right-hand rule over the vertex order, ties to the lower axis) and that component's sign.
enum class Facing : std::uint8_t { kPosX, kNegX, kPosY, kNegY, kPosZ, kNegZ };
inline constexpr std::size_t kFacings = 6;
/// "+x", "-x", "+y", "-y", "+z", "-z".
[[nodiscard]] const char* facingName(Facing f) noexcept;

/// Ground-truth samples and observed ones among the surface facing one way.
struct FacingCoverage {
  std::size_t ground_truth = 0;
  std::size_t observed = 0;
};

/// c_p = N_O / N_GT over a fixed ground-truth sampling, with a k-d tree (nanoflann) over the samples.
/// Use coverage(cloud) for a one-off cloud, or addPoints() sweep by sweep during a mission: each
/// call only searches around the new points, so nothing is rebuilt per scan.
/// \note Threading guarantees: const members may run concurrently; addPoints/reset must not overlap
/// any other call. Each call runs its parallel part in its own TBB arena.
class CoverageEvaluator {
 public:
  /// Throws vantage::InputError for an empty mesh or bad options.
  explicit CoverageEvaluator(const TriangleMesh& object, const CoverageOptions& options = {});
  ~CoverageEvaluator();
  CoverageEvaluator(CoverageEvaluator&&) noexcept;
  CoverageEvaluator& operator=(CoverageEvaluator&&) noexcept;

  /// c_p of this cloud alone, in [0, 1]; does not change the accumulated state.
  [[nodiscard]] double coverage(const PointCloud& cloud) const;
  /// Marks the samples that these points observe (the accumulated cloud grows by them).
  void addPoints(const PointCloud& cloud);
  /// c_p of everything added so far, in [0, 1].
  [[nodiscard]] double coverage() const;
  [[nodiscard]] std::size_t observedCount() const;
  [[nodiscard]] std::size_t groundTruthCount() const;
  [[nodiscard]] const PointCloud& groundTruth() const;
  /// Whether ground-truth sample i (groundTruth() order) is observed by what was added.
  [[nodiscard]] bool observed(std::size_t i) const;
  /// The ground-truth samples no added point observes: what the cloud missed.
  [[nodiscard]] PointCloud unobserved() const;
  /// Which way ground-truth sample i faces.
  [[nodiscard]] Facing facing(std::size_t i) const;
  /// The accumulated coverage split by the way the surface faces (index: Facing's value); the
  /// ground-truth and observed counts sum to groundTruthCount() and observedCount().
  [[nodiscard]] std::array<FacingCoverage, kFacings> coverageByFacing() const;
  /// Forgets the added points.
  void reset();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage
