// The built-in scenes. The procedural ones are modelled on the paper's test sites (Sec. IV: a car, a
// house, the Green Templeton College facade, 10 × 35 × 4 m, and the Fire Service College helicopter
// mock-up, 3 × 8 × 3 m, on a deck with stairwells, open edges, safety stanchions and a skirt under
// the fuselage); the others place the Gazebo models compiled into the library as Gazebo's model.sdf
// does (its <scale> and <pose>). Every builder is a pure function of constants: the same triangles
// on every call and machine.
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "procedural_mesh.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/io/mesh_io.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage::detail {
extern const unsigned char embedded_suv_obj[];
extern const std::size_t embedded_suv_obj_size;
extern const unsigned char embedded_house_1_dae[];
extern const std::size_t embedded_house_1_dae_size;
extern const unsigned char embedded_water_tower_dae[];
extern const std::size_t embedded_water_tower_dae_size;
Scene yardScene();  // builtin_yard.cpp
}  // namespace vantage::detail

namespace vantage {
namespace {

using detail::addBox;
using detail::addBoxFaces;
using detail::addCylinder;
using detail::addCylinderY;
using detail::addLoft;
using detail::addPolygon;
using detail::addQuad;
using detail::addWall;
using detail::Rect;
using V = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

/// A saloon-sized car, 4.5 × 1.8 × 1.5 m, length along x, on flat ground.
Scene carScene() {
  TriangleMesh car;
  // Body: a box whose top is open under the cabin (that face would lie inside the solid, and coverage
  // samples on it could never be observed).
  const double x0 = -2.25, x1 = 2.25, y0 = -0.9, y1 = 0.9, z0 = 0.35, z1 = 1.0;
  addQuad(car, {x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0});  // underside
  addQuad(car, {x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1});
  addQuad(car, {x1, y1, z0}, {x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1});
  addQuad(car, {x0, y1, z0}, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1});
  addQuad(car, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1});
  detail::addSlabTop(car, Rect{x0, y0, x1, y1}, {Rect{-1.5, -0.85, 1.0, 0.85}}, z1);  // bonnet, boot, sills
  addLoft(car, {{-1.5, -0.85, 1.0}, {1.0, -0.85, 1.0}, {1.0, 0.85, 1.0}, {-1.5, 0.85, 1.0}},
          {{-1.2, -0.72, 1.5}, {0.45, -0.72, 1.5}, {0.45, 0.72, 1.5}, {-1.2, 0.72, 1.5}}, false,
          true);  // cabin
  for (double x : {-1.45, 1.45})
    for (double y : {-0.79, 0.79}) addCylinderY(car, {x, y, 0.33}, 0.33, 0.22, 16);  // wheels
  return Scene("car", std::move(car), {}, 0.0, std::nullopt, 1.0, {-5.0, 0.0, 0.0});
}

/// A detached house, walls 10 × 8 × 3 m, gabled roof (ridge along x at 5.2 m, 0.3 m eaves),
/// window sills, a door canopy and a chimney.
Scene houseScene() {
  // Only faces a viewer outside the house could see are modelled: the walls, gables, roof and the soffit
  // under the eaves — no floor on the ground, no ceiling or soffit inside the walls, whose coverage
  // samples could never be observed.
  TriangleMesh h;
  const double e = 0.3, ridge = 5.2, eave_z = 2.9;
  addQuad(h, {-5.0, -4.0, 0.0}, {5.0, -4.0, 0.0}, {5.0, -4.0, 3.0}, {-5.0, -4.0, 3.0});
  addQuad(h, {5.0, 4.0, 0.0}, {-5.0, 4.0, 0.0}, {-5.0, 4.0, 3.0}, {5.0, 4.0, 3.0});
  addQuad(h, {-5.0, 4.0, 0.0}, {-5.0, -4.0, 0.0}, {-5.0, -4.0, 3.0}, {-5.0, 4.0, 3.0});
  addQuad(h, {5.0, -4.0, 0.0}, {5.0, 4.0, 0.0}, {5.0, 4.0, 3.0}, {5.0, -4.0, 3.0});
  // Roof: two sloped slabs and two gable triangles.
  addQuad(h, {-5 - e, -4 - e, eave_z}, {5 + e, -4 - e, eave_z}, {5 + e, 0.0, ridge}, {-5 - e, 0.0, ridge});
  addQuad(h, {5 + e, 4 + e, eave_z}, {-5 - e, 4 + e, eave_z}, {-5 - e, 0.0, ridge}, {5 + e, 0.0, ridge});
  addPolygon(h, {{-5.0, 4.0, 3.0}, {-5.0, -4.0, 3.0}, {-5.0, 0.0, ridge - 0.05}});
  addPolygon(h, {{5.0, -4.0, 3.0}, {5.0, 4.0, 3.0}, {5.0, 0.0, ridge - 0.05}});
  // Soffit: the ring under the eaves, outside the walls.
  addQuad(h, {-5 - e, -4 - e, eave_z}, {-5 - e, -4.0, eave_z}, {5 + e, -4.0, eave_z},
          {5 + e, -4 - e, eave_z});
  addQuad(h, {-5 - e, 4.0, eave_z}, {-5 - e, 4 + e, eave_z}, {5 + e, 4 + e, eave_z}, {5 + e, 4.0, eave_z});
  addQuad(h, {-5 - e, -4.0, eave_z}, {-5 - e, 4.0, eave_z}, {-5.0, 4.0, eave_z}, {-5.0, -4.0, eave_z});
  addQuad(h, {5.0, -4.0, eave_z}, {5.0, 4.0, eave_z}, {5 + e, 4.0, eave_z}, {5 + e, -4.0, eave_z});
  for (double x : {-3.5, -1.0, 2.5})
    for (double z : {0.9, 2.1}) {
      addBox(h, {x - 0.6, -4.12, z - 0.05}, {x + 0.6, -4.0, z + 0.03});  // sills, front
      addBox(h, {x - 0.6, 4.0, z - 0.05}, {x + 0.6, 4.12, z + 0.03});    // back
    }
  addBox(h, {0.2, -4.8, 2.3}, {1.6, -4.0, 2.4});  // door canopy
  addBox(h, {2.6, 1.2, 3.5}, {3.2, 1.8, 5.7});    // chimney
  return Scene("house", std::move(h), {}, 0.0, std::nullopt, 1.0, {-8.0, -7.0, 0.6});
}

/// A college building facade, 35 × 10 × 4 m (x × y × z), front face at y = 0 with recessed windows,
/// a colonnade of pillars 2.5 m in front, kerbs along the forecourt and a 0.15 m step down in the
/// ground 7 m in front of the building.
Scene facadeScene() {
  // The object of interest is the front facade, as at the paper's site: its wall with the window
  // recesses, the front of the parapet and the colonnade. The rest of the building (back, ends, roof,
  // parapet) is surroundings: the LiDAR sees it and the robot must walk round it, but coverage and the
  // ROI are the facade's. Pillars have no bottom face (it stands on the ground and is not surface).
  TriangleMesh front, b;
  const double x0 = -17.5, x1 = 17.5, depth = 10.0, height = 3.7, inset = 0.25;  // + 0.3 m parapet = 4 m
  // Windows: 12 a floor-height band on the front and back, recessed 0.25 m into the wall.
  std::vector<double> wx;
  for (int i = 0; i < 12; ++i) wx.push_back(x0 + 1.5 + i * (32.0 / 11.0));
  const double wz0 = 1.0, wz1 = 2.6, hw = 0.6;
  auto facadeWithWindows = [&](TriangleMesh& b, double y, double dir) {
    // dir = -1: the face looks towards -y (front); +1 towards +y (back).
    std::vector<double> xs{x0};
    for (double c : wx) {
      xs.push_back(c - hw);
      xs.push_back(c + hw);
    }
    xs.push_back(x1);
    auto wall = [&](double xa, double xb, double za, double zb) {
      if (dir < 0)
        addQuad(b, {xa, y, za}, {xb, y, za}, {xb, y, zb}, {xa, y, zb});
      else
        addQuad(b, {xb, y, za}, {xa, y, za}, {xa, y, zb}, {xb, y, zb});
    };
    wall(x0, x1, 0.0, wz0);
    wall(x0, x1, wz1, height);
    for (std::size_t i = 0; i + 1 < xs.size(); i += 2) wall(xs[i], xs[i + 1], wz0, wz1);
    for (double c : wx) {  // window recess: glass, jambs, sill, head
      const double yi = y - dir * inset;
      if (dir < 0) {
        addQuad(b, {c - hw, yi, wz0}, {c + hw, yi, wz0}, {c + hw, yi, wz1}, {c - hw, yi, wz1});
        addQuad(b, {c - hw, y, wz0}, {c - hw, yi, wz0}, {c - hw, yi, wz1}, {c - hw, y, wz1});
        addQuad(b, {c + hw, yi, wz0}, {c + hw, y, wz0}, {c + hw, y, wz1}, {c + hw, yi, wz1});
        addQuad(b, {c - hw, y, wz0}, {c + hw, y, wz0}, {c + hw, yi, wz0}, {c - hw, yi, wz0});
        addQuad(b, {c - hw, yi, wz1}, {c + hw, yi, wz1}, {c + hw, y, wz1}, {c - hw, y, wz1});
      } else {
        addQuad(b, {c + hw, yi, wz0}, {c - hw, yi, wz0}, {c - hw, yi, wz1}, {c + hw, yi, wz1});
        addQuad(b, {c - hw, yi, wz0}, {c - hw, y, wz0}, {c - hw, y, wz1}, {c - hw, yi, wz1});
        addQuad(b, {c + hw, y, wz0}, {c + hw, yi, wz0}, {c + hw, yi, wz1}, {c + hw, y, wz1});
        addQuad(b, {c + hw, y, wz0}, {c - hw, y, wz0}, {c - hw, yi, wz0}, {c + hw, yi, wz0});
        addQuad(b, {c + hw, yi, wz1}, {c - hw, yi, wz1}, {c - hw, y, wz1}, {c + hw, y, wz1});
      }
    }
  };
  facadeWithWindows(front, 0.0, -1.0);
  facadeWithWindows(b, depth, 1.0);
  addQuad(b, {x0, depth, 0.0}, {x0, 0.0, 0.0}, {x0, 0.0, height}, {x0, depth, height});  // west end
  addQuad(b, {x1, 0.0, 0.0}, {x1, depth, 0.0}, {x1, depth, height}, {x1, 0.0, height});  // east end
  addPolygon(b, detail::rectZ(x0, 0.0, x1, depth, height));                              // flat roof
  for (const auto& r : {Rect{x0, 0.0, x1, 0.3}, Rect{x0, depth - 0.3, x1, depth},
                        Rect{x0, 0.3, x0 + 0.3, depth - 0.3}, Rect{x1 - 0.3, 0.3, x1, depth - 0.3}})
    addBox(b, {r.x0, r.y0, height}, {r.x1, r.y1, height + 0.3});  // parapet
  addQuad(front, {x0, 0.0, height}, {x1, 0.0, height}, {x1, 0.0, height + 0.3}, {x0, 0.0, height + 0.3});
  // Colonnade: square pillars 0.4 m, 4 m tall, every 5 m, 2.5 m in front of the wall.
  for (int i = 0; i < 7; ++i) {
    const double c = -15.0 + 5.0 * i;
    const double a = c - 0.2, e = c + 0.2, y0 = -2.7, y1 = -2.3;
    addQuad(front, {a, y0, 0.0}, {e, y0, 0.0}, {e, y0, height}, {a, y0, height});
    addQuad(front, {e, y0, 0.0}, {e, y1, 0.0}, {e, y1, height}, {e, y0, height});
    addQuad(front, {e, y1, 0.0}, {a, y1, 0.0}, {a, y1, height}, {e, y1, height});
    addQuad(front, {a, y1, 0.0}, {a, y0, 0.0}, {a, y0, height}, {a, y1, height});
    addPolygon(front, detail::rectZ(a, y0, e, y1, height));
  }

  // Ground: z = 0 from the step at y = -7 to beyond the back, z = -0.15 in front of the step.
  TriangleMesh terrain;
  const double g = 60.0, step_y = -7.0, low = -0.15;
  addPolygon(terrain, detail::rectZ(-g, step_y, g, g, 0.0));
  addPolygon(terrain, detail::rectZ(-g, -g, g, step_y, low));
  addQuad(terrain, {-g, step_y, low}, {g, step_y, low}, {g, step_y, 0.0}, {-g, step_y, 0.0});  // riser
  // Kerbs: 0.2 m wide, 0.12 m high, along both sides of the forecourt and along the step.
  TriangleMesh kerbs;
  addBox(kerbs, {-21.2, -7.0, 0.0}, {-21.0, 14.0, 0.12});
  addBox(kerbs, {21.0, -7.0, 0.0}, {21.2, 14.0, 0.12});
  addBox(kerbs, {-21.2, 14.0, 0.0}, {21.2, 14.2, 0.12});
  std::vector<ScenePart> parts{{"building", std::move(b), false}, {"kerbs", std::move(kerbs), true}};
  return Scene("facade", std::move(front), std::move(parts), std::nullopt, std::move(terrain), 1.0,
               {0.0, -5.0, kPi / 2});
}

/// The helicopter on its deck (the Fire Service College mock-up): fuselage 8 × 3 × 3 m with a tail
/// boom and a skirt under it, on a 24 × 18 m deck 1.2 m above the ground with two stairwell
/// openings, safety stanchions along two edges and around the stairwells, two open edges and a ramp
/// (the only way on or off the deck for a legged robot).
Scene helicopterScene() {
  const double deck_z = 1.2;
  TriangleMesh heli;
  // Skirt: a frustum from the deck (5.0 × 3.0 m) up to the fuselage floor (4.6 × 2.4 m).
  addLoft(heli, {{-1.2, -1.5, deck_z}, {3.8, -1.5, deck_z}, {3.8, 1.5, deck_z}, {-1.2, 1.5, deck_z}},
          {{-1.0, -1.2, deck_z + 0.5},
           {3.6, -1.2, deck_z + 0.5},
           {3.6, 1.2, deck_z + 0.5},
           {-1.0, 1.2, deck_z + 0.5}},
          false, false);  // no top cap: it would lie on the cabin's floor, inside the fuselage
  // Cabin: an octagonal section 2.4 m wide, 2.0 m tall, from x = -1.2 to 3.2, and a tapering nose to 4.0.
  const double cz = deck_z + 1.5;
  const auto cabin_rear = detail::ringX(-1.2, 0.0, cz, 1.2, 1.0, 8, kPi / 8);
  const auto cabin_front = detail::ringX(3.2, 0.0, cz, 1.2, 1.0, 8, kPi / 8);
  const auto nose = detail::ringX(4.0, 0.0, cz - 0.2, 0.55, 0.45, 8, kPi / 8);
  addLoft(heli, cabin_rear, cabin_front, true, false);
  addLoft(heli, cabin_front, nose, false, true);
  // Tail boom, tapering from 0.8 m to 0.4 m, to x = -4.0; a fin to 3.0 m above the deck.
  const auto boom_root = detail::ringX(-1.2, 0.0, deck_z + 2.0, 0.4, 0.4, 4, kPi / 4);
  const auto boom_tip = detail::ringX(-3.7, 0.0, deck_z + 2.1, 0.2, 0.2, 4, kPi / 4);
  addLoft(heli, boom_root, boom_tip, false, true);
  addBox(heli, {-4.0, -0.05, deck_z + 1.9}, {-3.4, 0.05, deck_z + 3.0});
  // Rotor mast and hub.
  addBox(heli, {0.8, -0.15, cz + 0.9}, {1.2, 0.15, deck_z + 2.8});
  addBox(heli, {0.3, -0.3, deck_z + 2.8}, {1.7, 0.3, deck_z + 3.0});

  // Deck: a solid platform with two stairwell shafts down to the ground.
  const Rect deck{-12.0, -9.0, 12.0, 9.0};
  const std::vector<Rect> wells{{-10.0, 4.5, -7.0, 6.5}, {7.0, -6.5, 10.0, -4.5}};
  TriangleMesh d;
  detail::addSlabTop(d, deck, wells, deck_z);
  addQuad(d, {deck.x0, deck.y0, 0.0}, {deck.x1, deck.y0, 0.0}, {deck.x1, deck.y0, deck_z},
          {deck.x0, deck.y0, deck_z});
  addQuad(d, {deck.x1, deck.y1, 0.0}, {deck.x0, deck.y1, 0.0}, {deck.x0, deck.y1, deck_z},
          {deck.x1, deck.y1, deck_z});
  addQuad(d, {deck.x0, deck.y1, 0.0}, {deck.x0, deck.y0, 0.0}, {deck.x0, deck.y0, deck_z},
          {deck.x0, deck.y1, deck_z});
  addQuad(d, {deck.x1, deck.y0, 0.0}, {deck.x1, deck.y1, 0.0}, {deck.x1, deck.y1, deck_z},
          {deck.x1, deck.y0, deck_z});
  for (const auto& w : wells) detail::addShaftWalls(d, w, 0.0, deck_z);
  // Ramp off the west edge (open there): 2.5 m wide, 6 m long (11° slope).
  TriangleMesh ramp;
  const double rx0 = deck.x0 - 6.0, ry0 = -1.25, ry1 = 1.25;
  addQuad(ramp, {rx0, ry0, 0.0}, {deck.x0, ry0, deck_z}, {deck.x0, ry1, deck_z}, {rx0, ry1, 0.0});
  addPolygon(ramp, {{rx0, ry0, 0.0}, {deck.x0, ry0, 0.0}, {deck.x0, ry0, deck_z}});
  addPolygon(ramp, {{deck.x0, ry1, 0.0}, {rx0, ry1, 0.0}, {deck.x0, ry1, deck_z}});
  // Stanchions: 4 cm posts, 1.0 m tall, every 1.5 m, with a 3 cm top rail, along the north and east
  // edges and round three sides of each stairwell (the fourth side is the stair's entry).
  TriangleMesh st;
  auto stanchionLine = [&st, deck_z](V a, V b) {
    const double len = (b - a).norm();
    const int n = static_cast<int>(std::floor(len / 1.5 + 1e-9));
    for (int i = 0; i <= n; ++i) {
      const V p = a + (b - a) * (len > 0 ? (i * 1.5) / len : 0.0);
      addBox(st, {p.x() - 0.02, p.y() - 0.02, deck_z}, {p.x() + 0.02, p.y() + 0.02, deck_z + 1.0});
    }
    const V lo = a.cwiseMin(b), hi = a.cwiseMax(b);
    addBox(st, {lo.x() - 0.015, lo.y() - 0.015, deck_z + 0.985},
           {hi.x() + 0.015, hi.y() + 0.015, deck_z + 1.015});
  };
  stanchionLine({deck.x0 + 0.1, deck.y1 - 0.1, 0}, {deck.x1 - 0.1, deck.y1 - 0.1, 0});  // north edge
  stanchionLine({deck.x1 - 0.1, deck.y0 + 0.1, 0}, {deck.x1 - 0.1, deck.y1 - 0.1, 0});  // east edge
  for (const auto& w : wells) {
    stanchionLine({w.x0 - 0.1, w.y0 - 0.1, 0}, {w.x1 + 0.1, w.y0 - 0.1, 0});
    stanchionLine({w.x0 - 0.1, w.y1 + 0.1, 0}, {w.x1 + 0.1, w.y1 + 0.1, 0});
    stanchionLine({w.x1 + 0.1, w.y0 - 0.1, 0}, {w.x1 + 0.1, w.y1 + 0.1, 0});
  }
  std::vector<ScenePart> parts{
      {"deck", std::move(d), true}, {"ramp", std::move(ramp), true}, {"stanchions", std::move(st), false}};
  return Scene("helicopter", std::move(heli), std::move(parts), 0.0, std::nullopt, 1.0, {-8.0, -4.0, 0.0});
}

/// An industrial hall, 33 × 17 m in plan (x × y), far larger than the robot's 12 m elevation window: a
/// two-storey block 9 m high (flat roof at 8.4 m behind a 0.6 m parapet) with a 14 m stair and plant
/// tower over its north-east corner. Every side has the detail a survey must capture: two storeys of
/// recessed windows between pilasters, doors, on the east two roller doors with roller boxes and dock
/// bumpers under a loading-dock canopy on two columns, on the north an external steel staircase to a
/// first-floor door and two pipes on brackets with a downpipe, on the west a balcony. Around it: a
/// container, concrete barriers and two kerbs, all more than 8 m from the walls, so that a ring 3–8 m
/// wide round the building is flat, free ground.
Scene hallScene() {
  // The object is what a viewer on the ground outside can see: walls, recesses and everything fixed to
  // the walls. No face lies on the ground, against a wall or inside a solid (their coverage samples
  // could never be observed), but for the few square centimetres where railings and brackets meet. The roofs
  // (the deck, the parapet's top and inner faces, the tower's faces above the deck and its top, the canopy's
  // top) face the sky or the roof: the LiDAR, 0.7 m above the ground, sees none of them from anywhere round
  // the building, so they are surroundings, as the facade scene's roof is.
  using detail::WallFrame;
  using detail::WallOpening;
  TriangleMesh h, roof;
  const double X = 16.5, Y = 8.5;                        // half plan: 33 × 17 m
  const double top = 9.0, deck = 8.4;                    // parapet top, roof deck
  const double tower_top = 14.0, tx0 = 11.5, ty0 = 3.5;  // tower over [tx0, X] × [ty0, Y]
  const double par = 0.3;                                // parapet thickness
  const double g0 = 1.2, g1 = 2.8, f0 = 5.2, f1 = 6.8;   // ground- and first-floor window bands
  const double hw = 0.8;                                 // window half width (1.6 m)

  struct Side {
    WallFrame f;
    std::vector<Rect> covered;
    std::vector<WallOpening> openings;
  };
  // s runs along each wall to the right of a viewer outside: x on the south, y on the east, -x on the
  // north, -y on the west.
  Side south{{V(0, -Y, 0), V(1, 0, 0), V(0, -1, 0)}, {}, {}};
  Side east{{V(X, 0, 0), V(0, 1, 0), V(1, 0, 0)}, {}, {}};
  Side north{{V(0, Y, 0), V(-1, 0, 0), V(0, 1, 0)}, {}, {}};
  Side west{{V(-X, 0, 0), V(0, -1, 0), V(-1, 0, 0)}, {}, {}};

  auto faceFlag = [](const V& dir) -> unsigned {
    if (dir.x() < -0.5) return detail::kBoxMinusX;
    if (dir.x() > 0.5) return detail::kBoxPlusX;
    if (dir.y() < -0.5) return detail::kBoxMinusY;
    return detail::kBoxPlusY;
  };
  // A box on a wall, [s0, s1] × [z0, z1] and d0..d1 in front of it: with d0 = 0 it stands against the
  // wall (no back face, the wall is covered there); with z0 = 0 it stands on the ground (no bottom).
  auto attach = [&](Side& w, double s0, double s1, double z0, double z1, double d0, double d1) {
    const V a = w.f.at(s0, z0, d0), b = w.f.at(s1, z1, d1);
    unsigned faces = detail::kBoxAll;
    if (d0 <= 0.0) {
      faces &= ~faceFlag(-w.f.out);
      w.covered.push_back({s0, z0, s1, z1});
    }
    if (z0 <= 0.0) faces &= ~detail::kBoxBottom;
    addBoxFaces(h, a.cwiseMin(b), a.cwiseMax(b), faces);
  };
  auto window = [&](Side& w, double s, double z0, double z1) {
    w.openings.push_back({{s - hw, z0, s + hw, z1}, 0.2, true});
  };
  auto pilaster = [&](Side& w, double s) { attach(w, s - 0.25, s + 0.25, 0.0, 8.7, 0.0, 0.25); };

  // South: five pilasters, two windows a bay on both storeys, the main double door.
  for (double s : {-11.0, -5.5, 0.0, 5.5, 11.0}) pilaster(south, s);
  const std::vector<double> long_bays{-13.875, -8.25, -2.75, 2.75, 8.25, 13.875};
  for (double c : long_bays)
    for (double s : {c - 1.3, c + 1.3}) {
      if (c != 2.75) window(south, s, g0, g1);
      window(south, s, f0, f1);
    }
  south.openings.push_back({{1.75, 0.0, 3.75, 2.7}, 0.3, false});

  // East: two roller doors with roller boxes and dock bumpers under a canopy on two columns, a
  // personnel door, windows beside the canopy and high strip windows above it (lower windows there
  // would lie in the canopy's shadow, out of sight from the ground nearby).
  for (double s : {-7.6, 4.5}) pilaster(east, s);
  for (const auto& [a, b] : {std::pair{-6.25, -2.75}, std::pair{-1.25, 2.25}}) {
    east.openings.push_back({{a, 0.0, b, 4.2}, 0.3, false});
    attach(east, a - 0.1, b + 0.1, 4.25, 4.7, 0.0, 0.35);  // roller box
    attach(east, a - 0.45, a - 0.2, 0.9, 1.4, 0.0, 0.12);  // bumpers
    attach(east, b + 0.2, b + 0.45, 0.9, 1.4, 0.0, 0.12);
  }
  east.openings.push_back({{3.25, 0.0, 4.15, 2.2}, 0.2, false});
  window(east, 6.625, g0, g1);
  window(east, 6.625, f0, f1);
  for (double s : {-5.0, -2.0, 1.0}) east.openings.push_back({{s - hw, 7.0, s + hw, 7.8}, 0.2, true});
  {
    const double c0 = -7.0, c1 = 3.0, cz0 = 4.8, cz1 = 5.0, cd = 2.5;  // canopy, s = y
    const std::vector<Rect> columns{{X + 2.2, -6.9, X + 2.45, -6.65}, {X + 2.2, 2.65, X + 2.45, 2.9}};
    east.covered.push_back({c0, cz0, c1, cz1});
    detail::addHorizontal(h, {X, c0, X + cd, c1}, columns, cz0, false);  // soffit
    addBoxFaces(h, {X, c0, cz0}, {X + cd, c1, cz1},
                detail::kBoxPlusX | detail::kBoxMinusY | detail::kBoxPlusY);
    detail::addHorizontal(roof, {X, c0, X + cd, c1}, {}, cz1, true);
    for (const Rect& c : columns)
      addBoxFaces(h, {c.x0, c.y0, 0.0}, {c.x1, c.y1, cz0},
                  detail::kBoxAll & ~(detail::kBoxBottom | detail::kBoxTop));
  }

  // North: pilasters, two windows a bay on both storeys, an external steel staircase rising west to
  // east to a landing at the first-floor door, two pipes on brackets between the storeys and a downpipe
  // at the east corner. In x: s = -x.
  for (double s : {-11.0, -5.5, 0.0, 5.5, 11.0}) pilaster(north, s);
  for (double c : long_bays)
    for (double x : {c - 1.3, c + 1.3}) {
      window(north, -x, g0, g1);
      if (c != -2.75 || x < c) window(north, -x, f0, f1);  // else the door to the landing is there
    }
  north.openings.push_back({{1.35, 4.2, 2.55, 6.4}, 0.2, true});  // x in [-2.55, -1.35]
  {
    const int risers = 24;
    const double rise = 4.2 / risers, going = 0.28, lx0 = -3.2, lx1 = -0.6;  // landing x
    const double x0 = lx0 - (risers - 1) * going;                            // foot of the flight
    const double y0 = Y + 0.35, y1 = Y + 1.5;                                // clear of the pilasters
    // Open treads between two stringers (their ends are welded to the stringers: no end faces).
    for (int k = 1; k < risers; ++k)
      addBoxFaces(h, {x0 + (k - 1) * going, y0, k * rise - 0.04}, {x0 + k * going, y1, k * rise},
                  detail::kBoxAll & ~(detail::kBoxMinusY | detail::kBoxPlusY));
    // Stringers 0.25 m deep under the nosing line z = rise·((x - x0)/going + 1), from the ground at
    // the foot (cut off there at the first nosing) to the landing.
    auto nosing = [&](double x) { return rise * ((x - x0) / going + 1.0); };
    const double xs = x0;
    for (const auto& [ya, yb] : {std::pair{y0 - 0.05, y0}, std::pair{y1, y1 + 0.05}})
      addLoft(h, {{xs, ya, 0.0}, {xs, yb, 0.0}, {xs, yb, rise}, {xs, ya, rise}},
              {{lx0, ya, nosing(lx0) - 0.25}, {lx0, yb, nosing(lx0) - 0.25}, {lx0, yb, 4.2}, {lx0, ya, 4.2}},
              true, false);
    // Handrail on the outer side: posts on the stringer and an inclined rail 0.95 m above the nosing.
    const double hy0 = y1 + 0.005, hy1 = y1 + 0.045;
    for (int k = 2; k < risers; k += 4) {
      const double px = x0 + (k - 0.5) * going;
      addBoxFaces(h, {px - 0.02, hy0, nosing(px) - 0.02}, {px + 0.02, hy1, nosing(px) + 0.93},
                  detail::kBoxAll & ~(detail::kBoxBottom | detail::kBoxTop));
    }
    addLoft(h,
            {{xs, hy0, nosing(xs) + 0.93},
             {xs, hy1, nosing(xs) + 0.93},
             {xs, hy1, nosing(xs) + 0.97},
             {xs, hy0, nosing(xs) + 0.97}},
            {{lx0, hy0, 5.13}, {lx0, hy1, 5.13}, {lx0, hy1, 5.17}, {lx0, hy0, 5.17}}, true, true);
    // Landing: a 0.2 m slab against the wall on two posts, with a railing on its free sides.
    const double ly1 = y1 + 0.05;
    const std::vector<Rect> supports{{lx0 + 0.05, ly1 - 0.2, lx0 + 0.17, ly1 - 0.08},
                                     {lx1 - 0.17, ly1 - 0.2, lx1 - 0.05, ly1 - 0.08}};
    std::vector<Rect> rail_posts;
    for (double px : {lx0 + 0.05, 0.5 * (lx0 + lx1), lx1 - 0.05})
      rail_posts.push_back({px - 0.02, ly1 - 0.06, px + 0.02, ly1 - 0.02});
    rail_posts.push_back({lx1 - 0.06, Y + 0.7, lx1 - 0.02, Y + 0.74});
    north.covered.push_back({-lx1, 4.0, -lx0, 4.2});
    detail::addHorizontal(h, {lx0, Y, lx1, ly1}, supports, 4.0, false);
    detail::addHorizontal(h, {lx0, Y, lx1, ly1}, rail_posts, 4.2, true);
    addBoxFaces(h, {lx0, Y, 4.0}, {lx1, ly1, 4.2},
                detail::kBoxMinusX | detail::kBoxPlusX | detail::kBoxPlusY);
    for (const Rect& r : supports)
      addBoxFaces(h, {r.x0, r.y0, 0.0}, {r.x1, r.y1, 4.0},
                  detail::kBoxAll & ~(detail::kBoxBottom | detail::kBoxTop));
    for (const Rect& r : rail_posts)
      addBoxFaces(h, {r.x0, r.y0, 4.2}, {r.x1, r.y1, 5.15},
                  detail::kBoxAll & ~(detail::kBoxBottom | detail::kBoxTop));
    addBox(h, {lx0, ly1 - 0.07, 5.15}, {lx1, ly1 - 0.01, 5.2});               // top rail, north
    attach(north, -lx1 + 0.01, -lx1 + 0.07, 5.15, 5.2, 0.0, ly1 - 0.07 - Y);  // and east
  }
  {
    // Pipes 0.3 and 0.2 m across, clear of the pilasters, on brackets in every bay; a downpipe.
    const double px0 = 0.6, px1 = 15.8;
    addCylinder(h, {px0, Y + 0.45, 3.5}, {px1, Y + 0.45, 3.5}, 0.15, 12, true, true);
    addCylinder(h, {px0, Y + 0.4, 3.95}, {px1, Y + 0.4, 3.95}, 0.1, 12, true, true);
    for (double x : {2.75, 8.25, 13.875}) attach(north, -x - 0.04, -x + 0.04, 3.3, 4.05, 0.0, 0.3);
    addCylinder(h, {16.0, Y + 0.18, 0.0}, {16.0, Y + 0.18, 8.9}, 0.08, 12, false, true);
    for (double z : {3.0, 6.0}) attach(north, -16.03, -15.97, z - 0.03, z + 0.03, 0.0, 0.1);
  }

  // West: pilasters, a window a bay on both storeys, a door, and a balcony with a railing in front of a
  // first-floor door. In y: s = -y.
  for (double s : {-4.25, 0.0, 4.25}) pilaster(west, s);
  for (double y : {-6.5, -2.125, 2.125, 6.5}) {
    if (y != -2.125) window(west, -y, g0, g1);
    if (y != 2.125) window(west, -y, f0, f1);
  }
  west.openings.push_back({{1.625, 0.0, 2.625, 2.2}, 0.2, false});   // y in [-2.625, -1.625]
  west.openings.push_back({{-2.725, 4.2, -1.525, 6.4}, 0.2, true});  // y in [1.525, 2.725]
  {
    const double by0 = 0.4, by1 = 3.85, bx = -X - 1.2;  // balcony y range, outer edge x
    std::vector<Rect> posts;
    for (int i = 0; i < 4; ++i) {
      const double py = by0 + 0.05 + i * (by1 - by0 - 0.1) / 3.0;
      posts.push_back({bx + 0.02, py - 0.02, bx + 0.06, py + 0.02});
    }
    west.covered.push_back({-by1, 4.0, -by0, 4.2});
    detail::addHorizontal(h, {bx, by0, -X, by1}, {}, 4.0, false);
    detail::addHorizontal(h, {bx, by0, -X, by1}, posts, 4.2, true);
    addBoxFaces(h, {bx, by0, 4.0}, {-X, by1, 4.2},
                detail::kBoxMinusX | detail::kBoxMinusY | detail::kBoxPlusY);
    for (const Rect& r : posts)
      for (const auto& [za, zb] : {std::pair{4.2, 4.65}, std::pair{4.7, 5.15}})  // between the rails
        addBoxFaces(h, {r.x0, r.y0, za}, {r.x1, r.y1, zb},
                    detail::kBoxAll & ~(detail::kBoxBottom | detail::kBoxTop));
    for (double z : {4.65, 5.15}) {
      addBox(h, {bx + 0.01, by0, z}, {bx + 0.07, by1, z + 0.05});  // front rails
      for (double y : {by0, by1 - 0.06})                           // side rails, to the wall
        attach(west, -y - 0.06, -y, z, z + 0.05, 0.0, 1.2 - 0.07);
    }
  }

  // The walls themselves, and the tower's two outer faces above the parapet, with louvres.
  addWall(h, south.f, {-X, 0.0, X, top}, south.covered, south.openings);
  addWall(h, west.f, {-Y, 0.0, Y, top}, west.covered, west.openings);
  addWall(h, east.f, {-Y, 0.0, Y, top}, east.covered, east.openings);
  addWall(h, north.f, {-X, 0.0, X, top}, north.covered, north.openings);
  addWall(h, east.f, {ty0, top, Y, tower_top}, {}, {{{5.2, 10.5, 6.8, 12.5}, 0.15, true}});
  addWall(h, north.f, {-X, top, -tx0, tower_top}, {}, {{{-14.8, 10.5, -13.2, 12.5}, 0.15, true}});

  // Roofs (surroundings): the deck, the parapet's top and inner faces, the tower above the deck.
  const double ix = X - par, iy = Y - par;
  detail::addHorizontal(roof, {-ix, -iy, ix, iy}, {{tx0, ty0, X, Y}}, deck, true);
  detail::addHorizontal(roof, {-X, -Y, X, Y}, {{-ix, -iy, ix, iy}, {tx0, ty0, X, Y}}, top, true);
  addQuad(roof, {ix, -iy, deck}, {-ix, -iy, deck}, {-ix, -iy, top}, {ix, -iy, top});  // south, facing +y
  addQuad(roof, {-ix, iy, deck}, {tx0, iy, deck}, {tx0, iy, top}, {-ix, iy, top});    // north, facing -y
  addQuad(roof, {-ix, -iy, deck}, {-ix, iy, deck}, {-ix, iy, top}, {-ix, -iy, top});  // west, facing +x
  addQuad(roof, {ix, ty0, deck}, {ix, -iy, deck}, {ix, -iy, top}, {ix, ty0, top});    // east, facing -x
  addQuad(roof, {tx0, iy, deck}, {tx0, ty0, deck}, {tx0, ty0, top}, {tx0, iy, top});  // tower west
  addQuad(roof, {tx0, Y, top}, {tx0, ty0, top}, {tx0, ty0, tower_top}, {tx0, Y, tower_top});
  addQuad(roof, {tx0, ty0, deck}, {ix, ty0, deck}, {ix, ty0, top}, {tx0, ty0, top});  // tower south
  addQuad(roof, {tx0, ty0, top}, {X, ty0, top}, {X, ty0, tower_top}, {tx0, ty0, tower_top});
  addPolygon(roof, detail::rectZ(tx0, ty0, X, Y, tower_top));

  // Surroundings on the ground, all more than 8 m from the walls: a 20 ft container to the north-west,
  // two concrete barriers to the south-east, kerbs (walkable, 0.12 m) to the east and south.
  TriangleMesh obstacles, kerbs;
  addBoxFaces(obstacles, {-28.06, 17.0, 0.0}, {-22.0, 19.44, 2.59}, detail::kBoxAll & ~detail::kBoxBottom);
  for (double x : {18.0, 20.5})
    addBoxFaces(obstacles, {x, -19.6, 0.0}, {x + 2.0, -19.0, 0.8}, detail::kBoxAll & ~detail::kBoxBottom);
  addBoxFaces(kerbs, {27.0, -14.0, 0.0}, {27.2, 14.0, 0.12}, detail::kBoxAll & ~detail::kBoxBottom);
  addBoxFaces(kerbs, {-20.0, -25.2, 0.0}, {20.0, -25.0, 0.12}, detail::kBoxAll & ~detail::kBoxBottom);
  std::vector<ScenePart> parts{{"roof", std::move(roof), false},
                               {"obstacles", std::move(obstacles), false},
                               {"kerbs", std::move(kerbs), true}};
  // Start 4 m off the south-west corner, facing east along the south side.
  return Scene("hall", std::move(h), std::move(parts), 0.0, std::nullopt, 1.0, {-X - 4.0, -Y - 4.0, 0.0});
}

const char* kGazeboCredit = " (osrf/gazebo_models, CC-BY-3.0; see scenes/models/*/PROVENANCE.txt)";

Scene suvScene() {
  io::MeshPlacement p;  // model.sdf: <scale>0.06</scale>, <pose>0 0 0 0 0 -1.5708</pose>
  p.scale = Eigen::Vector3d::Constant(0.06);
  p.rpy = {0.0, 0.0, -kPi / 2};
  auto m = io::placeMesh(
      io::readMeshFromMemory(detail::embedded_suv_obj, detail::embedded_suv_obj_size, ".obj", "suv.obj"), p);
  return Scene("suv", std::move(m), {}, 0.0, std::nullopt, 1.0, {-6.0, 0.0, 0.0},
               std::string("SUV by Nate Koenig") + kGazeboCredit);
}

Scene house1Scene() {
  io::MeshPlacement p;  // model.sdf: <scale>1.5</scale>
  p.scale = Eigen::Vector3d::Constant(1.5);
  auto m = io::placeMesh(io::readMeshFromMemory(detail::embedded_house_1_dae,
                                                detail::embedded_house_1_dae_size, ".dae", "house_1.dae"),
                         p);
  return Scene("house1", std::move(m), {}, 0.0, std::nullopt, 1.0, {-12.0, -9.0, 0.6},
               std::string("House 1 by Cole Biesemeyer and Nate Koenig") + kGazeboCredit);
}

Scene waterTowerScene() {
  auto m = io::readMeshFromMemory(detail::embedded_water_tower_dae, detail::embedded_water_tower_dae_size,
                                  ".dae", "water_tower.dae");
  return Scene("water_tower", std::move(m), {}, 0.0, std::nullopt, 1.0, {-7.0, 0.0, 0.0},
               std::string("Water tower by Nate Koenig") + kGazeboCredit);
}

}  // namespace

std::vector<std::string> builtinSceneNames() {
  return {"car", "house", "facade", "helicopter", "suv", "house1", "water_tower", "hall", "yard"};
}

Scene builtinScene(const std::string& name) {
  if (name == "car") return carScene();
  if (name == "house") return houseScene();
  if (name == "facade") return facadeScene();
  if (name == "helicopter") return helicopterScene();
  if (name == "suv") return suvScene();
  if (name == "house1") return house1Scene();
  if (name == "water_tower") return waterTowerScene();
  if (name == "hall") return hallScene();
  if (name == "yard") return detail::yardScene();
  std::string known;
  for (const auto& n : builtinSceneNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown built-in scene '" + name + "' (known: " + known + ")");
}

}  // namespace vantage
