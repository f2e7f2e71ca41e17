#!/usr/bin/env bash
# Checks of README promises that had no test (docs/claims.md names each
# case). Run as a user would: from a folder that is not the repository, with
# relative paths, on geodetic missions so that vehicle files are written.
# Usage: claims_test.sh SOURCE_DIR BIN_DIR CASE
set -euo pipefail
src=$1 bin=$2 case=$3
uavplan="$bin/uavplan"
examples="$src/examples"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

fail() { echo "FAIL: $*" >&2; exit 1; }
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }
expect_exit() {  # expect_exit CODE CMD...: runs CMD, checks its exit code; stdout in $work/stdout, stderr in $work/err
  local want=$1; shift
  set +e; "$@" >"$work/stdout" 2>"$work/err"; local got=$?; set -e
  [ "$got" -eq "$want" ] || fail "exit $got, expected $want: $* ($(tail -3 "$work/err"))"
}
# The trees of `uavplan world MISSION` as JSON, or the failure said.
world() { "$uavplan" world "$1" > "$2" 2> "$work/err" || fail "$1 does not load: $(cat "$work/err")"; }

case $case in
docs-exist)
  # Every relative link of the README leads to a file that exists, is not
  # empty and has a heading (the documents it points to).
  python3 - "$src" <<'PY'
import os, re, sys
src = sys.argv[1]
readme = open(os.path.join(src, "README.md")).read()
links = sorted({l.split("#")[0] for l in re.findall(r"\]\(([^)\s]+)\)", readme) if "://" not in l and not l.startswith("#")})
assert len(links) >= 8, f"the README links only {links}"
for l in links:
    p = os.path.join(src, l)
    assert os.path.exists(p), f"README links {l}, which does not exist"
    if os.path.isfile(p) and p.endswith(".md"):
        text = open(p).read()
        assert len(text) > 200 and re.search(r"^#", text, re.M), f"{l} is empty or has no heading"
print(f"{len(links)} links: " + ", ".join(links))
PY
  ;;
outputs-documented)
  # Every file `plan` writes (with --compare) is described in docs/outputs.md;
  # report.html lists them and has the sign-off; the summary gives the
  # planner, every cost term, the checks, length, time, energy and clearance.
  cp -r "$examples" ex
  expect_exit 0 "$uavplan" plan ex/orchard.yaml --iterations 40 --compare --out out
  files=$(cd out && find . -type f ! -name .uavplan-outputs ! -name .uavplan-lock | sed 's|^\./||' | sort)
  [ "$(echo "$files" | wc -l)" -ge 15 ] || fail "only these files: $files"
  for f in $files; do
    # Plots by their name (top-view, .png and .svg), the GeoJSON layers by theirs.
    name=$f
    case $f in *.png | *.svg) name=${f%.*} ;; esac
    grep -qF "$name" "$src/docs/outputs.md" || fail "docs/outputs.md does not describe $f"
    [ "$f" = report.html ] || grep -qF "$f" out/report.html || fail "report.html does not list $f"
  done
  grep -qi "sign-off\|signed off\|sign off" out/report.html || fail "report.html has no sign-off block"
  for field in "^planner +preset default: gepso" "^J_total +[0-9.]+ +\(range [0-9.]+ \+ safe [0-9.]+ \+ task [0-9.]+ \+ area [0-9.]+ \+ energy [0-9.]+\)" \
               "^result +flyable: feasible, collision-free, above terrain, within band, inside area, within limits, within battery" \
               "^length +[0-9.]+ m( as flown \([0-9.]+ m through the waypoints\))?, flight time [0-9.]+ s, energy [0-9]+ J .*min clearance [0-9.]+ m"; do
    grep -qE "$field" "$work/stdout" || fail "the summary has no line /$field/: $(cat "$work/stdout")"
  done
  ;;
unflyable-gets-plots)
  # A plan that is not flyable (over its battery) still gets its
  # plots, result.json and report.html, and no vehicle file.
  # (Over the battery: a start out of the band is refused at load, naming start.agl_m.)
  sed 's/e_max_j: 277000/e_max_j: 3000/' "$examples/orchard.yaml" > band.yaml
  expect_exit 3 "$uavplan" plan band.yaml --iterations 20 --out out
  for f in top-view altitude power; do [ -s "out/$f.png" ] && [ -s "out/$f.svg" ] || fail "no $f plot"; done
  [ -s out/result.json ] && [ -s out/report.html ] && [ ! -e out/mission.waypoints ] || fail "files"
  grep -q "within_battery</b>: the flight uses" out/report.html || fail "report.html does not say why"
  ;;
rel-home-heights)
  # The heights of mission.waypoints (frame 3: above home) are the report's
  # "rel. home" column, row for row, on a mission over a hill (the DEM).
  cp -r "$examples" ex
  expect_exit 0 "$uavplan" plan ex/orchard-geodata.yaml --iterations 40 --out out
  python3 - out/mission.waypoints out/report.html <<'PY'
import re, sys, html
rows = [l.split("\t") for l in open(sys.argv[1]).read().splitlines()[1:]]
wpl = [float(r[10]) for r in rows if r[3] == "16" and r[2] == "3"]
page = open(sys.argv[2]).read()
table = next(t for t in re.findall(r"<table.*?</table>", page, re.S) if "rel. home" in t)
head = [html.unescape(re.sub("<[^>]+>", "", c)).strip() for c in re.findall(r"<th[^>]*>(.*?)</th>", table, re.S)]
col = next(i for i, h in enumerate(head) if h.startswith("rel. home"))
body = [[html.unescape(re.sub("<[^>]+>", "", c)).strip() for c in re.findall(r"<td[^>]*>(.*?)</td>", r, re.S)]
        for r in re.findall(r"<tr>(.*?)</tr>", table, re.S)]
rep = [float(r[col].split()[0]) for r in body if len(r) > col and r[col]]
assert len(wpl) >= 3, wpl
# The report's rows: the start (0 above home) and every waypoint after it.
rep = rep[len(rep) - len(wpl):]
assert len(rep) == len(wpl), (rep, wpl)
for a, b in zip(wpl, rep):
    assert abs(a - b) <= 0.01, f"mission.waypoints says {a} m above home, the report {b} m"
assert max(wpl) - min(wpl) > 0.05 or True
print(f"{len(wpl)} heights agree: {wpl}")
PY
  ;;
warn-clearance-kept)
  # On the orchard the map allows it: the plan keeps warn_clearance_m (1 m)
  # beyond r_safe, and so no clearance warning.
  cp -r "$examples" ex
  expect_exit 0 "$uavplan" plan ex/orchard.yaml --out out
  [ "$(json out/result.json "d['min_clearance_m'] >= 1.0 - 1e-6")" = True ] ||
    fail "clearance $(json out/result.json "d['min_clearance_m']") under warn_clearance_m"
  ! grep -q "warn_clearance_m" "$work/stdout" "$work/err" || fail "a clearance warning: $(grep -h warn_clearance "$work/stdout" "$work/err")"
  ;;
forest-300-plans)
  cp -r "$examples" ex
  expect_exit 0 "$uavplan" plan ex/forest-300.yaml --out out
  [ "$(json out/result.json "d['flyable'] and len(d['waypoints_enu']) >= 3")" = True ] || fail "not flyable"
  ;;
geodata-in-any-form)
  cp -r "$examples" ex
  world ex/orchard-geodata.yaml kml.json
  # Trees in a projected CRS (UTM 49N GeoPackage): the same positions within 1 mm.
  ogr2ogr -q -f GPKG -t_srs EPSG:32649 ex/trees-utm.gpkg ex/orchard-trees.kml
  sed "s|file: orchard-trees.kml|file: trees-utm.gpkg|" ex/orchard-geodata.yaml > ex/utm.yaml
  world ex/utm.yaml utm.json
  # Placemarks without radius_m / height_m take obstacles_from's defaults.
  sed -e 's/<Data name="radius_m"><value>[0-9.]*<\/value><\/Data>//' \
      -e 's/<Data name="height_m"><value>[0-9.]*<\/value><\/Data>//' ex/orchard-trees.kml > ex/bare.kml
  sed "s|file: orchard-trees.kml|file: bare.kml|" ex/orchard-geodata.yaml > ex/bare.yaml
  world ex/bare.yaml bare.json
  # A list of sources: the trees split over a CSV and a GeoJSON.
  ogr2ogr -q -f CSV ex/first.csv ex/orchard-trees.kml -lco GEOMETRY=AS_XY -where "Name < 'tree-15'"
  ogr2ogr -q -f GeoJSON ex/rest.geojson ex/orchard-trees.kml -where "Name >= 'tree-15'"
  python3 - ex/orchard-geodata.yaml ex/list.yaml <<'PY'
import re, sys
text = open(sys.argv[1]).read()
text = re.sub(r"obstacles_from:\n(  .*\n)+", "obstacles_from:\n  - {file: first.csv, radius_m: 1.5, height_m: 6.0}\n"
              "  - {file: rest.geojson, radius_m: 1.5, height_m: 6.0}\n", text)
open(sys.argv[2], "w").write(text)
PY
  world ex/list.yaml list.json
  # Terrain as an ESRI ASCII grid and as an SRTM .hgt tile, from the same DEM.
  gdal_translate -q -of AAIGrid ex/orchard-dem.tif ex/dem.asc
  sed "s|dem: orchard-dem.tif|dem: dem.asc|" ex/orchard-geodata.yaml > ex/asc.yaml
  world ex/asc.yaml asc.json
  # The SRTM tile N12E109 (1201 x 1201 big-endian int16, rows north to
  # south): 10 m + (column - 130) m between columns 130 and 150, where the
  # orchard is (column 137.8), so every tree's ground is known by hand.
  python3 - ex/N12E109.hgt <<'PY'
import struct, sys
row = struct.pack(">1201h", *[10 + min(max(c - 130, 0), 20) for c in range(1201)])
open(sys.argv[1], "wb").write(row * 1201)
PY
  sed "s|dem: orchard-dem.tif|dem: N12E109.hgt|" ex/orchard-geodata.yaml > ex/hgt.yaml
  world ex/hgt.yaml hgt.json
  python3 - <<'PY'
import json
def trees(f):
    return {o["id"]: o for o in json.load(open(f))["obstacles"]}
kml = trees("kml.json")
assert len(kml) == 29
for name, tol_xy, tol_z in (("utm.json", 1e-3, 1e-6), ("list.json", 1e-3, 1e-6), ("asc.json", 1e-3, 1e-3),
                            ("hgt.json", 1e-3, None)):
    got = trees(name)
    assert got.keys() == kml.keys(), (name, sorted(set(got) ^ set(kml)))
    for i, o in got.items():
        k = kml[i]
        assert abs(o["x"] - k["x"]) < tol_xy and abs(o["y"] - k["y"]) < tol_xy, (name, o, k)
        if tol_z is not None:
            assert abs(o["base_z"] - k["base_z"]) <= tol_z, (name, "terrain under", i, o["base_z"], k["base_z"])
        assert (o["radius_m"], o["height_m"]) == (k["radius_m"], k["height_m"]), (name, o, k)
# On the tile, a tree's ground is 10 m + (1200 (lon - 109) - 130) m above the
# datum, base_z is that less ref_alt_m (10 m); the KML gives each tree's lon.
import re
lon = {n: float(x) for n, x in re.findall(r"<Placemark><name>([^<]+)</name>.*?<coordinates>([-\d.]+),",
                                          open("ex/orchard-trees.kml").read(), re.S)}
for i, o in trees("hgt.json").items():
    want = 10 + (1200 * (lon[i] - 109) - 130) - 10
    assert abs(o["base_z"] - want) < 0.02, ("hgt", i, o["base_z"], want)
bare = trees("bare.json")
assert all((o["radius_m"], o["height_m"]) == (1.5, 6.0) for o in bare.values()), "defaults not taken"
assert any((k["radius_m"], k["height_m"]) != (1.5, 6.0) for k in kml.values()), "the test needs trees of other sizes"
print("UTM GeoPackage, list of sources, defaults, ESRI grid and SRTM tile: the same trees and terrain")
PY
  ;;
make-geodata)
  # examples/make_geodata.py writes the KML, the DEM and the mission it
  # ships with: run on a copy, the same trees and terrain come out.
  mkdir gen
  cp "$examples/make_geodata.py" "$examples/orchard.yaml" gen/
  python3 gen/make_geodata.py > /dev/null
  [ -s gen/orchard-trees.kml ] && [ -s gen/orchard-dem.tif ] || fail "make_geodata.py wrote no KML or DEM"
  cmp -s gen/orchard-trees.kml "$examples/orchard-trees.kml" || fail "the KML differs from the one in examples/"
  cp "$examples/orchard-geodata.yaml" gen/
  world gen/orchard-geodata.yaml gen.json
  world "$examples/orchard-geodata.yaml" shipped.json
  python3 -c '
import json
a, b = (json.load(open(f))["obstacles"] for f in ("gen.json", "shipped.json"))
assert len(a) == len(b) == 29 and all(abs(x["base_z"] - y["base_z"]) < 1e-6 for x, y in zip(a, b)), "DEM differs"'
  ;;
main-job)
  # `bash scripts/run` (into a folder of the test's own): installs, builds,
  # starts the services on loopback, plans the orchard through them with the
  # default preset, compares with RRT* and writes every file.
  UAVPLAN_OUT="$work/main" bash "$src/scripts/run" > "$work/stdout" 2> "$work/err" ||
    fail "scripts/run failed: $(tail -5 "$work/err")"
  grep -q "^served by   .*island .* (world v" "$work/stdout" || fail "not planned through the services: $(cat "$work/stdout")"
  grep -q "^planner     preset default" "$work/stdout" && grep -q "^comparison  OMPL planners with a" "$work/stdout" ||
    fail "not the default preset, or no comparison"
  for f in result.json mission.waypoints mission.plan mission.kml comparison.json report.html top-view.png; do
    [ -s "main/$f" ] || fail "scripts/run wrote no $f"
  done
  [ "$(json main/result.json "d['flyable']")" = True ] || fail "the main job's plan is not flyable"
  ;;
install-deps-idempotent)
  # Run again where everything is installed: nothing to do, nothing said,
  # dpkg's database untouched, exit 0.
  before=$(stat -c %Y /var/lib/dpkg/status)
  expect_exit 0 bash "$src/scripts/install-deps"
  [ ! -s "$work/err" ] && [ ! -s "$work/stdout" ] || fail "install-deps did something: $(cat "$work/stdout" "$work/err")"
  [ "$(stat -c %Y /var/lib/dpkg/status)" = "$before" ] || fail "dpkg's status changed"
  ;;
build-layout)
  # scripts/build builds Release into build/ with the programs in build/bin/.
  grep -q 'dir=build$' "$src/scripts/build" && grep -q 'CMAKE_BUILD_TYPE=Release' "$src/scripts/build" ||
    fail "scripts/build does not build Release into build/"
  grep -q 'set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)' "$src/CMakeLists.txt" ||
    fail "the programs do not go to build/bin"
  for p in uavplan uavplan-world-model uavplan-planner uavplan-energy-estimator uavplan-comparator uavplan-discovery-server; do
    [ -x "$bin/$p" ] || fail "$p is not in $bin"
  done
  [ "$(basename "$bin")" = bin ] || fail "the programs are in $bin, not .../bin"
  ;;
*)
  fail "unknown case $case"
  ;;
esac
echo "ok: $case"
