// Coverage c_p: uniform surface sampling and radius matching with a nanoflann k-d tree.
#include "vantage/engine/coverage.hpp"

#include <tbb/blocked_range.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <nanoflann.hpp>
#include <random>
#include <string>
#include <vector>

#include "vantage/engine/parallel.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/kernels/tbb_parallel.hpp"

namespace vantage {
namespace {

constexpr std::size_t kGrain = 2048;  // fixed chunking: results never depend on it

/// splitmix64: decorrelates the per-triangle seeds (OMPL-style one stream per task index).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

struct CloudAdaptor {
  const PointCloud* pts;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts->size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t d) const {
    return (*pts)[i][static_cast<int>(d)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>, CloudAdaptor, 3>;

/// nanoflann result callback that marks every sample within the radius and keeps searching.
struct MarkWithin {
  float radius2;
  std::atomic<std::uint8_t>* observed;
  std::size_t found = 0;
  [[nodiscard]] bool full() const { return true; }
  [[nodiscard]] float worstDist() const { return radius2; }
  bool addPoint(float dist, std::uint32_t index) {
    if (dist <= radius2) {
      observed[index].store(1, std::memory_order_relaxed);  // idempotent: the result is a set union
      ++found;
    }
    return true;
  }
  [[nodiscard]] std::size_t size() const { return found; }
};

Eigen::Vector3d vertex(const TriangleMesh& m, int i) {
  return m.vertices[static_cast<std::size_t>(i)].cast<double>();
}

}  // namespace

PointCloud sampleSurface(const TriangleMesh& mesh, double spacing, std::uint64_t seed, int threads,
                         std::vector<std::uint32_t>* triangles) {
  if (!std::isfinite(spacing) || spacing <= 0)
    throw InputError("surface sampling spacing must be a positive number of metres");
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= mesh.vertices.size())
        throw InputError("mesh triangle refers to vertex " + std::to_string(t[k]) + " of " +
                         std::to_string(mesh.vertices.size()));
  const double per_area = 1.0 / (spacing * spacing);
  const std::size_t n_tri = mesh.triangles.size();
  std::vector<std::size_t> offset(n_tri + 1, 0);
  ThreadArena arena(threads);
  PointCloud out;
  arena.execute([&] {
    // counts: floor(A / s²) plus one with probability frac(A / s²), from the triangle's own stream
    par::parallel_for(
        tbb::blocked_range<std::size_t>(0, n_tri, kGrain), [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t t = r.begin(); t < r.end(); ++t) {
            const auto& tri = mesh.triangles[t];
            const Eigen::Vector3d a = vertex(mesh, tri[0]), b = vertex(mesh, tri[1]),
                                  c = vertex(mesh, tri[2]);
            const double expected = 0.5 * (b - a).cross(c - a).norm() * per_area;
            std::mt19937_64 rng(mix(seed ^ mix(t)));
            const double whole = std::floor(expected);
            offset[t + 1] = static_cast<std::size_t>(whole) +
                            (std::uniform_real_distribution<double>(0, 1)(rng) < expected - whole ? 1 : 0);
          }
        });
    for (std::size_t t = 0; t < n_tri; ++t) offset[t + 1] += offset[t];
    out.resize(offset[n_tri]);
    par::parallel_for(tbb::blocked_range<std::size_t>(0, n_tri, kGrain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t t = r.begin(); t < r.end(); ++t) {
                          const auto& tri = mesh.triangles[t];
                          const Eigen::Vector3d a = vertex(mesh, tri[0]), b = vertex(mesh, tri[1]),
                                                c = vertex(mesh, tri[2]);
                          std::mt19937_64 rng(mix(seed ^ mix(t)));
                          std::uniform_real_distribution<double> u(0, 1);
                          (void)u(rng);  // the draw that decided the count
                          for (std::size_t i = offset[t]; i < offset[t + 1]; ++i) {
                            const double r1 = std::sqrt(u(rng)), r2 = u(rng);  // uniform over the triangle
                            out[i] = ((1 - r1) * a + r1 * (1 - r2) * b + r1 * r2 * c).cast<float>();
                          }
                        }
                      });
  });
  if (triangles) {
    triangles->resize(out.size());
    for (std::size_t t = 0; t < n_tri; ++t)
      std::fill(triangles->begin() + static_cast<std::ptrdiff_t>(offset[t]),
                triangles->begin() + static_cast<std::ptrdiff_t>(offset[t + 1]), static_cast<std::uint32_t>(t));
  }
  return out;
}

const char* facingName(Facing f) noexcept {
  static constexpr const char* kNames[kFacings] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  return kNames[static_cast<std::size_t>(f)];
}

struct CoverageEvaluator::Impl {
  CoverageOptions options;
  PointCloud samples;
  CloudAdaptor adaptor{&samples};
  std::unique_ptr<KdTree> tree;
  std::vector<std::atomic<std::uint8_t>> observed;
  std::vector<Facing> facing;  // per sample

  /// Marks into marks the samples within the radius of any cloud point.
  void mark(const PointCloud& cloud, std::atomic<std::uint8_t>* marks) const {
    for (const auto& p : cloud)
      if (!p.allFinite()) throw InputError("coverage: the cloud contains a non-finite point");
    const float r2 = static_cast<float>(options.radius * options.radius);
    ThreadArena arena(options.threads);
    arena.execute([&] {
      par::parallel_for(tbb::blocked_range<std::size_t>(0, cloud.size(), kGrain),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i < r.end(); ++i) {
                            MarkWithin cb{r2, marks};
                            tree->findNeighbors(cb, cloud[i].data(),
                                                nanoflann::SearchParams(32, 0.0f, false));
                          }
                        });
    });
  }
};

CoverageEvaluator::CoverageEvaluator(const TriangleMesh& object, const CoverageOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (object.empty()) throw InputError("coverage: the object mesh has no triangles");
  if (!std::isfinite(options.radius) || options.radius <= 0)
    throw InputError("coverage: radius must be a positive number of metres");
  impl_->options = options;
  std::vector<std::uint32_t> triangle;
  impl_->samples = sampleSurface(object, options.sample_spacing, options.seed, options.threads, &triangle);
  if (impl_->samples.empty()) throw InputError("coverage: the object mesh has no area to sample");
  std::vector<Facing> per_triangle(object.triangles.size());
  for (std::size_t t = 0; t < object.triangles.size(); ++t) {
    const auto& tri = object.triangles[t];
    const Eigen::Vector3d a = vertex(object, tri[0]);
    const Eigen::Vector3d n = (vertex(object, tri[1]) - a).cross(vertex(object, tri[2]) - a);
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(n[k]) > std::abs(n[axis])) axis = k;
    per_triangle[t] = static_cast<Facing>(2 * axis + (n[axis] < 0.0 ? 1 : 0));
  }
  impl_->facing.resize(triangle.size());
  for (std::size_t i = 0; i < triangle.size(); ++i) impl_->facing[i] = per_triangle[triangle[i]];
  impl_->adaptor.pts = &impl_->samples;
  impl_->tree = std::make_unique<KdTree>(3, impl_->adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  impl_->tree->buildIndex();
  impl_->observed = std::vector<std::atomic<std::uint8_t>>(impl_->samples.size());
}

CoverageEvaluator::~CoverageEvaluator() = default;
CoverageEvaluator::CoverageEvaluator(CoverageEvaluator&&) noexcept = default;
CoverageEvaluator& CoverageEvaluator::operator=(CoverageEvaluator&&) noexcept = default;

double CoverageEvaluator::coverage(const PointCloud& cloud) const {
  std::vector<std::atomic<std::uint8_t>> marks(impl_->samples.size());
  impl_->mark(cloud, marks.data());
  std::size_t n = 0;
  for (const auto& m : marks) n += m.load(std::memory_order_relaxed);
  return static_cast<double>(n) / static_cast<double>(impl_->samples.size());
}

void CoverageEvaluator::addPoints(const PointCloud& cloud) {
  impl_->mark(cloud, impl_->observed.data());
}

std::size_t CoverageEvaluator::observedCount() const {
  std::size_t n = 0;
  for (const auto& m : impl_->observed) n += m.load(std::memory_order_relaxed);
  return n;
}

double CoverageEvaluator::coverage() const {
  return static_cast<double>(observedCount()) / static_cast<double>(impl_->samples.size());
}

std::size_t CoverageEvaluator::groundTruthCount() const {
  return impl_->samples.size();
}
const PointCloud& CoverageEvaluator::groundTruth() const {
  return impl_->samples;
}

bool CoverageEvaluator::observed(std::size_t i) const {
  if (i >= impl_->samples.size()) throw InputError("coverage: no ground-truth sample " + std::to_string(i));
  return impl_->observed[i].load(std::memory_order_relaxed) != 0;
}

PointCloud CoverageEvaluator::unobserved() const {
  PointCloud out;
  for (std::size_t i = 0; i < impl_->samples.size(); ++i)
    if (impl_->observed[i].load(std::memory_order_relaxed) == 0) out.push_back(impl_->samples[i]);
  return out;
}

Facing CoverageEvaluator::facing(std::size_t i) const {
  if (i >= impl_->samples.size()) throw InputError("coverage: no ground-truth sample " + std::to_string(i));
  return impl_->facing[i];
}

std::array<FacingCoverage, kFacings> CoverageEvaluator::coverageByFacing() const {
  std::array<FacingCoverage, kFacings> out{};
  for (std::size_t i = 0; i < impl_->samples.size(); ++i) {
    auto& f = out[static_cast<std::size_t>(impl_->facing[i])];
    ++f.ground_truth;
    f.observed += impl_->observed[i].load(std::memory_order_relaxed);
  }
  return out;
}

void CoverageEvaluator::reset() {
  for (auto& m : impl_->observed) m.store(0, std::memory_order_relaxed);
}

}  // namespace vantage
