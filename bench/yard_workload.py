"""Inputs of bench/yard.sh: scan poses and scoring candidates for the built-in `yard` and `hall`.

    yard_workload.py poses yard N OFFSET     N poses on the ring OFFSET m round the yard's object box
    yard_workload.py poses hall N            bench_scoring's N poses on the ellipse 4 m round the hall
    yard_workload.py candidates SCENE N OUT  N candidates (CSV x,y,z,yaw) where a robot could stand
    yard_workload.py roi SCENE               the scene's ROI as x0,y0,z0,x1,y1,z1

Poses are printed one `--pose=x,y,yaw` a line, for `vantage survey`, in full precision. Everything is a
function of the arguments (the candidates' draws are seeded): the same files on every run. Needs the
`vantage` Python package (PYTHONPATH=build/release/python) for the scenes' boxes and ground heights.
"""
import math
import random
import sys

import vantage

# The yard's lanes, free of everything but the ground up to 4 m above it (README, engine/src/
# builtin_yard.cpp; tests/engine/test_scene.cpp checks them): the spine and the two cross lanes.
YARD_LANES = [(-58.0, -2.5, 58.0, 2.5), (-19.5, -40.0, -14.5, 40.0), (14.5, -40.0, 19.5, 40.0)]


def ring_pose(box, offset, s):
    """The point at arc length s on the curve `offset` m round the box's plan (straight sides, quarter
    circles at the corners), anticlockwise from the middle of the south side, heading along it."""
    x0, y0, x1, y1 = box
    w, h, quarter = x1 - x0, y1 - y0, 0.5 * math.pi * offset
    s %= 2 * (w + h) + 4 * quarter
    # (length, start or corner centre, direction of a side or start angle of a corner)
    pieces = [(w / 2, (0.5 * (x0 + x1), y0 - offset), (1, 0)),
              (quarter, (x1, y0), -0.5 * math.pi),
              (h, (x1 + offset, y0), (0, 1)),
              (quarter, (x1, y1), 0.0),
              (w, (x1, y1 + offset), (-1, 0)),
              (quarter, (x0, y1), 0.5 * math.pi),
              (h, (x0 - offset, y1), (0, -1)),
              (quarter, (x0, y0), math.pi),
              (w / 2, (x0, y0 - offset), (1, 0))]
    for k, (length, origin, how) in enumerate(pieces):
        if s <= length or k == len(pieces) - 1:
            if isinstance(how, float):  # a corner
                a = how + s / offset
                return origin[0] + offset * math.cos(a), origin[1] + offset * math.sin(a), a + 0.5 * math.pi
            return origin[0] + s * how[0], origin[1] + s * how[1], math.atan2(how[1], how[0])
        s -= length


def poses(scene_name, n, offset):
    scene = vantage.Scene.builtin(scene_name)
    x0, y0, _, x1, y1, _ = scene.object_bounds
    out = []
    if scene_name == "hall":
        # bench_scoring's makeHallWorkload: the ellipse 4 m outside the box, the first south of it.
        cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
        a, b = 0.5 * (x1 - x0) + 4.0, 0.5 * (y1 - y0) + 4.0
        for k in range(n):
            t = -1.5707963267948966 + 6.283185307179586 * k / n
            out.append((cx + a * math.cos(t), cy + b * math.sin(t), t + 1.5707963267948966))
    else:
        length = 2 * (x1 - x0 + y1 - y0) + 2 * math.pi * offset
        for k in range(n):
            x, y, yaw = ring_pose((x0, y0, x1, y1), offset, length * k / n)
            out.append((x, y, math.atan2(math.sin(yaw), math.cos(yaw))))
    for x, y, yaw in out:
        print(f"--pose={x!r},{y!r},{yaw!r}")


def candidates(scene_name, n, path):
    scene = vantage.Scene.builtin(scene_name)
    x0, y0, _, x1, y1, _ = scene.object_bounds
    rng = random.Random(13)
    rows = []
    if scene_name == "hall":
        # bench_scoring's: on the ellipse's ground, 0.8-1.15 of its half-axes, random headings.
        cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
        a, b = 0.5 * (x1 - x0) + 4.0, 0.5 * (y1 - y0) + 4.0
        while len(rows) < n:
            t, f = 2 * math.pi * rng.random(), 0.8 + 0.35 * rng.random()
            rows.append((cx + f * a * math.cos(t), cy + f * b * math.sin(t)))
    else:
        # The yard: uniform over its lanes and the band 2-8 m round the object's box, where a legged robot
        # walks; the lanes run 40 m into the site, so about a third of the candidates stand among the
        # structures.
        band = [(x0 - 8, y0 - 8, x1 + 8, y0 - 2), (x0 - 8, y1 + 2, x1 + 8, y1 + 8),
                (x0 - 8, y0 - 2, x0 - 2, y1 + 2), (x1 + 2, y0 - 2, x1 + 8, y1 + 2)]
        rects = YARD_LANES + band
        areas = [(r[2] - r[0]) * (r[3] - r[1]) for r in rects]
        while len(rows) < n:
            r = rng.choices(rects, weights=areas)[0]
            rows.append((r[0] + (r[2] - r[0]) * rng.random(), r[1] + (r[3] - r[1]) * rng.random()))
    with open(path, "w") as f:
        f.write("x,y,z,yaw\n")
        for x, y in rows:
            z = scene.ground_height(x, y) + 0.7  # the sensor 0.70 m above the ground
            f.write(f"{x!r},{y!r},{z!r},{2 * math.pi * rng.random()!r}\n")


def main(argv):
    if len(argv) >= 3 and argv[0] == "poses":
        poses(argv[1], int(argv[2]), float(argv[3]) if len(argv) > 3 else 0.0)
    elif len(argv) == 4 and argv[0] == "candidates":
        candidates(argv[1], int(argv[2]), argv[3])
    elif len(argv) == 2 and argv[0] == "roi":
        print(",".join(repr(v) for v in vantage.Scene.builtin(argv[1]).roi))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
