#!/usr/bin/env python3
"""Writes examples/forest-300.yaml: a SYNTHETIC 150 x 150 m forest of 300
trees (seeded, so the file is reproducible), start and goal in opposite
corners, the orchard's altitude band. The benchmark map of issue 7's
"300-tree forest" target (docs/results.md)."""
import os, random

rng = random.Random(300)
trees = []
while len(trees) < 300:
    x, y, r = rng.uniform(8, 142), rng.uniform(8, 142), rng.uniform(0.6, 1.8)
    if all((x - a) ** 2 + (y - b) ** 2 > (r + c + 0.6) ** 2 for a, b, c, _ in trees):
        trees.append((x, y, r, rng.uniform(5, 9)))
lines = ["# A SYNTHETIC forest of 300 trees over 150 x 150 m (examples/make_forest.py).",
         "name: forest-300", "frame: enu", "area: {size_m: [150, 150], height_m: 30}",
         "start: {x: 3, y: 3, agl_m: 2}", "goal: {x: 147, y: 147, agl_m: 2}", "altitude_band_m: [0.5, 4.0]",
         "obstacles:"]
lines += [f"  - {{id: tree-{i + 1:03d}, x: {x:.2f}, y: {y:.2f}, radius_m: {r:.2f}, height_m: {h:.1f}}}"
          for i, (x, y, r, h) in enumerate(trees)]
open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "forest-300.yaml"), "w").write("\n".join(lines) + "\n")
