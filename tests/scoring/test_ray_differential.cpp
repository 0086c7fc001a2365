// Per-ray differential test of the production kernels against the per-voxel reference walk (SPEC §2,
// §2b) on real maps: random sub-boxes as ROIs, origins inside and outside them and on voxel faces, so
// that rays enter an ROI through its faces, edges and corners and pass voxel edges exactly. With the
// visibility cutoff off, every ray agrees to 1e-9 (relative above 1). The rays it once found apart
// are kept below as regression tests.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "test_util.hpp"
#include "vantage/engine/map_builder.hpp"
#include "vantage/engine/occupancy_map.hpp"
#include "vantage/engine/scorer.hpp"
#include "vantage/io/point_cloud_io.hpp"
#include "vantage/kernels/reference_walk.hpp"

using vantage::Aabb;
using vantage::CandidateView;
using vantage::OccupancyMap;
using vantage::ScoreOptions;
namespace kernels = vantage::kernels;

namespace {

// A value on the voxel lattice (a face) or a random offset from it.
double latticeOr(std::mt19937& rng, double v, double res) {
  if (std::uniform_int_distribution<int>(0, 2)(rng) == 0) return std::round(v / res) * res;
  return v;
}

struct Mismatch {
  std::size_t ray = 0;
  double production = 0.0, reference = 0.0;
};

struct Differential {
  std::vector<std::string> failures;  ///< each ray that differs by more than `tolerance` (relative above 1)
  std::size_t rays = 0;               ///< rays compared
  std::size_t live = 0;               ///< of which with a reference gain > 0
};

// Compares every ray of `trials` random (ROI, candidate) pairs inside `bounds`.
Differential differential(const OccupancyMap& map, const Aabb& bounds, std::uint32_t seed, int trials,
                          kernels::GainModel model, kernels::GainKind kind, double tolerance = 1e-9,
                          vantage::ScoreKernel kernel = vantage::ScoreKernel::Automatic, double cutoff = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double res = map.resolution();
  Differential out;
  std::vector<std::string>& failures = out.failures;
  for (int t = 0; t < trials; ++t) {
    // A random sub-box of the map's bounds as the ROI, corners on the lattice or not.
    Aabb roi;
    for (int a = 0; a < 3; ++a) {
      const double lo = bounds.min[a], span = bounds.max[a] - bounds.min[a];
      double x0 = lo + span * u(rng) * 0.6, x1 = x0 + span * (0.15 + 0.4 * u(rng));
      roi.min[a] = latticeOr(rng, x0, res);
      roi.max[a] = latticeOr(rng, std::min(x1, bounds.max[a]), res);
      if (roi.max[a] <= roi.min[a]) roi.max[a] = roi.min[a] + 4 * res;
    }
    // The origin: inside the ROI, or outside it by up to 1.5 m (rays then enter through its faces,
    // edges and corners), its coordinates on voxel faces at times, and the heading a multiple of 45°
    // at times, so that some rays run through voxel edges exactly.
    Eigen::Vector3d o;
    const bool inside = u(rng) < 0.4;
    for (int a = 0; a < 3; ++a)
      o[a] = latticeOr(rng,
                       inside ? roi.min[a] + (roi.max[a] - roi.min[a]) * u(rng)
                              : roi.min[a] - 1.5 + (roi.max[a] - roi.min[a] + 3.0) * u(rng),
                       res);
    const double yaw = latticeOr(rng, 2.0 * M_PI * u(rng), M_PI / 4.0);
    ScoreOptions opt;
    opt.gain = kind;
    opt.model = model;
    opt.min_visibility = cutoff;  // exactness is defined without the cutoff (0)
    opt.kernel = kernel;
    opt.unknown_low = model == kernels::GainModel::Transparent ? 0.45 : 0.2;
    opt.unknown_high = model == kernels::GainModel::Transparent ? 0.55 : 0.8;
    opt.weight_far = model == kernels::GainModel::Transparent ? 10.0 : 0.0;
    opt.rays.angular_step_deg = 2.0;  // 9 720 rays
    opt.rays.max_range = 12.0;
    opt.roi = roi;
    opt.threads = 2;
    vantage::Scorer scorer(opt);
    scorer.setMap(map);
    const CandidateView c{o, yaw};
    const std::vector<double> gains = scorer.rayGains(c);
    const kernels::GainParams p = vantage::gainParams(opt);
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    for (std::size_t r = 0; r < gains.size(); ++r) {
      const Eigen::Vector3d d = kernels::worldDirection(scorer.pattern(), r, cy, sy);
      const double ref = kernels::referenceRayGain(map.tree(), o, d, opt.rays.max_range, roi, p).gain;
      ++out.rays;
      if (ref > 0.0) ++out.live;
      if (!(std::abs(gains[r] - ref) <= tolerance * std::max(1.0, std::abs(ref)))) {
        std::ostringstream s;
        s.precision(17);
        s << "trial " << t << " ray " << r << ": origin (" << o.x() << ", " << o.y() << ", " << o.z()
          << ") yaw " << yaw << " direction (" << d.x() << ", " << d.y() << ", " << d.z() << ") roi [" << roi.min.x() << ", "
          << roi.min.y() << ", " << roi.min.z() << "]-[" << roi.max.x() << ", " << roi.max.y() << ", "
          << roi.max.z() << "]: production " << gains[r] << ", reference " << ref;
        failures.push_back(s.str());
      }
    }
  }
  return out;
}

void requireNone(const Differential& d, const std::string& what) {
  INFO(what << ": " << d.failures.size() << " of " << d.rays << " rays differ (" << d.live << " with a gain)");
  for (std::size_t k = 0; k < std::min<std::size_t>(d.failures.size(), 5); ++k) UNSCOPED_INFO(d.failures[k]);
  CHECK(d.failures.empty());
  CHECK(d.live > 1000);  // thousands of rays gain something: the comparison is not vacuous
}

}  // namespace

TEST_CASE("every ray equals the reference walk on geb079.bt: random ROIs, origins inside and outside",
          "[property]") {
  const OccupancyMap map = OccupancyMap::load((vantage::test::dataDir() / "octree_bt" / "geb079.bt").string());
  const Aabb bounds = *map.knownBounds();
  requireNone(differential(map, bounds, 1, 12, kernels::GainModel::Transparent, kernels::GainKind::OcclusionAware),
              "geb079, transparent, OA");
  requireNone(differential(map, bounds, 2, 8, kernels::GainModel::Paper, kernels::GainKind::OcclusionAware),
              "geb079, paper, OA");
  requireNone(differential(map, bounds, 3, 4, kernels::GainModel::Paper, kernels::GainKind::RearSideEntropy),
              "geb079, paper, RSE");
}

// The grid kernel takes the reference walk's steps over its bricks: every ray is the reference's to
// the bit, with the cutoff and without, for both whole-ray gains; the box kernel on the same rays
// agrees to 1e-9.
TEST_CASE("the grid kernel's rays are the reference walk's bit for bit on geb079.bt", "[property]") {
  const OccupancyMap map = OccupancyMap::load((vantage::test::dataDir() / "octree_bt" / "geb079.bt").string());
  const Aabb bounds = *map.knownBounds();
  using vantage::ScoreKernel;
  requireNone(differential(map, bounds, 11, 10, kernels::GainModel::Transparent, kernels::GainKind::OcclusionAware,
                           0.0, ScoreKernel::Grid),
              "geb079, grid, OA");
  requireNone(differential(map, bounds, 12, 6, kernels::GainModel::Transparent, kernels::GainKind::OcclusionAware,
                           0.0, ScoreKernel::Grid, 1e-4),
              "geb079, grid, OA, cutoff 1e-4");
  requireNone(differential(map, bounds, 13, 6, kernels::GainModel::Transparent, kernels::GainKind::UnobservedVoxel,
                           0.0, ScoreKernel::Grid),
              "geb079, grid, UV");
  // Many more ROIs (1.5 M rays, two seconds): rays at 45° from origins on voxel faces, whose face
  // crossings tie, are a few in a hundred thousand.
  requireNone(differential(map, bounds, 101, 150, kernels::GainModel::Transparent,
                           kernels::GainKind::OcclusionAware, 0.0, ScoreKernel::Grid),
              "geb079, grid, OA, 150 ROIs");
  requireNone(differential(map, bounds, 11, 10, kernels::GainModel::Transparent, kernels::GainKind::OcclusionAware,
                           1e-9, ScoreKernel::Boxes),
              "geb079, boxes, OA");
}

TEST_CASE("every ray equals the reference walk on the map of OctoMap's real scan", "[property]") {
  vantage::Sweep sweep;
  sweep.points =
      vantage::io::readPointCloud((vantage::test::dataDir() / "lidar_octomap_scan" / "scan.dat.bz2").string());
  OccupancyMap map(0.1);
  vantage::InsertOptions o;
  o.threads = 2;
  vantage::insertSweep(map, sweep, o);
  const Aabb bounds{{-4.0, -8.0, -1.5}, {10.0, 6.0, 3.0}};
  requireNone(differential(map, bounds, 4, 12, kernels::GainModel::Transparent, kernels::GainKind::OcclusionAware),
              "scan.dat, transparent, OA");
  requireNone(differential(map, bounds, 4, 12, kernels::GainModel::Transparent, kernels::GainKind::OcclusionAware,
                           1e-9, vantage::ScoreKernel::Boxes),
              "scan.dat, transparent, OA, boxes");
  requireNone(differential(map, bounds, 14, 8, kernels::GainModel::Transparent, kernels::GainKind::OcclusionAware,
                           0.0, vantage::ScoreKernel::Grid, 1e-4),
              "scan.dat, grid, OA, cutoff 1e-4, bit for bit");
  requireNone(differential(map, bounds, 5, 8, kernels::GainModel::Paper, kernels::GainKind::OcclusionAware),
              "scan.dat, paper, OA");
}

namespace {

// One ray of the production kernel and of the reference walk, cutoff off.
std::pair<double, double> oneRay(const OccupancyMap& map, const Aabb& roi, const Eigen::Vector3d& o, double yaw,
                                 std::size_t ray, kernels::GainModel model) {
  ScoreOptions opt;
  opt.model = model;
  opt.min_visibility = 0.0;
  opt.unknown_low = model == kernels::GainModel::Transparent ? 0.45 : 0.2;
  opt.unknown_high = model == kernels::GainModel::Transparent ? 0.55 : 0.8;
  opt.weight_far = model == kernels::GainModel::Transparent ? 10.0 : 0.0;
  opt.rays.angular_step_deg = 2.0;
  opt.rays.max_range = 12.0;
  opt.roi = roi;
  vantage::Scorer scorer(opt);
  scorer.setMap(map);
  const double production = scorer.rayGains({o, yaw}).at(ray);
  const Eigen::Vector3d d = kernels::worldDirection(scorer.pattern(), ray, std::cos(yaw), std::sin(yaw));
  const double reference =
      kernels::referenceRayGain(map.tree(), o, d, opt.rays.max_range, roi, vantage::gainParams(opt)).gain;
  return {production, reference};
}

}  // namespace

// A ray through voxel edges exactly: the reference DDA visits a voxel that touches the ray only at an
// edge, and the box walk once counted a voxel of the gap's probability there instead (0.13 nats).
TEST_CASE("regression: a ray through voxel edges exactly", "[property]") {
  const OccupancyMap map = OccupancyMap::load((vantage::test::dataDir() / "octree_bt" / "geb079.bt").string());
  // Origin on the 0.08 m lattice in x and z, direction (0.75, 0.433, -0.5): x and z faces tie every 0.32 m.
  const auto [production, reference] =
      oneRay(map, {{14.853158145823453, -0.95999999999999996, 0.68424132303214491},
                   {30.960000000000001, 6.6657159274620517, 1.5532469154608992}},
             {29.920000000000002, -0.11672434240770091, 0.88}, 3.9269908169872414, 2242, kernels::GainModel::Paper);
  INFO("production " << production << ", reference " << reference);
  CHECK(std::abs(production - reference) <= 1e-9);
}

// The last voxels of a ray leaving the ROI through a face off the lattice (once 1.8e-7 nats apart).
TEST_CASE("regression: the last voxels of a ray leaving the ROI through an off-lattice face", "[property]") {
  const OccupancyMap map = OccupancyMap::load((vantage::test::dataDir() / "octree_bt" / "geb079.bt").string());
  const auto [production, reference] =
      oneRay(map, {{5.4951534489649081, -3.3131859237619574, 0.92125168143999847},
                   {13.954511982372399, 2.8459429108190912, 2.1543127393137307}},
             {6.7519161918190029, 1.9361227631382132, 1.5495282020178263}, 1.3651471685905847, 2321,
             kernels::GainModel::Paper);
  INFO("production " << production << ", reference " << reference);
  CHECK(std::abs(production - reference) <= 1e-9);
}

// A ray in a voxel face: heading 315°, so cos and sin leave 4e-16 of what is zero, from an origin on
// the face. The kernels once crossed the face at t values each rounded its own way (2e-4 nats apart
// under the transparent model); such components are now zero for every kernel (worldDirection).
TEST_CASE("regression: a ray in a voxel face", "[property]") {
  const OccupancyMap map = OccupancyMap::load((vantage::test::dataDir() / "octree_bt" / "geb079.bt").string());
  const auto [production, reference] =
      oneRay(map, {{-3.52, -2.9579701014764064, 0.64000000000000001}, {9.5999999999999996, 0.56000000000000005,
                                                                         1.3343128206019907}},
             {3.2000000000000002, 0.080000000000000002, 0.80091287252907761}, 5.497787143782138, 3397,
             kernels::GainModel::Transparent);
  INFO("production " << production << ", reference " << reference);
  CHECK(reference > 0.0);
  CHECK(std::abs(production - reference) <= 1e-9);
}
