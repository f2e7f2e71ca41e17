#!/usr/bin/env bash
# Geodetic missions end to end, where the coordinates themselves are the
# hard part. Usage: geodetic_test.sh UAVPLAN EXAMPLES DATA CASE
set -euo pipefail
uavplan=$1 examples=$2 data=$3 case=$4
. "$(dirname "$0")/cli_work_lib.sh"

small_field() {  # what the test fields share: a 0.5-6 m band, the paper's vehicle, a quick search
  cat <<'EOF'
altitude_band_m: [0.5, 6.0]
vehicle:
  safety_radius_m: 0.5
  cruise_speed_mps: 3.0
  energy: {model: momentum, e_max_j: 277000, reserve: 0.2}
planner: {algorithm: gepso, waypoints: 6, particles: 40, iterations: 40, seed: 1, islands: 1}
EOF
}

case $case in
geodetic-across-the-antimeridian)
  # A 65 m field on Taveuni (Fiji), which the 180th meridian crosses: the
  # corners, start and trees on both sides of it, in -180..180 as a GCS
  # writes them. The plan flies the short way (never the 40 000 km one
  # round the globe), its vehicle file reads back as flown, and the GIS
  # lines are cut where they cross (RFC 7946 section 3.1.9).
  { cat <<'EOF'
name: dateline-field
frame: geodetic
area:
  corners: [[-16.80030, 179.99970], [-16.79970, -179.99970]]
  ref_alt_m: 0.0
  height_m: 20.0
terrain: {flat_m: 0.0}
start: {lat: -16.80020, lon: 179.99980, agl_m: 2.0}
goal: {lat: -16.79980, lon: -179.99980, agl_m: 2.0}
obstacles:
  - {id: palm-1, lat: -16.80000, lon: 180.0, radius_m: 2.0, height_m: 8.0}
  - {id: palm-2, lat: -16.79990, lon: -179.99990, radius_m: 1.5, height_m: 7.0}
EOF
    small_field; } > "$work/dateline.yaml"
  o="$work/o"
  expect_exit 0 "$uavplan" plan "$work/dateline.yaml" --out "$o"
  [ "$(json "$o/result.json" "d['flyable'] and d['length_m'] < 150")" = True ] ||
    fail "not flyable, or not the short way: $(json "$o/result.json" "d['length_m']")"
  # Every position in the vehicle file within a few metres of the field
  # (a longitude that wrapped the wrong way is thousands of km off).
  python3 - "$o/mission.waypoints" <<'EOF' || fail "mission.waypoints: $(cat "$o/mission.waypoints")"
import sys
rows = [l.split("\t") for l in open(sys.argv[1]).read().splitlines()[1:]]
sides = set()
for r in rows:
    if int(r[3]) not in (16, 21, 22):  # NAV_WAYPOINT, NAV_LAND, NAV_TAKEOFF carry positions
        continue
    lat, lon = float(r[8]), float(r[9])
    assert -180 <= lon <= 180 and abs(lon) > 179.999 and abs(lat + 16.8) < 0.001, r
    sides.add(lon > 0)
assert sides == {True, False}, "the waypoints should lie on both sides of the 180th meridian"
EOF
  # Read back as ArduCopter flies it: the same flight.
  expect_exit 0 "$uavplan" evaluate "$work/dateline.yaml" "$o/mission.waypoints"
  python3 - "$o/result.json" "$work/out" <<'EOF' || fail "evaluate: $(head -c 600 "$work/out")"
import json, sys
plan, flown = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert flown["flyable"], flown.get("problems")
assert abs(flown["flight_time_s"] - plan["flight_time_s"]) <= 0.01 * plan["flight_time_s"], (flown["flight_time_s"], plan["flight_time_s"])
EOF
  # GIS lines: cut at the meridian, each part on one side, as GDAL reads them.
  for f in mission-path mission-field; do
    python3 - "$o/$f.geojson" <<'EOF' || fail "$f.geojson"
import json, sys
for feature in json.load(open(sys.argv[1]))["features"]:
    g = feature["geometry"]
    assert g["type"] == "MultiLineString", g["type"]
    for part in g["coordinates"]:
        assert len({p[0] > 0 for p in part}) == 1, part  # a cut ends at 180 and starts again at -180
        assert all(abs(p[0]) > 179.999 for p in part), part
EOF
    ogrinfo -ro -al -so "$o/$f.geojson" > "$work/ogr" 2>&1 && grep -qE "^Geometry: (3D )?Multi Line String" "$work/ogr" ||
      fail "GDAL does not read $f.geojson as lines: $(cat "$work/ogr")"
  done
  ;;
geodetic-high-latitude-open-field)
  # A field at Longyearbyen (78.2 N), where a degree of longitude is 22.8 km,
  # and nothing in it to clear: start and goal 44.6 m apart north and
  # 45.5 m east (the great-circle 63.7 m); the summary and the report say
  # there is no obstacle rather than print a margin of "-".
  { cat <<'EOF'
name: longyearbyen-field
frame: geodetic
area:
  corners: [[78.22300, 15.6400], [78.22360, 15.6430]]
  ref_alt_m: 0.0
  height_m: 20.0
terrain: {flat_m: 0.0}
start: {lat: 78.22310, lon: 15.6405, agl_m: 2.0}
goal: {lat: 78.22350, lon: 15.6425, agl_m: 2.0}
EOF
    small_field; } > "$work/svalbard.yaml"
  o="$work/o"
  expect_exit 0 "$uavplan" plan "$work/svalbard.yaml" --out "$o"
  [ "$(json "$o/result.json" "d['flyable'] and 63.6 < d['length_m'] < 65")" = True ] ||
    fail "not flyable, or not the 63.7 m between start and goal: $(json "$o/result.json" "d['length_m']")"
  grep -q "min clearance - (no obstacles)$" "$work/out" || fail "summary: $(grep "min clearance" "$work/out")"
  grep -q "<th>min clearance</th><td>- (no obstacles)</td>" "$o/report.html" ||
    fail "report: $(grep "min clearance" "$o/report.html")"
  ;;
*)
  echo "unknown case $case" >&2
  exit 2
  ;;
esac
