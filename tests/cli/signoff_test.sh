#!/usr/bin/env bash
# What an operator signs off (issue 31): a farmer's spreadsheet read as it
# is exported, load-time errors that name the key, a report and result.json
# that hold every check, one clearance vocabulary, GIS files that keep their
# heights. Missions of its own near 50.08 N 8.24 E, run from a folder of its own.
# Usage: signoff_test.sh UAVPLAN EXAMPLES CASE
set -euo pipefail
uavplan=$1 examples=$2 case=$3

. "$(dirname "$0")/cli_lib.sh"
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }

# A Rheingau orchard row: 60 x 40 m, flat at 110 m, three trees across the
# straight line; the trees from `sheet` (a CSV the caller writes).
orchard() {  # orchard FILE.yaml [extra obstacles_from lines...]
  local out=$1; shift
  {
    cat <<'YAML'
name: rheingau-row
frame: geodetic
area:
  corners: [[50.0800, 8.2400], [50.08036, 8.24084]]
  ref_alt_m: 110
  height_m: 30
terrain: {flat_m: 110}
start: {lat: 50.08018, lon: 8.24005, agl_m: 2.0}
goal: {lat: 50.08018, lon: 8.24079, agl_m: 2.0}
altitude_band_m: [0.5, 4.0]
YAML
    echo "obstacles_from:"
    for line in "$@"; do echo "  $line"; done
    cat <<'YAML'
vehicle: {safety_radius_m: 0.5, energy: {model: momentum, e_max_j: 277000, reserve: 0.2}}
planner: {algorithm: gepso, waypoints: 6, particles: 30, iterations: 40, seed: 1, islands: 1}
YAML
  } > "$out"
}
# The farmer's export: German Excel, semicolons and decimal commas, and the
# mission that maps its headers.
farmer_columns="columns: {id: Tree, diameter_m: \"Crown diameter (m)\", height_m: \"Height (m)\", lat: Breite, lon: \"L$(printf '\xc3\xa4')nge\"}"
farm() { german_sheet; orchard "$1" "file: trees.csv" "decimal: comma" "$farmer_columns"; }
german_sheet() {
  printf 'Tree;Crown diameter (m);Height (m);Breite;L\xc3\xa4nge\n' > trees.csv
  printf 'T01;3,2;6,5;50,08018;8,24030\nT02;2,8;5,5;50,08022;8,24045\nT03;3,0;7,0;50,08014;8,24060\n' >> trees.csv
}

case $case in
field-columns)
  farm m.yaml
  expect_exit 0 "$uavplan" world m.yaml
  python3 - out <<'PY'
import json, sys
obs = {o["id"]: o for o in json.load(open(sys.argv[1]))["obstacles"]}
assert sorted(obs) == ["T01", "T02", "T03"], sorted(obs)
assert (obs["T01"]["radius_m"], obs["T01"]["height_m"]) == (1.6, 6.5), obs["T01"]
assert (obs["T02"]["radius_m"], obs["T03"]["height_m"]) == (1.4, 7.0), (obs["T02"], obs["T03"])
# 8,24030 read as 8.2403, not as 8 (GDAL's own reading of a decimal comma): ~21 m east of the corner.
assert 20 < obs["T01"]["x"] < 23 and 19 < obs["T01"]["y"] < 21, obs["T01"]
PY
  # LibreOffice's formatted empty rows at the end (";;;;") are no trees, and no error.
  cp trees.csv trees-sheet.csv && printf ';;;;\n;;;;\r\n' >> trees.csv
  expect_exit 0 "$uavplan" world m.yaml
  [ "$(python3 -c "import json,sys; print(len(json.load(open('out'))['obstacles']))")" = 3 ] || fail "blank rows: $(head -c 300 err)"
  mv trees-sheet.csv trees.csv
  # A blank height cell takes obstacles_from.height_m; without that default it is named.
  cp trees.csv trees-sheet.csv && sed -i 's/^T02;2,8;5,5;/T02;2,8;;/' trees.csv
  orchard d.yaml "file: trees.csv" "decimal: comma" "$farmer_columns" "height_m: 4.5"
  expect_exit 0 "$uavplan" world d.yaml
  [ "$(python3 -c "import json; print({o['id']: o['height_m'] for o in json.load(open('out'))['obstacles']}['T02'])")" = 4.5 ] ||
    fail "a blank height cell: $(head -c 300 out err)"
  expect_exit 2 "$uavplan" world m.yaml
  grep -q "line 3 ('T02'): its 'Height (m)' cell is empty and no default height_m" err || fail "no default: $(cat err)"
  mv trees-sheet.csv trees.csv
  # The plan's messages and files name the farmer's trees.
  expect_exit 0 "$uavplan" plan m.yaml --out o
  [ "$(grep -o '"T0[123]"' o/mission-trees.geojson | sort -u | wc -l)" = 3 ] || fail "mission-trees.geojson does not name T01..T03"
  ! grep -q "trees-[0-9]" out o/*.json o/*.geojson o/report.html || fail "a tree is still called trees-N"
  # The report a person signs names the tree list it was planned around, by its hash, not the YAML alone.
  hash=$(sha256sum trees.csv | cut -d' ' -f1)
  grep -q "trees.csv</code> SHA-256 <code class=\"hash\">$hash" o/report.html || fail "report.html: no hash of trees.csv"
  expect_exit 0 "$uavplan" plan m.yaml --out oj --json
  [ "$(json out "[v for k, v in d['inputs_sha256'].items() if k.endswith('trees.csv')]")" = "['$hash']" ] ||
    fail "--json: no inputs_sha256 of trees.csv: $(head -c 300 out)"
  # A misspelt header: the key and the header named, with the headers the file has.
  orchard bad.yaml "file: trees.csv" "decimal: comma" "columns: {id: Tree, height_m: \"Hight (m)\", diameter_m: \"Crown diameter (m)\"}"
  expect_exit 2 "$uavplan" world bad.yaml
  grep -q "bad.yaml:[0-9]*: obstacles_from.columns.height_m: .*has no column 'Hight (m)' (its columns: 'Tree', 'Crown diameter (m)', 'Height (m)'" err ||
    fail "a bad header: $(cat err)"
  orchard both.yaml "file: trees.csv" "decimal: comma" "columns: {radius_m: Tree, diameter_m: Tree}"
  expect_exit 2 "$uavplan" world both.yaml
  grep -q "obstacles_from.columns.diameter_m: give radius_m or diameter_m, not both" err || fail "both: $(cat err)"
  orchard word.yaml "file: trees.csv" "decimal: komma"
  expect_exit 2 "$uavplan" world word.yaml
  grep -q "obstacles_from.decimal: expected point or comma, got 'komma'" err || fail "decimal word: $(cat err)"
  # Without decimal: comma the German file is still refused, naming the cell.
  orchard plain.yaml "file: trees.csv" "$farmer_columns"
  expect_exit 2 "$uavplan" world plain.yaml
  grep -q "trees.csv: line 2 ('T01'): Breite '50,08018' is not a number (degrees, with a decimal point and no unit; a decimal comma: say decimal: comma in obstacles_from)" err || fail "no decimal comma: $(cat err)"
  # With it, a point (a thousands separator?) is an error naming the cell.
  sed -i 's/T02;2,8/T02;2.8/' trees.csv
  expect_exit 2 "$uavplan" world m.yaml
  # Named by its line as a spreadsheet counts it (the header is line 1) and its id, not GDAL's feature number.
  grep -q "trees.csv: line 3 ('T02'): Crown diameter (m) '2.8' is not a number (metres, with a decimal comma and no unit)" err || fail "a point with decimal: comma: $(cat err)"
  ;;
load-time-keys)
  # A DEM and no area.ref_alt_m: the frame's zero is the DEM's ground at the
  # origin, and the summary says so (it failed "z = 121.17 m outside [0, 30]").
  cp "$examples/orchard-geodata.yaml" "$examples/orchard-trees.kml" .
  gdal_translate -q -scale 0 100 200 300 "$examples/orchard-dem.tif" orchard-dem.tif  # the field 200 m higher
  sed -i '/ref_alt_m:/d' orchard-geodata.yaml
  expect_exit 0 "$uavplan" plan orchard-geodata.yaml --iterations 20 --islands 1 --out o
  grep -q "^note        area.ref_alt_m not given: [0-9.]* m AMSL, the DEM's ground at the area's south-west corner" out ||
    fail "no note of the ref_alt_m taken: $(head -3 out)"
  [ "$(json o/result.json "d['flyable']")" = True ] || fail "the plan with ref_alt_m from the DEM is not flyable"
  # A band above the start height: refused at load, naming start.agl_m at its line, before any planning.
  farm band.yaml
  sed -i 's/altitude_band_m: \[0.5, 4.0\]/altitude_band_m: [3.0, 6.0]/' band.yaml
  expect_exit 2 "$uavplan" plan band.yaml --out b
  grep -q "band.yaml:8: start.agl_m: is 2 m above the terrain, outside altitude_band_m \[3, 6\]" err || fail "band: $(cat err)"
  [ ! -e b ] || fail "a refused mission wrote b/"
  ;;
report-signoff)
  # A 5 kJ battery: every other check passes, within_battery says no, in
  # the report's rows, result.json's problems and the terminal alike.
  farm small.yaml
  sed -i 's/e_max_j: 277000/e_max_j: 5000/; s/safety_radius_m: 0.5,/safety_radius_m: 0.5, warn_clearance_m: 5,/' small.yaml
  expect_exit 3 "$uavplan" plan small.yaml --out o
  # No vehicle file was written: nothing names its items.
  ! grep -q "of mission.waypoints" out err || fail "items of a file not written: $(grep 'of mission.waypoints' out err)"
  python3 - o/result.json out <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
out = open(sys.argv[2]).read().splitlines()
assert d["within_battery"] is False and d["within_limits"] is True and d["collision_free"] is True, d
printed = [l[len("NOT FLYABLE "):] for l in out if l.startswith("NOT FLYABLE ")]
assert d["problems"] == printed and any(p.startswith("within_battery: ") for p in printed), (d["problems"], printed)
warned = [l[len("warning     "):] for l in out if l.startswith("warning     ")]
assert d["warnings"] == warned and len(warned) == 1 and "warn_clearance_m" in warned[0], (d["warnings"], warned)
# The margin to the reserve (what within_battery leaves: TAKEOFF and LAND count), beside the old
# margin to an empty battery.
assert abs(d["battery_margin_to_reserve_J"] - (5000 * 0.8 - d["energy_J"] - d["takeoff_landing_J"])) < 1e-6, d
assert -d["battery_margin_to_reserve_J"] > 0, d
# The battery at landing counts take-off and landing too (a newcomer read the path's alone as it).
assert d["takeoff_landing_J"] > 0 and abs(d["battery_left_percent"] - 100 * (1 - (d["energy_J"] + d["takeoff_landing_J"]) / 5000)) < 1e-9, d
assert abs(d["battery_margin_J"] - (5000 - d["energy_J"])) < 1e-6, d
assert d["wind"].startswith("calm assumed"), d["wind"]
assert d["total_flight_time_s"] > d["flight_time_s"] + 2 and "take-off" in d["total_flight_time_includes"], d
assert 0 < d["lowest_agl_m"] <= d["highest_agl_m"], d
PY
  for want in 'within_limits</td><td class="ok"' 'within_battery</td><td class="bad"' '<th>wind</th><td>calm assumed' \
              '<th>battery margin</th><td>-[0-9]* J to the reserve' '<th>height above ground</th><td>[0-9.]* to [0-9.]* m along the path' \
              '<th>flight time</th><td>[0-9.]* s in all: take-off to 2 m' '<summary><b>Cost (J_total'; do
    grep -q "$want" o/report.html || fail "report.html has no $want"
  done
  grep -q "^wind        calm assumed" out && grep -q "^flight      [0-9.]* s in all: take-off" out || fail "summary: $(cat out)"
  # In wind, the wind assumed is said.
  farm windy.yaml
  echo "wind: {speed_mps: 3, from_deg: 270}" >> windy.yaml
  expect_exit 0 "$uavplan" plan windy.yaml --out w
  [ "$(json w/result.json "d['wind']")" = "3 m/s from 270 deg" ] || fail "wind: $(json w/result.json "d['wind']")"
  ;;
clearance-vocabulary)
  # One vocabulary: the closest tree by its id, the distance to its trunk
  # surface and the margin beyond r + r_safe, on a leg named by waypoint and
  # by the item numbers the GCS lists; never "segment N".
  farm m.yaml
  sed -i 's/safety_radius_m: 0.5,/safety_radius_m: 0.5, warn_clearance_m: 5,/' m.yaml
  expect_exit 0 "$uavplan" plan m.yaml --out o
  python3 - o/result.json out o/mission.waypoints o/report.html <<'PY'
import json, re, sys
d = json.load(open(sys.argv[1]))
out = open(sys.argv[2]).read()
rows = [l.split("\t") for l in open(sys.argv[3]).read().splitlines()[1:]]
line = re.search(r"^closest     tree '(T0[123])': ([0-9.]+) m from its surface, ([0-9.]+) m beyond r \+ r_safe "
                 r"= ([0-9.]+) \+ 0\.50 m, on the leg (\w+) -> (\w+) \(items (\d+) -> (\d+) of mission.waypoints\)$",
                 out, re.M)
assert line, out
tree, surface, margin, r, w_from, w_to, i_from, i_to = line.groups()
c = d["closest_obstacle"]
assert c["id"] == tree and c["kind"] == "tree", c
assert abs(c["surface_distance_m"] - c["margin_beyond_r_plus_r_safe_m"] - 0.5) < 1e-9, c
assert abs(c["margin_beyond_r_plus_r_safe_m"] - d["min_clearance_m"]) < 1e-9, (c, d["min_clearance_m"])
assert f"{c['surface_distance_m']:.2f}" == surface and f"{c['margin_beyond_r_plus_r_safe_m']:.2f}" == margin, c
# The items are the NAV_WAYPOINTs (16) of those waypoints, as the GCS lists them.
names = ["start"] + [f"W{k}" for k in range(1, len(d["waypoints_geodetic"]) - 1)] + ["goal"]
for w, item in ((w_from, int(i_from)), (w_to, int(i_to))):
    row = rows[item]
    assert int(row[0]) == item and row[3] in ("16", "22"), row
    lat, lon, _ = d["waypoints_geodetic"][names.index(w)]
    assert abs(float(row[8]) - lat) < 1e-8 and abs(float(row[9]) - lon) < 1e-8, (w, row, lat, lon)
assert f"closest tree &apos;{tree}&apos;: {surface} m from its surface" in open(sys.argv[4]).read(), "report.html"
PY
  grep -q "^warning     .*: the planner keeps that margin" out || fail "gepso kept a margin and did not say so: $(grep warning out)"
  # RRT* keeps no margin, and evaluate plans none: neither says it does.
  expect_exit 0 "$uavplan" plan m.yaml --algorithm rrtstar --out r
  grep -q "^warning     clearance .* beyond r + r_safe is under vehicle.warn_clearance_m" out || fail "rrtstar: no warning: $(cat out)"
  ! grep -q "keeps that margin" out r/result.json r/report.html || fail "rrtstar says the planner keeps a margin"
  expect_exit 0 "$uavplan" evaluate m.yaml o/mission.waypoints
  ! grep -q "keeps that margin" out || fail "evaluate says the planner keeps a margin"
  # Through a tree: "inside its surface", the tree by its id, no segment index.
  python3 - o/result.json > straight.csv <<'PY'
import json, sys
w = json.load(open(sys.argv[1]))["waypoints_enu"]
print(f"{w[0][0]},{w[0][1]},{w[0][2]}\n{w[-1][0]},{w[-1][1]},{w[-1][2]}")
PY
  expect_exit 3 "$uavplan" evaluate m.yaml straight.csv
  grep -q "not flyable: collision_free: tree 'T01': [0-9.]* m inside its surface, [0-9.]* m inside r + r_safe = 1.60 + 0.50 m, on the leg start -> goal" err ||
    fail "through T01: $(cat err)"
  ! grep -q "segment [0-9]" err out || fail "a segment index: $(cat err)"
  ;;
gis-files)
  # GPX by ogr2ogr from mission-waypoints.geojson, as a GIS user makes it:
  # no error per field, and every waypoint keeps its height (<ele>, AMSL).
  farm m.yaml
  expect_exit 0 "$uavplan" plan m.yaml --out o
  ogr2ogr -f GPX w.gpx o/mission-waypoints.geojson 2> gpx.err || fail "ogr2ogr: $(cat gpx.err)"
  [ ! -s gpx.err ] || fail "ogr2ogr -f GPX complained: $(head -3 gpx.err)"
  python3 - w.gpx o/result.json <<'PY'
import json, sys, xml.etree.ElementTree as ET
ns = {"g": "http://www.topografix.com/GPX/1/1"}
wpts = ET.parse(sys.argv[1]).getroot().findall("g:wpt", ns)
want = json.load(open(sys.argv[2]))["waypoints_geodetic"]
assert len(wpts) == len(want), (len(wpts), len(want))
for w, (lat, lon, alt) in zip(wpts, want):
    ele = w.find("g:ele", ns)
    assert ele is not None, "a waypoint without <ele>"
    assert abs(float(ele.text) - alt) < 1e-6 and abs(float(w.get("lat")) - lat) < 1e-9, (ele.text, alt)
    assert "m above the ground" in w.find("g:desc", ns).text
PY
  # The README's "your own mission" commands: each plan into a folder of its own.
  readme=$(dirname "$examples")/README.md
  outs=$(sed -n '/^## Your own mission/,/^## /p' "$readme" | grep '^build/bin/uavplan plan ' | grep -o -- '--out [^ ]*' || true)
  plans=$(sed -n '/^## Your own mission/,/^## /p' "$readme" | grep -c '^build/bin/uavplan plan ')
  [ "$plans" -ge 2 ] && [ "$(echo "$outs" | sort -u | grep -c .)" -eq "$plans" ] ||
    fail "README: $plans plan commands under 'Your own mission', $(echo "$outs" | sort -u | grep -c .) distinct --out"
  [ "$(wc -l < "$readme")" -le 200 ] || fail "README.md is over 200 lines"
  ;;
*)
  fail "unknown case $case"
  ;;
esac
echo ok
