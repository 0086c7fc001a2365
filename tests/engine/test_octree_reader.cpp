// The parallel reader of OctoMap files (engine/src/map/octree_file.hpp) against OctoMap's own
// readers: the same tree node for node, every log-odds bit for bit, for 1, 2 and 4 threads; and
// scoring straight from a file's bytes (MapFile) against scoring its tree.
#include <catch2/catch.hpp>

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <vector>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include "test_util.hpp"
#include "vantage/engine/map_file.hpp"
#include "vantage/engine/occupancy_map.hpp"
#include "vantage/engine/scorer.hpp"
#include "vantage/kernels/error.hpp"

namespace {

/// OctoMap reports its reads and writes on std::cout and std::cerr: kept out of the test's output.
struct QuietOctoMap {
  std::stringstream sink;
  std::streambuf* out = std::cout.rdbuf(sink.rdbuf());
  std::streambuf* err = std::cerr.rdbuf(sink.rdbuf());
  ~QuietOctoMap() {
    std::cout.rdbuf(out);
    std::cerr.rdbuf(err);
  }
};

/// The first difference between two trees (structure, then log-odds bits), or "" when there is none.
std::string treeDifference(const octomap::OcTree& a, const octomap::OcTree& b) {
  if (a.getResolution() != b.getResolution()) return "resolution";
  if (a.size() != b.size()) return "size " + std::to_string(a.size()) + " against " + std::to_string(b.size());
  if ((a.getRoot() == nullptr) != (b.getRoot() == nullptr)) return "one root is missing";
  if (a.getRoot() == nullptr) return "";
  std::size_t visited = 0;
  std::string where;
  const auto same = [&](const auto& self, const octomap::OcTreeNode* x, const octomap::OcTreeNode* y,
                        const std::string& path) -> bool {
    ++visited;
    const float lx = x->getLogOdds(), ly = y->getLogOdds();
    if (std::memcmp(&lx, &ly, sizeof lx) != 0) {
      where = "log-odds at " + path + ": " + std::to_string(lx) + " against " + std::to_string(ly);
      return false;
    }
    for (unsigned i = 0; i < 8; ++i) {
      const bool hx = a.nodeChildExists(x, i), hy = b.nodeChildExists(y, i);
      if (hx != hy) {
        where = "child " + std::to_string(i) + " of " + path;
        return false;
      }
      if (hx && !self(self, a.getNodeChild(x, i), b.getNodeChild(y, i), path + std::to_string(i)))
        return false;
    }
    return true;
  };
  if (!same(same, a.getRoot(), b.getRoot(), "/")) return where;
  if (visited != a.size()) return "visited " + std::to_string(visited) + " nodes of " + std::to_string(a.size());
  return "";
}

std::unique_ptr<octomap::OcTree> octomapRead(const std::string& path, bool binary) {
  const QuietOctoMap quiet;
  if (binary) {
    auto t = std::make_unique<octomap::OcTree>(0.1);
    if (!t->readBinary(path)) return nullptr;
    return t;
  }
  std::unique_ptr<octomap::AbstractOcTree> a(octomap::AbstractOcTree::read(path));
  auto* t = dynamic_cast<octomap::OcTree*>(a.get());
  if (t == nullptr) return nullptr;
  a.release();
  return std::unique_ptr<octomap::OcTree>(t);
}

void checkFileAllThreads(const std::string& path, bool binary) {
  const auto reference = octomapRead(path, binary);
  REQUIRE(reference);
  for (const int threads : {1, 2, 4}) {
    INFO(path << " on " << threads << " threads");
    const auto map = vantage::OccupancyMap::load(path, threads);
    CHECK(treeDifference(map.tree(), *reference) == "");
  }
}

/// A random tree: voxels set with random log-odds, whole aligned cubes set to one value (pruned to
/// leaves above the voxel level), far from the origin and across it (where the 8 top octants split).
octomap::OcTree randomTree(std::uint64_t seed, std::size_t voxels) {
  std::mt19937_64 rng(seed);
  const double res = std::uniform_int_distribution<int>(0, 2)(rng) == 0 ? 0.05 : 0.2;
  octomap::OcTree tree(res);
  std::uniform_real_distribution<float> log_odds(-2.0f, 3.5f);
  const bool across = seed % 2 == 0;
  const double half = 0.5 * res * std::cbrt(static_cast<double>(voxels)) * 4.0;
  const double cx = across ? 0.0 : 40.0 * res, cy = across ? 0.0 : -25.0 * res;
  std::uniform_real_distribution<double> ux(cx - half, cx + half), uy(cy - half, cy + half), uz(-half, half);
  for (std::size_t k = 0; k < voxels; ++k) {
    const octomap::point3d p(static_cast<float>(ux(rng)), static_cast<float>(uy(rng)), static_cast<float>(uz(rng)));
    tree.setNodeValue(p, log_odds(rng), true);
  }
  std::uniform_int_distribution<int> level(1, 4);
  for (int c = 0; c < 40; ++c) {  // uniform cubes of 2^level voxels a side
    const int side = 1 << level(rng);
    octomap::OcTreeKey k0 = tree.coordToKey(ux(rng), uy(rng), uz(rng));
    for (auto& v : k0.k) v = static_cast<octomap::key_type>(v & ~(side - 1));
    const float value = std::uniform_int_distribution<int>(0, 1)(rng) ? tree.getClampingThresMaxLog()
                                                                      : tree.getClampingThresMinLog();
    for (int i = 0; i < side; ++i)
      for (int j = 0; j < side; ++j)
        for (int l = 0; l < side; ++l)
          tree.setNodeValue(octomap::OcTreeKey(static_cast<octomap::key_type>(k0[0] + i),
                                               static_cast<octomap::key_type>(k0[1] + j),
                                               static_cast<octomap::key_type>(k0[2] + l)),
                            value, true);
  }
  tree.updateInnerOccupancy();
  tree.prune();
  return tree;
}

}  // namespace

TEST_CASE("the parallel reader gives OctoMap's tree of every fixture map", "[determinism]") {
  checkFileAllThreads((vantage::test::dataDir() / "octree_bt" / "geb079.bt").string(), true);
  // The same map through .ot: log-odds kept as they were read.
  const auto dir = vantage::test::scratchDir("octree-reader-fixtures");
  const auto bt = vantage::OccupancyMap::load((vantage::test::dataDir() / "octree_bt" / "geb079.bt").string());
  bt.save((dir / "geb079.ot").string());
  checkFileAllThreads((dir / "geb079.ot").string(), false);
}

TEST_CASE("the parallel reader gives OctoMap's tree of random trees, .bt and .ot", "[property]") {
  const auto dir = vantage::test::scratchDir("octree-reader-random");
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    // Small trees read in one task, larger ones (about 1 MB of .ot) split near the root.
    const std::size_t voxels = seed % 3 == 0 ? 200 : 60000;
    octomap::OcTree tree = randomTree(seed, voxels);
    INFO("seed " << seed << ", " << tree.size() << " nodes");
    const std::string ot = (dir / ("r" + std::to_string(seed) + ".ot")).string();
    const std::string bt = (dir / ("r" + std::to_string(seed) + ".bt")).string();
    bool written = false;
    {
      const QuietOctoMap quiet;
      written = tree.write(ot) && tree.writeBinary(bt);  // writeBinary makes the tree maximum-likelihood
    }
    REQUIRE(written);  // writeBinary makes the tree maximum-likelihood first
    checkFileAllThreads(ot, false);
    checkFileAllThreads(bt, true);
  }
}

TEST_CASE("the parallel reader reads trees of no node and of one voxel", "[unit]") {
  const auto dir = vantage::test::scratchDir("octree-reader-tiny");
  octomap::OcTree empty(0.05), one(0.05);
  one.updateNode(octomap::point3d(0.01f, 0.01f, 0.01f), true);
  bool written = false;
  {
    const QuietOctoMap quiet;
    written = empty.write((dir / "empty.ot").string()) && empty.writeBinary((dir / "empty.bt").string()) &&
              one.write((dir / "one.ot").string()) && one.writeBinary((dir / "one.bt").string());
  }
  REQUIRE(written);
  for (const char* name : {"empty.ot", "empty.bt"}) {
    const auto map = vantage::OccupancyMap::load((dir / name).string(), 2);
    CHECK(map.tree().size() == 0);
    CHECK(map.empty());
  }
  checkFileAllThreads((dir / "one.ot").string(), false);
  checkFileAllThreads((dir / "one.bt").string(), true);
}

namespace {

/// Scores and scene statistics of a few views round the middle of `bounds`, from the tree and from
/// the file, for the grid kernel and the box kernel.
void checkScoresFromFile(const std::string& path, int threads, bool every_kernel_and_roi) {
  const vantage::OccupancyMap map = vantage::OccupancyMap::load(path, threads);
  const vantage::MapFile file = vantage::MapFile::open(path, threads);
  const auto bounds = map.knownBounds();
  REQUIRE(bounds);
  REQUIRE(file.knownBounds());
  CHECK(file.knownBounds()->min == bounds->min);  // exactly: OctoMap's calcMinMax arithmetic
  CHECK(file.knownBounds()->max == bounds->max);
  CHECK(file.leafCount() == map.leafCount());
  CHECK(file.resolution() == map.resolution());
  const Eigen::Vector3d c = bounds->center();
  std::vector<vantage::CandidateView> views;
  for (int i = 0; i < 6; ++i) {
    const double a = 1.1 * i;
    views.push_back({c + Eigen::Vector3d(1.5 * std::cos(a), 1.2 * std::sin(a), 0.1 * (i % 3)), 0.9 * a});
  }
  for (const auto kernel : {vantage::ScoreKernel::Grid, vantage::ScoreKernel::Boxes}) {
    if (kernel == vantage::ScoreKernel::Boxes && !every_kernel_and_roi) continue;
    // The whole map and an ROI whose faces cut the octree's cubes.
    for (const bool cut : {false, true}) {
      if (cut && !every_kernel_and_roi) continue;
      vantage::ScoreOptions o;
      o.kernel = kernel;
      o.threads = threads;
      o.rays.angular_step_deg = 6.0;
      if (cut)
        o.roi = vantage::Aabb{bounds->min + Eigen::Vector3d(0.33, 0.71, 0.18),
                              bounds->max - Eigen::Vector3d(1.07, 0.26, 0.41)};
      INFO(path << ", " << threads << " threads, kernel " << vantage::scoreKernelName(kernel)
                << (cut ? ", cut ROI" : ", whole map"));
      vantage::Scorer from_tree(o), from_file(o);
      from_tree.setMap(map);
      from_file.setMap(file);
      const auto a = from_tree.sceneStats(), b = from_file.sceneStats();
      CHECK(a.grid == b.grid);
      CHECK(a.leaves == b.leaves);
      CHECK(a.boxes == b.boxes);
      CHECK(a.bricks == b.bricks);
      CHECK(a.mixed_bricks == b.mixed_bricks);
      CHECK(a.classes == b.classes);
      CHECK(a.scene_bytes == b.scene_bytes);
      const auto sa = from_tree.score(views), sb = from_file.score(views);
      REQUIRE(sa.size() == sb.size());
      for (std::size_t i = 0; i < sa.size(); ++i) {
        CHECK(std::memcmp(&sa[i].gain, &sb[i].gain, sizeof(double)) == 0);
        CHECK(sa[i].voxels == sb[i].voxels);
      }
    }
  }
}

}  // namespace

namespace {

/// geb079 as .bt and .ot, and a random tree of each format, in `dir`.
std::vector<std::string> scoringFiles(const std::filesystem::path& dir) {
  const std::string geb = (vantage::test::dataDir() / "octree_bt" / "geb079.bt").string();
  vantage::OccupancyMap::load(geb).save((dir / "geb079.ot").string());
  octomap::OcTree random = randomTree(5, 60000);
  bool written = false;
  {
    const QuietOctoMap quiet;
    written = random.write((dir / "r5.ot").string()) && random.writeBinary((dir / "r5.bt").string());
  }
  REQUIRE(written);
  return {geb, (dir / "geb079.ot").string(), (dir / "r5.ot").string(), (dir / "r5.bt").string()};
}

}  // namespace

TEST_CASE("scoring from a map file gives the scores and scene of its tree: both kernels, cut ROIs", "[property]") {
  for (const auto& f : scoringFiles(vantage::test::scratchDir("octree-reader-scoring"))) checkScoresFromFile(f, 2, true);
}

TEST_CASE("scoring from a map file gives the scores and scene of its tree, for any thread count",
          "[determinism]") {
  const auto files = scoringFiles(vantage::test::scratchDir("octree-reader-scoring-threads"));
  for (const int threads : {1, 2})
    for (const std::size_t k : {std::size_t{0}, std::size_t{2}})  // geb079.bt, the random .ot
      checkScoresFromFile(files[k], threads, false);
}

TEST_CASE("a map file that is not an OctoMap file is refused as OccupancyMap::load refuses it", "[unit]") {
  const auto dir = vantage::test::scratchDir("octree-reader-bad");
  CHECK_THROWS_AS(vantage::MapFile::open((dir / "missing.bt").string()), vantage::FileError);
  vantage::test::writeFile(dir / "text.bt", "hello world\n");
  CHECK_THROWS_AS(vantage::MapFile::open((dir / "text.bt").string()), vantage::InputError);
  const std::string real = vantage::test::readFile(vantage::test::dataDir() / "octree_bt" / "geb079.bt");
  vantage::test::writeFile(dir / "truncated.bt", real.substr(0, real.size() / 3));
  CHECK_THROWS_AS(vantage::MapFile::open((dir / "truncated.bt").string()), vantage::InputError);
}
