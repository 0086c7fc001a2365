// Map insertion: Vantage's insertSweep against OctoMap's own OcTree::insertPointCloud, in the same
// binary and run, on a single VLP-16 revolution (16 x 1800 = 28 800 rays) in a synthetic yard and on
// the two real scans of tests/data. Before timing, each case checks that both trees are identical
// (node count and the .ot bytes).
//
// Map files: OccupancyMap::load (the file checked, then read on 1 or 2 threads) against OctoMap's
// readBinary / AbstractOcTree::read, on tests/data's geb079.bt and the same map written as .ot, and
// on every file named in VANTAGE_BENCH_MAPS (colon-separated; bench/map_load.sh makes the site maps).
// Before timing, each file is read both ways and the trees' .ot bytes compared. Then what `vantage
// score` waits for before it casts a ray: OctoMap's reader and the grid kernel's bricks poured from
// the tree, against MapFile::open and the bricks poured from the file's bytes.
#include <benchmark/benchmark.h>

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <vector>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>

#include "support/synthetic_sweep.hpp"
#include "vantage/engine/map_builder.hpp"
#include "vantage/engine/map_file.hpp"
#include "vantage/engine/occupancy_map.hpp"
#include "vantage/engine/scorer.hpp"
#include "vantage/io/point_cloud_io.hpp"

namespace {

struct Case {
  vantage::Sweep sweep;
  double resolution = 0.05;
};

/// A yard: ground, a 30 m x 24 m x 7 m enclosure, a few round obstacles; one revolution from 0.7 m.
Case yardRevolution() {
  vantage::test::SyntheticWorld w;
  w.has_ground = true;
  w.room = {{-12.0, -10.0, -1.0}, {18.0, 14.0, 6.0}};
  w.spheres = {
      {{4.0, 2.0, 1.0}, 1.0}, {{-6.0, 5.0, 0.5}, 1.5}, {{10.0, -6.0, 2.0}, 2.0}, {{-3.0, -4.0, 0.3}, 0.6}};
  Case c;
  c.sweep = vantage::test::syntheticSweep(w, {0.2, 0.1, 0.7}, 1800, 1, 0.0, 0.03, 42);
  return c;
}

Case realScan(const std::string& file, const Eigen::Vector3d& origin) {
  Case c;
  c.sweep.origin = origin;
  c.sweep.points = vantage::io::readPointCloud(std::string(VANTAGE_BENCH_DATA_DIR) + "/" + file);
  return c;
}

const Case& getCase(int id) {
  static std::map<int, Case> cases;
  auto it = cases.find(id);
  if (it != cases.end()) return it->second;
  switch (id) {
    case 0:
      return cases[0] = yardRevolution();
    case 1:
      return cases[1] = realScan("lidar_octomap_scan/scan.dat.bz2", {0.0, 0.0, 0.0});
    default:
      return cases[2] = realScan("lidar_hdl32/251370668.pcd", {0.0, 0.0, 0.0});
  }
}

const char* caseName(int id) {
  return id == 0 ? "yard_28800" : id == 1 ? "octomap_scan" : "hdl32";
}

octomap::Pointcloud toOctomap(const vantage::PointCloud& pts) {
  octomap::Pointcloud pc;
  pc.reserve(pts.size());
  for (const auto& p : pts) pc.push_back(p.x(), p.y(), p.z());
  return pc;
}

octomap::point3d originOf(const vantage::Sweep& s) {
  return {static_cast<float>(s.origin.x()), static_cast<float>(s.origin.y()),
          static_cast<float>(s.origin.z())};
}

std::string otBytes(const vantage::OccupancyMap& m) {
  std::stringstream s;
  m.tree().write(s);
  return s.str();
}

/// Result check before timing: the fast tree is OctoMap's tree, byte for byte.
void checkIdentical(int id) {
  static std::map<int, bool> done;
  if (done[id]) return;
  const Case& c = getCase(id);
  vantage::OccupancyMap fast(c.resolution), ref(c.resolution);
  vantage::insertSweep(fast, c.sweep, {});
  ref.tree().insertPointCloud(toOctomap(c.sweep.points), originOf(c.sweep));
  if (fast.tree().size() != ref.tree().size() || otBytes(fast) != otBytes(ref)) {
    std::fprintf(stderr, "result check failed for %s: trees differ\n", caseName(id));
    std::abort();
  }
  done[id] = true;
}

void BM_OctoMap_InsertPointCloud(benchmark::State& state) {
  const int id = static_cast<int>(state.range(0));
  checkIdentical(id);
  const Case& c = getCase(id);
  const octomap::Pointcloud pc = toOctomap(c.sweep.points);
  for (auto _ : state) {
    auto* tree = new octomap::OcTree(c.resolution);
    tree->insertPointCloud(pc, originOf(c.sweep));
    benchmark::DoNotOptimize(tree->size());
    state.PauseTiming();
    delete tree;  // freeing millions of nodes is not part of the insertion
    state.ResumeTiming();
  }
  state.SetLabel(caseName(id));
  state.counters["rays/s"] = benchmark::Counter(
      static_cast<double>(c.sweep.points.size()) * state.iterations(), benchmark::Counter::kIsRate);
}

void BM_Vantage_InsertSweep(benchmark::State& state) {
  const int id = static_cast<int>(state.range(0));
  checkIdentical(id);
  const Case& c = getCase(id);
  vantage::InsertOptions o;
  o.threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    auto* map = new vantage::OccupancyMap(c.resolution);
    vantage::insertSweep(*map, c.sweep, o);
    benchmark::DoNotOptimize(map->tree().size());
    state.PauseTiming();
    delete map;
    state.ResumeTiming();
  }
  state.SetLabel(caseName(id));
  state.counters["rays/s"] = benchmark::Counter(
      static_cast<double>(c.sweep.points.size()) * state.iterations(), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_OctoMap_InsertPointCloud)
    ->ArgName("scan")
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Vantage_InsertSweep)
    ->ArgNames({"scan", "threads"})
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// OctoMap's own reader of a .bt or .ot file (the format by the first line, as OccupancyMap::load).
std::unique_ptr<octomap::OcTree> octomapRead(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string first;
  std::getline(in, first);
  in.close();
  std::stringstream quiet;  // OctoMap reports progress on std::cout and std::cerr
  auto* out = std::cout.rdbuf(quiet.rdbuf());
  auto* err = std::cerr.rdbuf(quiet.rdbuf());
  std::unique_ptr<octomap::OcTree> tree;
  if (first.rfind("# Octomap OcTree binary file", 0) == 0) {
    tree = std::make_unique<octomap::OcTree>(0.1);
    if (!tree->readBinary(path)) tree.reset();
  } else {
    std::unique_ptr<octomap::AbstractOcTree> a(octomap::AbstractOcTree::read(path));
    if (auto* t = dynamic_cast<octomap::OcTree*>(a.get())) {
      a.release();
      tree.reset(t);
    }
  }
  std::cout.rdbuf(out);
  std::cerr.rdbuf(err);
  if (!tree) throw std::runtime_error("OctoMap cannot read '" + path + "'");
  return tree;
}

std::string otBytes(const octomap::OcTree& tree) {
  std::ostringstream s;
  tree.write(s);
  return s.str();
}

void BM_OctoMap_ReadMap(benchmark::State& state, const std::string& path) {
  std::size_t nodes = 0;
  for (auto _ : state) {
    const auto tree = octomapRead(path);
    nodes = tree->size();
    benchmark::DoNotOptimize(nodes);
  }
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
}

/// What `vantage score` waited for before the parallel reader: OctoMap's reader, then the grid
/// kernel's bricks poured from the tree (Scorer::setMap, the ROI the map's known bounds).
void BM_OctoMapRead_GridBuild(benchmark::State& state, const std::string& path) {
  vantage::ScoreOptions o;
  o.threads = static_cast<int>(state.range(0));
  std::size_t bricks = 0;
  for (auto _ : state) {
    auto tree = octomapRead(path);
    vantage::OccupancyMap map(tree->getResolution());
    map.tree().swapContent(*tree);  // the tree OctoMap read, in a map
    vantage::Scorer scorer(o);
    scorer.setMap(map);
    bricks = scorer.sceneStats().bricks;
    benchmark::DoNotOptimize(bricks);
  }
  state.counters["bricks"] = static_cast<double>(bricks);
}

/// What it waits for now: the file indexed (MapFile::open) and the bricks poured from its bytes.
void BM_MapFile_GridBuild(benchmark::State& state, const std::string& path) {
  vantage::ScoreOptions o;
  o.threads = static_cast<int>(state.range(0));
  std::size_t bricks = 0;
  for (auto _ : state) {
    const auto file = vantage::MapFile::open(path, o.threads);
    vantage::Scorer scorer(o);
    scorer.setMap(file);
    bricks = scorer.sceneStats().bricks;
    benchmark::DoNotOptimize(bricks);
  }
  state.counters["bricks"] = static_cast<double>(bricks);
}

void BM_Vantage_LoadMap(benchmark::State& state, const std::string& path) {
  const int threads = static_cast<int>(state.range(0));
  std::size_t nodes = 0;
  for (auto _ : state) {
    const auto map = vantage::OccupancyMap::load(path, threads);
    nodes = map.tree().size();
    benchmark::DoNotOptimize(nodes);
  }
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
}

/// The map files to read: geb079.bt, its .ot (written next to the system's temporary files), and
/// VANTAGE_BENCH_MAPS. Each is checked: both readers give the same .ot bytes.
std::vector<std::string> mapFiles() {
  const std::string geb = std::string(VANTAGE_BENCH_DATA_DIR) + "/octree_bt/geb079.bt";
  const std::string geb_ot = (std::filesystem::temp_directory_path() / "vantage_bench_geb079.ot").string();
  vantage::OccupancyMap::load(geb).save(geb_ot);
  std::vector<std::string> files = {geb, geb_ot};
  if (const char* extra = std::getenv("VANTAGE_BENCH_MAPS"); extra != nullptr) {
    std::stringstream list(extra);
    for (std::string f; std::getline(list, f, ':');)
      if (!f.empty()) files.push_back(f);
  }
  for (const auto& f : files)
    if (otBytes(vantage::OccupancyMap::load(f).tree()) != otBytes(*octomapRead(f)))
      throw std::runtime_error("the two readers give different trees of '" + f + "'");
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  try {
    for (const auto& f : mapFiles()) {
      const std::string name = std::filesystem::path(f).filename().string();
      benchmark::RegisterBenchmark(("BM_OctoMap_ReadMap/" + name).c_str(), BM_OctoMap_ReadMap, f)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark(("BM_Vantage_LoadMap/" + name).c_str(), BM_Vantage_LoadMap, f)
          ->ArgName("threads")
          ->Arg(1)
          ->Arg(2)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      for (auto* run : {benchmark::RegisterBenchmark(("BM_OctoMapRead_GridBuild/" + name).c_str(),
                                                     BM_OctoMapRead_GridBuild, f),
                        benchmark::RegisterBenchmark(("BM_MapFile_GridBuild/" + name).c_str(),
                                                     BM_MapFile_GridBuild, f)})
        run->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_mapping: " << e.what() << "\n";
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
