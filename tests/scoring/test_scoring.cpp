// Information-gain scoring (SPEC §2): the shared accumulator, the reference walk against closed
// forms, and the production Scorer against the reference walk on random, adversarial and real maps.
#include <octomap/OcTree.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <thread>

#include "test_util.hpp"
#include "vantage/engine/terrain_occlusion.hpp"
#include "vantage/kernels/reference_walk.hpp"
#include "vantage/kernels/voxel_walk.hpp"
#include "vantage/vantage.hpp"

using namespace vantage;
using kernels::GainKind;

namespace {

constexpr double kLn2 = 0.69314718055994530942;

// See "paper model scores are pinned": OA then RSE, three candidates each, in round-trip precision
// (`vantage score --step 3 --max-range 20` on geb079.bt before the transparent model was added).
constexpr double kPinnedPaperScores[2][3] = {{8037.270664038122, 5988.0854957503852, 6771.283961586696},
                                             {0.0085032275408111271, 2956.4087016117492, 190.77388507853573}};

double relDiff(double a, double b) {
  const double scale = std::max({std::abs(a), std::abs(b), 1e-300});
  return std::abs(a - b) / scale;
}

kernels::GainParams paramsOf(GainKind kind, double cutoff) {
  kernels::GainParams p;
  p.kind = kind;
  p.min_visibility = cutoff;
  return p;
}

kernels::GainParams paramsOf(const ScoreOptions& o) {
  return vantage::gainParams(o);
}

// Reference G_c for every candidate, with the same ROI rule as the Scorer.
std::vector<double> referenceScores(const OccupancyMap& map, const ScoreOptions& o, const Aabb& roi,
                                    const std::vector<CandidateView>& cands,
                                    const kernels::TerrainHeightfield* terrain = nullptr,
                                    const kernels::InformationWeights* weights = nullptr) {
  const kernels::RayPattern pattern(o.rays);
  const kernels::GainParams p = paramsOf(o);
  std::vector<double> out;
  for (const auto& c : cands)
    out.push_back(
        kernels::referenceCandidateGain(map.tree(), pattern, c.origin, c.yaw, roi, p, terrain, weights).gain);
  return out;
}

// A rough terrain under the ROI: 0.07 m cells (not aligned to the voxels), heights in the lower third
// of the box in random plateaus, so rays end on it at every angle.
kernels::TerrainHeightfield roughTerrain(const Aabb& roi, std::uint32_t seed) {
  const double cell = 0.07;
  const int nx = static_cast<int>(std::ceil((roi.max.x() - roi.min.x()) / cell)) + 2;
  const int ny = static_cast<int>(std::ceil((roi.max.y() - roi.min.y()) / cell)) + 2;
  std::vector<float> h(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  const double z0 = roi.min.z(), dz = roi.max.z() - roi.min.z();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int bi = i / 3, bj = j / 3;  // plateaus of 3 × 3 cells
      std::mt19937 cell_rng(seed * 7919u + static_cast<std::uint32_t>(bi * 131 + bj));
      h[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i)] =
          static_cast<float>(z0 +
                             dz * (0.05 + 0.3 * std::uniform_real_distribution<double>(0.0, 1.0)(cell_rng)));
    }
  return kernels::TerrainHeightfield(roi.min.x() - cell, roi.min.y() - cell, cell, nx, ny, std::move(h));
}

// Information weights (SPEC §2b, "unresolved voxels") on about a tenth of the ROI's voxels: single
// voxels and 4³ clusters (as a scan leaves them), factors of repeated scans, some outside the ROI.
kernels::InformationWeights randomWeights(const Aabb& roi, double res, std::uint32_t seed) {
  kernels::InformationWeights w;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const kernels::VoxelIndex lo = kernels::voxelOf(roi.min, res), hi = kernels::voxelOf(roi.max, res);
  const double factors[] = {0.5, 0.25, 0.125, 0.7};
  const std::int64_t n = (hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1);
  for (std::int64_t k = 0; k < std::max<std::int64_t>(n / 200, 8); ++k) {
    kernels::VoxelIndex c;
    for (int a = 0; a < 3; ++a)
      c[a] = lo[a] - 2 + static_cast<std::int64_t>(u(rng) * static_cast<double>(hi[a] - lo[a] + 5));
    const double f = factors[static_cast<int>(u(rng) * 4) % 4];
    const int side = u(rng) < 0.5 ? 1 : 4;
    for (int i = 0; i < side; ++i)
      for (int j = 0; j < side; ++j)
        for (int l = 0; l < side; ++l) w.scale({c[0] + i, c[1] + j, c[2] + l}, f);
  }
  return w;
}

// One model configuration of the comparison battery.
struct ModelCase {
  const char* name;
  GainModel model;
  bool weight, terrain, unresolved;
  bool no_endpoint = false;  // ig.endpoint_information false
  double transmittance = 0.0;  // ig.unknown_transmittance
  bool incidence = false;      // ig.frontier_weight.incidence
};

// Compares the Scorer with the reference walk for every gain, both cutoffs and every model
// configuration (SPEC §2 tolerances; SPEC §2b: each model has its reference walk).
// `unresolved` false leaves out the cases with information weights (whose voxels are not uniform).
void compareWithReference(const OccupancyMap& map, const std::vector<CandidateView>& cands, ScoreOptions o,
                          const Aabb& roi, const std::string& what, bool unresolved = true) {
  const ModelCase cases[] = {
      {"paper", GainModel::Paper, false, false, false},
      {"transparent", GainModel::Transparent, false, false, false},
      {"transparent+weight+terrain", GainModel::Transparent, true, true, false},
      {"paper+weight+terrain", GainModel::Paper, true, true, false},
      {"transparent+weight+terrain+unresolved", GainModel::Transparent, true, true, true},
      {"paper+unresolved", GainModel::Paper, false, false, true},
      {"transparent+weight+terrain, no endpoint information", GainModel::Transparent, true, true, false,
       true},
      {"transparent+weight+terrain+unresolved, unknown transmittance 0.9", GainModel::Transparent, true, true,
       true, false, 0.9},
      {"transparent+weight+terrain+incidence, no endpoint information", GainModel::Transparent, true, true,
       false, true, 0.0, true},
      {"paper+weight+terrain+unresolved+incidence", GainModel::Paper, true, true, true, false, 0.0, true}};
  const kernels::TerrainHeightfield terrain = roughTerrain(roi, 17);
  const kernels::InformationWeights weights = randomWeights(roi, map.resolution(), 23);
  for (const ModelCase& mc : cases) {
    if (mc.unresolved && !unresolved) continue;
    for (GainKind kind : {GainKind::OcclusionAware, GainKind::RearSideEntropy, GainKind::UnobservedVoxel,
                          GainKind::RearSideVoxel}) {
      for (double cutoff : {0.0, 1e-4}) {
        o.gain = kind;
        o.min_visibility = cutoff;
        o.roi = roi;
        o.model = mc.model;
        o.unknown_low = mc.model == GainModel::Transparent ? 0.45 : 0.2;  // the narrow band SPEC §2b invites
        o.unknown_high = mc.model == GainModel::Transparent ? 0.55 : 0.8;
        o.weight_near = mc.weight ? 0.2 : 0.0;
        o.weight_far = mc.weight ? 0.9 : 0.0;
        o.weight_dense = mc.weight && cutoff > 0.0 ? 0.5 : 0.0;  // both weight rules
        o.endpoint_information = !mc.no_endpoint;
        o.unknown_transmittance = mc.transmittance;
        o.weight_incidence = mc.incidence;
        Scorer scorer(o);
        scorer.setMap(map, mc.unresolved ? &weights : nullptr);
        if (mc.terrain) scorer.setTerrain(terrain);
        const auto fast = scorer.score(cands);
        const auto ref = referenceScores(map, o, roi, cands, mc.terrain ? &terrain : nullptr,
                                         mc.unresolved ? &weights : nullptr);
        const double tol = cutoff == 0.0 ? 1e-9 : 1e-5;
        for (std::size_t i = 0; i < cands.size(); ++i) {
          INFO(what << " model=" << mc.name << " gain=" << kernels::gainKindName(kind) << " cutoff=" << cutoff
                    << " candidate " << i << " at " << cands[i].origin.transpose() << " yaw " << cands[i].yaw
                    << ": fast " << fast[i].gain << " ref " << ref[i]);
          CHECK(relDiff(fast[i].gain, ref[i]) <= tol);
          CHECK(fast[i].rays == kernels::RayPattern(o.rays).size());
        }
      }
    }
  }
}

// Random map at resolution res over [0, n·res)³: blocks of 8/4/2/1 voxels split at random, each
// left unknown, or set to one of a few log-odds (shared values give big homogeneous leaves after
// pruning) or a random one; plus an occupied spherical shell.
OccupancyMap randomMap(std::uint32_t seed, int n, double res) {
  OccupancyMap map(res);
  octomap::OcTree& tree = map.tree();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const float shared[] = {-2.0f, -1.2f, -0.405465f, 0.0f, 0.405465f, 0.85f, 3.5f};
  const double cx = n * res * (0.3 + 0.4 * u(rng)), cy = n * res * (0.3 + 0.4 * u(rng)),
               cz = n * res * (0.3 + 0.4 * u(rng));
  const double radius = n * res * (0.15 + 0.2 * u(rng));
  std::function<void(int, int, int, int)> fill = [&](int x, int y, int z, int size) {
    const double r = u(rng);
    if (size > 1 && r < 0.45) {
      const int h = size / 2;
      for (int i = 0; i < 8; ++i) fill(x + (i & 1) * h, y + ((i >> 1) & 1) * h, z + ((i >> 2) & 1) * h, h);
      return;
    }
    if (r < 0.6) return;  // unknown hole
    float value =
        (u(rng) < 0.7) ? shared[static_cast<int>(u(rng) * 7) % 7] : static_cast<float>(-2.0 + 5.5 * u(rng));
    for (int i = 0; i < size; ++i)
      for (int j = 0; j < size; ++j)
        for (int k = 0; k < size; ++k) {
          const octomap::OcTreeKey key(static_cast<octomap::key_type>(32768 + x + i),
                                       static_cast<octomap::key_type>(32768 + y + j),
                                       static_cast<octomap::key_type>(32768 + z + k));
          tree.setNodeValue(key, value);
        }
  };
  for (int x = 0; x < n; x += 8)
    for (int y = 0; y < n; y += 8)
      for (int z = 0; z < n; z += 8) fill(x, y, z, 8);
  // Occupied shell: voxels whose centre lies within half a voxel of the sphere.
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) {
        const double px = (x + 0.5) * res - cx, py = (y + 0.5) * res - cy, pz = (z + 0.5) * res - cz;
        if (std::abs(std::sqrt(px * px + py * py + pz * pz) - radius) < 0.5 * res && u(rng) < 0.8) {
          const octomap::OcTreeKey key(static_cast<octomap::key_type>(32768 + x),
                                       static_cast<octomap::key_type>(32768 + y),
                                       static_cast<octomap::key_type>(32768 + z));
          tree.setNodeValue(key, 2.0f);
        }
      }
  tree.updateInnerOccupancy();
  tree.prune();
  return map;
}

// SPEC §2's paper model with a coarse pattern: the closed forms below are its.
ScoreOptions coarseOptions(double step, double range) {
  ScoreOptions o;
  o.model = GainModel::Paper;
  o.unknown_low = 0.2;
  o.unknown_high = 0.8;
  o.weight_near = o.weight_far = 0.0;
  o.endpoint_information = true;  // SPEC §2
  o.rays.angular_step_deg = step;
  o.rays.max_range = range;
  o.threads = 2;
  return o;
}

}  // namespace

TEST_CASE("gain kinds parse and print", "[unit]") {
  CHECK(kernels::parseGainKind("oa") == GainKind::OcclusionAware);
  CHECK(kernels::parseGainKind("rse") == GainKind::RearSideEntropy);
  CHECK(std::string(kernels::gainKindName(GainKind::RearSideEntropy)) == "rse");
  CHECK(kernels::parseGainKind("uv") == GainKind::UnobservedVoxel);
  CHECK(kernels::parseGainKind("rsv") == GainKind::RearSideVoxel);
  for (GainKind k : {GainKind::OcclusionAware, GainKind::RearSideEntropy, GainKind::UnobservedVoxel,
                     GainKind::RearSideVoxel})
    CHECK(kernels::parseGainKind(kernels::gainKindName(k)) == k);
  CHECK_THROWS_AS(kernels::parseGainKind("OA"), InputError);
  CHECK_THROWS_AS(kernels::parseGainKind(""), InputError);
}

TEST_CASE("a run of k voxels equals k single voxels in the accumulator", "[property]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 400; ++trial) {
    const GainKind kinds[] = {GainKind::OcclusionAware, GainKind::RearSideEntropy, GainKind::UnobservedVoxel,
                              GainKind::RearSideVoxel};
    const GainKind kind = kinds[trial % 4];
    const double cutoff = (trial / 4) % 2 ? 1e-4 : 0.0;
    kernels::RayGainAccumulator runs(paramsOf(kind, cutoff)), single(paramsOf(kind, cutoff));
    bool runs_live = true, single_live = true;
    const int n_runs = 1 + static_cast<int>(u(rng) * 8);
    for (int r = 0; r < n_runs; ++r) {
      double p = u(rng) < 0.3 ? 0.5 : 0.1 + 0.85 * u(rng);
      if (r == n_runs - 1 && u(rng) < 0.5) p = 0.97;  // an occupied endpoint
      const auto k = static_cast<std::int64_t>(1 + u(rng) * 40);
      if (runs_live) runs_live = runs.add(p, k);
      for (std::int64_t i = 0; i < k && single_live; ++i) single_live = single.add(p, 1);
    }
    INFO("trial " << trial);
    CHECK(relDiff(runs.gain(), single.gain()) <= (cutoff == 0.0 ? 1e-12 : 1e-9));
    CHECK(runs.endedOnOccupied() == single.endedOnOccupied());
  }
}

TEST_CASE("rear side entropy counts only the unknown run before an occupied endpoint", "[unit]") {
  const auto rse = paramsOf(GainKind::RearSideEntropy, 0.0);
  const double h5 = kernels::entropy(0.5), h12 = kernels::entropy(0.12);
  {
    kernels::RayGainAccumulator a(rse);  // free, unknown ×2, occupied
    a.add(0.12, 1);
    a.add(0.5, 2);
    CHECK_FALSE(a.add(0.97, 1));
    CHECK(a.gain() == Approx(0.88 * h5 + 0.88 * 0.5 * h5).epsilon(1e-14));
  }
  {
    kernels::RayGainAccumulator a(rse);  // unknown, free (breaks the run), unknown, occupied
    a.add(0.5, 1);
    a.add(0.12, 1);
    a.add(0.5, 1);
    a.add(0.97, 1);
    CHECK(a.gain() == Approx(0.5 * 0.88 * h5).epsilon(1e-14));
  }
  {
    kernels::RayGainAccumulator a(rse);  // a void ray gives nothing
    a.add(0.5, 5);
    CHECK(a.gain() == 0.0);
  }
  {
    kernels::RayGainAccumulator oa(paramsOf(GainKind::OcclusionAware, 0.0));  // OA includes the endpoint
    oa.add(0.12, 1);
    oa.add(0.97, 1);
    CHECK(oa.gain() == Approx(h12 + 0.88 * kernels::entropy(0.97)).epsilon(1e-14));
  }
  {
    // With the cutoff, RSE keeps an unknown run below the cutoff alive until the ray ends.
    kernels::RayGainAccumulator a(paramsOf(GainKind::RearSideEntropy, 1e-2));
    CHECK(a.add(0.5, 20));  // visibility 2^-20 < 1e-2, but the run may still end on a surface
    CHECK_FALSE(a.add(0.97, 1));
    double expect = 0.0;
    for (int i = 0; i < 20; ++i)
      if (std::pow(0.5, i) >= 1e-2) expect += std::pow(0.5, i) * h5;
    CHECK(a.gain() == Approx(expect).epsilon(1e-12));
    kernels::RayGainAccumulator b(paramsOf(GainKind::RearSideEntropy, 1e-2));
    b.add(0.5, 20);
    CHECK_FALSE(b.add(0.12, 1));  // a known free voxel breaks the run: nothing more can count
    CHECK(b.gain() == 0.0);
  }
}

TEST_CASE("unknown transmittance: unknown voxels pass that visibility, in closed form as voxel by voxel", "[unit]") {
  // Transparent model, OA: seen free (2), unknown (5), a band voxel (P_o 0.48), unknown (3), a surface.
  // With ig.unknown_transmittance t every unknown voxel, band included, passes t of its visibility and
  // adds V·I as before; the paper model ignores the key.
  const double t = 0.9, h5 = kernels::entropy(0.5), h52 = kernels::entropy(0.48), h7 = kernels::entropy(0.7);
  for (const GainKind kind : {GainKind::OcclusionAware, GainKind::RearSideEntropy}) {
    INFO(kernels::gainKindName(kind));
    kernels::GainParams params = paramsOf(kind, 0.0);
    params.model = GainModel::Transparent;
    params.unknown_low = 0.45;
    params.unknown_high = 0.55;
    params.unknown_transmittance = t;
    kernels::RayGainAccumulator runs(params), voxels(params);
    CHECK(runs.add(0.3, kernels::entropy(0.3), 2));
    CHECK(runs.add(0.5, h5, 5));
    CHECK(runs.add(0.48, h52, 1));
    CHECK(runs.add(0.5, h5, 3));
    CHECK_FALSE(runs.add(0.7, h7, 1));
    for (int i = 0; i < 2; ++i) CHECK(voxels.add(0.3, kernels::entropy(0.3), 1));
    for (int i = 0; i < 5; ++i) CHECK(voxels.add(0.5, h5, 1));
    CHECK(voxels.add(0.48, h52, 1));
    for (int i = 0; i < 3; ++i) CHECK(voxels.add(0.5, h5, 1));
    CHECK_FALSE(voxels.add(0.7, h7, 1));
    double expect = 0.0, v = 1.0;
    for (int i = 0; i < 5; ++i, v *= t) expect += v * h5;
    expect += v * h52;
    v *= t;
    for (int i = 0; i < 3; ++i, v *= t) expect += v * h5;
    if (kind == GainKind::OcclusionAware) expect += v * h7;  // the surface, at visibility t^9
    CHECK(runs.gain() == Approx(expect).epsilon(1e-12));
    CHECK(voxels.gain() == Approx(expect).epsilon(1e-12));
    CHECK(runs.visibility() == Approx(std::pow(t, 9)).epsilon(1e-12));
    kernels::GainParams paper = params;
    paper.model = GainModel::Paper;
    paper.unknown_low = 0.2;
    paper.unknown_high = 0.8;
    kernels::GainParams plain = paper;
    plain.unknown_transmittance = 0.0;
    kernels::RayGainAccumulator a(paper), b(plain);
    for (kernels::RayGainAccumulator* acc : {&a, &b}) {
      acc->add(0.3, kernels::entropy(0.3), 2);
      acc->add(0.5, h5, 5);
      acc->add(0.7, h7, 1);
    }
    CHECK(a.gain() == b.gain());
  }
  kernels::GainParams bad = paramsOf(GainKind::OcclusionAware, 0.0);
  for (const double x : {1.0, -0.1, std::nan("")}) {
    bad.unknown_transmittance = x;
    CHECK_THROWS_AS(kernels::validate(bad), vantage::InputError);
  }
}

TEST_CASE("without endpoint information a ray adds only the unknown voxels before its surface", "[unit]") {
  // Three unknown voxels then a surface hit once (P_o = 0.7): SPEC §2 adds V·H(0.7) for the surface,
  // ig.endpoint_information false adds nothing for it, for OA and UV alike; RSE never counts it.
  const double h5 = kernels::entropy(0.5), h7 = kernels::entropy(0.7);
  for (const GainKind kind : {GainKind::OcclusionAware, GainKind::UnobservedVoxel, GainKind::RearSideEntropy}) {
    INFO(kernels::gainKindName(kind));
    for (const GainModel model : {GainModel::Paper, GainModel::Transparent}) {
      kernels::GainParams with = paramsOf(kind, 0.0);
      with.model = model;
      with.unknown_low = 0.45;
      with.unknown_high = 0.55;
      kernels::GainParams without = with;
      without.endpoint_information = false;
      kernels::RayGainAccumulator a(with), b(without);
      for (kernels::RayGainAccumulator* acc : {&a, &b}) {
        CHECK(acc->add(0.4, kind == GainKind::UnobservedVoxel ? 0.0 : kernels::entropy(0.4), 2));  // seen free
        CHECK(acc->add(0.5, kind == GainKind::UnobservedVoxel ? 1.0 : h5, 3));
        CHECK_FALSE(acc->add(0.7, kind == GainKind::UnobservedVoxel ? 0.0 : h7, 1));
        CHECK(acc->endedOnOccupied());
      }
      const double v0 = model == GainModel::Paper ? 0.6 * 0.6 : 1.0;  // visibility at the unknown run
      const double i5 = kind == GainKind::UnobservedVoxel ? 1.0 : h5;
      // The seen-free run adds its entropy only under the paper model's OA (UV: 0.4 is not unknown).
      const double free_part =
          model == GainModel::Paper && kind == GainKind::OcclusionAware ? kernels::entropy(0.4) * (1.0 + 0.6) : 0.0;
      const double before = free_part + v0 * i5 * (1.0 + 0.5 + 0.25);
      const double surface = kind == GainKind::OcclusionAware ? v0 * 0.125 * h7 : 0.0;
      if (kind == GainKind::RearSideEntropy) {
        CHECK(b.gain() == Approx(a.gain()).epsilon(1e-15));  // the rear-side run, endpoint excluded
        CHECK(a.gain() == Approx(v0 * h5 * 1.75).epsilon(1e-12));
      } else {
        CHECK(a.gain() == Approx(before + surface).epsilon(1e-12));
        CHECK(b.gain() == Approx(before).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("all-unknown space gives 2 ln2 (1 - 2^-n) per ray", "[unit]") {
  OccupancyMap map(0.05);
  const Aabb roi{{-1.0, -1.0, -0.5}, {1.0, 1.0, 1.5}};
  ScoreOptions o = coarseOptions(5.0, 3.0);
  o.min_visibility = 0.0;
  o.roi = roi;
  const CandidateView c{{0.013, -0.021, 0.70}, 0.3};
  // Expected: per ray, n = voxels between the clipped segment's end voxels.
  const kernels::RayPattern pattern(o.rays);
  double expect = 0.0;
  for (std::size_t r = 0; r < pattern.size(); ++r) {
    const Eigen::Vector3d d = kernels::worldDirection(pattern, r, std::cos(c.yaw), std::sin(c.yaw));
    double t0 = 0.0, t1 = 0.0;
    REQUIRE(kernels::clipSegment(c.origin, d, o.rays.max_range, roi, t0, t1));
    kernels::VoxelIndex a, b;
    kernels::segmentEndVoxels(c.origin, d, t0, t1, 0.05, a, b);
    const auto n = static_cast<double>(kernels::voxelsBetween(a, b));
    expect += 2.0 * kLn2 * (1.0 - std::pow(2.0, -n));
  }
  Scorer scorer(o);
  scorer.setMap(map);
  const auto s = scorer.score({c});
  CHECK(relDiff(s[0].gain, expect) <= 1e-12);
  const double ref = referenceScores(map, o, roi, {c})[0];
  CHECK(relDiff(ref, expect) <= 1e-12);
  CHECK(relDiff(s[0].gain_per_ray, expect / static_cast<double>(pattern.size())) <= 1e-12);
  // Rear Side Entropy and Rear Side Voxel: every ray is void, so nothing.
  for (GainKind kind : {GainKind::RearSideEntropy, GainKind::RearSideVoxel}) {
    o.gain = kind;
    Scorer rear(o);
    rear.setMap(map);
    CHECK(rear.score({c})[0].gain == 0.0);
  }
  // Unobserved Voxel: each unknown voxel adds its visibility 2^-i, so 2 (1 - 2^-n) per ray = OA / ln 2.
  o.gain = GainKind::UnobservedVoxel;
  Scorer uv(o);
  uv.setMap(map);
  CHECK(relDiff(uv.score({c})[0].gain, expect / kLn2) <= 1e-12);
  CHECK(relDiff(referenceScores(map, o, roi, {c})[0], expect / kLn2) <= 1e-12);
}

TEST_CASE("a ray through uniform free space follows the geometric series", "[unit]") {
  const double res = 0.1;
  OccupancyMap map(res);
  const float logodds = -1.2f;
  for (int x = -16; x < 16; ++x)
    for (int y = -16; y < 16; ++y)
      for (int z = -16; z < 16; ++z)
        map.tree().setNodeValue(octomap::OcTreeKey(static_cast<octomap::key_type>(32768 + x),
                                                   static_cast<octomap::key_type>(32768 + y),
                                                   static_cast<octomap::key_type>(32768 + z)),
                                logodds);
  map.tree().updateInnerOccupancy();
  map.tree().prune();
  CHECK(map.leafCount() < 64);  // pruned into big homogeneous leaves
  const double p = 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(logodds)));
  const double h = kernels::entropy(p);
  const Aabb roi{{-1.6, -1.6, -1.6}, {1.6, 1.6, 1.6}};
  ScoreOptions o = coarseOptions(7.0, 10.0);
  o.min_visibility = 0.0;
  o.roi = roi;
  const CandidateView c{{0.031, 0.017, -0.043}, 1.1};
  const kernels::RayPattern pattern(o.rays);
  double expect = 0.0;
  for (std::size_t r = 0; r < pattern.size(); ++r) {
    const Eigen::Vector3d d = kernels::worldDirection(pattern, r, std::cos(c.yaw), std::sin(c.yaw));
    double t0 = 0.0, t1 = 0.0;
    REQUIRE(kernels::clipSegment(c.origin, d, o.rays.max_range, roi, t0, t1));
    kernels::VoxelIndex a, b;
    kernels::segmentEndVoxels(c.origin, d, t0, t1, res, a, b);
    const auto n = static_cast<double>(kernels::voxelsBetween(a, b));
    expect += h * (1.0 - std::pow(1.0 - p, n)) / p;
  }
  Scorer scorer(o);
  scorer.setMap(map);
  CHECK(relDiff(scorer.score({c})[0].gain, expect) <= 1e-12);
  CHECK(relDiff(referenceScores(map, o, roi, {c})[0], expect) <= 1e-12);
  // Unobserved Voxel: P_o = 0.23 lies in the unknown band, so each voxel adds its visibility (h = 1).
  CHECK(p >= 0.2);
  CHECK(p <= 0.8);
  o.gain = GainKind::UnobservedVoxel;
  Scorer uv(o);
  uv.setMap(map);
  CHECK(relDiff(uv.score({c})[0].gain, expect / h) <= 1e-12);
  CHECK(relDiff(referenceScores(map, o, roi, {c})[0], expect / h) <= 1e-12);
}

namespace {

// The transparent model as the rough-terrain tests score it: coarse rays, the default band, a
// frontier weight over the small ROI.
ScoreOptions roughTerrainOptions(double step, const Aabb& roi) {
  ScoreOptions o = coarseOptions(step, 3.0);
  o.model = GainModel::Transparent;
  o.unknown_low = 0.45;
  o.unknown_high = 0.55;
  o.weight_near = 0.2;
  o.weight_far = 0.9;
  o.roi = roi;
  return o;
}

}  // namespace

// The grid kernel with the ground occluding (SPEC §2b): every ray is the reference's to the bit, the
// rays the ground cuts short among them.
TEST_CASE("grid kernel over rough terrain: every ray is the reference walk's bit for bit", "[property]") {
  const double res = 0.05;
  const int n = 32;
  std::size_t clipped = 0, rays = 0, outside = 0;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    const OccupancyMap map = randomMap(seed, n, res);
    const Aabb roi{{0.0, 0.0, 0.0}, {n * res, n * res, n * res}};
    // The terrain reaches half the ROI's side beyond it (ig.ground_beyond_roi): rays from the
    // candidates outside the ROI can end on it before they enter the ROI.
    const double m = 0.5 * n * res;
    const kernels::TerrainHeightfield terrain =
        roughTerrain(Aabb{{-m, -m, 0.0}, {n * res + m, n * res + m, n * res}}, 17 + seed);
    std::mt19937 rng(seed * 37);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (double cutoff : {0.0, 1e-4}) {
      ScoreOptions o = roughTerrainOptions(4.0, roi);
      o.min_visibility = cutoff;
      o.kernel = ScoreKernel::Grid;
      Scorer scorer(o);
      scorer.setMap(map);
      scorer.setTerrain(terrain);
      const kernels::GainParams p = gainParams(o);
      for (int i = 0; i < 8; ++i) {
        // Four candidates inside the ROI, four in the ring beyond it (rejection-sampled).
        Eigen::Vector3d xy(u(rng), u(rng), 0.4 + 0.6 * u(rng));
        while (i >= 4 && xy.x() >= 0.0 && xy.x() <= 1.0 && xy.y() >= 0.0 && xy.y() <= 1.0)
          xy = Eigen::Vector3d(2.0 * u(rng) - 0.5, 2.0 * u(rng) - 0.5, xy.z());
        const CandidateView c{xy * (n * res), 6.283 * u(rng)};
        const auto gains = scorer.rayGains(c);
        const double cy = std::cos(c.yaw), sy = std::sin(c.yaw);
        for (std::size_t r = 0; r < gains.size(); ++r) {
          const Eigen::Vector3d d = kernels::worldDirection(scorer.pattern(), r, cy, sy);
          const double ref = kernels::referenceRayGain(map.tree(), c.origin, d, o.rays.max_range, roi, p, &terrain).gain;
          const double free = kernels::referenceRayGain(map.tree(), c.origin, d, o.rays.max_range, roi, p).gain;
          clipped += ref != free;
          double t0 = 0.0, t1 = 0.0;
          if (kernels::clipSegment(c.origin, d, o.rays.max_range, roi, t0, t1) && t0 > 0.0 &&
              terrain.clip(c.origin, d, 0.0, t1) <= t0)
            ++outside;  // ends on the terrain before it reaches the ROI
          ++rays;
          INFO("seed " << seed << " cutoff " << cutoff << " candidate " << i << " ray " << r);
          REQUIRE(gains[r] == ref);
        }
      }
    }
  }
  CHECK(clipped > 500);  // hundreds of rays gain differently for the ground: the test is not vacuous
  CHECK(outside > 100);  // and some of them end outside the ROI
  CHECK(rays > 50000);
}

// score() builds each candidate's terrain horizon and takes the candidates in chunks when a terrain is
// set: neither may change a score. 600 candidates (more than one chunk) scored at once equal each
// scored alone, bit for bit, and the reference walk's sums with the same terrain.
TEST_CASE("score() over terrain: the horizons and the chunks of candidates change no score", "[property]") {
  const double res = 0.05;
  const int n = 32;
  const OccupancyMap map = randomMap(5, n, res);
  const Aabb roi{{0.0, 0.0, 0.0}, {n * res, n * res, n * res}};
  const double m = 0.5 * n * res;
  const kernels::TerrainHeightfield terrain =
      roughTerrain(Aabb{{-m, -m, 0.0}, {n * res + m, n * res + m, n * res}}, 23);
  const ScoreOptions o = roughTerrainOptions(8.0, roi);
  Scorer scorer(o);
  scorer.setMap(map);
  scorer.setTerrain(terrain);
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<CandidateView> cands;
  for (int i = 0; i < 600; ++i)
    cands.push_back({Eigen::Vector3d((2.0 * u(rng) - 0.5) * n * res, (2.0 * u(rng) - 0.5) * n * res,
                                     (0.4 + 0.6 * u(rng)) * n * res),
                     6.283 * u(rng)});
  const std::vector<CandidateScore> all = scorer.score(cands);
  const std::vector<double> ref = referenceScores(map, o, roi, {cands.begin(), cands.begin() + 40}, &terrain);
  std::size_t live = 0;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    INFO("candidate " << i);
    if (i % 15 == 0) REQUIRE(scorer.score({cands[i]})[0].gain == all[i].gain);
    if (i < ref.size()) CHECK(relDiff(all[i].gain, ref[i]) <= 1e-12);
    live += all[i].gain > 0.0;
  }
  CHECK(live > 300);  // most candidates see something: the comparison is not vacuous
  Scorer bare(o);     // and the terrain cuts many of them short
  bare.setMap(map);
  const std::vector<CandidateScore> without = bare.score(cands);
  std::size_t cut = 0;
  for (std::size_t i = 0; i < cands.size(); ++i) cut += without[i].gain != all[i].gain;
  CHECK(cut > 100);
}

// A ray that is already below the terrain where it enters the ROI adds nothing (SPEC §2b), also when
// the ground cuts its segment to a sliver shorter than 2δ rather than to nothing: there the rule that
// gives so short a segment its middle voxel would count an unknown voxel under the ground. The
// terrain is a wall that begins 1e-9 m inside the ROI's face (the sliver) or on it (where rounding
// decides between the two), in front of a candidate outside the ROI: every ray that reaches the ROI
// meets the wall at once. The reference walk, the grid and the boxes all give 0; the same candidate
// without the terrain sees the ROI's unknown voxels.
TEST_CASE("a ray below the terrain where it enters the ROI adds nothing, not a sliver's voxel", "[unit]") {
  const double res = 0.05;
  const int n = 32;
  const OccupancyMap map(res);  // every voxel never observed
  const Aabb roi{{0.0, 0.0, 0.0}, {n * res, n * res, n * res}};
  const CandidateView c{Eigen::Vector3d(-1.0, 0.5 * n * res, 0.4), 0.0};
  for (double x0 : {1e-9, 0.0}) {
    const kernels::TerrainHeightfield wall(x0, -2.0, 0.1, 40, 40, std::vector<float>(1600, 10.0f));
    for (ScoreKernel kernel : {ScoreKernel::Grid, ScoreKernel::Boxes}) {
      ScoreOptions o = roughTerrainOptions(4.0, roi);
      o.kernel = kernel;
      Scorer scorer(o);
      scorer.setMap(map);
      const double open = scorer.score({c})[0].gain;
      CHECK(open > 1.0);  // without the wall the candidate sees the ROI
      scorer.setTerrain(wall);
      INFO("wall at x = " << x0 << ", kernel " << scoreKernelName(kernel));
      CHECK(scorer.score({c})[0].gain == 0.0);
      for (double g : scorer.rayGains(c)) CHECK(g == 0.0);
      const kernels::GainParams p = gainParams(o);
      std::size_t sliver = 0;
      const double cy = std::cos(c.yaw), sy = std::sin(c.yaw);
      for (std::size_t r = 0; r < scorer.pattern().size(); ++r) {
        const Eigen::Vector3d d = kernels::worldDirection(scorer.pattern(), r, cy, sy);
        double t0 = 0.0, t1 = 0.0;
        if (!kernels::clipSegment(c.origin, d, o.rays.max_range, roi, t0, t1)) continue;
        const double ground = wall.clip(c.origin, d, 0.0, t1);
        sliver += ground > t0;  // a segment the old rule (t0 < t_ground) would have walked
        CHECK(kernels::referenceRayGain(map.tree(), c.origin, d, o.rays.max_range, roi, p, &wall).gain ==
              0.0);
      }
      if (x0 > 0.0) CHECK(sliver > 100);  // the sliver case is exercised, not only the empty one
    }
  }
}

TEST_CASE("production kernel matches the reference walk on random maps", "[property]") {
  const double res = 0.05;
  const int n = 32;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const OccupancyMap map = randomMap(seed, n, res);
    std::mt19937 rng(seed * 31);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<CandidateView> cands;
    for (int i = 0; i < 4; ++i)
      cands.push_back({Eigen::Vector3d(u(rng), u(rng), u(rng)) * (n * res), 6.283 * u(rng)});
    const Aabb roi{{0.0, 0.0, 0.0}, {n * res, n * res, n * res}};
    compareWithReference(map, cands, coarseOptions(4.0, 3.0), roi, "random map seed " + std::to_string(seed));
  }
}

TEST_CASE("production kernel matches the reference walk on adversarial cases", "[property]") {
  const double res = 0.05;
  const int n = 32;
  const OccupancyMap map = randomMap(99, n, res);
  const double side = n * res;
  const Aabb full{{0.0, 0.0, 0.0}, {side, side, side}};
  const ScoreOptions o = coarseOptions(5.0, 3.0);

  SECTION("empty map with an explicit ROI") {
    compareWithReference(OccupancyMap(res), {{{0.3, 0.2, 0.7}, 0.0}}, o, full, "empty map");
  }
  SECTION("candidate inside an occupied voxel") {
    OccupancyMap m = map;
    m.tree().setNodeValue(octomap::OcTreeKey(32768 + 10, 32768 + 11, 32768 + 12), 3.0f);
    compareWithReference(m, {{{10.5 * res, 11.5 * res, 12.5 * res}, 0.4}}, o, full, "inside occupied");
  }
  SECTION("candidate outside the ROI") {
    compareWithReference(map, {{{-0.7, 0.4, 0.6}, 0.2}, {{side + 0.5, side + 0.3, side + 0.2}, 2.0}}, o, full,
                         "outside ROI");
  }
  SECTION("origin on voxel faces, edges and corners") {
    compareWithReference(map,
                         {{{0.40, 0.4123, 0.70}, 0.0},
                          {{0.40, 0.45, 0.7123}, 0.1},
                          {{0.40, 0.45, 0.70}, 0.7},
                          {{0.40, 0.45, 0.70}, 0.0}},
                         o, full, "origin on faces");
  }
  SECTION("ROI clipping: an ROI smaller than the map, not aligned to voxels") {
    const Aabb small{{0.213, 0.177, 0.301}, {1.234, 1.111, 1.017}};
    compareWithReference(map, {{{0.6, 0.6, 0.6}, 0.3}, {{1.5, 0.1, 0.2}, 1.3}}, o, small, "small ROI");
  }
  SECTION("rays along voxel boundaries and through edges") {
    // yaw = -Δ/2 turns the azimuth-0 column onto the x axis (rays inside voxel faces); -Δ/2 + 45°
    // sends rays through voxel edges. SPEC §2 lets such a ray go either way at an edge, so the
    // comparison is made where either way gives the same voxels' probabilities: a uniform map.
    const double half = 2.5 * 3.14159265358979323846 / 180.0;
    OccupancyMap uniform(res);
    for (int x = 0; x < n; ++x)
      for (int y = 0; y < n; ++y)
        for (int z = 0; z < n; ++z)
          uniform.tree().setNodeValue(octomap::OcTreeKey(static_cast<octomap::key_type>(32768 + x),
                                                         static_cast<octomap::key_type>(32768 + y),
                                                         static_cast<octomap::key_type>(32768 + z)),
                                      -0.4f);
    uniform.tree().updateInnerOccupancy();
    const std::vector<CandidateView> cands = {{{0.40, 0.40, 0.40}, -half},
                                              {{0.40, 0.40, 0.40}, -half + 0.78539816339744831},
                                              {{0.40, 0.4321, 0.40}, -half},
                                              {{0.40, 0.40, 0.40}, 0.0}};
    // Information weights would make the map non-uniform: left out here.
    compareWithReference(uniform, cands, o, full, "boundary rays, uniform map", false);
    compareWithReference(OccupancyMap(res), cands, o, full, "boundary rays, unknown map", false);
  }
}

TEST_CASE("production kernel matches the reference walk on geb079.bt", "[integration]") {
  const OccupancyMap map = OccupancyMap::load((test::dataDir() / "octree_bt" / "geb079.bt").string());
  const Aabb roi = *map.knownBounds();
  const std::vector<CandidateView> cands = {
      {{0.0, 0.0, 0.7}, 0.0}, {{5.0, 2.0, 1.0}, 1.2}, {{15.0, -3.0, 0.5}, 3.0}};
  compareWithReference(map, cands, coarseOptions(3.0, 20.0), roi, "geb079");
}

TEST_CASE("scores do not depend on the thread count or the progress callback", "[determinism]") {
  const OccupancyMap map = randomMap(5, 32, 0.05);
  std::vector<CandidateView> cands;
  for (int i = 0; i < 20; ++i)
    cands.push_back({Eigen::Vector3d(0.05 + 0.07 * i, 0.8, 0.3 + 0.05 * i), 0.3 * i});
  std::vector<std::vector<CandidateScore>> results;
  for (int threads : {1, 2, 4}) {
    ScoreOptions o = coarseOptions(3.0, 3.0);
    o.threads = threads;
    Scorer s(o);
    s.setMap(map);
    results.push_back(s.score(cands));
    std::size_t calls = 0;
    results.push_back(s.score(cands, [&](std::size_t done, std::size_t total) {
      ++calls;
      CHECK(done <= total);
    }));
    CHECK(calls > 0);
  }
  for (const auto& r : results)
    for (std::size_t i = 0; i < cands.size(); ++i) {
      CHECK(r[i].gain == results[0][i].gain);  // bitwise
      CHECK(r[i].voxels == results[0][i].voxels);
    }
}

TEST_CASE("grid and box kernels: each thread-invariant, equal to each other, chosen as documented",
          "[determinism]") {
  const OccupancyMap map = randomMap(5, 32, 0.05);
  std::vector<CandidateView> cands;
  for (int i = 0; i < 20; ++i)
    cands.push_back({Eigen::Vector3d(0.05 + 0.07 * i, 0.8, 0.3 + 0.05 * i), 0.3 * i});
  ScoreOptions o = coarseOptions(3.0, 3.0);
  o.model = GainModel::Transparent;
  o.unknown_low = 0.45;
  o.unknown_high = 0.55;
  o.weight_near = 1.0;
  o.weight_far = 10.0;
  o.min_visibility = 0.0;
  std::vector<CandidateScore> by_kernel[2];
  for (ScoreKernel kernel : {ScoreKernel::Grid, ScoreKernel::Boxes}) {
    std::vector<CandidateScore> first;
    for (int threads : {1, 2, 4}) {
      o.kernel = kernel;
      o.threads = threads;
      Scorer s(o);
      s.setMap(map);
      CHECK(s.sceneStats().grid == (kernel == ScoreKernel::Grid));
      const auto r = s.score(cands);
      if (first.empty()) first = r;
      for (std::size_t i = 0; i < cands.size(); ++i) {
        CHECK(r[i].gain == first[i].gain);  // bitwise
        CHECK(r[i].voxels == first[i].voxels);
      }
    }
    by_kernel[kernel == ScoreKernel::Grid ? 0 : 1] = first;
  }
  std::size_t live = 0;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const double g = by_kernel[0][i].gain, b = by_kernel[1][i].gain;
    live += g > 0.0;
    CHECK(std::abs(g - b) <= 1e-9 * std::max(1.0, std::abs(g)));
  }
  CHECK(live > 10);
  // Automatic: the grid for the transparent whole-ray gains, the boxes for the rest.
  o.kernel = ScoreKernel::Automatic;
  o.threads = 2;
  for (GainKind kind : {GainKind::OcclusionAware, GainKind::UnobservedVoxel, GainKind::RearSideEntropy}) {
    o.gain = kind;
    Scorer s(o);
    s.setMap(map);
    CHECK(s.sceneStats().grid == (kind != GainKind::RearSideEntropy));
  }
  o.gain = GainKind::OcclusionAware;
  {
    ScoreOptions paper = coarseOptions(3.0, 3.0);
    Scorer s(paper);
    s.setMap(map);
    CHECK_FALSE(s.sceneStats().grid);
    paper.kernel = ScoreKernel::Grid;
    CHECK_THROWS_AS(Scorer(paper), InputError);
    ScoreOptions rse = o;
    rse.gain = GainKind::RearSideEntropy;
    rse.kernel = ScoreKernel::Grid;
    CHECK_THROWS_AS(Scorer(rse), InputError);
  }
  // setOptions: OA -> UV keeps the grid and rescores as a fresh scorer; a change of kernel, or to a
  // gain the grid does not serve, needs setMap().
  Scorer s(o);
  s.setMap(map);
  o.gain = GainKind::UnobservedVoxel;
  s.setOptions(o);
  {
    Scorer fresh(o);
    fresh.setMap(map);
    const auto a = s.score(cands), b = fresh.score(cands);
    for (std::size_t i = 0; i < cands.size(); ++i) CHECK(a[i].gain == b[i].gain);
  }
  o.kernel = ScoreKernel::Boxes;
  s.setOptions(o);
  CHECK_THROWS_AS(s.score(cands), std::logic_error);
  s.setMap(map);
  CHECK_FALSE(s.sceneStats().grid);
  o.kernel = ScoreKernel::Automatic;
  s.setOptions(o);
  CHECK_THROWS_AS(s.score(cands), std::logic_error);
  s.setMap(map);
  CHECK(s.sceneStats().grid);
  o.gain = GainKind::RearSideVoxel;
  s.setOptions(o);
  CHECK_THROWS_AS(s.score(cands), std::logic_error);
}

TEST_CASE("score() called concurrently on one Scorer gives the serial scores", "[determinism]") {
  // The threading guarantee of Scorer: score() is const and may run from several threads at once.
  const OccupancyMap map = randomMap(7, 32, 0.05);
  std::vector<CandidateView> cands;
  for (int i = 0; i < 8; ++i) cands.push_back({Eigen::Vector3d(0.1 + 0.1 * i, 0.6, 0.4), 0.5 * i});
  ScoreOptions o = coarseOptions(3.0, 3.0);
  o.threads = 2;
  Scorer s(o);
  s.setMap(map);
  const auto serial = s.score(cands);
  std::vector<CandidateScore> concurrent[3];
  std::vector<std::thread> callers;
  for (auto& out : concurrent) callers.emplace_back([&s, &cands, &out] { out = s.score(cands); });
  for (auto& t : callers) t.join();
  for (const auto& r : concurrent) {
    REQUIRE(r.size() == serial.size());
    for (std::size_t i = 0; i < cands.size(); ++i) {
      CHECK(r[i].gain == serial[i].gain);  // bitwise
      CHECK(r[i].voxels == serial[i].voxels);
    }
  }
}

TEST_CASE("setOptions keeps the scene only when it can: gain kind changes rescore, model changes need setMap",
          "[unit]") {
  const OccupancyMap map = randomMap(11, 32, 0.05);
  const Aabb roi{{0.0, 0.0, 0.0}, {1.6, 1.6, 1.6}};
  ScoreOptions o = coarseOptions(6.0, 3.0);
  o.roi = roi;
  const std::vector<CandidateView> cands = {{{0.8, 0.8, 0.8}, 0.0}, {{0.3, 1.2, 0.5}, 2.0}};
  Scorer s(o);
  s.setMap(map);
  (void)s.score(cands);
  for (GainKind kind : {GainKind::UnobservedVoxel, GainKind::RearSideEntropy, GainKind::RearSideVoxel}) {
    o.gain = kind;
    s.setOptions(o);  // same ROI, band and model: the scene is kept, its per-box information is not
    Scorer fresh(o);
    fresh.setMap(map);
    const auto a = s.score(cands), b = fresh.score(cands);
    for (std::size_t i = 0; i < cands.size(); ++i) CHECK(a[i].gain == b[i].gain);
  }
  o.model = GainModel::Transparent;
  s.setOptions(o);
  CHECK_THROWS_AS(s.score(cands), std::logic_error);  // the sparse scene must be built
  s.setMap(map);
  Scorer fresh(o);
  fresh.setMap(map);
  CHECK(s.score(cands)[0].gain == fresh.score(cands)[0].gain);
  // Transparent OA builds no free boxes; the rear-side kinds need them (a free voxel ends a run).
  o.gain = GainKind::OcclusionAware;
  s.setOptions(o);
  s.setMap(map);
  o.gain = GainKind::RearSideEntropy;
  s.setOptions(o);
  CHECK_THROWS_AS(s.score(cands), std::logic_error);
  s.setMap(map);
  Scorer fresh_rse(o);
  fresh_rse.setMap(map);
  CHECK(s.score(cands)[1].gain == fresh_rse.score(cands)[1].gain);
  o.unknown_low = 0.3;
  s.setOptions(o);
  CHECK_THROWS_AS(s.score(cands), std::logic_error);
}

TEST_CASE("scorer API errors", "[unit]") {
  ScoreOptions bad;
  bad.rays.angular_step_deg = 0.0;
  CHECK_THROWS_AS(Scorer(bad), InputError);
  bad = {};
  bad.min_visibility = -1.0;
  CHECK_THROWS_AS(Scorer(bad), InputError);
  bad = {};
  bad.roi = Aabb{{1, 1, 1}, {0, 0, 0}};
  CHECK_THROWS_AS(Scorer(bad), InputError);
  Scorer s;
  CHECK_THROWS_AS(s.score({}), std::logic_error);
  s.setMap(OccupancyMap(0.05));
  CHECK_THROWS_AS(s.score({{{std::nan(""), 0, 0}, 0.0}}), InputError);
  // An empty map without an ROI has nothing to score: zero gain, full ray count.
  const auto r = s.score({{{0, 0, 0}, 0.0}});
  CHECK(r[0].gain == 0.0);
  CHECK(r[0].rays == 39600u);
}

TEST_CASE("gain models parse and print", "[unit]") {
  CHECK(kernels::parseGainModel("paper") == GainModel::Paper);
  CHECK(kernels::parseGainModel("transparent") == GainModel::Transparent);
  for (GainModel m : {GainModel::Paper, GainModel::Transparent})
    CHECK(kernels::parseGainModel(kernels::gainModelName(m)) == m);
  CHECK_THROWS_AS(kernels::parseGainModel("Paper"), InputError);
  kernels::GainParams p;
  p.model = GainModel::Transparent;
  p.unknown_low = 0.6;  // above the occupancy threshold: nothing could be unknown and free
  CHECK_THROWS_AS(kernels::validate(p), InputError);
  p = {};
  p.weight_near = 5.0;
  p.weight_far = 2.0;
  CHECK_THROWS_AS(kernels::validate(p), InputError);
}

TEST_CASE("transparent model: observed free space passes visibility and adds nothing", "[unit]") {
  kernels::GainParams oa = paramsOf(GainKind::OcclusionAware, 0.0);
  oa.model = GainModel::Transparent;
  const double h5 = kernels::entropy(0.5), h97 = kernels::entropy(0.97), h4 = kernels::entropy(0.4);
  {
    kernels::RayGainAccumulator a(oa);  // free ×30, unknown ×2, occupied
    CHECK(a.add(0.12, 30));
    CHECK(a.visibility() == 1.0);
    CHECK(a.gain() == 0.0);
    a.add(0.5, 2);
    CHECK_FALSE(a.add(0.97, 1));
    CHECK(a.gain() == Approx(h5 + 0.5 * h5 + 0.25 * h97).epsilon(1e-14));
  }
  {
    kernels::RayGainAccumulator a(oa);  // band voxel (P_o 0.4 in 0.2–0.8) attenuates like unknown
    a.add(0.4, 1);
    a.add(0.12, 5);
    a.add(0.5, 1);
    CHECK(a.gain() == Approx(h4 + 0.6 * h5).epsilon(1e-14));
  }
  {
    kernels::GainParams rse = oa;
    rse.kind = GainKind::RearSideEntropy;
    kernels::RayGainAccumulator a(rse);  // unknown, free (breaks the run), unknown, occupied
    a.add(0.5, 1);
    a.add(0.12, 1);
    a.add(0.5, 1);
    a.add(0.97, 1);
    CHECK(a.gain() == Approx(0.5 * h5).epsilon(1e-14));  // the free voxel did not attenuate
  }
  {
    // The paper model on the same ray: free space attenuates and pays.
    kernels::RayGainAccumulator a(paramsOf(GainKind::OcclusionAware, 0.0));
    a.add(0.12, 1);
    a.add(0.5, 1);
    CHECK(a.gain() == Approx(kernels::entropy(0.12) + 0.88 * h5).epsilon(1e-14));
  }
}

TEST_CASE("frontier weight scales a ray by its clamped frontier distance squared", "[unit]") {
  kernels::GainParams p = paramsOf(GainKind::OcclusionAware, 0.0);
  p.model = GainModel::Transparent;
  p.weight_near = 1.0;
  p.weight_far = 10.0;
  const double h5 = kernels::entropy(0.5);
  for (double r : {0.4, 1.0, 3.7, 10.0, 14.0}) {
    kernels::RayGainAccumulator a(p);
    CHECK(a.needsFrontier());
    a.add(0.12, kernels::entropy(0.12), 1, std::log1p(-0.12), 0.0);  // free: not the frontier
    CHECK(a.needsFrontier());
    a.add(0.5, h5, 1, std::log1p(-0.5), r);
    CHECK_FALSE(a.needsFrontier());
    a.add(0.5, h5, 1, std::log1p(-0.5), r + 0.05);  // later runs do not move it
    CHECK(a.frontier() == r);
    const double w = std::pow(std::clamp(r, 1.0, 10.0) / 10.0, 2.0);
    CHECK(a.gain() == Approx(w * 1.5 * h5).epsilon(1e-14));
  }
}

TEST_CASE("frontier weight beyond the dense range grows linearly", "[unit]") {
  kernels::GainParams p = paramsOf(GainKind::OcclusionAware, 0.0);
  p.model = GainModel::Transparent;
  p.weight_near = 1.0;
  p.weight_far = 10.0;
  p.weight_dense = 2.5;
  const double h5 = kernels::entropy(0.5);
  // g(r) = r² up to 2.5 m, 2.5·r beyond; w = g(clamp(r, 1, 10)) / g(10) = g / 25
  const std::pair<double, double> expect[] = {{0.4, 1.0 / 25.0},  {2.0, 4.0 / 25.0}, {2.5, 6.25 / 25.0},
                                              {4.0, 10.0 / 25.0}, {10.0, 1.0},       {14.0, 1.0}};
  for (const auto& [r, w] : expect) {
    kernels::RayGainAccumulator a(p);
    a.add(0.5, h5, 1, std::log1p(-0.5), r);
    INFO("r = " << r);
    CHECK(a.gain() == Approx(w * h5).epsilon(1e-14));
  }
  p.weight_dense = 10.0;  // at or beyond far: the r² rule
  kernels::RayGainAccumulator a(p);
  a.add(0.5, h5, 1, std::log1p(-0.5), 4.0);
  CHECK(a.gain() == Approx(0.16 * h5).epsilon(1e-14));
  p.weight_dense = std::nan("");
  CHECK_THROWS_AS(kernels::validate(p), InputError);
}

TEST_CASE("frontier weight with incidence: min(w / c, r / far) of the frontier's entry cosine", "[unit]") {
  kernels::GainParams p = paramsOf(GainKind::OcclusionAware, 0.0);
  p.model = GainModel::Transparent;
  p.weight_near = 1.0;
  p.weight_far = 10.0;
  p.weight_incidence = true;
  const double h5 = kernels::entropy(0.5);
  // (r, c, w): w = min((r / 10)² / c, r / 10), r = clamp(r_f, 1, 10)
  const double expect[][3] = {{10.0, 1.0, 1.0}, {5.0, 1.0, 0.25}, {10.0, 0.2, 1.0}, {3.0, 0.2, 0.3},
                              {2.0, 0.5, 0.08}, {0.5, 0.5, 0.02}, {14.0, 0.3, 1.0}, {4.0, 0.0, 0.0}};
  for (const auto& [r, c, w] : expect) {
    kernels::RayGainAccumulator a(p);
    CHECK(a.needsIncidence());
    a.add(0.12, kernels::entropy(0.12), 1, std::log1p(-0.12), 0.0, 0.9);  // free: not the frontier
    CHECK(a.needsIncidence());
    a.add(0.5, h5, 1, std::log1p(-0.5), r, c);
    CHECK_FALSE(a.needsIncidence());
    a.add(0.5, h5, 1, std::log1p(-0.5), r + 0.05, 1.0);  // later runs move neither distance nor cosine
    INFO("r = " << r << ", c = " << c);
    CHECK(a.gain() == Approx(w * 1.5 * h5).epsilon(1e-14).margin(1e-300));
  }
  // Off, or without a far range: the cosine changes nothing.
  p.weight_incidence = false;
  kernels::RayGainAccumulator off(p);
  CHECK_FALSE(off.needsIncidence());
  off.add(0.5, h5, 1, std::log1p(-0.5), 5.0, 0.1);
  CHECK(off.gain() == Approx(0.25 * h5).epsilon(1e-14));
  p.weight_incidence = true;
  p.weight_far = 0.0;
  kernels::RayGainAccumulator unweighted(p);
  CHECK_FALSE(unweighted.needsIncidence());
}

TEST_CASE("entry cosine: the face of the voxel a ray enters through", "[unit]") {
  const double res = 0.1;
  const Eigen::Vector3d o(0.05, 0.05, 0.05);  // the centre of voxel (0, 0, 0)
  // Rising at 30 degrees along x: it enters (1, 0, 0) through its -x face (t = 0.058), then (1, 0, 1)
  // through its -z face (t = 0.1).
  const Eigen::Vector3d d(std::cos(0.5235987755982988), 0.0, std::sin(0.5235987755982988));
  CHECK(kernels::entryCosine(o, d, res, {1, 0, 0}) == std::abs(d.x()));
  CHECK(kernels::entryCosine(o, d, res, {1, 0, 1}) == std::abs(d.z()));
  CHECK(kernels::entryCosine(o, d, res, {0, 0, 0}) == 1.0);  // it starts inside: no face
  const Eigen::Vector3d down(0.0, -0.6, -0.8);               // negative steps: the +y and +z faces
  CHECK(kernels::entryCosine(o, down, res, {0, -1, 0}) == Approx(0.6).epsilon(1e-15));
  CHECK(kernels::entryCosine(o, down, res, {0, 0, -1}) == Approx(0.8).epsilon(1e-15));
}

TEST_CASE("terrain clip ends a ray where it first passes below the height field", "[unit]") {
  // Flat terrain at 0.2 with a 1 m high block over x in [2, 3).
  const double cell = 0.1;
  const int nx = 60, ny = 60;
  std::vector<float> h(static_cast<std::size_t>(nx * ny), 0.2f);
  for (int j = 0; j < ny; ++j)
    for (int i = 20; i < 30; ++i) h[static_cast<std::size_t>(j * nx + i)] = 1.0f;
  const kernels::TerrainHeightfield t(0.0, -1.0, cell, nx, ny, h);
  const Eigen::Vector3d o(0.05, 0.03, 0.9);
  {
    const Eigen::Vector3d d = Eigen::Vector3d(1.0, 0.0, -0.2).normalized();  // reaches z = 0.2 at x = 3.55
    const double t_flat = (0.2 - 0.9) / d.z();
    // The block comes first: at x = 2 the ray is at z = 0.9 - 0.2·1.95 = 0.51 < 1.
    const double t_block = (2.0 - o.x()) / d.x();
    CHECK(t.clip(o, d, 0.0, 20.0) == Approx(t_block).epsilon(1e-12));
    CHECK(t.clip(o, d, 0.0, 1.0) == 1.0);  // not reached yet
    CHECK(t_flat > t_block);
  }
  {
    const Eigen::Vector3d d = Eigen::Vector3d(0.0, 1.0, -0.2).normalized();  // along y over the flat part
    CHECK(t.clip(o, d, 0.0, 20.0) == Approx((static_cast<double>(0.2f) - 0.9) / d.z()).epsilon(1e-12));
  }
  {
    const Eigen::Vector3d up = Eigen::Vector3d(1.0, 0.2, 0.3).normalized();
    CHECK(t.clip(o, up, 0.0, 20.0) == 20.0);  // climbs over everything
  }
  {
    const Eigen::Vector3d d(1.0, 0.0, 0.0);
    const Eigen::Vector3d low(0.05, 0.03, 0.1);  // starts below the surface
    CHECK(t.clip(low, d, 0.5, 3.0) == 0.5);
    CHECK(t.clip(Eigen::Vector3d(-3.0, 0.0, 0.1), d, 0.0, 2.0) == 2.0);  // outside the field: no terrain
  }
  CHECK(kernels::TerrainHeightfield().clip(o, Eigen::Vector3d(0, 0, -1), 0.0, 5.0) == 5.0);
  CHECK_THROWS_AS(kernels::TerrainHeightfield(0, 0, 0.1, 2, 2, {0.f, 0.f, 0.f}), InputError);
  CHECK_THROWS_AS(kernels::TerrainHeightfield(0, 0, 0.1, 1, 1, {std::nanf("")}), InputError);
}

namespace {

// The clip by brute force: the first sample, 0.1 mm apart, below the cell under it (t1 when none).
double marchClip(const std::vector<float>& h, double x0, double y0, double cell, int nx, int ny,
                 const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0, double t1) {
  for (double s = t0; s <= t1; s += 1e-4) {
    const Eigen::Vector3d p = o + s * d;
    const int i = static_cast<int>(std::floor((p.x() - x0) / cell));
    const int j = static_cast<int>(std::floor((p.y() - y0) / cell));
    if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
    if (p.z() < h[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i)])
      return s;
  }
  return t1;
}

// An elevation window's kind of field: ground rough by up to `rough` m and `walls` walls a few cells
// thick, up to `length` cells long and 1-4 m tall, in x and in y by turns.
std::vector<float> wallField(std::mt19937& rng, int nx, int ny, double rough, int walls, int length) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<float> h(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (auto& v : h) v = static_cast<float>(rough * u(rng));
  for (int w = 0; w < walls; ++w) {
    const int i0 = static_cast<int>(u(rng) * nx), j0 = static_cast<int>(u(rng) * ny);
    const int wi = 2 + static_cast<int>(u(rng) * length), wj = 2 + static_cast<int>(u(rng) * 6);
    const float top = static_cast<float>(1.0 + 3.0 * u(rng));
    for (int j = j0; j < std::min(ny, j0 + (w % 2 ? wi : wj)); ++j)
      for (int i = i0; i < std::min(nx, i0 + (w % 2 ? wj : wi)); ++i)
        h[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i)] = top;
  }
  return h;
}

}  // namespace

TEST_CASE("terrain clip equals a dense march on random height fields", "[property]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int nx = 5 + static_cast<int>(u(rng) * 40), ny = 5 + static_cast<int>(u(rng) * 40);
    const double cell = 0.05 + 0.2 * u(rng);
    std::vector<float> h(static_cast<std::size_t>(nx * ny));
    for (auto& v : h) v = static_cast<float>(u(rng) * 1.5);
    const kernels::TerrainHeightfield t(-1.0, -2.0, cell, nx, ny, h);
    const Eigen::Vector3d o(-1.5 + u(rng) * (nx * cell + 1.0), -2.5 + u(rng) * (ny * cell + 1.0),
                            1.6 + u(rng));
    const Eigen::Vector3d d = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, -0.6 * u(rng) + 0.1).normalized();
    const double t1 = 15.0;
    // Half the segments start on the way (a ray entering the ROI), some of them already below.
    const double t0 = trial % 2 == 0 ? 0.0 : 3.0 * u(rng);
    const double got = t.clip(o, d, t0, t1);
    const double expect = marchClip(h, -1.0, -2.0, cell, nx, ny, o, d, t0, t1);
    INFO("trial " << trial << " got " << got << " march " << expect);
    CHECK(std::abs(got - expect) <= 2e-4);
  }
}

TEST_CASE("terrain clip equals a dense march on window-sized fields with walls", "[property]") {
  // Fields of 100-700 cells a side (12.5-87 blocks of 8 cells): low rough ground with a few walls, so
  // that most blocks are passed over and some are walked down to their cells. Segments start on block
  // faces too (origins on the lattice), where the walk of a block's cells begins.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 80; ++trial) {
    const int nx = 100 + static_cast<int>(u(rng) * 600), ny = 100 + static_cast<int>(u(rng) * 600);
    const double cell = trial % 3 == 0 ? 0.05 : 0.02 + 0.04 * u(rng);
    const std::vector<float> h = wallField(rng, nx, ny, 0.05, 3, 60);
    const double x0 = -0.5 * nx * cell, y0 = -0.5 * ny * cell;
    const kernels::TerrainHeightfield t(x0, y0, cell, nx, ny, h);
    Eigen::Vector3d o(x0 + u(rng) * nx * cell, y0 + u(rng) * ny * cell, 0.7 + u(rng));
    if (trial % 4 == 1) o.x() = x0 + 64.0 * cell * std::floor(u(rng) * nx / 64.0);  // on a block face
    if (trial % 4 == 2) o.y() = y0 + 8.0 * cell * std::floor(u(rng) * ny / 8.0);
    const double az = 6.283185307179586 * u(rng);
    const double el = trial % 5 == 0 ? 0.0 : -0.3 + 0.5 * u(rng);  // level, down to the ground, or up
    const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const double t1 = 20.0, t0 = trial % 2 == 0 ? 0.0 : 2.0 * u(rng);
    const double got = t.clip(o, d, t0, t1);
    const double expect = marchClip(h, x0, y0, cell, nx, ny, o, d, t0, t1);
    INFO("trial " << trial << " got " << got << " march " << expect);
    CHECK(std::abs(got - expect) <= 2e-4);
  }
}

TEST_CASE("terrain horizon: cleared rays are never clipped, a later start changes no clip", "[property]") {
  // Window-sized fields (low rough ground, walls of 1-4 m), origins on and off the field, rays in every
  // direction of the candidate band: the horizon's two answers must be borne out by the clip itself.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t cleared = 0, rising = 0, started_later = 0, falling = 0, cut = 0;
  for (int field = 0; field < 12; ++field) {
    const int nx = 60 + static_cast<int>(u(rng) * 300), ny = 60 + static_cast<int>(u(rng) * 300);
    const double cell = 0.05;
    const std::vector<float> h = wallField(rng, nx, ny, 0.04, 4, 80);
    const double x0 = -0.5 * nx * cell, y0 = -0.5 * ny * cell;
    const kernels::TerrainHeightfield t(x0, y0, cell, nx, ny, h);
    for (int origin = 0; origin < 6; ++origin) {
      Eigen::Vector3d o(x0 + (1.4 * u(rng) - 0.2) * nx * cell, y0 + (1.4 * u(rng) - 0.2) * ny * cell,
                        0.7 + 0.5 * u(rng));
      if (origin == 0) o.head<2>() = Eigen::Vector2d(x0 + 8 * cell * 5, y0 + 8 * cell * 3);  // a block corner
      const double range = 20.0;
      const kernels::TerrainHorizon hz = t.horizon(o, range);
      for (int r = 0; r < 400; ++r) {
        const double az = r % 50 == 0 ? 0.0 : 6.283185307179586 * u(rng);  // +x itself: the sector seam
        const double el = (-55.0 + 110.0 * u(rng)) * 3.141592653589793 / 180.0;
        Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
        const double t1 = range * (0.2 + 0.8 * u(rng));
        const double full = t.clip(o, d, 0.0, t1);
        cut += full < t1;
        if (d.z() > 0.0) ++rising;
        if (hz.clears(d)) {
          ++cleared;
          INFO("field " << field << " origin " << origin << " ray " << r);
          CHECK(full == t1);
          continue;
        }
        const double from = hz.aboveUntil(d);
        CHECK(from >= 0.0);
        if (d.z() < 0.0) ++falling;
        if (from > 0.0) ++started_later;
        INFO("field " << field << " origin " << origin << " ray " << r << " from " << from << " full "
                      << full);
        CHECK(t.clip(o, d, 0.0, t1, from) == full);  // bit for bit
        CHECK((from <= full || full == t1));
      }
    }
  }
  // Not vacuous: the horizon clears most rising rays and starts most falling ones later, and the
  // terrain does cut rays.
  CHECK(cleared > rising / 2);
  CHECK(started_later > falling / 2);
  CHECK(cut > 1000);
  CHECK(kernels::TerrainHorizon().clears(Eigen::Vector3d(1, 0, 0)) == false);
  CHECK(kernels::TerrainHorizon().aboveUntil(Eigen::Vector3d(1, 0, -0.1).normalized()) == 0.0);
  CHECK(kernels::TerrainHeightfield()
            .horizon(Eigen::Vector3d(0, 0, 1), 20.0)
            .clears(Eigen::Vector3d(1, 0, -0.5)));
}

TEST_CASE("terrain from the elevation map: the known floor, the nearest floor where unseen", "[unit]") {
  planners::ElevationMapOptions eo;
  eo.cell = 0.1;
  planners::ElevationMap elevation(eo);
  PointCloud pts;
  // Ground at 0.3 over x < 1, a wall's foot at x in [1, 1.1) (floor 0.3, a 2 m tall column above it),
  // nothing seen for x >= 1.1.
  for (double x = -1.0; x < 1.1; x += 0.1)
    for (double y = -0.5; y < 0.5; y += 0.1)
      for (int k = 0; k < 2; ++k) pts.emplace_back(x + 0.05, y + 0.05, 0.3);
  for (double z = 0.3; z < 2.3; z += 0.05) pts.emplace_back(1.05, 0.05, z);
  elevation.insert(pts);
  const Aabb roi{{-1.0, -0.5, -1.0}, {2.0, 0.5, 3.0}};
  const auto t = terrainFromElevation(elevation, roi, 0.1);
  REQUIRE_FALSE(t.empty());
  CHECK(t.cell() == 0.1);
  // Every cell, seen or not, is the ground's floor (0.3) minus the margin; the wall's column keeps its
  // floor bin's top (its foot may share the 5 cm bin with the ground), never the wall's 2.3 m top, and
  // the unseen cells beyond it take the nearest known floor.
  for (int j = 0; j < t.ny(); ++j)
    for (int i = 0; i < t.nx(); ++i) {
      INFO("cell " << i << ", " << j);
      CHECK(t.height(i, j) >= 0.2f - 1e-6f);
      CHECK(t.height(i, j) <= 0.25f + 1e-6f);
      if (i < 19) CHECK(t.height(i, j) == Approx(0.2).margin(1e-6));
    }
  CHECK(t.height(t.nx() - 1, 0) == Approx(0.2).margin(1e-6));
  CHECK(terrainFromElevation(planners::ElevationMap(eo), roi, 0.1).empty());
  CHECK_THROWS_AS(terrainFromElevation(elevation, roi, -1.0), InputError);

  // beyond_roi: the field also covers the window (12 m round the origin); outside the ROI the height
  // of what was seen there (a wall's top, not its foot) and kNoTerrain elsewhere, the fill kept inside
  // the ROI.
  PointCloud far;
  for (int k = 0; k < 2; ++k) far.emplace_back(-3.95, 0.05, 0.5);  // a patch of ground 3 m west of the ROI
  for (double z = 0.3; z < 2.3; z += 0.05) far.emplace_back(-4.95, 0.05, z);  // a wall 4 m west of it
  elevation.insert(far);
  const auto b = terrainFromElevation(elevation, roi, 0.1, true);
  REQUIRE(b.nx() > t.nx());
  REQUIRE(b.ny() > t.ny());
  const auto at = [&](double x, double y) {
    return b.height(static_cast<int>(std::floor((x - b.x0()) / b.cell())),
                    static_cast<int>(std::floor((y - b.y0()) / b.cell())));
  };
  CHECK(at(-3.95, 0.05) == Approx(0.4).margin(1e-6));  // seen beyond the ROI
  // A wall beyond the ROI: its height by the elevation map's rule (up to `clearance`, 0.9 m, above its
  // floor of 0.3: what a low sensor's rays meet), minus the margin; not its floor.
  CHECK(at(-4.95, 0.05) > 0.3f + 0.7f - 0.1f);
  CHECK(at(-2.5, 0.05) == kNoTerrain);                 // unseen beyond the ROI: not filled
  CHECK(at(1.55, 0.05) == Approx(0.2).margin(0.05 + 1e-6));  // unseen inside the ROI: filled as before
  for (int j = 0; j < t.ny(); ++j)  // over the ROI, the same field
    for (int i = 0; i < t.nx(); ++i)
      CHECK(at(t.x0() + (i + 0.5) * t.cell(), t.y0() + (j + 0.5) * t.cell()) == t.height(i, j));
}

TEST_CASE("paper model scores are pinned", "[unit]") {
  // G_c of three candidates on geb079.bt under SPEC §2 exactly, with a 3° pattern and the default
  // cutoff; the values were computed before the transparent model existed and must not move.
  const OccupancyMap map = OccupancyMap::load((test::dataDir() / "octree_bt" / "geb079.bt").string());
  ScoreOptions o = coarseOptions(3.0, 20.0);
  o.roi = *map.knownBounds();
  const std::vector<CandidateView> cands = {
      {{0.0, 0.0, 0.7}, 0.0}, {{5.0, 2.0, 1.0}, 1.2}, {{15.0, -3.0, 0.5}, 3.0}};
  for (GainKind kind : {GainKind::OcclusionAware, GainKind::RearSideEntropy}) {
    o.gain = kind;
    Scorer s(o);
    s.setMap(map);
    const auto r = s.score(cands);
    for (std::size_t i = 0; i < cands.size(); ++i) {
      INFO(kernels::gainKindName(kind) << " candidate " << i << " gain " << std::hexfloat << r[i].gain);
      CHECK(r[i].gain == kPinnedPaperScores[kind == GainKind::OcclusionAware ? 0 : 1][i]);
    }
  }
}
