#!/usr/bin/env bash
# Missions of several legs (issue 30), as a user runs them: the orchard
# inspection example planned from another folder, its files read back and
# scored as ArduCopter flies them; a round trip of one point; a battery too
# small for one flight split into sorties; a path through a no-fly zone.
# Usage: legs_test.sh UAVPLAN EXAMPLES CASE
set -euo pipefail
uavplan=$1 examples=$2 case=$3
. "$(dirname "$0")/cli_lib.sh"

# Three points too far apart for one flight of a 17 kJ battery.
far_mission() {
  cat <<'YAML'
name: far
frame: enu
area: {size_m: [60, 40], height_m: 20}
start: {x: 5, y: 5, agl_m: 2}
goal: start
visit:
  points:
    - {id: a, x: 55, y: 35, agl_m: 2}
    - {id: b, x: 55, y: 5, agl_m: 2}
    - {id: c, x: 5, y: 35, agl_m: 2}
vehicle: {energy: {e_max_j: 17000, reserve: 0.2}}
planner: {particles: 30, iterations: 30, islands: 1}
YAML
}

case $case in
orchard-inspection)
  # Smaller swarms than the example's: the same rules, a CI-sized run.
  expect_exit 0 "$uavplan" plan "$examples/orchard-inspection.yaml" --particles 40 --iterations 40 --islands 2 --out insp
  grep -q "order best (exact)" out || fail "the 12 points' order is not the exact best: $(head -3 out)"
  [ -f insp/mission.waypoints ] && [ -f insp/mission.plan ] && [ -f insp/mission.param ] || fail "no vehicle files: $(ls insp)"
  python3 - insp/result.json "$examples/orchard-inspection.yaml" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["flyable"], "not flyable"
assert len(r["order"]) == 12 and len(set(r["order"])) == 12, f"not every point once: {r['order']}"
assert r["order_exact"], "order not exact"
[s] = r["sorties"]
assert s["returns_to_start"] and s["flyable"], s
assert len(s["visit_miss_m"]) == 12 and max(s["visit_miss_m"]) <= 0.5, f"a point missed: {s['visit_miss_m']}"
assert s["min_clearance_m"] > 0, "inside a tree's or the house's margin"
assert len(r["legs"]) == 13 and all(l["flyable"] for l in r["legs"]), "a leg not flyable"
# Two sets of totals, each named: the legs as planned, the sorties as their files fly.
assert abs(r["J_total"] - sum(l["J_total"] for l in r["legs"])) < 1e-6, r["J_total"]
assert abs(r["J_flown"] - sum(s["J_total"] for s in r["sorties"])) < 1e-6, r["J_flown"]
assert abs(r["energy_J"] - sum(s["energy_J"] for s in r["sorties"])) < 1e-6, r["energy_J"]
PY
  grep -q "^result      flyable: J_total [0-9.]* (the legs as planned); the sorties as flown: J [0-9.]*, " out ||
    fail "the totals are not named: $(grep ^result out)"
  grep -q "all legs, as planned" insp/report.html && grep -q "the sorties, as their files fly" insp/report.html ||
    fail "report.html: the totals are not named"
  # report.html: the order, a row per leg, the sortie's battery; KML and GeoJSON beside the files.
  for f in report.html mission.kml mission-path.geojson mission-no-fly.geojson top-view.svg; do
    [ -s "insp/$f" ] || fail "no $f: $(ls insp)"
  done
  grep -q "the exact best order" insp/report.html || fail "report.html does not say how the order was chosen"
  rows=$(sed -n '/<h2>Legs/,/<h2>Plots/p' insp/report.html | grep -c '<tr><td class="num">')
  [ "$rows" -eq 13 ] || fail "report.html: $rows leg rows, expected 13"
  grep -q "battery left at landing" insp/report.html || fail "report.html: no battery left per sortie"
  # Each visit point is a waypoint with a hold (ArduCopter stops there); the file ends with LAND at home.
  holds=$(awk -F'\t' '$4 == 16 && $5 == 1' insp/mission.waypoints | wc -l)
  [ "$holds" -eq 12 ] || fail "$holds held waypoints, expected 12"
  tail -1 insp/mission.waypoints | awk -F'\t' '$4 != 21 {exit 1}' || fail "the file does not end with LAND"
  # The file as written, scored as ArduCopter flies it: flyable, and no part in the house's margin.
  expect_exit 0 "$uavplan" evaluate "$examples/orchard-inspection.yaml" insp/mission.waypoints
  python3 -c "import json,sys; d=json.load(open('out')); assert d['flyable'], d" || fail "evaluate: $(head -c 400 out)"
  # The closest obstacle is found on the flight that was scored, stopping and holding at the points
  # (it was taken on the file flown without them: 1 cm closer than min_clearance_m).
  python3 -c "import json; d=json.load(open('out')); assert abs(d['min_clearance_m'] - d['closest_obstacle']['margin_beyond_r_plus_r_safe_m']) < 1e-9, d" ||
    fail "two clearances: $(grep -A3 closest_obstacle out)"
  # A held waypoint moved 2 m by hand: the one flight no longer visits that point: not flyable, as
  # plan would judge it (it was flyable with a warning that other sorties visit the rest).
  awk -F'\t' 'BEGIN {OFS = "\t"} $4 == 16 && $5 == 1 && !done {$9 = sprintf("%.9f", $9 + 0.000018); done = 1} {print}' \
    insp/mission.waypoints > moved.waypoints
  expect_exit 3 "$uavplan" evaluate "$examples/orchard-inspection.yaml" moved.waypoints
  grep -q "not flyable: visit_reached: no waypoint within 0.5 m of visit point(s) 'inspect-[0-9]*' ([12].[0-9]* m)" err ||
    fail "the missed point is not a problem: $(cat err)"
  # With sorties: auto the file may be one sortie of several: a warning.
  { cat "$examples/orchard-inspection.yaml"; echo "sorties: auto"; } > auto.yaml
  expect_exit 0 "$uavplan" evaluate auto.yaml moved.waypoints
  python3 -c "import json; d=json.load(open('out')); assert d['flyable'] and len(d['visit_points_missed']) == 1, d" ||
    fail "sorties: auto: $(head -c 400 out)"
  ;;
optimum-tour)
  # `optimum` of several legs: on an open field (no obstacles) every exact leg is the straight line,
  # so the exact best tour is the shortest of all orders, found here by trying each.
  cat > open.yaml <<'YAML'
name: open
frame: enu
area: {size_m: [80, 60], height_m: 20}
start: {x: 5, y: 5, agl_m: 2}
goal: {x: 75, y: 55, agl_m: 2}
visit:
  order: best
  points:
    - {id: a, x: 60, y: 10, agl_m: 2}
    - {id: b, x: 20, y: 50, agl_m: 2}
    - {id: c, x: 40, y: 30, agl_m: 2}
    - {id: d, x: 10, y: 30, agl_m: 2}
    - {id: e, x: 70, y: 35, agl_m: 2}
YAML
  expect_exit 0 "$uavplan" optimum open.yaml --out opt
  grep -q "exact best order" out || fail "not the exact best order: $(cat out)"
  python3 - opt/result.json <<'PY'
import itertools, json, math, sys
r = json.load(open(sys.argv[1]))
pts = {"a": (60, 10), "b": (20, 50), "c": (40, 30), "d": (10, 30), "e": (70, 35)}
def tour(order):
    path = [(5, 5)] + [pts[p] for p in order] + [(75, 55)]
    return sum(math.dist(p, q) for p, q in zip(path, path[1:]))
best = min(itertools.permutations(pts), key=tour)
assert abs(r["optimum_m"] - tour(best)) < 1e-6, f"optimum {r['optimum_m']} vs brute force {tour(best)}"
assert r["order"] == list(best), f"order {r['order']} vs {best}"
assert r["order_exact"] and r["legs_exact"] and len(r["legs"]) == 6, r
PY
  # The inspection example: its energy-ignored plan within 2 % of the exact tour (issue 30).
  expect_exit 0 "$uavplan" optimum "$examples/orchard-inspection.yaml" --out ref
  expect_exit 0 "$uavplan" plan "$examples/orchard-inspection.yaml" --energy-ignored --particles 40 --iterations 40 \
    --islands 2 --out ei
  python3 - ref/result.json ei/result.json <<'PY'
import json, sys
ref, plan = (json.load(open(p)) for p in sys.argv[1:])
assert ref["order_exact"] and len(ref["legs"]) == 13, ref["order_exact"]
ratio = plan["J_total"] / ref["length_3d_at_least_m"]
print(f"energy-ignored J {plan['J_total']:.3f} / exact tour {ref['length_3d_at_least_m']:.3f} = {ratio:.4f}")
assert 1 <= ratio <= 1.02, f"{ratio:.4f} of the exact tour"
PY
  [ ! -e ref/mission.waypoints ] || fail "optimum of several legs wrote a vehicle file"
  ;;
round-trip-and-no-fly)
  cat > trip.yaml <<'YAML'
name: trip
frame: enu
area: {size_m: [60, 40], height_m: 20}
start: {x: 5, y: 20, agl_m: 2}
goal: start
visit: {points: [{id: far, x: 55, y: 20, agl_m: 2}]}
no_fly:
  - {id: house, polygon_m: [[25, 5], [35, 5], [35, 35], [25, 35]], margin_m: 2}
planner: {particles: 30, iterations: 40, islands: 1}
YAML
  expect_exit 0 "$uavplan" plan trip.yaml --out trip
  python3 - trip/result.json <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["flyable"] and r["round_trip"], r["flyable"]
[s] = r["sorties"]
assert s["min_clearance_m"] > 0, f"in the house's margin: {s['min_clearance_m']}"
for leg in r["legs"]:
    assert leg["flyable"], leg["from"]
    # Round the house: every waypoint at least its 2 m margin from the footprint x [25, 35], y [5, 35].
    for x, y, z in leg["waypoints_enu"]:
        dx, dy = max(25 - x, 0, x - 35), max(5 - y, 0, y - 35)
        assert (dx * dx + dy * dy) ** 0.5 >= 2 - 1e-6, f"waypoint {x:.2f}, {y:.2f} in the house's margin"
PY
  # A round trip of nothing, and a point in the zone: refused, naming the key.
  sed '/^visit:/d' trip.yaml > empty.yaml
  expect_exit 2 "$uavplan" plan empty.yaml --out e
  grep -q "goal" err || fail "no key named: $(cat err)"
  sed 's/x: 55, y: 20/x: 30, y: 20/' trip.yaml > inside.yaml
  expect_exit 2 "$uavplan" plan inside.yaml --out i
  grep -q "visit.points\[0\].*no-fly zone 'house'" err || fail "not named: $(cat err)"
  [ ! -e i/result.json ] || fail "a result for a refused mission"
  ;;
no-fly-from-geodata)
  # The house of round-trip-and-no-fly drawn in a GIS instead: a GeoJSON polygon in lon/lat around
  # x 25..35, y 5..35 m of an ENU field at 50.08 N 8.24 E (1 m = 1/111,320 deg north, 1/71,400 east).
  python3 - <<'PY'
import json
lon = lambda x: 8.24 + x / 71400.0
lat = lambda y: 50.08 + y / 111320.0
ring = [[lon(x), lat(y)] for x, y in ((25, 5), (35, 5), (35, 35), (25, 35), (25, 5))]
json.dump({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"name": "house"},
           "geometry": {"type": "Polygon", "coordinates": [ring]}}]}, open("zones.geojson", "w"))
json.dump({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"name": "pear"},
           "geometry": {"type": "Point", "coordinates": [lon(30), lat(20)]}}]}, open("tree.geojson", "w"))
PY
  cat > gis.yaml <<'YAML'
name: gis-zones
frame: enu
area: {size_m: [60, 40], height_m: 20, origin: {lat: 50.08, lon: 8.24}}
start: {x: 5, y: 20, agl_m: 2}
goal: start
visit: {points: [{id: far, x: 55, y: 20, agl_m: 2}]}
no_fly_from: {file: zones.geojson, margin_m: 2}
planner: {particles: 30, iterations: 40, islands: 1}
YAML
  expect_exit 0 "$uavplan" plan gis.yaml --out gis
  python3 - gis/result.json <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["flyable"], "not flyable"
for leg in r["legs"]:
    for x, y, z in leg["waypoints_enu"]:
        dx, dy = max(25 - x, 0, x - 35), max(5 - y, 0, y - 35)
        assert (dx * dx + dy * dy) ** 0.5 >= 2 - 0.05, f"waypoint {x:.2f}, {y:.2f} in the house's margin"
PY
  # A point is a tree, not a zone: refused, naming the key and the feature.
  sed 's/zones.geojson/tree.geojson/' gis.yaml > point.yaml
  expect_exit 2 "$uavplan" plan point.yaml --out p
  grep -q "no_fly_from.file.*'pear' is a point" err || fail "a point taken as a zone: $(cat err)"
  [ ! -e p/result.json ] || fail "a result for a refused mission"
  ;;
sorties-keep-the-reserve)
  far_mission > far.yaml
  expect_exit 3 "$uavplan" plan far.yaml --out one
  grep -q "over the 13600 J the battery leaves above its 20 % reserve (sorties: auto splits it)" err || fail "no reason given: $(cat err)"
  # Rule 1: not flyable, so no file a vehicle could fly (and no sortie of it).
  ! ls one/*.waypoints one/*.plan >/dev/null 2>&1 || fail "a vehicle file for an unflyable mission: $(ls one)"
  echo "sorties: auto" >> far.yaml
  expect_exit 0 "$uavplan" plan far.yaml --out split
  python3 - split/result.json <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["flyable"] and len(r["sorties"]) >= 2, len(r["sorties"])
for s in r["sorties"]:
    assert s["within_battery"] and s["energy_J"] <= 0.8 * 17000, s["energy_J"]
    assert s["returns_to_start"], s
PY
  # The top view labels the first sortie's return "back to start" and, where a later sortie ends
  # there, the goal too (it had no label when the first sortie flew home).
  sed 's/^goal: start$/goal: {x: 30, y: 20, agl_m: 2}/' far.yaml > away.yaml
  grep -q "^goal: {x: 30" away.yaml || fail "away.yaml keeps goal: start"
  expect_exit 0 "$uavplan" plan away.yaml --out away
  python3 - away/top-view.svg <<'PY'
import re, sys
svg = open(sys.argv[1]).read()
texts = {re.sub(r"<[^>]+>", "", t).strip() for t in re.findall(r"<text>(.*?)</text>", svg, re.S)}
assert "back to start" in texts and "goal" in texts, sorted(texts)
PY
  # On Earth (area.origin): every sortie's vehicle, GCS and GIS files under its own name, and one
  # report with a row per sortie.
  sed 's/height_m: 20}/height_m: 20, origin: {lat: 47.37, lon: 8.54}}/' far.yaml > geo.yaml
  expect_exit 0 "$uavplan" plan geo.yaml --out geo
  n=$(python3 -c "import json; print(len(json.load(open('geo/result.json'))['sorties']))")
  for k in $(seq 1 "$n"); do
    for f in mission-$k.waypoints mission-$k.plan mission-$k.kml mission-$k-path.geojson mission-$k-waypoints.geojson; do
      [ -s "geo/$f" ] || fail "no $f for sortie $k of $n: $(ls geo)"
    done
  done
  [ ! -e geo/mission.waypoints ] && [ ! -e geo/mission.kml ] || fail "a one-sortie file beside $n sorties"
  rows=$(sed -n '/<h2>Sorties/,/<h2>Legs/p' geo/report.html | grep -c '<tr><td class="num">')
  [ "$rows" -eq "$n" ] || fail "report.html: $rows sortie rows for $n sorties"
  ;;
no-sortie-fits-the-battery)
  # A battery too small for any visit point and back: said at once, naming the battery and the
  # cheapest point (12 sorties were planned for 40 s and each listed as not flyable, none saying why).
  sed 's/e_max_j: 277000/e_max_j: 3000/' "$examples/orchard-inspection.yaml" > small.yaml
  grep -q "e_max_j: 3000" small.yaml || fail "small.yaml keeps its battery"
  grep -q "^sorties: auto" small.yaml || echo "sorties: auto" >> small.yaml
  expect_exit 3 timeout 20 "$uavplan" plan small.yaml --out s
  grep -q "vehicle.energy.e_max_j: no sortie can fly: its 3000 J leave 2400 J above the 20 % reserve; the cheapest visit point, 'inspect-.*', needs about [0-9]* J" err ||
    fail "the battery is not named: $(cat err)"
  [ "$(grep -c 'not flyable' err)" -eq 0 ] || fail "every sortie listed: $(head -3 err)"
  [ ! -e s ] || fail "outputs for a mission no sortie can fly: $(ls s)"
  ;;
force-unsafe-names-the-files)
  # --force-unsafe for several legs does what it does for one: the vehicle file under a name that
  # says so, nothing a GCS would open as a plan, and every message saying not to fly it.
  far_mission | sed 's/height_m: 20}/height_m: 20, origin: {lat: 47.37, lon: 8.54}}/' > far.yaml
  grep -q origin far.yaml || fail "far.yaml has no origin"
  expect_exit 3 "$uavplan" plan far.yaml --out safe
  ! ls safe/*.waypoints >/dev/null 2>&1 || fail "a vehicle file without --force-unsafe: $(ls safe)"
  grep -q "force-unsafe writes them under names that say so" err || fail "no hint of --force-unsafe: $(cat err)"
  expect_exit 3 "$uavplan" plan far.yaml --out unsafe --force-unsafe
  [ -s unsafe/mission.UNSAFE-NOT-FLYABLE.waypoints ] || fail "--force-unsafe wrote no vehicle file: $(ls unsafe)"
  [ -s unsafe/mission.param ] || fail "no mission.param beside it"
  ! ls unsafe/mission.waypoints unsafe/*.plan unsafe/*.kml >/dev/null 2>&1 || fail "a GCS file of a NOT flyable plan: $(ls unsafe)"
  grep -q "wrote mission.UNSAFE-NOT-FLYABLE.waypoints (--force-unsafe): NOT flyable, do not fly it" err ||
    fail "stderr does not say it: $(cat err)"
  grep -q "mission.UNSAFE-NOT-FLYABLE.waypoints (NOT flyable" out || fail "the summary does not say it: $(cat out)"
  grep -q "must not be" unsafe/report.html || fail "report.html does not say it"
  # The file is the plan: scored as flown, it fails the same check.
  expect_exit 3 "$uavplan" evaluate far.yaml unsafe/mission.UNSAFE-NOT-FLYABLE.waypoints
  grep -q "within_battery" out err || fail "evaluate does not name the failed check: $(cat out err)"
  ;;
auto-keeps-one-flight)
  # sorties: auto splits a mission only where the rest of the tour does not fit: a newcomer's field
  # mission that one flight does was split in two for the way home from a visit, 50 % more energy.
  cat > near.yaml <<'YAML'
name: near
frame: enu
area: {size_m: [60, 40], height_m: 20}
start: {x: 5, y: 5, agl_m: 2}
goal: {x: 55, y: 35, agl_m: 2}
obstacles:
  - {id: t1, x: 30, y: 20, radius_m: 1.5, height_m: 6}
visit:
  points:
    - {id: a, x: 20, y: 30, agl_m: 2}
    - {id: b, x: 50, y: 33, agl_m: 2}
vehicle: {safety_radius_m: 0.5}
planner: {particles: 30, iterations: 30, islands: 1}
YAML
  expect_exit 0 "$uavplan" plan near.yaml --out one
  # A battery whose usable part is 10 % over the one flight with its TAKEOFF and LAND (at hover
  # power: ~1.5 kJ here): well short of the way out to b and home again.
  e_max=$(python3 -c "import json; d = json.load(open('one/result.json')); print(round(1.1 * (d['energy_J'] + 1600) / 0.8))")
  sed "s/vehicle: {safety_radius_m: 0.5}/vehicle: {safety_radius_m: 0.5, energy: {e_max_j: $e_max, reserve: 0.2}}/" near.yaml > tight.yaml
  echo "sorties: auto" >> tight.yaml
  grep -q "e_max_j: $e_max" tight.yaml || fail "tight.yaml has no battery"
  expect_exit 0 "$uavplan" plan tight.yaml --out auto
  grep -q "^mission .*, 1 sortie(s)" out || fail "a mission one flight does was split: $(grep -E '^(mission|sortie)' out)"
  ;;
outputs-of-sorties)
  # What a single-leg plan gives, for several legs (a newcomer's field missions): --json one object,
  # evaluate of result.json, report.html's checks, waypoints and files per sortie, problems named
  # in the sortie's file, and the power plot ending where the sortie's flight does.
  cat > two.yaml <<'YAML'
name: two sorties
frame: enu
area: {size_m: [60, 40], height_m: 20, origin: {lat: 47.37, lon: 8.54}}
start: {x: 5, y: 5, agl_m: 2}
goal: start
visit:
  hold_s: 2
  points:
    - {id: a, x: 55, y: 35, agl_m: 2}
    - {id: b, x: 55, y: 5, agl_m: 2}
    - {id: c, x: 5, y: 35, agl_m: 2}
sorties: auto
vehicle: {energy: {e_max_j: 17000, reserve: 0.2}}
planner: {particles: 30, iterations: 30, islands: 1}
YAML
  expect_exit 0 "$uavplan" plan two.yaml --out two --json
  python3 - out two <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))  # one object, nothing else on stdout
assert j["exit_code"] == 0 and j["outputs_written"] and j["flyable"], j.get("exit_code")
n = len(j["sorties"])
assert n >= 2 and j["vehicle_files"] == [f"mission-{k}.waypoints" for k in range(1, n + 1)], j["vehicle_files"]
assert set(j["vehicle_files"]) <= set(j["files"]) and "report.html" in j["files"], j["files"]
assert all("within_band" in s and s["problems"] == [] for s in j["sorties"]), "no checks per sortie"
assert all("within_band" in l and "problems" in l for l in j["legs"]), "no checks per leg"
assert j["problems"] == [] and isinstance(j["warnings"], list)
PY
  # evaluate takes the result.json: every sortie, as its file mission-N.waypoints is scored.
  expect_exit 0 "$uavplan" evaluate two.yaml two/result.json
  cp out eval-result.json
  n=$(python3 -c "import json; print(len(json.load(open('two/result.json'))['sorties']))")
  for k in $(seq 1 "$n"); do
    expect_exit 0 "$uavplan" evaluate two.yaml "two/mission-$k.waypoints"
    python3 - eval-result.json out "$k" <<'PY'
import json, sys
whole, one, k = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), int(sys.argv[3])
s = whole["sorties"][k - 1]
assert whole["flyable"] and s["flyable"] and s["file"] == f"mission-{k}.waypoints", s.get("file")
for key in ("energy_J", "flight_time_s"):
    assert abs(s[key] - one[key]) <= 1e-3 * one[key], f"sortie {k} {key}: {s[key]} vs the file's {one[key]}"
PY
  done
  # report.html: per sortie its flight checks and waypoints (rel. home), and what opens each file.
  for k in $(seq 1 "$n"); do
    sed -n "/<h2>Sortie $k: mission-$k.waypoints/,/<h2>/p" two/report.html > sortie.html
    grep -q "<h3>Flight checks</h3>" sortie.html && grep -q "within_battery" sortie.html || fail "report: no checks of sortie $k"
    grep -q "rel. home (m)" sortie.html || fail "report: no waypoint table of sortie $k"
    grep -q "mission-$k.waypoints and mission-$k.plan give it" sortie.html || fail "report: sortie $k's table names no file"
  done
  grep -q "<td><a href=\"mission-2.waypoints\">mission-2.waypoints</a></td><td>ArduPilot Mission Planner" two/report.html ||
    fail "report: the files list says nothing opens mission-2.waypoints"
  # The power plot is of the flights the sorties' rows give: its time axis reaches the longest one
  # (holds and stops included), as the axis's ticks say. The altitude plot draws the sorties one after
  # another: its distance axis reaches their lengths added (it was the first sortie's alone).
  for plot in power:max:flight_time_s altitude:sum:length_m; do
  python3 - two/result.json "two/${plot%%:*}.svg" "${plot#*:}" <<'PY'
import json, re, sys
how, key = sys.argv[3].split(":")
values = [s[key] for s in json.load(open(sys.argv[1]))["sorties"]]
longest = max(values) if how == "max" else sum(values)
ticks = [float(t) for t in re.findall(r">\s*(-?[0-9.]+)</tspan>", open(sys.argv[2]).read())]
runs, run = [], []
for t in ticks:
    if run and t <= run[-1]:
        runs.append(run); run = []
    run.append(t)
runs.append(run)
axis = [r for r in runs if len(r) >= 3 and r[-1] <= longest < r[-1] + 2 * (r[1] - r[0])]
assert axis, f"{sys.argv[2]}: no axis reaches the sorties' {how} {key} {longest:.1f}: {runs}"
PY
  done
  # A ridge higher than the area across the field: the second leg of the sortie cannot fly. Its
  # problems name the sortie's file and its waypoints there, past the first leg's.
  python3 - <<'PY'
rows = [" ".join("40.0" if 28 <= 2 * c <= 32 else "0.0" for c in range(32)) for r in range(22)]
open("ridge.asc", "w").write("ncols 32\nnrows 22\nxllcorner 0\nyllcorner 0\ncellsize 2.0\n" + "\n".join(rows) + "\n")
PY
  cat > ridge.yaml <<'YAML'
name: ridge
frame: enu
area: {size_m: [60, 40], height_m: 20, origin: {lat: 47.37, lon: 8.54}}
terrain: {grid: ridge.asc}
start: {x: 5, y: 5, agl_m: 2}
goal: start
visit:
  order: given
  points:
    - {id: near, x: 20, y: 35, agl_m: 2}
    - {id: far, x: 50, y: 20, agl_m: 2}
planner: {particles: 20, iterations: 20, islands: 1, deadline_s: 5}
YAML
  expect_exit 3 "$uavplan" plan ridge.yaml --out ridge --json
  python3 - out ridge/result.json <<'PY'
import json, re, sys
j, r = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert j["exit_code"] == 3 and not j["flyable"] and j["vehicle_files"] == [], j["exit_code"]
legs = [l for l in r["legs"] if l["sortie"] == 1]
first = len(legs[0]["waypoints_enu"]) - 1  # the second leg starts at this point of mission.waypoints
named = [p for p in j["problems"] if p["leg"] == 2 and "items" in p["where"]]
assert named, f"no problem of leg 2 names items: {j['problems']}"
for p in named:
    m = re.search(r"the leg (\w+) -> (\w+) \(items (\d+) -> (\d+) of (\S+)\)", p["where"])
    assert m and m.group(5) == "mission.waypoints", p["where"]
    w = int(m.group(2)[1:]) if m.group(2).startswith("W") else len(r["sorties"][0]["waypoints_enu"]) - 1
    assert first < w <= first + len(legs[1]["waypoints_enu"]) - 1, f"W{w} is not on leg 2 ({first}+): {p['where']}"
    assert int(m.group(4)) > w, f"item {m.group(4)} for W{w}: {p['where']}"
PY
  ;;
*) fail "unknown case $case" ;;
esac
echo "ok: $case"
