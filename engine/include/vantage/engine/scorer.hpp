// Information-gain scoring of scan candidates (paper Sec. III-A, Eqs. 2–7; SPEC §2): G_c, the
// mean gain per ray and the ray count for a batch of candidate sensor poses, over the current
// occupancy map. Embree, TBB and the scene are hidden behind this small API.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/engine/occupancy_map.hpp"
#include "vantage/kernels/gain.hpp"
#include "vantage/kernels/geometry.hpp"
#include "vantage/kernels/information_weights.hpp"
#include "vantage/kernels/ray_pattern.hpp"
#include "vantage/kernels/terrain.hpp"

namespace vantage {

class MapFile;

using kernels::GainKind;
using kernels::GainModel;

/// Which production kernel integrates the rays (`ig.kernel`). Both give SPEC §2's G_c (the grid each
/// ray's bit for bit as the per-voxel reference walk, the boxes within SPEC §2's exactness); they
/// differ in cost.
enum class ScoreKernel {
  /// The grid where it applies (the transparent model's whole-ray gains, OA and UV, with a cutoff of
  /// at most 1, on an ROI whose grid fits), the boxes otherwise.
  Automatic,
  /// The map's leaves as merged homogeneous boxes in an Embree scene, each box one closed-form run.
  Boxes,
  /// The ROI's voxels as 8³ bricks of classes, walked voxel by voxel by SPEC §2's DDA, observed free
  /// space passed over (transparent model, OA and UV only).
  Grid,
};
/// Parses "auto", "boxes" or "grid" (`ig.kernel`, `vantage score --kernel`). Throws vantage::InputError
/// otherwise.
[[nodiscard]] ScoreKernel parseScoreKernel(const std::string& name);
/// The name parseScoreKernel() accepts.
[[nodiscard]] const char* scoreKernelName(ScoreKernel kernel) noexcept;

/// Options of the scorer (`ig.*` keys). Defaults are the product's gain model (SPEC §2b, chosen by
/// measurement: docs/RESULTS.md): transparent free space, only never-observed voxels unknown, frontier
/// weight 1–10 m. The ray pattern and cutoff are SPEC §2's. `model = GainModel::Paper` with the band
/// 0.2–0.8 and no weight is SPEC §2 exactly (the paper and Isler et al.).
struct ScoreOptions {
  GainKind gain = GainKind::OcclusionAware;  ///< `ig.gain` (SPEC §2; the paper evaluates OA and RSE)
  GainModel model = GainModel::Transparent;  ///< `ig.model` (SPEC §2 "paper", §2b "transparent")
  /// `ig.frontier_weight.near` / `.far`, m: ray gain × (clamp(r_f, near, far) / far)², r_f the distance to
  /// the ray's first voxel that is not observed free (kernels::GainParams); far <= 0 turns it off (SPEC §2).
  /// 10 m: the sweep's 0.2° azimuth step spaces returns 3.5 cm apart at 10 m, inside the 4.3 cm coverage
  /// tolerance (SPEC §4), so a surface up to there is covered densely and a ray stands for r²·Ω of it;
  /// farther, the sweep's own density falls as 1/r² and the weight stays at 1. 1 m: nearer frontier is
  /// the air around the robot, not the object.
  double weight_near = 1.0;
  double weight_far = 10.0;
  /// `ig.frontier_weight.dense`, m: beyond this range the weight grows as r, not r² (kernels::GainParams):
  /// the sweep's rows lie 2° apart (VLP-16 beams; the roll moves them 2° a revolution, onto each other),
  /// 8.6 cm at 2.5 m, twice the coverage tolerance, so a farther surface is only partly covered by one
  /// sweep. 0: r² up to far.
  double weight_dense = 0.0;
  /// `ig.frontier_weight.incidence`: the weight follows the angle at which a ray meets its frontier
  /// too (kernels::GainParams::weight_incidence).
  bool weight_incidence = false;
  /// `ig.endpoint_information`: the occupied endpoint of a ray adds its information, V·H(P_o) (SPEC §2,
  /// true). false, the product's: only the unknown space before the surface counts
  /// (kernels::GainParams::endpoint_information). A surface hit once (P_o = 0.7) pays 0.61 nats on every
  /// later ray that reaches it, and a far candidate sees most of the seen surface at full frontier
  /// weight, so with it the views drift away from the object re-observing what the map shows
  /// (docs/RESULTS.md, "Only unknown space pays").
  bool endpoint_information = false;
  /// `ig.unknown_transmittance`: the visibility an unknown voxel lets through under the transparent
  /// model, instead of 1 − P_o; 0: 1 − P_o (kernels::GainParams::unknown_transmittance).
  double unknown_transmittance = 0.0;
  kernels::RayPatternOptions rays;  ///< `ig.angular_step_deg` 1°, ±55°, `ig.max_range` 20 m (SPEC §2)
  double min_visibility = 1e-4;     ///< `ig.min_visibility` (SPEC §2 default; 0 disables the cutoff)
  /// `ig.unknown_low` / `ig.unknown_high`. 0.45–0.55: only never-observed voxels (0.5) are unknown; air
  /// seen free once (OctoMap's miss, 0.4) is known free and transparent. SPEC §2's band of Isler et al.'s
  /// code (0.2–0.8) would keep once-seen air unknown, so the transparent rule would change nothing.
  double unknown_low = 0.45;
  double unknown_high = 0.55;
  std::optional<Aabb>
      roi;          ///< gain is counted inside this box; default: the map's roi(), else its knownBounds()
  int threads = 0;  ///< <= 0: all hardware threads; results do not depend on it (SPEC §5)
  /// `ig.kernel`: Grid for a model or gain it does not serve is an InputError.
  ScoreKernel kernel = ScoreKernel::Automatic;
};

/// One scan candidate: sensor origin (map frame, metres) and heading (radians).
struct CandidateView {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

/// Score of one candidate.
struct CandidateScore {
  double gain = 0.0;          ///< G_c = Σ_r Σ_v I(v)  (Eq. 2)
  double gain_per_ray = 0.0;  ///< G_c / |R_c|
  std::size_t rays = 0;       ///< |R_c|
  std::size_t voxels = 0;     ///< voxels integrated on the rays (a closed-form run counts all its voxels)
};

/// Progress report: candidates done out of total. Called on the thread that called score().
using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

/// The kernel parameters these options stand for (gain kind, cutoff, band, model, frontier weight):
/// what the Scorer scores with, and what a reference walk must be given to compare with it.
[[nodiscard]] kernels::GainParams gainParams(const ScoreOptions& options) noexcept;

/// Scores candidates with a production kernel (ScoreKernel). Boxes: the map's leaves, merged into
/// homogeneous boxes, are an Embree scene; each ray integrates every box and every unknown gap it
/// crosses in closed form (SPEC §2, Exactness); results equal the per-voxel reference walk of SPEC §2
/// within 1e-9 relative (cutoff 0) and 1e-5 (default cutoff). Grid (the default model's OA): the
/// reference walk's own steps over a brick grid of the ROI; each ray's gain equals the reference's bit
/// for bit (rayGains()), G_c up to the order of its sum. Either is
/// bitwise identical for any thread count.
/// \note Threading guarantees: score() is const and may be called concurrently from several
/// threads; setMap() and setOptions() must not overlap any other call. The Scorer keeps its own
/// copy of what it needs from the map: the map may change or go away after setMap() returns.
class Scorer {
 public:
  /// Throws vantage::InputError for invalid options (step <= 0, a negative cutoff, an inverted ROI...).
  explicit Scorer(const ScoreOptions& options = {});
  ~Scorer();
  Scorer(Scorer&&) noexcept;
  Scorer& operator=(Scorer&&) noexcept;
  Scorer(const Scorer&) = delete;
  Scorer& operator=(const Scorer&) = delete;

  /// (Re)builds the scene from the map's leaves inside the ROI. Call after every map update. With
  /// `weights` (SPEC §2b, "unresolved voxels"), a voxel's information is w(v)·I(v), and a voxel with
  /// w < 1 still in the unknown band ends the ray; the weights are copied into the scene and kept until
  /// the next setMap().
  void setMap(const OccupancyMap& map, const kernels::InformationWeights* weights = nullptr);
  /// setMap() of the tree the file holds (OccupancyMap::load), with the same scene and scores, bit for
  /// bit: the grid kernel pours its bricks straight from the file's bytes, without the tree; the box
  /// kernel (or a map the grid cannot hold) reads the tree first.
  void setMap(const MapFile& file);
  /// As setMap(), for a map that has changed since the last setMap() or updateMap() only where `changes`
  /// says (the bricks insertSweep() and insertFreeCylinder() report): the grid kernel pours again only
  /// those bricks, and the scores are then those setMap() would give, bit for bit. Falls back to
  /// setMap() where that cannot be done in place: the box kernel, information weights (now or at the
  /// last build), another ROI or resolution, or no scene yet.
  void updateMap(const OccupancyMap& map, const MapChanges& changes,
                 const kernels::InformationWeights* weights = nullptr);
  /// The terrain known to the robot (SPEC §2b, "The ground occludes"): every ray ends where it first
  /// passes below it. An empty field (the default) ends no ray. Kept until replaced.
  void setTerrain(kernels::TerrainHeightfield terrain);
  /// Changes the options; the scene is kept when the ROI, the unknown band and the model are unchanged
  /// (e.g. a new gain kind or cutoff); otherwise setMap() must be called again before score(). Under
  /// the transparent model a scene built for OA or UV holds no free space, so a change to RSE or RSV
  /// needs setMap() too.
  void setOptions(const ScoreOptions& options);
  [[nodiscard]] const ScoreOptions& options() const noexcept;
  /// The candidate ray pattern (unrotated) of the current options.
  [[nodiscard]] const kernels::RayPattern& pattern() const noexcept;

  /// One score per candidate, in input order. Throws vantage::InputError for a non-finite candidate
  /// and std::logic_error when no map was set.
  [[nodiscard]] std::vector<CandidateScore> score(const std::vector<CandidateView>& candidates,
                                                  const ProgressFn& progress = {}) const;

  /// The gain of each ray of one candidate, in pattern order (for differential tests and diagnostics:
  /// score() sums these per block of rays, so its G_c equals their sum up to rounding). Same errors
  /// as score().
  [[nodiscard]] std::vector<double> rayGains(const CandidateView& candidate) const;

  /// Statistics of the current scene (for benchmarks and diagnostics).
  struct SceneStats {
    std::size_t leaves = 0;      ///< octree leaves inside the ROI (at the last full build)
    std::size_t boxes = 0;       ///< homogeneous boxes after merging (box kernel)
    bool grid = false;           ///< the brick grid scores (ScoreKernel::Grid, or Automatic chose it)
    std::size_t bricks = 0;      ///< grid: 8³ bricks over the ROI
    std::size_t mixed_bricks = 0;  ///< grid: bricks holding more than one class, stored voxel by voxel
    std::size_t scene_bytes = 0;   ///< grid: memory of the bricks
    std::size_t classes = 0;       ///< grid: distinct (P_o, weight) pairs of the voxels that are not free
    bool incremental = false;      ///< the last scene change was updateMap() pouring only changed bricks
    std::size_t poured_bricks = 0;  ///< incremental: the bricks it poured again
    double build_seconds = 0.0;  ///< wall time of the last setMap() or updateMap()
  };
  [[nodiscard]] SceneStats sceneStats() const noexcept;
  /// The ROI in use (set by setMap()); nullopt before, or when the map is empty and has no ROI.
  [[nodiscard]] std::optional<Aabb> roi() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage
