#!/usr/bin/env bash
# What a newcomer's first field day showed (polish5): no-fly zones written
# as what they are, a not-flyable summary without "-nan", an --out that is
# refused leaves nothing of uavplan's behind, and obstacles far outside the
# field are said. Usage: field_messages_test.sh UAVPLAN CASE
set -euo pipefail
uavplan=$1 case=$2
. "$(dirname "$0")/cli_lib.sh"

# A 60 x 40 m field at 50.08 N 8.24 E, a neighbour's plot (no-fly, margin 2 m) off the straight line.
field() {
  cat <<'YAML'
name: zones
frame: enu
area: {size_m: [60, 40], height_m: 20, origin: {lat: 50.08, lon: 8.24}}
start: {x: 5, y: 10, agl_m: 2}
goal: {x: 55, y: 10, agl_m: 2}
no_fly:
  - {id: plot, polygon_m: [[25, 24], [35, 24], [35, 34], [25, 34]], margin_m: 2}
vehicle: {safety_radius_m: 0.5}
planner: {particles: 20, iterations: 20, islands: 1}
YAML
}

case $case in
no-fly-zones-as-zones)
  field > z.yaml
  expect_exit 0 "$uavplan" plan z.yaml --out o
  [ -s o/mission-no-fly.geojson ] || fail "no mission-no-fly.geojson: $(ls o)"
  [ ! -e o/mission-buildings.geojson ] || fail "the zone written as a building"
  python3 - o/mission-no-fly.geojson <<'PY'
import json, sys
[f] = json.load(open(sys.argv[1]))["features"]
p = f["properties"]
assert p["name"] == "plot" and p["kind"] == "no-fly zone" and p["margin_m"] == 2, p
assert "top_amsl_m" not in p and "height_m" not in p, p
PY
  grep -q "<Folder><name>No-fly zones</name>" o/mission.kml || fail "no No-fly zones folder in the KML"
  ! grep -q "kept r_safe = 0.5 m away" o/mission.kml || fail "the zone kept r_safe away in the KML"
  # The top view: the zone under its own name, its dashed outline the 2 m margin (not r_safe's 0.5 m),
  # measured in the SVG against the zone's own 10 m width.
  python3 - o/top-view.svg <<'PY'
import re, sys
svg = open(sys.argv[1]).read()
assert "building safety margin" not in svg, "the zone drawn as a building"
def box(title):
    """The x extent, in pixels, of the widest path or polygon drawn under a key entry (not its key sample)."""
    g = re.search(r"<title>" + re.escape(title) + r"</title>(.*?)(<g id=\"gnuplot_plot_|$)", svg, re.S)
    assert g, f"no '{title}' in the top view"
    extents = []
    for shape in re.findall(r"(?:d|points) ?= ?'([^']*)'", g[1]):
        xs = [float(x) for x in re.findall(r"([-\d.]+),[-\d.]+", shape)]
        if xs:
            extents.append((max(xs) - min(xs), min(xs), max(xs)))
    assert extents, f"nothing drawn under '{title}'"
    return max(extents)[1:]
z, mg = box("no-fly zones"), box("no-fly margin (kept by the planner)")
px_per_m = (z[1] - z[0]) / 10
margin = ((mg[1] - mg[0]) - (z[1] - z[0])) / 2 / px_per_m
assert abs(margin - 2) < 0.25, f"the zone's outline drawn {margin:.2f} m out, expected its 2 m margin"
print(f"no-fly margin drawn {margin:.2f} m out")
PY
  ;;
not-flyable-summary-has-no-nan)
  # Ground 12 m high all over but for a pad at each end, the box 10 m high, band 1-4 m: the one waypoint
  # is underground (J_task infinite), and the summary's energy term was "inf - inf" = -nan.
  python3 - <<'PY'
rows = [" ".join("12" if 4 <= i <= 27 else "0" for i in range(32)) for j in range(12)]
open("wall.asc", "w").write("ncols 32\nnrows 12\nxllcorner -1\nyllcorner -1\ncellsize 1\n" + "\n".join(rows) + "\n")
PY
  cat > wall.yaml <<'YAML'
name: wall
frame: enu
area: {size_m: [30, 10], height_m: 10}
terrain: {grid: wall.asc}
start: {x: 1, y: 5, agl_m: 2}
goal: {x: 29, y: 5, agl_m: 2}
altitude_band_m: [1, 4]
planner: {particles: 10, iterations: 2, islands: 1, waypoints: 1}
YAML
  expect_exit 3 "$uavplan" plan wall.yaml --out o
  grep -q "^J_total .*task inf" out || fail "J_task is not infinite (the case tests nothing): $(grep J_total out)"
  ! grep -qi "nan" out || fail "a NaN in the summary: $(grep -i nan out)"
  grep -q "energy [0-9]" out || fail "no energy term: $(grep J_total out)"
  ;;
wind-it-cannot-fly-against)
  # A gale across the field: the flight never arrives. The first problem says so and names the wind
  # (the drift's "20 km outside the area" came first, and the wind went unnamed).
  field | sed 's/^vehicle:/wind: {speed_mps: 25, from_deg: 90}\nvehicle:/' > gale.yaml
  grep -q "speed_mps: 25" gale.yaml || fail "gale.yaml has no wind"
  expect_exit 3 "$uavplan" plan gale.yaml --out g
  first=$(grep -m1 "not flyable:" err)
  case $first in
    *"within_limits: the vehicle does not come to rest at the goal"*"the wind, 25.0 m/s from 90 deg, may be more than it can fly against"*) ;;
    *) fail "the first problem is not the wind: $first" ;;
  esac
  [ ! -e g/mission.waypoints ] || fail "a vehicle file for a flight that never arrives"
  ;;
refused-out-leaves-nothing)
  # A file of the user's where an output goes: refused, and no lock of uavplan's left beside it.
  field > z.yaml
  mkdir o && echo mine > o/mission.kml
  expect_exit 2 "$uavplan" plan z.yaml --out o
  grep -q "mission.kml there is not a file uavplan wrote" err || fail "not refused: $(cat err)"
  [ "$(ls -A o)" = "mission.kml" ] || fail "left in the refused folder: $(ls -A o)"
  [ "$(cat o/mission.kml)" = mine ] || fail "the user's file was changed"
  # A committed run leaves its list, not its lock.
  expect_exit 0 "$uavplan" plan z.yaml --out ok
  [ ! -e ok/.uavplan-lock ] || fail "the lock left after a run"
  # A file uavplan wrote and the user then changed (Mission Planner saved over it) is the user's:
  # the next run refuses to replace it, and a run that writes nothing neither removes nor retires it.
  printf 'QGC WPL 110\r\n' > ok/mission.waypoints
  expect_exit 2 "$uavplan" plan z.yaml --out ok
  grep -q "mission.waypoints there was changed since uavplan wrote it" err || fail "an edited file replaced: $(cat err)"
  [ "$(cat ok/mission.waypoints)" = "$(printf 'QGC WPL 110\r')" ] || fail "the edited file was changed"
  # Refused for what --out holds, the run leaves --out as it was: nothing set aside either.
  [ -s ok/mission.plan ] && [ -s ok/result.json ] && [ ! -e ok/.uavplan-retired ] ||
    fail "a refused run moved the earlier plan's files: $(ls -A ok)"
  sed 's/vehicle: {safety_radius_m: 0.5}/vehicle: {safety_radius_m: 0.5, energy: {e_max_j: 500}}/' z.yaml > drained.yaml
  grep -q "e_max_j: 500" drained.yaml || fail "the drained mission has no small battery"
  expect_exit 3 "$uavplan" plan drained.yaml --out ok
  [ -e ok/mission.waypoints ] && [ "$(head -c 11 ok/mission.waypoints)" = "QGC WPL 110" ] ||
    fail "a run that wrote nothing removed or retired the edited file: $(ls -A ok)"
  [ ! -e ok/mission.plan ] || fail "a stale output of the earlier plan left beside the failure"
  # --out naming a file: said to be a file, and the file untouched.
  echo notes > notes.txt
  expect_exit 2 "$uavplan" plan z.yaml --out notes.txt
  grep -q -- "--out notes.txt: is a file, not a folder" err || fail "a file as --out: $(cat err)"
  [ "$(cat notes.txt)" = notes ] || fail "the file was changed"
  ;;
far-obstacles-are-said)
  # A tree 1 km east of the field (a typo in a survey): planned, with a note naming it.
  field > z.yaml
  printf 'obstacles:\n  - {id: pear-far, x: 1060, y: 20, radius_m: 1, height_m: 5}\n  - {id: pear, x: 40, y: 35, radius_m: 1, height_m: 5}\n' >> z.yaml
  expect_exit 0 "$uavplan" plan z.yaml --out o
  grep -q "^note .*1 obstacle lies wholly outside the area ('pear-far')" out || fail "not said: $(cat out)"
  python3 -c "import json; n = json.load(open('o/result.json'))['notes']; assert any('pear-far' in x for x in n), n"
  grep -q "pear-far" o/report.html || fail "not in the report"
  ;;
*)
  fail "unknown case $case"
  ;;
esac
