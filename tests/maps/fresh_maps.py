#!/usr/bin/env python3
"""Geodetic map classes for the quality sweep that no planner option was tuned
on (issue 15): a concave L-shaped field, a slalom of staggered rows, low
shrubs among tall trees, start and goal each beside a tree, a long strip, a
pentagon field at 60.7 N, a ridge with trees on its slopes, a U-shaped
trap across the straight line, a 12 x 25 orchard block (and the same
turned 37 degrees) entered from south-west of every tree, and a 2.5 km
corridor of 4,000 trees (issue 29). Each map's place, jitter and trees come from
a seed, so a new seed is a map nobody has seen.

Each class returns (mission text, files beside it, trees in ENU metres, the
field polygon in ENU, the terrain function) so that an independent check
(independent_check.py) can judge the plan without uavplan's code."""
import math, random


class Frame:
    """Local ENU metres <-> lat/lon near (lat0, lon0), the field's south-west corner."""

    def __init__(self, lat0, lon0):
        self.lat0, self.lon0 = lat0, lon0
        self.m_lat = 111132.92 - 559.82 * math.cos(2 * math.radians(lat0)) + 1.175 * math.cos(4 * math.radians(lat0))
        self.m_lon = 111412.84 * math.cos(math.radians(lat0)) - 93.5 * math.cos(3 * math.radians(lat0))

    def ll(self, x, y):
        return self.lat0 + y / self.m_lat, self.lon0 + x / self.m_lon


def _mission(name, frame, polygon, start, goal, trees, terrain="terrain: {flat_m: 0.0}", planner=""):
    corners = ", ".join("[%.9f, %.9f]" % frame.ll(x, y) for x, y in polygon)
    lines = [f"name: {name}", "frame: geodetic", "area:", f"  corners: [{corners}]", "  ref_alt_m: 0.0",
             "  height_m: 40.0", terrain]
    for key, (x, y) in (("start", start), ("goal", goal)):
        lines.append("%s: {lat: %.9f, lon: %.9f, agl_m: 2.0}" % ((key,) + frame.ll(x, y)))
    lines += ["altitude_band_m: [0.5, 4.0]", "obstacles:"]
    lines += ["  - {id: t%d, lat: %.9f, lon: %.9f, radius_m: %.2f, height_m: %.2f}" % ((i,) + frame.ll(x, y) + (r, h))
              for i, (x, y, r, h) in enumerate(trees)]
    lines += ["vehicle: {safety_radius_m: 0.5, cruise_speed_mps: 3.0}", planner]
    return "\n".join(lines) + "\n"


def _clear_of(points, x, y, r, gap=3.0):
    return all(math.hypot(x - px, y - py) > r + gap for px, py in points)


def l_field(rng, frame):
    w, notch = rng.uniform(70, 90), rng.uniform(0.55, 0.7)
    poly = [(0, 0), (w, 0), (w, w * (1 - notch)), (w * (1 - notch), w * (1 - notch)), (w * (1 - notch), w), (0, w)]
    start, goal = (w - 6, 6), (6, w - 6)
    arm = w * (1 - notch)
    trees = []
    for _ in range(10):
        x, y = (rng.uniform(3, w - 3), rng.uniform(3, arm - 3)) if rng.random() < 0.5 else \
            (rng.uniform(3, arm - 3), rng.uniform(3, w - 3))
        r = rng.uniform(0.8, 1.6)
        if _clear_of([start, goal] + [(t[0], t[1]) for t in trees], x, y, r):
            trees.append((x, y, r, rng.uniform(5, 9)))
    return poly, start, goal, trees


def slalom(rng, frame):
    gates, depth = 7, rng.uniform(36, 44)
    length = 20 + 16 * gates
    poly = [(0, 0), (length, 0), (length, depth), (0, depth)]
    start, goal = (4, depth / 2), (length - 4, depth / 2)
    trees = []
    for g in range(gates):
        x = 18 + 16 * g + rng.uniform(-1, 1)
        gap = rng.uniform(7, 9)
        lo, hi = (0.0, depth - gap) if g % 2 == 0 else (gap, depth)
        y = lo + 1.0
        while y < hi - 0.5:
            trees.append((x, y, 1.2, rng.uniform(7, 10)))
            y += 2.2  # trunk to trunk: no way between them
    return poly, start, goal, trees


def mixed(rng, frame):
    w, d = rng.uniform(70, 100), rng.uniform(40, 55)
    start, goal = (4, rng.uniform(5, d - 5)), (w - 4, rng.uniform(5, d - 5))
    trees = []
    for i in range(5):
        x = 12 + (w - 24) * (i + 0.5) / 5
        y = rng.uniform(2, 5)
        while y < d - 2:
            low = rng.random() < 0.5  # a shrub whose top + r_safe is under the band's top: flown over
            r = rng.uniform(0.8, 1.4) if low else rng.uniform(1.2, 1.9)
            if _clear_of([start, goal], x, y, r):
                trees.append((x + rng.uniform(-0.6, 0.6), y, r, rng.uniform(1.2, 2.4) if low else rng.uniform(6, 9)))
            y += rng.uniform(5.5, 8.0)
    return [(0, 0), (w, 0), (w, d), (0, d)], start, goal, trees


def beside(rng, frame):
    poly, start, goal, trees = mixed(rng, frame)
    trees = [t for t in trees if t[3] > 3]
    for (px, py), side in ((start, 1), (goal, -1)):
        r = rng.uniform(1.2, 1.8)
        a = rng.uniform(-1.0, 1.0)
        dist = r + 0.5 + rng.uniform(0.2, 0.5)  # just outside r + r_safe
        trees.append((px + side * dist * math.cos(a), py + dist * math.sin(a), r, 8.0))
    trees = [t for t in trees if all(0 < c < m for c, m in ((t[0], poly[1][0]), (t[1], poly[2][1])))]
    return poly, start, goal, trees


def strip(rng, frame):
    length, d = 1000.0, 40.0
    start, goal = (5, rng.uniform(8, 32)), (length - 5, rng.uniform(8, 32))
    trees = [(x, 20 + rng.uniform(-1, 1), rng.uniform(1, 1.6), 8.0) for x in range(30, 980, 25)]
    return [(0, 0), (length, 0), (length, d), (0, d)], start, goal, trees


def pentagon(rng, frame):
    R, c = 45.0, (50.0, 50.0)
    turn = rng.uniform(0, 2 * math.pi)
    poly = [(c[0] + R * math.cos(turn + 2 * math.pi * k / 5), c[1] + R * math.sin(turn + 2 * math.pi * k / 5))
            for k in range(5)]
    start = tuple(c[i] + 0.8 * (poly[0][i] - c[i]) for i in range(2))
    goal = tuple(c[i] + 0.8 * ((poly[2][i] + poly[3][i]) / 2 - c[i]) for i in range(2))
    trees = []
    for _ in range(25):
        x, y = c[0] + rng.uniform(-30, 30), c[1] + rng.uniform(-30, 30)
        r = rng.uniform(0.8, 1.6)
        if _clear_of([start, goal] + [(t[0], t[1]) for t in trees], x, y, r):
            trees.append((x, y, r, rng.uniform(5, 9)))
    return poly, start, goal, trees


def ridge_height(x, y, top, at):
    return top * math.exp(-((x - at) / 14.0) ** 2)


def ridge(rng, frame):
    w, d = 100.0, 60.0
    top, at = rng.uniform(10, 16), rng.uniform(45, 55)
    start, goal = (5, rng.uniform(10, 50)), (w - 5, rng.uniform(10, 50))
    trees = []
    for _ in range(14):
        x, y = at + rng.choice([-1, 1]) * rng.uniform(4, 20), rng.uniform(4, d - 4)
        r = rng.uniform(0.8, 1.5)
        if _clear_of([start, goal] + [(t[0], t[1]) for t in trees], x, y, r):
            trees.append((x, y, r, rng.uniform(5, 8)))
    return [(0, 0), (w, 0), (w, d), (0, d)], start, goal, trees, (top, at)


def u_trap(rng, frame):
    w, d = rng.uniform(80, 100), 60.0
    start, goal = (5, d / 2), (w - 5, d / 2)
    cx, half = w / 2 + rng.uniform(-5, 5), rng.uniform(9, 12)
    trees = []
    for k in range(-5, 6):  # the back wall across the line, the arms towards the start
        trees.append((cx + half, d / 2 + k * 2.0 * half / 10, 1.1, 8.0))
    for side in (-1, 1):
        for k in range(0, 10):
            trees.append((cx + half - k * 2.0 * half / 10 - 2.0, d / 2 + side * half, 1.1, 8.0))
    return [(0, 0), (w, 0), (w, d), (0, d)], start, goal, trees


def _turned(points, angle_deg, about):
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    return [(about[0] + c * (x - about[0]) - s * (y - about[1]), about[1] + s * (x - about[0]) + c * (y - about[1]))
            for x, y in points]


def orchard_block(rng, frame, angle_deg=0.0):
    """12 rows of 25 trees, the start south-west of every tree and the goal
    north-east of all (issue 29: the neighbour search skipped the start's
    cells there), the whole block turned by angle_deg in a field turned
    with it."""
    row_gap, tree_gap = rng.uniform(5.5, 7.0), rng.uniform(4.4, 5.2)
    w, d = 24 * tree_gap + 20, 11 * row_gap + 20
    trees = [(10 + i * tree_gap + rng.uniform(-0.2, 0.2), 10 + j * row_gap + rng.uniform(-0.2, 0.2),
              rng.uniform(1.0, 1.4), rng.uniform(5, 8)) for j in range(12) for i in range(25)]
    start, goal = (rng.uniform(2, 6), rng.uniform(2, 6)), (w - rng.uniform(2, 6), d - rng.uniform(2, 6))
    poly = [(0, 0), (w, 0), (w, d), (0, d)]
    if angle_deg:
        about = (w / 2, d / 2)
        poly = _turned(poly, angle_deg, about)
        start, goal = _turned([start, goal], angle_deg, about)
        trees = [(x, y, r, h) for (x, y), (_, _, r, h) in zip(_turned([t[:2] for t in trees], angle_deg, about), trees)]
    return poly, start, goal, trees


def orchard_block_turned(rng, frame):
    return orchard_block(rng, frame, 37.0)


def corridor(rng, frame, length=2500.0, count=4000, d=40.0):
    """A long corridor `d` m wide, `count` trees scattered in it (issue 29:
    2.5 km and 4,000 trees needed 72 straight pieces and 172 arcs)."""
    start, goal = (3, rng.uniform(0.25 * d, 0.75 * d)), (length - 3, rng.uniform(0.25 * d, 0.75 * d))
    trees = []
    while len(trees) < count:
        x, y, r = rng.uniform(8, length - 8), rng.uniform(2, d - 2), rng.uniform(0.9, 1.5)
        if _clear_of([start, goal], x, y, r, 2.0):
            trees.append((x, y, r, rng.uniform(5, 9)))
    return [(0, 0), (length, 0), (length, d), (0, d)], start, goal, trees


CLASSES = {"L-shaped field": l_field, "7-gate slalom": slalom, "shrubs and tall trees": mixed,
           "start and goal beside trees": beside, "1 km strip": strip, "pentagon at 60.7 N": pentagon,
           "ridge with trees": ridge, "U-shaped trap": u_trap,
           "orchard block 12x25": orchard_block, "orchard block turned 37 deg": orchard_block_turned,
           "2.5 km corridor (4,000 trees)": corridor}


def make_frame(name, seed):
    """Where on Earth the map of this class and seed lies: its local origin."""
    rng = random.Random(seed * 7919 + sum(map(ord, name)))
    return (60.7 if "60.7" in name else rng.uniform(-45, 50)), rng.uniform(-170, 170)


def make(name, seed):
    """Mission text, {file name: text} to write beside it, and the world for the independent check."""
    frame = Frame(*make_frame(name, seed))
    rng = random.Random(seed * 104729 + sum(map(ord, name)))
    made = CLASSES[name](rng, frame)
    poly, start, goal, trees = made[:4]
    files, terrain_text, height = {}, "terrain: {flat_m: 0.0}", (lambda x, y: 0.0)
    if len(made) > 4:
        top, at = made[4]
        cell, nx, ny = 1.0, 102, 62
        rows = [" ".join("%.6f" % ridge_height(-1 + i * cell, -1 + (ny - 1 - j) * cell, top, at) for i in range(nx))
                for j in range(ny)]
        files["ridge.asc"] = (f"ncols {nx}\nnrows {ny}\nxllcenter -1\nyllcenter -1\ncellsize {cell}\n" +
                              "\n".join(rows) + "\n")
        terrain_text = "terrain: {grid: ridge.asc}"
        # The mission's terrain is the grid: bilinear between cell centres
        # (mission-file.md), not the smooth ridge it was sampled from.
        values = [[ridge_height(-1 + i * cell, -1 + j * cell, top, at) for i in range(nx)] for j in range(ny)]

        def height(x, y):
            fx, fy = min(max((x + 1) / cell, 0), nx - 1.000001), min(max((y + 1) / cell, 0), ny - 1.000001)
            i, j = int(fx), int(fy)
            u, v = fx - i, fy - j
            return ((1 - u) * (1 - v) * values[j][i] + u * (1 - v) * values[j][i + 1] +
                    (1 - u) * v * values[j + 1][i] + u * v * values[j + 1][i + 1])
    text = _mission(name.replace(" ", "-").replace(".", ""), frame, poly, start, goal, trees, terrain_text)
    return text, files, {"polygon": poly, "trees": trees, "height": height, "r_safe": 0.5, "band": (0.5, 4.0)}
