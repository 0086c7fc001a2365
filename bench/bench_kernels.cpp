// Micro-benchmarks of the ground-floor kernels. The closed-form run integral (SPEC §2) is what lets
// a kernel integrate a homogeneous octree leaf in O(1); the baseline is the per-voxel product loop
// it replaces, measured in the same binary and run.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "vantage/kernels/entropy.hpp"
#include "vantage/kernels/ray_pattern.hpp"

namespace {

struct Run {
  double p;
  int k;
};

std::vector<Run> makeRuns(int n, int max_len) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> prob(0.12, 0.97);
  std::uniform_int_distribution<int> len(1, max_len);
  std::vector<Run> runs(static_cast<std::size_t>(n));
  for (auto& r : runs) r = {prob(rng), len(rng)};
  return runs;
}

double perVoxel(const std::vector<Run>& runs) {
  double total = 0.0;
  for (const auto& r : runs) {
    const double h = vantage::kernels::entropy(r.p);
    double v = 1.0;
    for (int i = 0; i < r.k; ++i) {
      total += v * h;
      v *= 1.0 - r.p;
    }
  }
  return total;
}

double closedForm(const std::vector<Run>& runs) {
  double total = 0.0;
  for (const auto& r : runs)
    total += vantage::kernels::integrateRun(1.0, r.p, vantage::kernels::entropy(r.p), r.k).gain;
  return total;
}

void checkEqual(double a, double b) {
  if (std::abs(a - b) > 1e-9 * std::abs(b)) {
    std::fprintf(stderr, "result check failed: %.17g vs %.17g\n", a, b);
    std::abort();
  }
}

void BM_RunIntegral_PerVoxel(benchmark::State& state) {
  const auto runs = makeRuns(4096, static_cast<int>(state.range(0)));
  checkEqual(perVoxel(runs), closedForm(runs));
  long voxels = 0;
  for (const auto& r : runs) voxels += r.k;
  for (auto _ : state) benchmark::DoNotOptimize(perVoxel(runs));
  state.counters["voxels/s"] =
      benchmark::Counter(static_cast<double>(voxels) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RunIntegral_PerVoxel)->ArgName("max_run")->Arg(4)->Arg(32)->Arg(256);

void BM_RunIntegral_ClosedForm(benchmark::State& state) {
  const auto runs = makeRuns(4096, static_cast<int>(state.range(0)));
  checkEqual(closedForm(runs), perVoxel(runs));
  long voxels = 0;
  for (const auto& r : runs) voxels += r.k;
  for (auto _ : state) benchmark::DoNotOptimize(closedForm(runs));
  state.counters["voxels/s"] =
      benchmark::Counter(static_cast<double>(voxels) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RunIntegral_ClosedForm)->ArgName("max_run")->Arg(4)->Arg(32)->Arg(256);

void BM_RayPattern_Default(benchmark::State& state) {
  if (vantage::kernels::RayPattern().size() != 39600) std::abort();
  for (auto _ : state) {
    vantage::kernels::RayPattern p;
    benchmark::DoNotOptimize(p.dx());
  }
  state.counters["rays/s"] = benchmark::Counter(39600.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RayPattern_Default);

}  // namespace

BENCHMARK_MAIN();
