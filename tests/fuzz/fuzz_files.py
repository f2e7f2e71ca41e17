#!/usr/bin/env python3
"""A mutator for the files uavplan reads besides missions (issue 18): the
paths `uavplan evaluate` takes (result.json, a QGroundControl .plan, a
Mission Planner .waypoints, CSV) and the geodata `obstacles_from` and
`terrain.dem` open through GDAL (KML, GeoJSON, CSV, GeoPackage, GeoTIFF).

Every run must end in exit 0, 2 (one line on stderr, "uavplan: ...") or 3:
never a signal, never a hang (a run still going after 30 s counts as one),
and no process may reach 600 MB of resident memory. First a corpus of the
reproducers of issue 18, each with the exit it must give, then random
mutations of the files of a fresh plan of the geodetic orchard until
--seconds have passed. Issue 28 added multi-part features and buildings,
DEMs in feet, in scaled integers and in a unit nobody knows, and vehicle
files with the items a GCS adds (holds, DO_JUMP, ROI, camera, servo,
splines, loiters, unknown commands) to the corpus and the seeds. Failures are kept in --keep.

usage: fuzz_files.py --uavplan BIN --examples DIR [--seconds N] [--seed S] [--keep DIR]"""
import argparse, json, math, os, random, re, resource, shutil, sqlite3, subprocess, sys, tempfile, time

from fuzz_verdict import defect

HANG_S = 30
MAX_RSS_KB = 600 * 1024
EXTREMES = ["1e308", "-1e308", "nan", "NaN", "inf", "-0", "0", "1e-300", "9223372036854775808", "-91", "181",
            "\"x\"", "[]", "{}", "null", "true", "1" * 400]


def run(cmd, cwd):
    """(problem or None, exit code, stderr, peak RSS in kB) of one run."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, errors="replace")
    try:
        _, err = p.communicate(timeout=HANG_S)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        return f"hang ({time.monotonic() - t0:.0f} s)", None, "", 0
    rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return defect(p.returncode, err), p.returncode, err, rss


def write(path, text, mode="w"):
    with open(path, mode) as f:
        f.write(text)
    return path


def corpus(work, examples, plan_dir):
    """(name, argv, exits it may give) for each reproducer of issue 18."""
    orchard = os.path.join(examples, "orchard.yaml")
    geodata = os.path.join(work, "orchard-geodata.yaml")
    result = open(os.path.join(plan_dir, "result.json")).read()
    plan = json.load(open(os.path.join(plan_dir, "mission.plan")))
    wpl = open(os.path.join(plan_dir, "mission.waypoints")).read().splitlines()
    cases = []

    def evaluate(name, text, exits, why="", mission=orchard):
        cases.append((name, ["evaluate", mission, write(os.path.join(work, name), text)], exits, why))

    evaluate("dup.json", result.replace('"waypoints_enu"', '"waypoints_enu": [[0, 0, 0]], "waypoints_enu"', 1), {2},
             "the key is given twice")
    evaluate("deep.json", '{"a":' * 100000 + "1" + "}" * 100000, {2}, "nested more than 64 deep")
    evaluate("nan.json", result.replace('"J_total": ', '"J_total": NaN, "x": ', 1), {2}, "not valid JSON")
    typed = dict(plan, fileType=3)
    evaluate("filetype-number.plan", json.dumps(typed), {2}, "fileType: expected a string, got number")
    peru = json.loads(json.dumps(plan))
    item = next(i for i in peru["mission"]["items"] if i.get("command") == 16)
    item["params"][4], item["params"][5] = -12.05, -77.04  # 19,000 km away: it would fold onto the field
    evaluate("peru.plan", json.dumps(peru), {2}, "km from the mission's area")
    rows = [r for r in wpl[1:] if r.split("\t")[3] == "16"]
    evaluate("long.waypoints", "\n".join(wpl[:3] + rows[:1] * 20000 + wpl[3:]) + "\n", {0, 2, 3})  # bounded, any verdict
    # 10,000 copies of one tree by YAML aliases; a 2,000-tree clump where a route exists.
    text = open(os.path.join(examples, "enu-field.yaml")).read()
    head = text[: text.index("obstacles:")]
    alias = head + "obstacles:\n  - &t {x: 20.0, y: 20.0, radius_m: 1.0, height_m: 8.0}\n" + "  - *t\n" * 9999
    cases.append(("aliases.yaml", ["plan", write(os.path.join(work, "aliases.yaml"), alias + "planner: {iterations: 10}\n"),
                                   "--out", os.path.join(work, "o")], {0}, ""))
    rng = random.Random(7)
    big = head.replace("size_m: [60.0, 40.0]", "size_m: [200.0, 200.0]").replace("x: 57.0, y: 37.0", "x: 190.0, y: 190.0")
    clump = "".join(f"  - {{x: {rng.uniform(95, 105):.4f}, y: {rng.uniform(95, 105):.4f}, radius_m: 0.3, height_m: 8.0}}\n"
                    for _ in range(2000))
    cases.append(("clump.yaml", ["plan", write(os.path.join(work, "clump.yaml"), big + "obstacles:\n" + clump +
                                               "planner: {iterations: 10}\n"), "--out", os.path.join(work, "o")], {0}, ""))
    # Geodata: a GeoPackage layer that is a recursive view; a complex DEM; a field with no trees.
    gpkg = os.path.join(work, "view.gpkg")
    subprocess.run(["ogr2ogr", "-q", "-f", "GPKG", gpkg, os.path.join(work, "orchard-trees.kml")], check=True)
    db = sqlite3.connect(gpkg)
    table, geom = db.execute("SELECT table_name, column_name FROM gpkg_geometry_columns").fetchone()
    db.execute(f'CREATE VIEW forever AS WITH RECURSIVE n(k) AS (SELECT 1 UNION ALL SELECT k + 1 FROM n) '
               f'SELECT t.* FROM "{table}" t, n')
    db.execute("INSERT INTO gpkg_contents (table_name, data_type, identifier, srs_id) "
               "VALUES ('forever', 'features', 'forever', 4326)")
    db.execute("INSERT INTO gpkg_geometry_columns VALUES ('forever', ?, 'POINT', 4326, 0, 0)", (geom,))
    db.commit()
    db.close()
    mission = open(geodata).read()
    cases.append(("view.gpkg", ["world", write(os.path.join(work, "m-view.yaml"),
                                               mission.replace("file: orchard-trees.kml", "file: view.gpkg"))], {2}, "is a view"))
    subprocess.run(["gdal_translate", "-q", "-ot", "CFloat64", os.path.join(work, "orchard-dem.tif"),
                    os.path.join(work, "complex.tif")], check=True)
    cases.append(("complex.tif", ["world", write(os.path.join(work, "m-complex.yaml"),
                                                 mission.replace("dem: orchard-dem.tif", "dem: complex.tif"))], {2}, "complex numbers"))
    # Issue 28: multi-part features, buildings, DEM units and scales, and the
    # MAVLink items a GCS adds.
    cases.extend(issue28_corpus(work, mission, plan_dir, orchard))
    write(os.path.join(work, "empty.csv"), "lon,lat,radius_m,height_m\n")
    cases.append(("empty.csv", ["plan", write(os.path.join(work, "m-empty.yaml"),
                                              mission.replace("file: orchard-trees.kml", "file: empty.csv")),
                                "--out", os.path.join(work, "o")], {2}, "no features"))
    return cases


def trees_of(kml):
    return [(float(x), float(y)) for x, y in re.findall(r"<coordinates>([-\d.]+),([-\d.]+),0</coordinates>", kml)]


def lonlat(x, y, lat0=12.233106, lon0=109.114506):
    return [lon0 + x / (111320 * math.cos(math.radians(lat0))), lat0 + y / 110574]


def field_geojson(kml):
    """The trees as one MultiPoint, a barn and two sheds (a MultiPolygon)."""
    ring = lambda pts: [[lonlat(x, y) for x, y in pts + pts[:1]]]
    return json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"id": "orchard", "radius_m": 1.6},
         "geometry": {"type": "MultiPoint", "coordinates": [list(t) for t in trees_of(kml)]}},
        {"type": "Feature", "properties": {"id": "barn", "height_m": 5},
         "geometry": {"type": "Polygon", "coordinates": ring([(60, 2), (70, 2), (70, 9), (60, 9)])}},
        {"type": "Feature", "properties": {"id": "sheds", "height_m": 3}, "geometry": {"type": "MultiPolygon", "coordinates": [
            ring([(3, 40), (7, 40), (7, 44)]), ring([(70, 40), (75, 40), (75, 45), (72, 42), (70, 45)])]}}]})


def waypoints_with_items(wpl):
    """The plan's .waypoints with what a GCS adds: a hold, ROI, camera and
    servo items, a DO_JUMP back twice."""
    rows = [r.split("\t") for r in wpl[1:]]
    nav = [i for i, r in enumerate(rows) if r[3] == "16" and i > 0]
    rows[nav[1]][4] = "3"
    for c in ("201", "206", "183", "2000"):
        rows.insert(nav[2], ["0", "0", "3", c, "1", "1", "0", "0", "12.2333", "109.1148", "0", "1"])
    rows.insert(len(rows) - 1, ["0", "0", "0", "177", str(nav[0]), "2", "0", "0", "0", "0", "0", "1"])
    for i, r in enumerate(rows):
        r[0] = str(i)
    return "QGC WPL 110\n" + "\n".join("\t".join(r) for r in rows) + "\n"


def issue28_corpus(work, mission, plan_dir, orchard):
    kml = open(os.path.join(work, "orchard-trees.kml")).read()
    wpl = open(os.path.join(plan_dir, "mission.waypoints")).read().splitlines()
    cases = []

    def world(name, yaml_text, exits, why=""):
        cases.append((name, ["world", write(os.path.join(work, "m-" + name + ".yaml"), yaml_text)], exits, why))

    def trees(file):
        return mission.replace("file: orchard-trees.kml", "file: " + file)

    def dem(file):
        return mission.replace("dem: orchard-dem.tif", "dem: " + file)

    write(os.path.join(work, "field.geojson"), field_geojson(kml))
    world("multipart.geojson", trees("field.geojson"), {0})
    bowtie = [[lonlat(x, y) for x, y in ((10, 10), (20, 20), (20, 10), (10, 20), (10, 10))]]
    write(os.path.join(work, "bowtie.geojson"), json.dumps({"type": "Feature", "properties": {"height_m": 4},
                                                           "geometry": {"type": "Polygon", "coordinates": bowtie}}))
    world("bowtie.geojson", trees("bowtie.geojson"), {2}, "the polygon is not a simple outline")
    write(os.path.join(work, "line.geojson"), json.dumps({"type": "Feature", "properties": {}, "geometry": {
        "type": "LineString", "coordinates": [lonlat(1, 1), lonlat(9, 9)]}}))
    world("line.geojson", trees("line.geojson"), {2}, "is a line")
    tif = os.path.join(work, "orchard-dem.tif")
    subprocess.run(["gdal_translate", "-q", "-scale", "0", "100", "0", "328.0839895", tif, os.path.join(work, "ft.tif")], check=True)
    subprocess.run(["gdal_edit.py", "-units", "ft", os.path.join(work, "ft.tif")], check=True)
    world("feet.tif", dem("ft.tif"), {0})
    subprocess.run(["gdal_translate", "-q", "-ot", "Int16", "-scale", "0", "100", "0", "1000", tif,
                    os.path.join(work, "dm.tif")], check=True)
    subprocess.run(["gdal_edit.py", "-scale", "0.1", os.path.join(work, "dm.tif")], check=True)
    world("decimetres.tif", dem("dm.tif"), {0})
    subprocess.run(["gdal_translate", "-q", tif, os.path.join(work, "cubit.tif")], check=True)
    subprocess.run(["gdal_edit.py", "-units", "cubit", os.path.join(work, "cubit.tif")], check=True)
    world("cubit.tif", dem("cubit.tif"), {2}, "a unit uavplan does not know")

    def evaluate(name, text, exits, why=""):
        cases.append((name, ["evaluate", orchard, write(os.path.join(work, name), text)], exits, why))

    items = waypoints_with_items(wpl)
    evaluate("items.waypoints", items, {0, 3})
    nav = [r for r in wpl[1:] if r.split("\t")[3] == "16"]
    evaluate("spline.waypoints", items.replace("\t16\t", "\t82\t", 2), {2}, "NAV_SPLINE_WAYPOINT")
    evaluate("forever.waypoints", items.replace("\t177\t", "\t177\t", 1).replace("\t2\t0\t0\t0\t0\t0\t1", "\t-1\t0\t0\t0\t0\t0\t1"),
             {2}, "repeats for ever")
    evaluate("unknown.waypoints", items.replace("\t2000\t", "\t31337\t", 1), {2}, "a command uavplan does not know")
    evaluate("loiter.waypoints", items.replace("\t201\t", "\t17\t", 1), {2}, "loiters until told otherwise")
    return cases


def mutate(text, rng):
    """A few edits of the kinds a broken export or a hostile user makes."""
    lines = text.split("\n")
    for _ in range(rng.randint(1, 3)):
        i = rng.randrange(len(lines))
        kind = rng.randrange(6)
        if kind <= 2:
            numbers = re.findall(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?", lines[i])
            if numbers:
                lines[i] = lines[i].replace(rng.choice(numbers), rng.choice(EXTREMES), 1)
        elif kind == 3:
            lines.insert(i, lines[rng.randrange(len(lines))])
        elif kind == 4:
            lines[i] = lines[i][: rng.randrange(len(lines[i]) + 1)]
        else:
            lines.insert(i, rng.choice(["\x1b]52;c;cm0gLXJmIH4=\x07", "<!ENTITY x SYSTEM \"file:///etc/passwd\">",
                                        "/vsicurl/http://127.0.0.1:9/x", "MEM:::DATAPOINTER=0x10", "{", "]", "\t\t"]))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--uavplan", required=True)
    ap.add_argument("--examples", required=True)
    ap.add_argument("--seconds", type=float, default=45)
    ap.add_argument("--seed", type=int, default=int(time.time()))
    ap.add_argument("--keep", default=None)
    args = ap.parse_args()
    uavplan = os.path.abspath(args.uavplan)
    args.examples = os.path.abspath(args.examples)
    rng = random.Random(args.seed)
    work = tempfile.mkdtemp(prefix="uavplan-fuzz-files-")
    keep = args.keep or tempfile.mkdtemp(prefix="uavplan-fuzz-files-failures-")
    for n in ("orchard-geodata.yaml", "orchard-trees.kml", "orchard-dem.tif"):
        shutil.copy(os.path.join(args.examples, n), work)
    plan_dir = os.path.join(work, "plan")
    p = subprocess.run([uavplan, "plan", os.path.join(args.examples, "orchard.yaml"), "--iterations", "30", "--out",
                        plan_dir], capture_output=True, text=True)
    if p.returncode != 0:
        print(f"FAIL: the orchard does not plan: {p.stderr}")
        return 1
    failures, runs = 0, 0
    for name, argv, exits, why in corpus(work, args.examples, plan_dir):
        problem, code, err, rss = run([uavplan, *argv], work)
        runs += 1
        if not problem and code not in exits:
            problem = f"exit {code}, expected {sorted(exits)}"
        if not problem and why not in err:
            problem = f"stderr does not say '{why}'"
        if not problem and rss > MAX_RSS_KB:
            problem = f"{rss // 1024} MB resident, over 600 MB"
        if problem:
            failures += 1
        print(f"{'FAIL' if problem else 'ok  '} {name}: exit {code}, {rss // 1024} MB peak so far"
              + (f": {problem}: {err.strip()[-300:]}" if problem else f" ({err.strip()[:120]})"), flush=True)
    # Mutations: the vehicle and result files of the plan, and the tree file in three formats.
    subprocess.run(["ogr2ogr", "-q", "-f", "GeoJSON", os.path.join(work, "trees.geojson"),
                    os.path.join(work, "orchard-trees.kml")], check=True)
    subprocess.run(["ogr2ogr", "-q", "-f", "CSV", os.path.join(work, "trees.csv"), os.path.join(work, "orchard-trees.kml"),
                    "-lco", "GEOMETRY=AS_XY"], check=True)
    seeds = {n: open(os.path.join(plan_dir, n)).read() for n in ("result.json", "mission.plan", "mission.waypoints")}
    for n in ("orchard-trees.kml", "trees.geojson", "trees.csv", "field.geojson"):
        seeds[n] = open(os.path.join(work, n)).read()
    seeds["items.waypoints"] = waypoints_with_items(seeds["mission.waypoints"].splitlines())
    mission = open(os.path.join(work, "orchard-geodata.yaml")).read()
    orchard = os.path.join(args.examples, "orchard.yaml")
    end, mutated = time.monotonic() + args.seconds, 0
    while time.monotonic() < end:
        name = rng.choice(sorted(seeds))
        text = mutate(seeds[name], rng)
        target = os.path.join(work, "mutated-" + name)
        write(target, text, "w")
        if name in ("result.json", "mission.plan", "mission.waypoints", "items.waypoints"):
            argv = ["evaluate", orchard, target]
        else:
            argv = ["world", write(os.path.join(work, "m-mutated.yaml"),
                                   mission.replace("file: orchard-trees.kml", "file: " + os.path.basename(target)))]
        problem, code, err, rss = run([uavplan, *argv], work)
        runs, mutated = runs + 1, mutated + 1
        if not problem and rss > MAX_RSS_KB:
            problem = f"{rss // 1024} MB resident, over 600 MB"
        if problem:
            failures += 1
            kept = write(os.path.join(keep, f"failure-{failures}-{name}"), text)
            print(f"FAIL {argv[0]} {name}: {problem}: kept as {kept}\n{err[-400:]}", flush=True)
    shutil.rmtree(work, ignore_errors=True)
    print(f"fuzz files: seed {args.seed}, a corpus of {runs - mutated} reproducers and {mutated} mutations")
    print(f"{runs - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
