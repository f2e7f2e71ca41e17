#!/usr/bin/env python3
"""Reads back every GCS file of a plan with tools others wrote (GDAL's ogrinfo,
Python's XML parser, a JSON schema validator) and checks that each position
matches result.json's waypoints_geodetic within 1 mm.

usage: check_gcs_files.py OUT_DIR SCHEMA"""
import json, math, os, re, subprocess, sys
import xml.etree.ElementTree as ET

import jsonschema

MM = 1e-3


def metres(a, b):
    """Distance between (lat, lon, alt) a and b, locally flat (fine for mm)."""
    dn = (a[0] - b[0]) * 111320.0
    de = (a[1] - b[1]) * 111320.0 * math.cos(math.radians(a[0]))
    return math.sqrt(dn * dn + de * de + (a[2] - b[2]) ** 2)


def same(name, got, want):
    assert len(got) == len(want), f"{name}: {len(got)} positions, result.json has {len(want)}"
    worst = max(metres(g, w) for g, w in zip(got, want))
    assert worst <= MM, f"{name}: a position is {worst * 1000:.3f} mm from result.json"
    print(f"{name}: {len(got)} positions, worst {worst * 1e3:.4f} mm")


def ogr_linestring(path):
    """The first LINESTRING Z that GDAL reads in the file, as (lat, lon, alt)."""
    out = subprocess.run(["ogrinfo", "-ro", "-al", "-geom=ISO_WKT", path], capture_output=True, text=True, check=True)
    m = re.search(r"LINESTRING Z \(([^)]*)\)", out.stdout)
    assert m, f"ogrinfo found no 3-D line in {path}"
    return [(float(y), float(x), float(z)) for x, y, z in (p.split() for p in m.group(1).split(","))]


def main(out_dir, schema):
    r = json.load(open(os.path.join(out_dir, "result.json")))
    want = [tuple(p) for p in r["waypoints_geodetic"]]

    same("mission.geojson (ogrinfo)", ogr_linestring(os.path.join(out_dir, "mission.geojson")), want)
    same("mission.kml (ogrinfo)", ogr_linestring(os.path.join(out_dir, "mission.kml")), want)

    ns = {"k": "http://www.opengis.net/kml/2.2"}
    root = ET.parse(os.path.join(out_dir, "mission.kml")).getroot()
    line = root.find(".//k:LineString", ns)
    assert line.find("k:altitudeMode", ns).text == "absolute", "the path's altitudeMode is not absolute"
    coords = [tuple(map(float, c.split(","))) for c in line.find("k:coordinates", ns).text.split()]
    same("mission.kml (XML)", [(c[1], c[0], c[2]) for c in coords], want)

    plan = json.load(open(os.path.join(out_dir, "mission.plan")))
    jsonschema.validate(plan, json.load(open(schema)))
    home = plan["mission"]["plannedHomePosition"]
    items = [i for i in plan["mission"]["items"] if i["command"] in (16, 22)]
    same("mission.plan", [(i["params"][4], i["params"][5], home[2] + i["params"][6]) for i in items], want)
    assert any(i["command"] == 178 for i in plan["mission"]["items"]), "no DO_CHANGE_SPEED in mission.plan"
    fence = plan["geoFence"]
    assert fence["polygons"][0]["inclusion"] is True and all(not c["inclusion"] for c in fence["circles"])

    rows = [l.split("\t") for l in open(os.path.join(out_dir, "mission.waypoints")).read().splitlines()[1:]]
    home_alt = float(rows[0][10])
    nav = [(float(c[8]), float(c[9]), home_alt + float(c[10])) for c in rows[1:] if c[3] in ("16", "22")]
    same("mission.waypoints", nav, want)
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
