// Coverage c_p against known answers: the samples themselves (100 %), an independent sampling of
// the same mesh (~100 %), the cloud shifted off the surface by 10 cm (0 %), half the object (~50 %).
#include <catch2/catch.hpp>
#include <Eigen/Geometry>

#include <string>
#include <vector>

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

TEST_CASE("coverage by facing: a cloud on one face of a box observes that face and no other", "[unit]") {
  const TriangleMesh box = unitBox();  // outward normals
  std::vector<std::uint32_t> tri;
  const PointCloud with = vantage::sampleSurface(box, 0.02, 5, 2, &tri);
  CHECK(with == vantage::sampleSurface(box, 0.02, 5, 1));  // the same samples with or without indices
  REQUIRE(tri.size() == with.size());
  for (std::size_t i = 0; i < with.size(); i += 97) {  // each sample lies on its own triangle's plane
    const auto& t = box.triangles[tri[i]];
    const Eigen::Vector3f a = box.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3f n =
        (box.vertices[static_cast<std::size_t>(t[1])] - a).cross(box.vertices[static_cast<std::size_t>(t[2])] - a);
    CHECK(std::abs(n.normalized().dot(with[i] - a)) < 1e-5f);
  }

  CoverageEvaluator eval(box);
  for (std::size_t i = 0; i < eval.groundTruthCount(); ++i) {
    const auto& p = eval.groundTruth()[i];
    // A sample well inside a face faces out of the box along that face's axis.
    if (p.x() > 0.999f && p.y() > 0.1f && p.y() < 0.9f && p.z() > 0.1f && p.z() < 0.9f)
      CHECK(eval.facing(i) == vantage::Facing::kPosX);
    if (p.z() < 0.001f && p.x() > 0.1f && p.x() < 0.9f && p.y() > 0.1f && p.y() < 0.9f)
      CHECK(eval.facing(i) == vantage::Facing::kNegZ);
  }
  PointCloud face;  // points on the +x face only, inset from its edges by more than the radius
  for (float y = 0.05f; y <= 0.95f; y += 0.02f)
    for (float z = 0.05f; z <= 0.95f; z += 0.02f) face.push_back({1.0f, y, z});
  eval.addPoints(face);
  const auto by = eval.coverageByFacing();
  std::size_t gt = 0, seen = 0;
  for (std::size_t k = 0; k < vantage::kFacings; ++k) {
    INFO(vantage::facingName(static_cast<vantage::Facing>(k)));
    gt += by[k].ground_truth;
    seen += by[k].observed;
    CHECK(static_cast<double>(by[k].ground_truth) == Approx(1.0 / 0.0004).epsilon(0.03));  // 1 m² each
    if (k == static_cast<std::size_t>(vantage::Facing::kPosX)) {
      CHECK(static_cast<double>(by[k].observed) / static_cast<double>(by[k].ground_truth) ==
            Approx((0.9 + 2 * 0.043) * (0.9 + 2 * 0.043)).margin(0.02));
    } else {
      CHECK(by[k].observed == 0);
    }
  }
  CHECK(gt == eval.groundTruthCount());
  CHECK(seen == eval.observedCount());
  CHECK(std::string(vantage::facingName(vantage::Facing::kNegY)) == "-y");

  // What was missed is every sample the cloud does not observe, and only those.
  const PointCloud missed = eval.unobserved();
  CHECK(missed.size() == eval.groundTruthCount() - eval.observedCount());
  std::size_t k = 0;
  for (std::size_t i = 0; i < eval.groundTruthCount(); ++i)
    if (!eval.observed(i)) {
      REQUIRE(k < missed.size());
      CHECK(missed[k++] == eval.groundTruth()[i]);
    }
  CHECK(eval.coverage(missed) < 1.0);
  CHECK_THROWS_AS(eval.observed(eval.groundTruthCount()), vantage::InputError);
  CHECK_THROWS_AS(eval.facing(eval.groundTruthCount()), vantage::InputError);
}
