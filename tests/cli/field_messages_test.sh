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
  # --out naming a file: said to be a file, and the file untouched.
  echo notes > notes.txt
  expect_exit 2 "$uavplan" plan z.yaml --out notes.txt
  grep -q -- "--out notes.txt: is a file, not a folder" err || fail "a file as --out: $(cat err)"
  [ "$(cat notes.txt)" = notes ] || fail "the file was changed"
  ;;
*)
  fail "unknown case $case"
  ;;
esac
