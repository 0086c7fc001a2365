#!/usr/bin/env python3
# Expected geometry of the corpus scenes (scenes/corpus/<model>.yaml), derived independently of the
# project's mesh loader: this script uses no code of io/src/mesh_io.cpp, assimp or any other library,
# only the Python 3 standard library (bz2, xml.etree, json, math, struct).
#
# For each of the twelve osrf/gazebo_models meshes copied to scenes/models/<model>/<mesh>.bz2 it
#   1. decompresses the .bz2 and parses the mesh itself:
#      - Collada: <asset><unit meter=..>, the <visual_scene> named by <scene><instance_visual_scene>,
#        its <node> hierarchy with <matrix>, <translate>, <rotate>, <scale> (applied in document
#        order, parent x child), <instance_geometry> (and <instance_node>) of <geometry><mesh> with
#        <triangles>, <polylist>, <polygons> (polygons triangulated as fans: n corners -> n-2
#        triangles); <lines>/<linestrips> carry no triangles and are ignored. The up axis is NOT
#        applied (every mesh here is Z_UP anyway), as the project's loader keeps raw Z-up coordinates.
#        Only vertices referenced by triangle primitives are counted (assimp's Collada importer builds
#        its meshes from the primitives, so unreferenced <source> entries never reach the loader).
#      - Wavefront OBJ: `v` and `f` lines (f with n vertices -> n-2 fan triangles, negative indices
#        resolved); `l`/`p` lines ignored; only vertices referenced by faces counted.
#   2. applies unit x node matrices, then the scene placement p' = position + R(rpy)(scale * p), with
#      rpy extrinsic X, then Y, then Z (SDF <pose> order), exactly as the scene file states it;
#   3. prints one JSON line per model: vertices after deduplication by position (the transformed
#      coordinates in the mesh file's frame rounded to float32, as the loader deduplicates float
#      positions before the placement is applied), triangles, bbox_min / bbox_max (to 1 mm), size,
#      area_m2 (sum of triangle areas, world frame), the number of zero-area triangles (< 1e-12 m^2,
#      counted in `triangles` too), and, when
#      scenes/corpus/<model>.yaml exists, whether its object block matches the placement below, the
#      start pose, the xy distance from the start to the bounding box and to the nearest triangle's xy
#      footprint (0 would mean the robot stands under/inside part of the object), and the yaw that
#      faces the bounding-box centre.
#
# Usage:  /usr/bin/python3 scenes/corpus/expected_boxes.py [--nodes] [model ...]
#   --nodes  also prints, per Collada node holding geometry, its world-frame bounding box
#            (used to check that polaris_ranger_ev's wheels sit under its body).
#         /usr/bin/python3 scenes/corpus/expected_boxes.py --polaris-sdf
#   places polaris.dae's 9 submeshes as its model.sdf's links and visuals do in Gazebo (centring the
#   <center>true</center> ones) and prints, per part, how far that is from the scene's single placement.
#         /usr/bin/python3 scenes/corpus/expected_boxes.py --selftest
#   recomputes the stats of the three existing fixtures (house_1.dae, water_tower.dae, suv.obj) and
#   compares box, size, triangles and area with the numbers in their PROVENANCE.txt (vertex counts
#   are printed side by side; see selftest()).
import bz2
import json
import math
import os
import re
import struct
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
MODELS_DIR = os.path.normpath(os.path.join(HERE, "..", "models"))

# Placement of each mesh in its scene file, from the model's model.sdf (see each PROVENANCE.txt):
# scale = <mesh><scale>, position/rpy = the link <pose> composed with the visual <pose> (at most one
# of the two is non-zero in every model here, so they compose to a single pose).
HALF_PI_SDF = 1.57079632679
PLACEMENTS = {
    "ambulance": dict(mesh="ambulance.obj", scale=[0.0254, 0.0254, 0.0254], position=[0, 0, 0], rpy=[0, 0, 0]),
    "bus": dict(mesh="bus.obj", scale=[0.01, 0.01, 0.01], position=[0, 0, 0], rpy=[0, 0, 0]),
    "hatchback": dict(mesh="hatchback.obj", scale=[0.0254, 0.0254, 0.0254], position=[0, 0, 0],
                      rpy=[0, 0, HALF_PI_SDF]),
    "polaris_ranger_ev": dict(mesh="polaris.dae", scale=[1, 1, 1], position=[0, 0, 0], rpy=[0, 0, -1.570796]),
    "house_2": dict(mesh="house_2.dae", scale=[1.5, 1.5, 1.5], position=[0, 0, 0], rpy=[0, 0, 0]),
    "post_office": dict(mesh="post_office.dae", scale=[1, 1, 1], position=[0, 0, 0], rpy=[0, 0, 0]),
    "gas_station": dict(mesh="gas_station.dae", scale=[1, 1, 1], position=[0, 0, 0], rpy=[0, 0, 0]),
    "fire_station": dict(mesh="fire_station.dae", scale=[1, 1, 1], position=[0, 0, 0], rpy=[0, 0, 0]),
    "fast_food": dict(mesh="fast_food.dae", scale=[3, 3, 2], position=[0, 0, 3.15931296], rpy=[0, 0, 0]),
    "apartment": dict(mesh="apartment.dae", scale=[1, 1, 1], position=[0, 0, 0], rpy=[0, 0, 0]),
    "reactor": dict(mesh="reactor.dae", scale=[1, 1, 1], position=[0, 0, 0], rpy=[0, 0, 0]),
    # Lifted by 0.931039 m (not in model.sdf): its floor beams hang 0.931 m below the model origin.
    "truss_bridge": dict(mesh="truss_bridge.dae", scale=[1, 1, 1], position=[0, 0, 0.931039], rpy=[0, 0, 0]),
}

# ----------------------------------------------------------------------------------------- matrices


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def identity():
    return [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]


def translate(x, y, z):
    m = identity()
    m[0][3], m[1][3], m[2][3] = x, y, z
    return m


def scale(sx, sy, sz):
    m = identity()
    m[0][0], m[1][1], m[2][2] = sx, sy, sz
    return m


def rotate_axis(ax, ay, az, deg):
    n = math.sqrt(ax * ax + ay * ay + az * az)
    ax, ay, az = ax / n, ay / n, az / n
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    t = 1 - c
    m = identity()
    m[0][:3] = [t * ax * ax + c, t * ax * ay - s * az, t * ax * az + s * ay]
    m[1][:3] = [t * ax * ay + s * az, t * ay * ay + c, t * ay * az - s * ax]
    m[2][:3] = [t * ax * az - s * ay, t * ay * az + s * ax, t * az * az + c]
    return m


def rpy_matrix(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll): extrinsic X, then Y, then Z (SDF <pose>)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def apply(m, p):
    x, y, z = p
    return (m[0][0] * x + m[0][1] * y + m[0][2] * z + m[0][3],
            m[1][0] * x + m[1][1] * y + m[1][2] * z + m[1][3],
            m[2][0] * x + m[2][1] * y + m[2][2] * z + m[2][3])


def placement_matrix(pl):
    """4x4 of p' = position + R(rpy) (scale * p)."""
    r = rpy_matrix(*pl["rpy"])
    s = pl["scale"]
    m = identity()
    for i in range(3):
        for j in range(3):
            m[i][j] = r[i][j] * s[j]
        m[i][3] = pl["position"][i]
    return m

# ------------------------------------------------------------------------------------------ Collada


def strip_ns(root):
    for el in root.iter():
        if isinstance(el.tag, str) and "}" in el.tag:
            el.tag = el.tag.split("}", 1)[1]
    return root


def node_matrix(node):
    m = identity()
    for ch in node:
        vals = [float(v) for v in (ch.text or "").split()]
        if ch.tag == "matrix":
            m = mat_mul(m, [vals[0:4], vals[4:8], vals[8:12], vals[12:16]])
        elif ch.tag == "translate":
            m = mat_mul(m, translate(*vals))
        elif ch.tag == "rotate":
            m = mat_mul(m, rotate_axis(*vals))
        elif ch.tag == "scale":
            m = mat_mul(m, scale(*vals))
        elif ch.tag in ("lookat", "skew"):
            raise ValueError("unsupported Collada transform <%s>" % ch.tag)
    return m


def read_source(src):
    fa = src.find("float_array")
    data = [float(v) for v in fa.text.split()]
    acc = src.find("technique_common/accessor")
    stride = int(acc.get("stride", "1"))
    offset = int(acc.get("offset", "0"))
    count = int(acc.get("count"))
    return [tuple(data[offset + i * stride: offset + i * stride + 3]) for i in range(count)]


def geometry_polygons(geom):
    """Yield (positions list, list of polygons as position-index lists) for one <geometry>."""
    mesh = geom.find("mesh")
    if mesh is None:
        return
    sources = {s.get("id"): s for s in mesh.findall("source")}
    verts = {}
    for v in mesh.findall("vertices"):
        for inp in v.findall("input"):
            if inp.get("semantic") == "POSITION":
                verts[v.get("id")] = inp.get("source").lstrip("#")
    cache = {}
    for prim in mesh:
        if prim.tag not in ("triangles", "polylist", "polygons"):
            continue  # lines, linestrips: no surface
        inputs = prim.findall("input")
        stride = max(int(i.get("offset", "0")) for i in inputs) + 1
        vin = [i for i in inputs if i.get("semantic") == "VERTEX"][0]
        voff = int(vin.get("offset", "0"))
        sid = verts[vin.get("source").lstrip("#")]
        if sid not in cache:
            cache[sid] = read_source(sources[sid])
        pos = cache[sid]
        polys = []
        if prim.tag == "triangles":
            idx = [int(v) for v in prim.find("p").text.split()]
            corners = idx[voff::stride]
            polys = [corners[i:i + 3] for i in range(0, len(corners) - len(corners) % 3, 3)]
        elif prim.tag == "polylist":
            vc = [int(v) for v in prim.find("vcount").text.split()]
            idx = [int(v) for v in prim.find("p").text.split()]
            corners = idx[voff::stride]
            k = 0
            for n in vc:
                polys.append(corners[k:k + n])
                k += n
        else:  # polygons: one <p> per polygon (<ph> holes not supported)
            if prim.find("ph") is not None:
                raise ValueError("unsupported <ph> in <polygons>")
            for p in prim.findall("p"):
                idx = [int(v) for v in p.text.split()]
                polys.append(idx[voff::stride])
        yield pos, polys


def load_collada(data):
    """Returns (unit_meter, up_axis, parts): parts = [(node_name, world_matrix_in_metres, pos, polys)]."""
    root = strip_ns(ET.fromstring(data))
    unit_el = root.find("asset/unit")
    unit = float(unit_el.get("meter")) if unit_el is not None else 1.0
    up = (root.findtext("asset/up_axis") or "Y_UP").strip()
    geoms = {g.get("id"): g for g in root.iter("geometry")}
    lib_nodes = {n.get("id"): n for lib in root.findall("library_nodes") for n in lib.findall("node")}
    scenes = {vs.get("id"): vs for vs in root.iter("visual_scene")}
    inst = root.find("scene/instance_visual_scene")
    vs = scenes[inst.get("url").lstrip("#")] if inst is not None else list(scenes.values())[0]
    parts = []

    def walk(node, parent, name):
        m = mat_mul(parent, node_matrix(node))
        name = node.get("name") or node.get("id") or name
        for ig in node.findall("instance_geometry"):
            g = geoms[ig.get("url").lstrip("#")]
            for pos, polys in geometry_polygons(g):
                parts.append((name, m, pos, polys))
        for inn in node.findall("instance_node"):
            walk(lib_nodes[inn.get("url").lstrip("#")], m, name)
        for ch in node.findall("node"):
            walk(ch, m, name)

    for n in vs.findall("node"):
        walk(n, scale(unit, unit, unit), None)
    return unit, up, parts

# ---------------------------------------------------------------------------------------------- OBJ


def load_obj(data):
    pos, polys = [], []
    for line in data.decode("utf-8", "replace").splitlines():
        t = line.split()
        if not t:
            continue
        if t[0] == "v":
            pos.append((float(t[1]), float(t[2]), float(t[3])))
        elif t[0] == "f":
            idx = []
            for c in t[1:]:
                i = int(c.split("/")[0])
                idx.append(i - 1 if i > 0 else len(pos) + i)
            polys.append(idx)
    return 1.0, None, [(None, identity(), pos, polys)]

# --------------------------------------------------------------------------------------------- stats


def f32(v):
    return struct.unpack("<3f", struct.pack("<3f", *v))


def world_triangles(parts, place):
    """Yields (node_name, (a, b, c) in the world frame, (a, b, c) in the mesh file's frame: unit and
    node matrices applied, no placement); polygons triangulated as fans."""
    for name, m, pos, polys in parts:
        full = mat_mul(place, m)
        cache = {}

        def w(i):
            if i not in cache:
                cache[i] = (apply(full, pos[i]), apply(m, pos[i]))
            return cache[i]
        for poly in polys:
            for k in range(1, len(poly) - 1):
                a, b, c = w(poly[0]), w(poly[k]), w(poly[k + 1])
                yield name, (a[0], b[0], c[0]), (a[1], b[1], c[1])


def tri_area(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    cx = u[1] * v[2] - u[2] * v[1]
    cy = u[2] * v[0] - u[0] * v[2]
    cz = u[0] * v[1] - u[1] * v[0]
    return 0.5 * math.sqrt(cx * cx + cy * cy + cz * cz)


def r3(v):
    return [round(x, 3) + 0.0 for x in v]


def stats(tris):
    lo = [math.inf] * 3
    hi = [-math.inf] * 3
    area = 0.0
    degenerate = 0
    keys = set()
    for _, t, tm in tris:
        for q in tm:
            keys.add(f32(q))  # the loader deduplicates float positions in the mesh file's frame
        for p in t:
            for i in range(3):
                lo[i] = min(lo[i], p[i])
                hi[i] = max(hi[i], p[i])
        a = tri_area(*t)
        area += a
        degenerate += a < 1e-12
    return dict(vertices=len(keys), triangles=len(tris), bbox_min=r3(lo), bbox_max=r3(hi),
                size=r3([hi[i] - lo[i] for i in range(3)]), area_m2=round(area, 1),
                zero_area_triangles=degenerate)


def load_mesh(path):
    with open(path, "rb") as f:
        data = f.read()
    if path.endswith(".bz2"):
        data = bz2.decompress(data)
        path = path[:-4]
    if path.lower().endswith(".dae"):
        return load_collada(data)
    if path.lower().endswith(".obj"):
        return load_obj(data)
    raise ValueError("unsupported mesh " + path)

# ---------------------------------------------------------------------------- scene file cross-check


def parse_scene(path):
    """Minimal reader of the corpus scene files (flat keys, the object block, inline lists)."""
    out, obj, section = {}, {}, None
    for raw in open(path, encoding="utf-8"):
        line = raw.split("#", 1)[0].rstrip()
        if not line.strip():
            continue
        indent = len(line) - len(line.lstrip())
        key, _, val = line.strip().partition(":")
        val = val.strip()
        if indent == 0:
            section = key
            if val:
                out[key] = val
        elif section == "object":
            obj[key] = val
    def num(v):
        if v.startswith("["):
            return [float(x) for x in v.strip("[]").split(",")]
        return float(v)
    scene = {"start": num(out["start"]), "mesh": obj.get("mesh")}
    s = num(obj["scale"]) if "scale" in obj else 1.0
    scene["scale"] = s if isinstance(s, list) else [s, s, s]
    scene["position"] = num(obj["position"]) if "position" in obj else [0.0, 0.0, 0.0]
    scene["rpy"] = num(obj["rpy"]) if "rpy" in obj else [0.0, 0.0, 0.0]
    return scene


def point_tri_dist2d(p, a, b, c):
    def cross(o, u, v):
        return (u[0] - o[0]) * (v[1] - o[1]) - (u[1] - o[1]) * (v[0] - o[0])
    d1, d2, d3 = cross(a, b, p), cross(b, c, p), cross(c, a, p)
    flat = abs(cross(a, b, c)) < 1e-12  # vertical or degenerate triangle: its footprint is a segment
    if not flat and ((d1 >= 0 and d2 >= 0 and d3 >= 0) or (d1 <= 0 and d2 <= 0 and d3 <= 0)):
        return 0.0

    def seg(u, v):
        dx, dy = v[0] - u[0], v[1] - u[1]
        L = dx * dx + dy * dy
        t = 0.0 if L == 0 else max(0.0, min(1.0, ((p[0] - u[0]) * dx + (p[1] - u[1]) * dy) / L))
        return math.hypot(p[0] - u[0] - t * dx, p[1] - u[1] - t * dy)
    return min(seg(a, b), seg(b, c), seg(c, a))


def start_check(tris, st, start):
    x, y = start[0], start[1]
    lo, hi = st["bbox_min"], st["bbox_max"]
    dx = max(lo[0] - x, 0.0, x - hi[0])
    dy = max(lo[1] - y, 0.0, y - hi[1])
    foot = min(point_tri_dist2d((x, y), *t) for _, t, _ in tris)
    cx, cy = (lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2
    return dict(start=start, start_to_bbox_xy_m=round(math.hypot(dx, dy), 3),
                start_to_footprint_m=round(foot, 3),
                yaw_to_centre=round(math.atan2(cy - y, cx - x), 4),
                start_yaw_error=round(math.remainder(start[2] - math.atan2(cy - y, cx - x), 2 * math.pi), 4))

# ------------------------------------------------------- polaris_ranger_ev: one placement vs Gazebo


def sdf_pose(el):
    text = el.findtext("pose") if el is not None else None
    v = [float(x) for x in text.split()] if text else [0.0] * 6
    m = identity()
    r = rpy_matrix(*v[3:])
    for i in range(3):
        m[i][:3] = r[i]
        m[i][3] = v[i]
    return m


def nearest(grid, h, p):
    k = tuple(int(math.floor(x / h)) for x in p)
    best, r = math.inf, 1
    while True:
        for dx in range(-r, r + 1):
            for dy in range(-r, r + 1):
                for dz in range(-r, r + 1):
                    for q in grid.get((k[0] + dx, k[1] + dy, k[2] + dz), ()):
                        best = min(best, math.dist(p, q))
        if best <= r * h or r > 60:
            return best
        r += 1


def hausdorff(a, b, h=0.02):
    """Symmetric Hausdorff distance between two vertex sets (correspondence-free)."""
    ga, gb = {}, {}
    for p in a:
        ga.setdefault(tuple(int(math.floor(x / h)) for x in p), []).append(p)
    for p in b:
        gb.setdefault(tuple(int(math.floor(x / h)) for x in p), []).append(p)
    return max(max(nearest(gb, h, p) for p in a), max(nearest(ga, h, p) for p in b))


def polaris_check():
    """Gazebo draws polaris.dae as 9 <submesh> visuals, each in its own link: the submesh's vertices
    (node transforms baked in), moved so that their box centre is at 0 when <center>true</center>,
    then placed by link pose x visual pose. Compares that with the scene's single placement of the
    whole file and prints, per part, the centroid shift and the vertex-set Hausdorff distance."""
    name = "polaris_ranger_ev"
    pl = PLACEMENTS[name]
    _, _, parts = load_mesh(os.path.join(MODELS_DIR, name, pl["mesh"] + ".bz2"))
    model = strip_ns(ET.parse(os.path.join(MODELS_DIR, name, "model.sdf")).getroot()).find("model")
    sub = {}
    for link in model.findall("link"):
        for vis in link.findall("visual"):
            sm = vis.find("geometry/mesh/submesh")
            if sm is not None:
                sub[sm.findtext("name")] = (link.get("name"), mat_mul(sdf_pose(link), sdf_pose(vis)),
                                            (sm.findtext("center") or "").strip() == "true")
    place = placement_matrix(pl)
    for node, m, pos, polys in parts:
        pts = [apply(m, pos[i]) for i in sorted(set(i for p in polys for i in p))]
        c = [(min(p[k] for p in pts) + max(p[k] for p in pts)) / 2 for k in range(3)]
        link, t, centre = sub[node]
        gz = [apply(t, [p[k] - (c[k] if centre else 0.0) for k in range(3)]) for p in pts]
        ours = [apply(place, p) for p in pts]
        cg = [sum(p[k] for p in gz) / len(gz) for k in range(3)]
        co = [sum(p[k] for p in ours) / len(ours) for k in range(3)]
        print(json.dumps({"submesh": node, "link": link, "centred": centre, "gazebo_centroid": r3(cg),
                          "scene_centroid": r3(co), "centroid_shift_m": round(math.dist(cg, co), 3),
                          "hausdorff_m": round(hausdorff(gz, ours), 3),
                          "gazebo_zmin": round(min(p[2] for p in gz), 3), "scene_zmin": round(min(p[2] for p in ours), 3)}))
    return 0

# --------------------------------------------------------------------------------------------- main


def report(name, path, place, nodes=False, scene_path=None):
    unit, up, parts = load_mesh(path)
    m = placement_matrix(place)
    tris = list(world_triangles(parts, m))
    out = {"name": name, "mesh": os.path.basename(path), "unit_m": unit, "up_axis": up}
    out.update(stats(tris))
    if scene_path and os.path.exists(scene_path):
        sc = parse_scene(scene_path)
        out["scene_placement_matches"] = all(
            all(abs(a - b) < 1e-12 for a, b in zip(sc[k], place[k])) for k in ("scale", "position", "rpy")
        ) and os.path.basename(sc["mesh"]) == os.path.basename(path)
        out.update(start_check(tris, out, sc["start"]))
    print(json.dumps(out))
    if nodes:
        by = {}
        for tri in tris:
            by.setdefault(tri[0], []).append(tri)
        for n, ts in by.items():
            s = stats(ts)
            c = [round((a + b) / 2, 3) for a, b in zip(s["bbox_min"], s["bbox_max"])]
            print(json.dumps({"node": n, "triangles": s["triangles"], "bbox_min": s["bbox_min"],
                              "bbox_max": s["bbox_max"], "centre": c, "size": s["size"]}))
    return out


def selftest():
    cases = [("house_1", "house_1/house_1.dae", dict(scale=[1.5] * 3, position=[0, 0, 0], rpy=[0, 0, 0])),
             ("industrial_water_tower", "industrial_water_tower/water_tower.dae",
              dict(scale=[1, 1, 1], position=[0, 0, 0], rpy=[0, 0, 0])),
             ("car_suv", "car_suv/suv.obj", dict(scale=[0.06] * 3, position=[0, 0, 0], rpy=[0, 0, 0]))]
    ok = True
    for name, rel, place in cases:
        got = report(name, os.path.join(MODELS_DIR, rel), place)
        text = open(os.path.join(MODELS_DIR, name, "PROVENANCE.txt"), encoding="utf-8").read()
        want = json.loads(re.search(r"Expected stats \(metres, \+Z up\): (\{.*\})", text).group(1))
        # Vertices are reported, not compared: house_1's PROVENANCE gives 1174, the number of entries
        # of its position array, which holds two exact duplicates (1172 distinct positions).
        same = all(got[k] == want[k] for k in want if k not in ("area_m2", "vertices")) and \
            abs(got["area_m2"] - want["area_m2"]) <= 0.1
        ok &= same
        print(json.dumps({"selftest": name, "box_triangles_area_match_provenance": same,
                          "vertices": got["vertices"], "provenance_vertices": want["vertices"]}))
    return 0 if ok else 1


def main(argv):
    if "--selftest" in argv:
        return selftest()
    if "--polaris-sdf" in argv:
        return polaris_check()
    nodes = "--nodes" in argv
    names = [a for a in argv if not a.startswith("--")] or list(PLACEMENTS)
    for name in names:
        place = PLACEMENTS[name]
        report(name, os.path.join(MODELS_DIR, name, place["mesh"] + ".bz2"), place, nodes,
               os.path.join(HERE, name + ".yaml"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
