#!/usr/bin/env python3
"""Judges a plan written by `uavplan plan` without uavplan's code: reads the
waypoints back from result.json's geodetic list and from mission.waypoints,
turns them into the map's own ENU metres (fresh_maps.Frame), and samples
every segment each 5 cm against the trees (cost-model.md: the distance to
the solid cylinder at least r_safe), the band over the terrain and the field
polygon. A 1 cm tolerance covers the two geodesies' difference."""
import json, math, os

TOL = 0.01


def inside(poly, x, y):
    hit = False
    for (x1, y1), (x2, y2) in zip(poly, poly[1:] + poly[:1]):
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            hit = not hit
    return hit


def edge_distance(poly, x, y):
    best = math.inf
    for (x1, y1), (x2, y2) in zip(poly, poly[1:] + poly[:1]):
        dx, dy = x2 - x1, y2 - y1
        t = max(0.0, min(1.0, ((x - x1) * dx + (y - y1) * dy) / (dx * dx + dy * dy)))
        best = min(best, math.hypot(x1 + t * dx - x, y1 + t * dy - y))
    return best


def check(out_dir, frame, world):
    """Problems found (empty: flyable) and the least clearance beyond r_safe."""
    r = json.load(open(os.path.join(out_dir, "result.json")))
    problems = []
    wpl = os.path.join(out_dir, "mission.waypoints")
    if not os.path.exists(wpl) or not os.path.exists(os.path.join(out_dir, "mission.plan")):
        problems.append("no vehicle file")
        rows = []
    else:
        rows = [l.split("\t") for l in open(wpl).read().splitlines()[1:]]
    geo = r["waypoints_geodetic"]
    nav = [(float(c[8]), float(c[9])) for c in rows[1:] if c[3] in ("16", "22")]
    if rows and (len(nav) != len(geo) or max(abs(a - g[0]) + abs(b - g[1]) for (a, b), g in zip(nav, geo)) > 1e-7):
        problems.append("mission.waypoints is not result.json's path")

    def to_enu(lat, lon):
        return (lon - frame.lon0) * frame.m_lon, (lat - frame.lat0) * frame.m_lat

    pts = [(*to_enu(g[0], g[1]), g[2]) for g in geo]
    # Trees by 10 m cells (or wider, for wide trees): a 2.5 km corridor of
    # 4,000 trees is checked in seconds, not by every tree at every sample.
    cell = max([10.0] + [t[2] + 5 for t in world["trees"]])
    grid = {}
    for t in world["trees"]:
        grid.setdefault((math.floor(t[0] / cell), math.floor(t[1] / cell)), []).append(t)

    def near(x, y):
        i, j = math.floor(x / cell), math.floor(y / cell)
        return [t for di in (-1, 0, 1) for dj in (-1, 0, 1) for t in grid.get((i + di, j + dj), ())]

    least = math.inf
    zmin, zmax = world["band"]
    for j in range(len(pts) - 1):
        a, b = pts[j], pts[j + 1]
        n = max(1, int(math.dist(a, b) / 0.05))
        for i in range(n + 1):
            p = [a[k] + (b[k] - a[k]) * i / n for k in range(3)]
            agl = p[2] - world["height"](p[0], p[1])
            if not zmin - TOL <= agl <= zmax + TOL:
                problems.append(f"segment {j}: {agl:.3f} m above the terrain, band [{zmin}, {zmax}]")
                break
            if not inside(world["polygon"], p[0], p[1]) and edge_distance(world["polygon"], p[0], p[1]) > TOL:
                problems.append(f"segment {j}: outside the field at ({p[0]:.2f}, {p[1]:.2f})")
                break
            for (tx, ty, tr, th) in near(p[0], p[1]):
                if abs(p[0] - tx) > tr + 5 or abs(p[1] - ty) > tr + 5:
                    continue
                top = world["height"](tx, ty) + th
                d = math.hypot(max(0.0, math.hypot(p[0] - tx, p[1] - ty) - tr), max(0.0, p[2] - top))
                least = min(least, d - world["r_safe"])
                if d < world["r_safe"] - TOL:
                    problems.append(f"segment {j}: {world['r_safe'] - d:.3f} m inside a tree's safety radius")
                    break
            else:
                continue
            break
    return problems, least
