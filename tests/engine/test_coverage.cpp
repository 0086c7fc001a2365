// Coverage c_p against known answers: the samples themselves (100 %), an independent sampling of
// the same mesh (~100 %), the cloud shifted off the surface by 10 cm (0 %), half the object (~50 %).
#include <catch2/catch.hpp>

#include "vantage/engine/coverage.hpp"
#include "vantage/kernels/error.hpp"

using vantage::CoverageEvaluator;
using vantage::PointCloud;
using vantage::TriangleMesh;

namespace {

/// A square plate [0, size]² at z = 0, split into n x n cells of two triangles.
TriangleMesh plate(float size, int n) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.push_back({size * i / n, size * j / n, 0.0f});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      m.triangles.push_back({a, a + 1, a + n + 2});
      m.triangles.push_back({a, a + n + 2, a + n + 1});
    }
  return m;
}

TriangleMesh unitBox() {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)});
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m.triangles.push_back({t[0], t[1], t[2]});
  return m;
}

}  // namespace

TEST_CASE("surface sampling has one point per 2 cm x 2 cm, on the surface, for any thread count",
          "[determinism]") {
  const TriangleMesh box = unitBox();
  const PointCloud a = vantage::sampleSurface(box, 0.02, 7, 1);
  const PointCloud b = vantage::sampleSurface(box, 0.02, 7, 2);
  CHECK(a == b);
  CHECK(static_cast<double>(a.size()) == Approx(6.0 / 0.0004).epsilon(0.01));
  std::size_t off = 0;
  for (const auto& p : a) {
    const float d = std::min({p.x(), 1 - p.x(), p.y(), 1 - p.y(), p.z(), 1 - p.z()});
    off += std::abs(d) > 1e-6f;
  }
  CHECK(off == 0);
  CHECK(vantage::sampleSurface(box, 0.02, 8, 2) != a);  // the seed matters
}

TEST_CASE("coverage known answers: itself 100 %, shifted 10 cm 0 %, half about 50 %", "[unit]") {
  const TriangleMesh box = unitBox();
  const CoverageEvaluator eval(box);
  CHECK(eval.groundTruthCount() > 14000);
  CHECK(eval.coverage(eval.groundTruth()) == 1.0);
  vantage::CoverageOptions other;
  other.seed = 99;  // an independent sampling of the same surface at the same density
  CHECK(eval.coverage(vantage::sampleSurface(box, 0.02, other.seed)) > 0.999);

  const TriangleMesh flat = plate(2.0f, 8);
  const CoverageEvaluator on_plate(flat);
  PointCloud shifted = on_plate.groundTruth();
  for (auto& p : shifted) p.z() += 0.10f;
  CHECK(on_plate.coverage(shifted) == 0.0);
  for (auto& p : shifted) p.z() -= 0.06f;  // 4 cm off: within 4.3 cm
  CHECK(on_plate.coverage(shifted) == 1.0);

  PointCloud half;
  for (const auto& p : on_plate.groundTruth())
    if (p.x() < 1.0f) half.push_back(p);
  // half the plate, plus the 4.3 cm band beyond the cut that its points still reach
  CHECK(on_plate.coverage(half) == Approx(0.5 + 0.043 / 2.0).margin(0.01));
  CHECK(on_plate.coverage({}) == 0.0);
}

TEST_CASE("incremental coverage accumulates sweeps and equals the one-off value", "[unit]") {
  const TriangleMesh flat = plate(2.0f, 4);
  CoverageEvaluator eval(flat);
  PointCloud left, right;
  for (const auto& p : eval.groundTruth()) (p.x() < 0.7f ? left : right).push_back(p);
  eval.addPoints(left);
  const double first = eval.coverage();
  CHECK(first == eval.coverage(left));
  CHECK(first < 0.5);
  eval.addPoints(left);  // the same sweep again adds nothing
  CHECK(eval.coverage() == first);
  eval.addPoints(right);
  CHECK(eval.coverage() == 1.0);
  CHECK(eval.observedCount() == eval.groundTruthCount());
  eval.reset();
  CHECK(eval.coverage() == 0.0);
  CHECK_THROWS_AS(CoverageEvaluator(TriangleMesh{}), vantage::InputError);
}
