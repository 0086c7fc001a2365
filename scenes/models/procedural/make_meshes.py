#!/usr/bin/python3
"""Writes the procedural meshes of the held-out scenes (scenes/held_out/), metres, +Z up, each object's
base on z = 0. Objects of the paper's subject (industrial plant) that no default of the planner was
chosen on, built after the defaults were:

- process_skid.obj: two vertical tanks, a horizontal vessel on saddles, pipe runs, a platform with
  handrails, a ladder, a pump and its motor on a steel base frame, about 7 x 3.5 x 4.2 m. Thin
  members (pipes of 6-8 cm, rails of 4 cm, rungs of 3 cm) beside large convex vessels, and parts
  hidden behind others from most bearings.
- pipe_rack.obj: a pipe rack 18 m long, 3 m wide and 5.5 m tall: eight portal frames 2.5 m apart,
  longitudinal beams on two tiers, a dozen pipes of 5-30 cm on the tiers, a cable tray, knee braces,
  two pipes rising from the ground and a ladder: longer than the robot's 12 m elevation window.

Deterministic: the same files on every run.

    /usr/bin/python3 scenes/models/procedural/make_meshes.py scenes/models/procedural
"""
import math
import os
import sys

verts = []
faces = []


def reset():
    verts.clear()
    faces.clear()


def v(p):
    verts.append(p)
    return len(verts)  # OBJ indices are 1-based


def quad(a, b, c, d):
    faces.append((a, b, c))
    faces.append((a, c, d))


def box(lo, hi):
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    p = [v((x, y, z)) for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)]
    # p index: x + 2y + 4z
    quad(p[0], p[2], p[3], p[1])  # bottom
    quad(p[4], p[5], p[7], p[6])  # top
    quad(p[0], p[1], p[5], p[4])  # y0
    quad(p[2], p[6], p[7], p[3])  # y1
    quad(p[0], p[4], p[6], p[2])  # x0
    quad(p[1], p[3], p[7], p[5])  # x1


def frame(u):
    """Two unit vectors perpendicular to the unit vector u."""
    a = (1.0, 0.0, 0.0) if abs(u[0]) < 0.9 else (0.0, 1.0, 0.0)
    e1 = (u[1] * a[2] - u[2] * a[1], u[2] * a[0] - u[0] * a[2], u[0] * a[1] - u[1] * a[0])
    n = math.sqrt(sum(c * c for c in e1))
    e1 = tuple(c / n for c in e1)
    e2 = (u[1] * e1[2] - u[2] * e1[1], u[2] * e1[0] - u[0] * e1[2], u[0] * e1[1] - u[1] * e1[0])
    return e1, e2


def cylinder(a, b, r, n=24, caps=True, top_cone=0.0):
    """A closed cylinder of radius r from point a to point b; with top_cone > 0 the end at b is a
    cone of that height instead of a flat cap (a vessel's head)."""
    d = tuple(b[i] - a[i] for i in range(3))
    length = math.sqrt(sum(c * c for c in d))
    u = tuple(c / length for c in d)
    e1, e2 = frame(u)
    ring = []
    for end in (a, b):
        ring.append([v(tuple(end[i] + r * (math.cos(2 * math.pi * k / n) * e1[i] +
                                           math.sin(2 * math.pi * k / n) * e2[i]) for i in range(3)))
                     for k in range(n)])
    for k in range(n):
        k1 = (k + 1) % n
        quad(ring[0][k], ring[0][k1], ring[1][k1], ring[1][k])
    if caps:
        c0 = v(a)
        for k in range(n):
            faces.append((c0, ring[0][(k + 1) % n], ring[0][k]))
        c1 = v(tuple(b[i] + top_cone * u[i] for i in range(3)))
        for k in range(n):
            faces.append((c1, ring[1][k], ring[1][(k + 1) % n]))


def process_skid():
    # Base frame: two long I-beams (as boxes) along x, four cross members, on z = 0.
    for y in (-1.6, 1.6):
        box((-3.4, y - 0.1, 0.0), (3.4, y + 0.1, 0.25))
    for x in (-3.3, -1.0, 1.2, 3.3):
        box((x - 0.1, -1.5, 0.0), (x + 0.1, 1.5, 0.25))

    # Two vertical tanks with conical heads.
    tanks = [(-2.0, -0.3, 0.75, 3.0), (0.0, 0.4, 0.6, 2.6)]
    for x, y, r, h in tanks:
        for dx, dy in ((-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)):  # legs
            box((x + dx * r * 1.2 - 0.04, y + dy * r * 1.2 - 0.04, 0.25), (x + dx * r * 1.2 + 0.04, y + dy * r * 1.2 + 0.04, 0.6))
        cylinder((x, y, 0.6), (x, y, 0.6 + h), r, n=32, top_cone=0.35 * r)

    # A horizontal vessel on two saddles.
    box((1.6, -0.5, 0.25), (1.8, 0.5, 0.75))
    box((2.8, -0.5, 0.25), (3.0, 0.5, 0.75))
    cylinder((1.2, 0.0, 1.2), (3.3, 0.0, 1.2), 0.5, n=28)

    # Pipe runs (8 cm and 6 cm): tank 1's head to tank 2 over a bridge, tank 2 down into the vessel, a
    # riser at the skid's corner with a bend over to the vessel, and a low line to the pump.
    cylinder((-2.0, -0.3, 3.9), (-2.0, -0.3, 4.1), 0.08)
    cylinder((-2.0, -0.3, 4.1), (0.0, -0.3, 4.1), 0.08)
    cylinder((0.0, -0.3, 4.1), (0.0, 0.4, 4.1), 0.08)
    cylinder((0.0, 0.4, 3.4), (0.0, 0.4, 4.1), 0.08)
    cylinder((0.6, 0.4, 1.6), (1.6, 0.4, 1.6), 0.06)
    cylinder((1.6, 0.4, 1.6), (1.6, 0.3, 1.6), 0.06)
    cylinder((3.2, -1.3, 0.25), (3.2, -1.3, 2.6), 0.07)
    cylinder((3.2, -1.3, 2.6), (2.4, -1.3, 2.6), 0.07)
    cylinder((2.4, -1.3, 2.6), (2.4, -0.3, 2.6), 0.07)
    cylinder((2.4, -0.3, 1.7), (2.4, -0.3, 2.6), 0.07)
    cylinder((-2.6, 1.1, 0.5), (-0.3, 1.1, 0.5), 0.06)
    cylinder((-2.0, 0.45, 0.9), (-2.0, 1.1, 0.5), 0.06)

    # A platform between the tanks at 2.2 m, with handrail posts and a top rail on its open sides.
    box((-1.3, -1.4, 2.15), (-0.5, 0.0, 2.2))
    for x, y in ((-1.28, -1.38), (-0.52, -1.38), (-1.28, -0.7), (-0.52, -0.7)):
        box((x - 0.02, y - 0.02, 2.2), (x + 0.02, y + 0.02, 3.2))
    box((-1.3, -1.40, 3.18), (-0.5, -1.36, 3.22))
    box((-1.30, -1.4, 3.18), (-1.26, 0.0, 3.22))
    box((-0.54, -1.4, 3.18), (-0.50, 0.0, 3.22))
    for x, y in ((-1.28, -0.05), (-0.52, -0.05)):  # platform posts down to the frame
        box((x - 0.03, y - 0.03, 0.25), (x + 0.03, y + 0.03, 2.15))
    box((-1.31, -1.43, 0.25), (-1.25, -1.37, 2.15))
    box((-0.55, -1.43, 0.25), (-0.49, -1.37, 2.15))

    # A ladder up to the platform on its south side: two 4 cm rails and 3 cm rungs every 0.3 m.
    for x in (-1.1, -0.7):
        box((x - 0.02, -1.62, 0.25), (x + 0.02, -1.58, 3.2))
    z = 0.5
    while z < 2.2:
        box((-1.1, -1.615, z - 0.015), (-0.7, -1.585, z + 0.015))
        z += 0.3

    # A pump and its motor on a plinth at the skid's west end.
    box((-3.2, 0.7, 0.25), (-2.4, 1.5, 0.35))
    box((-3.1, 0.85, 0.35), (-2.75, 1.35, 0.75))
    cylinder((-2.75, 1.1, 0.55), (-2.45, 1.1, 0.55), 0.15)



def pipe_rack():
    n_frames, bay, width = 8, 2.5, 3.0
    x0 = -bay * (n_frames - 1) / 2
    tiers = (3.0, 4.8)
    xs = [x0 + i * bay for i in range(n_frames)]
    for x in xs:
        for y in (-width / 2, width / 2):  # two columns, 20 cm H-sections as boxes, on plinths
            box((x - 0.25, y - 0.25, 0.0), (x + 0.25, y + 0.25, 0.3))
            box((x - 0.1, y - 0.1, 0.3), (x + 0.1, y + 0.1, tiers[1] + 0.25))
        for z in tiers:  # the frame's cross beams
            box((x - 0.1, -width / 2 - 0.1, z), (x + 0.1, width / 2 + 0.1, z + 0.25))
        for y, s in ((-width / 2, 1), (width / 2, -1)):  # knee braces under the lower beam
            a = (x, y + s * 0.1, tiers[0] - 0.6)
            b = (x, y + s * 0.7, tiers[0])
            cylinder(a, b, 0.05, n=8)
    for z in tiers:  # longitudinal beams along both sides
        for y in (-width / 2, width / 2):
            box((xs[0] - 0.1, y - 0.08, z + 0.05), (xs[-1] + 0.1, y + 0.08, z + 0.2))
    # Pipes on the tiers, along x, resting on the cross beams (radius, y).
    lower = [(0.15, -1.1), (0.15, -0.7), (0.1, -0.3), (0.3, 0.3), (0.08, 0.85), (0.05, 1.1)]
    upper = [(0.2, -1.0), (0.12, -0.5), (0.12, -0.15), (0.08, 0.3), (0.25, 0.9)]
    for z, pipes in ((tiers[0] + 0.25, lower), (tiers[1] + 0.25, upper)):
        for r, y in pipes:
            cylinder((xs[0] - 0.6, y, z + r), (xs[-1] + 0.6, y, z + r), r, n=16)
    # A cable tray on brackets on the south side of the upper tier.
    box((xs[0], -width / 2 - 0.6, tiers[1] - 0.4), (xs[-1], -width / 2 - 0.1, tiers[1] - 0.35))
    box((xs[0], -width / 2 - 0.6, tiers[1] - 0.35), (xs[-1], -width / 2 - 0.57, tiers[1] - 0.2))
    for x in xs:
        box((x - 0.03, -width / 2 - 0.6, tiers[1] - 0.35), (x + 0.03, -width / 2 - 0.1, tiers[1] - 0.3))
    # Two pipes rising from the ground into the lower tier, with their bends.
    for x, y, r in ((xs[2] + 1.2, -0.7, 0.15), (xs[5] + 0.8, 0.85, 0.08)):
        cylinder((x, y, 0.0), (x, y, tiers[0] + 0.25 + r), r, n=16)
    # A ladder up the first frame's north column to the lower tier.
    for y in (width / 2 + 0.25, width / 2 + 0.65):
        box((xs[0] - 0.35, y - 0.02, 0.0), (xs[0] - 0.31, y + 0.02, tiers[0] + 1.0))
    z = 0.3
    while z < tiers[0]:
        box((xs[0] - 0.35, width / 2 + 0.25, z - 0.015), (xs[0] - 0.31, width / 2 + 0.65, z + 0.015))
        z += 0.3


def write(path):
    with open(path, 'w') as f:
        f.write('# %s: written by make_meshes.py (procedural, no external data)\n' % os.path.basename(path))
        for p in verts:
            f.write('v %.4f %.4f %.4f\n' % p)
        for t in faces:
            f.write('f %d %d %d\n' % t)


if __name__ == '__main__':
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    for name, build in (('process_skid', process_skid), ('pipe_rack', pipe_rack)):
        reset()
        build()
        write(os.path.join(out, name + '.obj'))
        print('%s.obj: %d vertices, %d triangles' % (name, len(verts), len(faces)))
