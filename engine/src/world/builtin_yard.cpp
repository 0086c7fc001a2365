// The built-in `yard`: a plant-sized site, 99 × 64 m in plan with structures up to 40 m high, for the
// scale benchmarks (bench/yard.sh) and for embedders who need a map larger than one building. A pure
// function of the constants below: the same triangles on every call.
//
// Layout (x east, y north; the object's box is [-49.5, 49.5] × [-31.5, 32.5]). Three lanes cross
// the site and are free of everything but the ground up to 4 m above it: the spine |y| <= 2.5 under
// the main pipe rack, and two cross lanes |x ± 17| <= 2.5 (pipes cross them only overhead, on the
// rack and on a pipe bridge). Between them six blocks:
//   north-west  a tank farm: four storage tanks 12 m across, 14 m high, a pipe manifold on sleepers;
//   north       the process area: columns of 40 and 32 m, vertical vessels, a horizontal drum on
//               saddles, a three-level steel frame with two vessels in it;
//   north-east  six tanks 8 m across, 10 m high, and their manifold;
//   south-west  two water towers and an office (House 1), cars and an SUV parked between them;
//   south       two sheds with roller doors, SUVs and a car in the yard between them;
//   south-east  a workshop shed, a control room (House 1), a helicopter on its pad, a 38 m flare stack.
// The ground is a smooth relief (0–1.2 m, slopes of a few degrees) fading to the plane z = 0 at 80 ×
// 65 m from the centre; every structure stands on a concrete footing from below the lowest ground of
// its footprint to 0.15 m above the highest, so no face of the object lies under the ground.
//
// The object (coverage target) is the plant as a viewer on the ground can see it: the shells of tanks,
// columns and vessels, the steel, the pipes, the shed walls and gables, the placed water towers and
// houses. The surroundings are the roofs (tank and vessel tops, shed roofs: above the LiDAR's view from
// anywhere on the ground, as the hall's roofs), the concrete footings and sleepers, and the vehicles.
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include "procedural_mesh.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/io/scene_file.hpp"

namespace vantage::detail {
namespace {

using V = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

// ---- the ground ---------------------------------------------------------------------------------

constexpr double kHalfX = 80.0, kHalfY = 65.0;  // terrain extent; the plane z = 0 beyond
constexpr int kNx = 160, kNy = 130;             // 1 m cells
constexpr double kCell = 2.0 * kHalfX / kNx;
constexpr double kRelief = 1.2;  // m, the relief's range
constexpr double kFade = 20.0;   // m from the terrain's border over which the relief fades to 0

double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

/// The relief, in [0, kRelief]: two long waves (47–67 m), faded to 0 at the terrain's border.
double relief(double x, double y) {
  const double g = 0.5 + 0.25 * std::sin(2.0 * kPi * x / 53.0 + 0.7) * std::cos(2.0 * kPi * y / 41.0 - 0.4) +
                   0.25 * std::sin(2.0 * kPi * (0.6 * x + 0.8 * y) / 67.0 + 1.9);
  const double edge = std::min(kHalfX - std::abs(x), kHalfY - std::abs(y));
  return kRelief * g * smoothstep(edge / kFade);
}

/// The terrain mesh (a grid of 1 m cells, each split along its (i, j)–(i+1, j+1) diagonal) and the
/// height of that mesh anywhere on it.
class Ground {
 public:
  Ground() : z_(static_cast<std::size_t>((kNx + 1) * (kNy + 1))) {
    for (int j = 0; j <= kNy; ++j)
      for (int i = 0; i <= kNx; ++i) z_[index(i, j)] = static_cast<float>(relief(xAt(i), yAt(j)));
  }

  [[nodiscard]] TriangleMesh mesh() const {
    TriangleMesh m;
    for (int j = 0; j <= kNy; ++j)
      for (int i = 0; i <= kNx; ++i)
        m.vertices.emplace_back(static_cast<float>(xAt(i)), static_cast<float>(yAt(j)), z_[index(i, j)]);
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        const int a = static_cast<int>(index(i, j)), b = a + 1, d = static_cast<int>(index(i, j + 1)),
                  c = d + 1;
        m.triangles.emplace_back(a, b, c);
        m.triangles.emplace_back(a, c, d);
      }
    return m;
  }

  /// Height of the mesh at (x, y), which must lie on it.
  [[nodiscard]] double height(double x, double y) const {
    const double fx = (x + kHalfX) / kCell, fy = (y + kHalfY) / kCell;
    const int i = std::clamp(static_cast<int>(std::floor(fx)), 0, kNx - 1);
    const int j = std::clamp(static_cast<int>(std::floor(fy)), 0, kNy - 1);
    const double u = fx - i, v = fy - j;
    const double za = z_[index(i, j)], zb = z_[index(i + 1, j)], zc = z_[index(i + 1, j + 1)],
                 zd = z_[index(i, j + 1)];
    return u >= v ? za + u * (zb - za) + v * (zc - zb) : za + u * (zc - zd) + v * (zd - za);
  }

  /// Lowest and highest ground over the rectangle, sampled every 0.25 m and at its edges (the mesh's
  /// slopes stay below 0.2, so the samples are within 3 cm of the true extremes).
  [[nodiscard]] std::pair<double, double> range(const Rect& r) const {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const int nx = static_cast<int>(std::ceil((r.x1 - r.x0) / 0.25)), ny = static_cast<int>(std::ceil((r.y1 - r.y0) / 0.25));
    for (int b = 0; b <= ny; ++b)
      for (int a = 0; a <= nx; ++a) {
        const double z = height(r.x0 + (r.x1 - r.x0) * a / nx, r.y0 + (r.y1 - r.y0) * b / ny);
        lo = std::min(lo, z);
        hi = std::max(hi, z);
      }
    return {lo, hi};
  }

 private:
  static double xAt(int i) { return -kHalfX + kCell * i; }
  static double yAt(int j) { return -kHalfY + kCell * j; }
  static std::size_t index(int i, int j) { return static_cast<std::size_t>(j * (kNx + 1) + i); }
  std::vector<float> z_;
};

// ---- structures ---------------------------------------------------------------------------------

constexpr unsigned kStanding = kBoxAll & ~kBoxBottom;  // a box standing on something

struct Site {
  const Ground& ground;
  TriangleMesh object, roofs, footings, vehicles;

  /// A concrete footing under r grown by `apron`, from 0.15 m below its lowest ground to 0.15 m above
  /// its highest; returns its top, where the structure stands.
  double footing(const Rect& r, double apron = 0.3) {
    const Rect f{r.x0 - apron, r.y0 - apron, r.x1 + apron, r.y1 + apron};
    const auto [lo, hi] = ground.range(f);
    const double top = hi + 0.15;
    addBoxFaces(footings, {f.x0, f.y0, lo - 0.15}, {f.x1, f.y1, top}, kStanding);
    return top;
  }

  /// A round footing (a ring wall) of radius r + 0.3 about (x, y); returns its top.
  double ringFooting(double x, double y, double r) {
    const double R = r + 0.3;
    const auto [lo, hi] = ground.range({x - R, y - R, x + R, y + R});
    const double top = hi + 0.15;
    addCylinder(footings, {x, y, lo - 0.15}, {x, y, top}, R, 48, false, true);
    return top;
  }

  /// The top of a vertical shell as a roof: a disc facing up.
  void cap(double x, double y, double z, double r, int n) {
    Ring top;
    for (int i = 0; i < n; ++i) {
      const double t = 2.0 * kPi * i / n;
      top.emplace_back(x + r * std::cos(t), y + r * std::sin(t), z);
    }
    addPolygon(roofs, top);
  }

  /// A vertical tank or vessel of radius r and height h on its ring footing, with a caged ladder on
  /// the side at bearing `ladder` (radians from +x) when it is taller than 6 m; returns its base.
  double tank(double x, double y, double r, double h, double ladder) {
    const int n = r >= 3.0 ? 64 : 32;
    const double base = ringFooting(x, y, r);
    addCylinder(object, {x, y, base}, {x, y, base + h}, r, n, false, false);
    cap(x, y, base + h, r, n);
    if (h > 6.0) {
      // Rails 0.25 m off the shell, 0.5 m apart, from 2.5 m up to 1 m above the top, and the cage: a bar
      // across them 0.45 m off the shell every 2 m.
      const V out(std::cos(ladder), std::sin(ladder), 0.0), side(-out.y(), out.x(), 0.0);
      for (double s : {-0.25, 0.25}) {
        const V p = V(x, y, 0.0) + (r + 0.25) * out + s * side;
        addCylinder(object, {p.x(), p.y(), base + 2.5}, {p.x(), p.y(), base + h + 1.0}, 0.03, 6, true, true);
      }
      for (double z = base + 3.0; z < base + h; z += 2.0) {
        const V c = V(x, y, 0.0) + (r + 0.45) * out;
        const V a = c - 0.4 * side, b = c + 0.4 * side;
        addBox(object, a.cwiseMin(b) + V(-0.02, -0.02, z), a.cwiseMax(b) + V(0.02, 0.02, z + 0.05));
      }
    }
    return base;
  }

  /// A steel column (0.3 m square) from its own footing up to z1.
  void column(double x, double y, double z1) {
    const double base = footing({x - 0.15, y - 0.15, x + 0.15, y + 0.15}, 0.15);
    addBoxFaces(object, {x - 0.15, y - 0.15, base}, {x + 0.15, y + 0.15, z1}, kStanding);
  }

  /// A horizontal pipe from a to b with its ends capped.
  void pipe(const V& a, const V& b, double r) { addCylinder(object, a, b, r, r > 0.2 ? 16 : 12, true, true); }

  /// Pipes along x from xa to xb at heights y (pipe centre lines y, radii r) on concrete sleepers every
  /// 4 m, 0.45 m above the highest ground of the run; returns the sleepers' top.
  double sleeperRun(double xa, double xb, const std::vector<std::pair<double, double>>& pipes) {
    double y0 = std::numeric_limits<double>::infinity(), y1 = -y0;
    for (const auto& [y, r] : pipes) {
      y0 = std::min(y0, y - r - 0.3);
      y1 = std::max(y1, y + r + 0.3);
    }
    const auto [lo, hi] = ground.range({xa, y0, xb, y1});
    const double top = hi + 0.45;
    for (double x = xa + 1.0; x < xb; x += 4.0)
      addBoxFaces(footings, {x - 0.15, y0, lo - 0.15}, {x + 0.15, y1, top}, kStanding);
    for (const auto& [y, r] : pipes) pipe({xa, y, top + r}, {xb, y, top + r}, r);
    return top;
  }

  /// A shed over r: walls from its slab to `eaves`, a gabled roof (ridge along x at `ridge`, 0.4 m
  /// overhang) and roller doors (s ranges along the south and north walls, 4.5 m high, recessed 0.15 m).
  void shed(const Rect& r, double eaves, double ridge, const std::vector<std::pair<double, double>>& south,
            const std::vector<std::pair<double, double>>& north) {
    const double base = footing(r, 0.3);
    const double cx = 0.5 * (r.x0 + r.x1), cy = 0.5 * (r.y0 + r.y1), hx = 0.5 * (r.x1 - r.x0),
                 hy = 0.5 * (r.y1 - r.y0);
    const double z1 = base + eaves, zr = base + ridge;
    auto doors = [](const std::vector<std::pair<double, double>>& at) {
      std::vector<WallOpening> o;
      for (const auto& [s0, s1] : at) o.push_back({{s0, 0.0, s1, 4.5}, 0.15, false});
      return o;
    };
    addWall(object, {V(cx, r.y0, base), V(1, 0, 0), V(0, -1, 0)}, {-hx, 0.0, hx, eaves}, {}, doors(south));
    addWall(object, {V(cx, r.y1, base), V(-1, 0, 0), V(0, 1, 0)}, {-hx, 0.0, hx, eaves}, {}, doors(north));
    addWall(object, {V(r.x1, cy, base), V(0, 1, 0), V(1, 0, 0)}, {-hy, 0.0, hy, eaves}, {}, {});
    addWall(object, {V(r.x0, cy, base), V(0, -1, 0), V(-1, 0, 0)}, {-hy, 0.0, hy, eaves}, {}, {});
    addPolygon(object, {{r.x0, r.y1, z1}, {r.x0, r.y0, z1}, {r.x0, cy, zr - 0.05}});  // gables
    addPolygon(object, {{r.x1, r.y0, z1}, {r.x1, r.y1, z1}, {r.x1, cy, zr - 0.05}});
    const double e = 0.4, ze = z1 - e * (ridge - eaves) / hy;
    addQuad(roofs, {r.x0 - e, r.y0 - e, ze}, {r.x1 + e, r.y0 - e, ze}, {r.x1 + e, cy, zr}, {r.x0 - e, cy, zr});
    addQuad(roofs, {r.x1 + e, r.y1 + e, ze}, {r.x0 - e, r.y1 + e, ze}, {r.x0 - e, cy, zr}, {r.x1 + e, cy, zr});
  }

  /// `mesh` yawed about z and moved to (x, y, z).
  static TriangleMesh placed(const TriangleMesh& mesh, double x, double y, double z, double yaw) {
    io::MeshPlacement p;
    p.position = {x, y, z};
    p.rpy = {0.0, 0.0, yaw};
    return io::placeMesh(mesh, p);
  }

  /// A built-in model (its ground at z = 0) placed on a footing under its footprint.
  void onFooting(const TriangleMesh& mesh, double x, double y, double yaw) {
    const Aabb b = placed(mesh, x, y, 0.0, yaw).bounds();
    const double base = footing({b.min.x(), b.min.y(), b.max.x(), b.max.y()}, 0.3);
    object.append(placed(mesh, x, y, base, yaw));
  }

  /// A vehicle (its wheels at z = lift) standing on the ground: at the highest ground under it.
  void vehicle(const TriangleMesh& mesh, double x, double y, double yaw, double lift = 0.0) {
    const Aabb b = placed(mesh, x, y, 0.0, yaw).bounds();
    const double z = ground.range({b.min.x(), b.min.y(), b.max.x(), b.max.y()}).second;
    vehicles.append(placed(mesh, x, y, z - lift, yaw));
  }
};

}  // namespace

Scene yardScene() {
  const Ground ground;
  Site s{ground, {}, {}, {}, {}};

  // Main pipe rack along the spine: bents of two columns (y = ±3) every 6 m, none in the cross lanes,
  // beams at 5.6 and 7.6 m, stringers along the top, eleven pipes on the two levels, 99 m long.
  const double level1 = 5.6, level2 = 7.6;
  for (double x : {-48.0, -42.0, -36.0, -30.0, -24.0, -12.0, -6.0, 0.0, 6.0, 12.0, 24.0, 30.0, 36.0, 42.0, 48.0}) {
    for (double y : {-3.0, 3.0}) s.column(x, y, level2);
    for (double z : {level1, level2}) addBox(s.object, {x - 0.15, -3.15, z - 0.3}, {x + 0.15, 3.15, z});
  }
  for (double y : {-3.0, 3.0}) addBox(s.object, {-48.15, y - 0.15, level2}, {48.15, y + 0.15, level2 + 0.25});
  for (const auto& [y, r] : std::vector<std::pair<double, double>>{
           {-2.3, 0.3}, {-1.45, 0.2}, {-0.8, 0.15}, {0.0, 0.25}, {0.8, 0.15}, {1.6, 0.3}, {2.45, 0.1}})
    s.pipe({-49.5, y, level1 + r}, {49.5, y, level1 + r}, r);
  for (const auto& [y, r] : std::vector<std::pair<double, double>>{{-2.0, 0.2}, {-0.8, 0.35}, {0.6, 0.15}, {1.8, 0.25}})
    s.pipe({-49.5, y, level2 + r}, {49.5, y, level2 + r}, r);

  // North-west: the tank farm, its manifold between the rows, and a pipe bridge over the west cross
  // lane (portals at x = -21 and -13, pipes 6.3 m up) to the process area's manifold.
  for (double x : {-43.5, -28.5})
    for (double y : {11.0, 26.0}) s.tank(x, y, 6.0, 14.0, y < 15.0 ? -kPi / 2 : kPi / 2);
  const std::vector<std::pair<double, double>> manifold{{18.1, 0.15}, {18.9, 0.15}};
  const double west_top = s.sleeperRun(-49.0, -21.6, manifold);
  const double process_top = s.sleeperRun(-12.4, -4.0, manifold);
  const double bridge = 6.3;
  for (double x : {-21.0, -13.0}) {
    for (double y : {17.2, 19.8}) s.column(x, y, bridge);
    addBox(s.object, {x - 0.15, 17.05, bridge - 0.3}, {x + 0.15, 19.95, bridge});
  }
  for (const auto& [y, r] : manifold) {
    s.pipe({-21.6, y, bridge + r}, {-12.4, y, bridge + r}, r);
    addCylinder(s.object, {-21.6, y, west_top + r}, {-21.6, y, bridge + 2.0 * r}, r, 12, false, false);
    addCylinder(s.object, {-12.4, y, process_top + r}, {-12.4, y, bridge + 2.0 * r}, r, 12, false, false);
  }

  // North: the process area. Two columns (39 and 32 m; their ladders reach 40 and 33 m) with a pipe up their side, two vessels, a
  // horizontal drum on saddles, a steel frame (levels at 4.5, 9 and 13 m) with a vessel in two bays.
  for (const auto& [x, r, h] : std::vector<std::tuple<double, double, double>>{{-8.0, 1.6, 39.0}, {-1.0, 1.3, 32.0}}) {
    const double base = s.tank(x, 25.0, r, h, 0.0);
    addCylinder(s.object, {x - r - 0.45, 25.0, base + 1.0}, {x - r - 0.45, 25.0, base + h - 1.5}, 0.15, 12, true, true);
  }
  s.tank(7.0, 26.0, 2.0, 12.0, -kPi / 2);
  s.tank(11.5, 26.0, 1.5, 10.0, -kPi / 2);
  {
    const double base = s.footing({0.0, 11.5, 10.0, 14.5}, 0.3), zc = base + 0.8 + 1.5;
    addCylinder(s.object, {0.0, 13.0, zc}, {10.0, 13.0, zc}, 1.5, 32, true, true);
    for (double x : {1.5, 8.5}) addBoxFaces(s.object, {x - 0.2, 11.8, base}, {x + 0.2, 14.2, zc - 0.9}, kStanding);
  }
  {
    const std::vector<double> fx{-12.0, -7.5, -3.0}, fy{6.0, 10.0, 14.0};
    const double base = ground.range({-12.3, 5.7, -2.7, 14.3}).second + 0.15;
    for (double x : fx)
      for (double y : fy) s.column(x, y, base + 13.0);
    for (double z : {base + 4.5, base + 9.0, base + 13.0}) {
      for (double y : fy) addBox(s.object, {-12.15, y - 0.125, z - 0.25}, {-2.85, y + 0.125, z});
      for (double x : fx) addBox(s.object, {x - 0.125, 6.15, z - 0.25}, {x + 0.125, 13.85, z});
    }
    s.tank(-9.75, 8.0, 1.0, 10.0, kPi);
    s.tank(-5.25, 12.0, 0.8, 7.0, 0.0);
  }

  // North-east: six tanks and their manifold.
  for (double x : {25.5, 35.0, 44.5})
    for (double y : {9.5, 26.0}) s.tank(x, y, 4.0, 10.0, y < 15.0 ? kPi / 2 : -kPi / 2);
  s.sleeperRun(21.0, 49.0, {{17.0, 0.2}, {17.8, 0.15}, {18.6, 0.15}});

  // The built-in models.
  const TriangleMesh water_tower = builtinScene("water_tower").object();
  const TriangleMesh house = builtinScene("house1").object();
  const TriangleMesh car = builtinScene("car").object();
  const TriangleMesh suv = builtinScene("suv").object();
  const TriangleMesh helicopter = builtinScene("helicopter").object();  // its skirt stands at z = 1.2

  // South-west: two water towers, the office, cars and an SUV.
  s.onFooting(water_tower, -44.0, -8.0, 0.0);
  s.onFooting(water_tower, -26.0, -9.0, kPi / 4);
  s.onFooting(house, -35.0, -24.0, 0.0);
  for (double x : {-40.0, -36.5, -33.0}) s.vehicle(car, x, -14.5, kPi / 2);
  s.vehicle(suv, -27.5, -15.65, 0.0);

  // South: two sheds, SUVs and a car between them, two small tanks.
  s.shed({-13.0, -14.0, 13.0, -5.0}, 7.0, 9.5, {{-9.0, -4.0}, {3.0, 8.0}}, {});
  s.shed({-13.0, -31.5, 5.0, -21.0}, 6.0, 8.0, {}, {{-7.5, -3.0}, {2.0, 4.0}});
  s.vehicle(suv, -6.0, -17.5, 0.0);
  s.vehicle(suv, 0.5, -17.5, 0.0);
  s.vehicle(car, 7.0, -17.5, kPi);
  s.tank(9.5, -24.5, 2.0, 6.0, 0.0);
  s.tank(9.5, -29.5, 2.0, 6.0, 0.0);

  // South-east: the workshop, the control room, the helicopter on its pad, cars, the flare stack.
  s.shed({22.0, -31.0, 40.0, -20.0}, 7.0, 9.0, {}, {{-6.0, -1.0}});
  s.onFooting(house, 29.5, -11.0, 0.0);
  {
    const double pad = s.footing({38.5, -18.0, 49.5, -6.0}, 0.0);
    s.vehicles.append(Site::placed(helicopter, 44.0, -12.0, pad - 1.2, 0.3));
  }
  for (double x : {42.0, 45.5}) s.vehicle(car, x, -24.0, kPi / 2);
  s.tank(47.0, -29.5, 0.6, 38.0, kPi);

  std::vector<ScenePart> parts{{"roofs", std::move(s.roofs), false},
                               {"footings", std::move(s.footings), false},
                               {"vehicles", std::move(s.vehicles), false}};
  // Start 4 m off the south-west corner of the object's box, facing east.
  return Scene("yard", std::move(s.object), std::move(parts), 0.0, ground.mesh(), 1.0, {-53.5, -36.0, 0.0});
}

}  // namespace vantage::detail
