// The built-in scenes. The procedural ones are modelled on the paper's test sites (Sec. IV: a car, a
// house, the Green Templeton College facade, 10 × 35 × 4 m, and the Fire Service College helicopter
// mock-up, 3 × 8 × 3 m, on a deck with stairwells, open edges, safety stanchions and a skirt under
// the fuselage); the others place the Gazebo models compiled into the library as Gazebo's model.sdf
// does (its <scale> and <pose>). Every builder is a pure function of constants: the same triangles
// on every call and machine.
#include <cmath>
#include <cstddef>
#include <string>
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
}  // namespace vantage::detail

namespace vantage {
namespace {

using detail::addBox;
using detail::addCylinderY;
using detail::addLoft;
using detail::addPolygon;
using detail::addQuad;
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
  return {"car", "house", "facade", "helicopter", "suv", "house1", "water_tower"};
}

Scene builtinScene(const std::string& name) {
  if (name == "car") return carScene();
  if (name == "house") return houseScene();
  if (name == "facade") return facadeScene();
  if (name == "helicopter") return helicopterScene();
  if (name == "suv") return suvScene();
  if (name == "house1") return house1Scene();
  if (name == "water_tower") return waterTowerScene();
  std::string known;
  for (const auto& n : builtinSceneNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown built-in scene '" + name + "' (known: " + known + ")");
}

}  // namespace vantage
