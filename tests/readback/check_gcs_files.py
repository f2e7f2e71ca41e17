#!/usr/bin/env python3
"""Reads back every GCS and GIS file of a plan with tools others wrote (GDAL's
ogrinfo and ogr2ogr, Python's XML parser, a JSON schema validator) and checks
that each position matches result.json's waypoints_geodetic within 1 mm, and
that each GIS file converts with ogr2ogr as it is (no filter, no layer
chosen): every GeoJSON layer to GPX, Shapefile and GeoPackage, the KML to
Shapefile and GeoPackage, each with every feature.

usage: check_gcs_files.py OUT_DIR SCHEMA"""
import concurrent.futures, json, math, os, re, subprocess, sys, tempfile
import xml.etree.ElementTree as ET

import jsonschema

MM = 1e-3
LAYERS = {"mission-field.geojson": "LINESTRING", "mission-trees.geojson": "POINT",
          "mission-path.geojson": "LINESTRING", "mission-waypoints.geojson": "POINT"}
KML_FOLDERS = ("field", "trees", "margins", "path", "waypoints")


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


def horizontal_gap(centre, a, b):
    """Horizontal metres from centre (lat, lon) to segment a-b (lat, lon, alt), locally flat."""
    k = 111320.0 * math.cos(math.radians(centre[0]))
    to_xy = lambda p: ((p[1] - centre[1]) * k, (p[0] - centre[0]) * 111320.0)
    (ax, ay), (bx, by) = to_xy(a), to_xy(b)
    dx, dy = bx - ax, by - ay
    t = max(0.0, min(1.0, -(ax * dx + ay * dy) / (dx * dx + dy * dy))) if dx or dy else 0.0
    return math.hypot(ax + t * dx, ay + t * dy)


def ogrinfo(path, *layers):
    return subprocess.run(["ogrinfo", "-ro", "-al", "-geom=ISO_WKT", path, *layers], capture_output=True, text=True,
                          check=True).stdout


def ogr_linestring(path, *layers):
    """The first LINESTRING Z that GDAL reads in the file, as (lat, lon, alt)."""
    m = re.search(r"LINESTRING Z \(([^)]*)\)", ogrinfo(path, *layers))
    assert m, f"ogrinfo found no 3-D line in {path}"
    return [(float(y), float(x), float(z)) for x, y, z in (p.split() for p in m.group(1).split(","))]


def ogr_points(path):
    return [(float(y), float(x), float(z)) for x, y, z in re.findall(r"POINT Z \(([-\d.e]+) ([-\d.e]+) ([-\d.e]+)\)",
                                                                      ogrinfo(path))]


def feature_counts(path):
    """Layer name -> feature count, as GDAL reads the file."""
    out = subprocess.run(["ogrinfo", "-ro", "-al", "-so", path], capture_output=True, text=True, check=True).stdout
    return dict(zip(re.findall(r"Layer name: (.*)", out), map(int, re.findall(r"Feature Count: (\d+)", out))))


def converts(src, formats):
    """ogr2ogr SRC to each format, as a user would type it; every feature arrives."""
    total = sum(feature_counts(src).values())

    def one(fmt, name):
        with tempfile.TemporaryDirectory() as tmp:
            dst = os.path.join(tmp, name)
            run = subprocess.run(["ogr2ogr", "-f", fmt, dst, src], capture_output=True, text=True)
            assert run.returncode == 0, f"ogr2ogr -f {fmt} {os.path.basename(src)}: {run.stderr.strip()}"
            # (GPX is read back with its routes' and tracks' points as layers of their own.)
            got = sum(n for layer, n in feature_counts(dst).items() if layer not in ("route_points", "track_points"))
            assert got == total, f"ogr2ogr -f {fmt} {os.path.basename(src)}: {got} features of {total}"

    with concurrent.futures.ThreadPoolExecutor(max_workers=len(formats)) as pool:
        for done in [pool.submit(one, *f) for f in formats]:
            done.result()
    print(f"{os.path.basename(src)}: {total} features to {', '.join(f for f, _ in formats)}")


def main(out_dir, schema):
    r = json.load(open(os.path.join(out_dir, "result.json")))
    want = [tuple(p) for p in r["waypoints_geodetic"]]
    path = lambda name: os.path.join(out_dir, name)

    # GeoJSON: one layer per file, one geometry type each, lon/lat/AMSL.
    for name, kind in LAYERS.items():
        wkt = ogrinfo(path(name))
        kinds = set(re.findall(r"^  ([A-Z]+)(?: Z)? \(", wkt, re.M))
        assert kinds == {kind}, f"{name}: geometry types {kinds}, expected {kind} only"
    same("mission-path.geojson (ogrinfo)", ogr_linestring(path("mission-path.geojson")), want)
    same("mission-waypoints.geojson (ogrinfo)", ogr_points(path("mission-waypoints.geojson")), want)
    waypoints = json.load(open(path("mission-waypoints.geojson")))["features"]
    # (GPX's fields only, so that ogr2ogr -f GPX keeps them: the height above the ground is in desc.)
    agl = [float(f["properties"]["desc"].split(" m above the ground")[0]) for f in waypoints]
    trees = json.load(open(path("mission-trees.geojson")))["features"]
    for name in LAYERS:
        converts(path(name), [("GPX", "out.gpx"), ("ESRI Shapefile", "shp"), ("GPKG", "out.gpkg")])

    # KML: the path and waypoints relativeToGround at their planned height above the terrain.
    counts = feature_counts(path("mission.kml"))
    assert list(counts) == list(KML_FOLDERS), f"mission.kml layers {list(counts)}"
    assert counts["trees"] == counts["margins"] == len(trees) and counts["waypoints"] == len(want), counts
    line = ogr_linestring(path("mission.kml"), "path")
    same("mission.kml path (ogrinfo, above the terrain)", line, [(w[0], w[1], a) for w, a in zip(want, agl)])
    converts(path("mission.kml"), [("ESRI Shapefile", "shp"), ("GPKG", "out.gpkg")])
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    root = ET.parse(path("mission.kml")).getroot()
    folders = {f.find("k:name", ns).text: f for f in root.iter("{%s}Folder" % ns["k"])}
    kml_line = folders["path"].find(".//k:LineString", ns)
    assert kml_line.find("k:altitudeMode", ns).text == "relativeToGround", "the path is not relativeToGround"
    coords = [tuple(map(float, c.split(","))) for c in kml_line.find("k:coordinates", ns).text.split()]
    same("mission.kml path (XML)", [(c[1], c[0], c[2]) for c in coords], [(w[0], w[1], a) for w, a in zip(want, agl)])
    for tree, placemark in zip(trees, folders["trees"].findall("k:Placemark", ns)):
        ring = placemark.find("k:LineString", ns)
        assert ring.find("k:extrude", ns).text == "1", "a tree is not extruded"
        heights = {float(c.split(",")[2]) for c in ring.find("k:coordinates", ns).text.split()}
        assert heights == {tree["properties"]["height_m"]}, f"tree {tree['properties']['name']}: ring at {heights}"

    plan = json.load(open(path("mission.plan")))
    jsonschema.validate(plan, json.load(open(schema)))
    home = plan["mission"]["plannedHomePosition"]
    items = [i for i in plan["mission"]["items"] if i["command"] in (16, 22)]
    same("mission.plan", [(i["params"][4], i["params"][5], home[2] + i["params"][6]) for i in items], want)
    assert any(i["command"] == 178 for i in plan["mission"]["items"]), "no DO_CHANGE_SPEED in mission.plan"
    fence = plan["geoFence"]
    assert fence["polygons"][0]["inclusion"] is True and all(not c["inclusion"] for c in fence["circles"])
    # Each exclusion circle is a tree at its own radius, and the path never
    # enters one (ArduPilot fences have no top: an over-flown shrub gets none).
    least = math.inf
    for c in fence["circles"]:
        lat, lon = c["circle"]["center"]
        t = min(trees, key=lambda t: metres((lat, lon, 0), (t["geometry"]["coordinates"][1],
                                                          t["geometry"]["coordinates"][0], 0)))
        assert abs(c["circle"]["radius"] - t["properties"]["radius_m"]) < 1e-9, f"fence {c} is not a tree's radius"
        gap = min(horizontal_gap((lat, lon), want[j], want[j + 1]) for j in range(len(want) - 1)) - c["circle"]["radius"]
        assert gap > 0, f"the path enters tree {t['properties']['name']}'s fence by {-gap:.3f} m"
        least = min(least, gap)
    print(f"mission.plan: {len(fence['circles'])} fence circles, the path at least {least:.3f} m outside each")

    rows = [l.split("\t") for l in open(path("mission.waypoints")).read().splitlines()[1:]]
    home_alt = float(rows[0][10])
    nav = [(float(c[8]), float(c[9]), home_alt + float(c[10])) for c in rows[1:] if c[3] in ("16", "22")]
    same("mission.waypoints", nav, want)
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
