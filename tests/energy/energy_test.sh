#!/usr/bin/env bash
# Issue 16 as a user meets it: planner-chosen speeds on orchards nobody tuned
# for, run from another working directory with relative paths; the vehicle
# files fly the speeds; an independent re-implementation of cost-model.md
# 4c-4e agrees with the energy and finds no better speeds on the same route.
# Usage: energy_test.sh UAVPLAN TESTDIR CASE
set -euo pipefail
uavplan=$1 here=$2 case=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"  # every path below is relative to here, as a user's would be
fail() { echo "FAIL: $*" >&2; exit 1; }
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }

# The DO_CHANGE_SPEED rows of mission.waypoints against result.json: each
# stands before the waypoint its segment flies to and commands V_j |d_xy|.
check_speed_rows() {
  python3 - "$1/mission.waypoints" "$1/mission.plan" "$1/result.json" <<'PY'
import json, math, sys
rows = [l.split("\t") for l in open(sys.argv[1]).read().splitlines()[1:]]
r = json.load(open(sys.argv[3]))
enu, speeds = r["waypoints_enu"], r["speeds_mps"]
def horizontal(j):
    d = [enu[j + 1][i] - enu[j][i] for i in range(3)]
    L = math.sqrt(sum(x * x for x in d))
    return speeds[j] * math.hypot(d[0], d[1]) / L if L > 0 else None
commanded, segment, changes = None, 0, 0
for c in rows[2:]:  # after home and TAKEOFF
    if c[3] == "178":
        commanded = float(c[5]); changes += 1
        assert c[4] == "1", "DO_CHANGE_SPEED is not a ground speed"
    elif c[3] == "16":
        h = horizontal(segment)
        if h is not None:
            # Rounded down to the cm/s: never more than planned.
            assert commanded is not None and -1e-9 <= h - commanded < 0.01 + 1e-9, f"segment {segment}: {commanded} m/s commanded, {h} planned"
        segment += 1
assert segment == len(enu) - 1, f"{segment} waypoints after the start, {len(enu) - 1} expected"
plan = json.load(open(sys.argv[2]))
items = plan["mission"]["items"]
assert sum(i["command"] == 178 for i in items) == changes, "the .plan's speed items differ from the .waypoints rows"
first = next(i["params"][1] for i in items if i["command"] == 178)
assert plan["mission"]["cruiseSpeed"] == first, "cruiseSpeed is not the first commanded speed"
legs = plan["uavplan"]["legs"]
assert len(legs) == len(enu) - 1 and abs(sum(l["time_s"] for l in legs) - r["flight_time_s"]) < 1e-6, "leg times"
print(f"{changes} speed changes, {segment} waypoints")
PY
}

case $case in
plan-chooses-speeds)
  # Held-out orchards, calm and in a 6 m/s wind: flyable, speeds within 1 %
  # of the independent optimum on the same route, 50 % under 3 m/s fixed.
  # The independent re-implementation is of 4c-4e, so these fly 4c's
  # profile (autopilot: trapezoid); ArduCopter's flight is the corpus's
  # and arducopter-speeds-are-reached's to check.
  for seed in 101 202; do
    for wind in calm windy; do
      extra=(); check=()
      [ $wind = windy ] && extra=(--wind 6 "$((seed % 360))") && check=(--wind 6 "$((seed % 360))")
      python3 "$here/make_orchard.py" "$seed" "m-$seed-$wind.yaml" --speed-range 1 15 --autopilot trapezoid "${extra[@]}"
      "$uavplan" plan "m-$seed-$wind.yaml" --out "out-$seed-$wind" > plan.log 2>&1 || fail "plan $seed $wind: $(cat plan.log)"
      o="out-$seed-$wind"
      [ "$(json "$o/result.json" "d['flyable'] and d['within_limits'] and d['within_battery'] and d['energy_model'] == 'momentum'")" = True ] ||
        fail "$seed $wind: not flyable"
      [ -s "$o/mission.waypoints" ] && [ -s "$o/mission.plan" ] || fail "$seed $wind: no vehicle files"
      check_speed_rows "$o"
      if [ $wind = calm ]; then
        python3 "$here/momentum_check.py" "$o/result.json" --range 1 15 --fixed-speed 3 --saving 0.5 || fail "$seed calm"
      else
        python3 "$here/momentum_check.py" "$o/result.json" --range 1 15 "${check[@]}" || fail "$seed windy"
      fi
    done
  done
  ;;
evaluate-flies-the-files-speeds)
  python3 "$here/make_orchard.py" 303 m.yaml --speed-range 1 15 --wind 4 90
  "$uavplan" plan m.yaml --out o > plan.log 2>&1 || fail "plan: $(cat plan.log)"
  planned=$(json o/result.json "d['energy_J']")
  # The vehicle files' speed rows are written to the cm/s: the energy read
  # back from them is the plan's within 0.5 %; the result.json's exactly.
  for f in o/mission.waypoints o/mission.plan o/result.json; do
    "$uavplan" evaluate m.yaml "$f" > e.json 2> e.err || fail "evaluate $f: $(cat e.err)"
    [ "$(json e.json "abs(d['energy_J'] / $planned - 1) < (1e-12 if '$f'.endswith('json') else 5e-3) and d['flyable']")" = True ] ||
      fail "$f: energy $(json e.json "d['energy_J']") J read back, $planned J planned"
  done
  # A CSV with a fourth column: segment j's speed on row j.
  python3 - o/result.json > path.csv <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
for p, s in zip(r["waypoints_enu"], r["speeds_mps"] + [None]):
    print(",".join(map(repr, p)) + ("" if s is None else f",{s!r}"))
PY
  "$uavplan" evaluate m.yaml path.csv > e.json || fail "csv with speeds"
  [ "$(json e.json "abs(d['energy_J'] / $planned - 1) < 1e-12")" = True ] || fail "CSV speeds not flown"
  # Without speeds the path flies the cruise speed, and costs more (as
  # ArduCopter flies these 10 m legs, jerk-limited, a few per cent more:
  # no leg reaches the speeds 4c's profile would).
  cut -d, -f1-3 path.csv > plain.csv
  "$uavplan" evaluate m.yaml plain.csv > e.json || true
  [ "$(json e.json "d['energy_J'] > 1.02 * $planned and set(d['speeds_mps']) <= {0.0, 3.0}")" = True ] ||
    fail "a path without speeds is not flown at the cruise speed"
  # The speeds are what the flight reaches, but for a command a corner's
  # earlier blend needs: none over its leg's peak by more than 0.06 m/s
  # where lowering it would fly the same.
  [ "$(json o/result.json "len(d['peak_speeds_mps']) == len(d['speeds_mps']) and sum(v > p + 0.06 for v, p in zip(d['speeds_mps'], d['peak_speeds_mps'])) <= len(d['speeds_mps']) // 2")" = True ] ||
    fail "speeds commanded that the flight does not reach: $(json o/result.json "list(zip(d['speeds_mps'], d['peak_speeds_mps']))")"
  # A speed on the goal's row, a missing one, a negative one: each a clear error naming the file.
  for bad in goal missing negative; do
    case $bad in
    goal) sed '$ s/$/,5/' path.csv > bad.csv ;;
    missing) sed '2 s/,[^,]*$//' path.csv > bad.csv ;;
    negative) sed '1 s/,[^,]*$/,-2/' path.csv > bad.csv ;;
    esac
    set +e; "$uavplan" evaluate m.yaml bad.csv > /dev/null 2> e.err; code=$?; set -e
    [ $code -eq 2 ] && grep -q "bad.csv" e.err || fail "$bad: exit $code: $(cat e.err)"
  done
  # Speeds with the paper model are an error.
  sed 's/^vehicle:/vehicle:\n  energy: {model: paper}/; /speed_range_mps/d; /^wind:/d' m.yaml > paper.yaml
  set +e; "$uavplan" evaluate paper.yaml path.csv > /dev/null 2> e.err; code=$?; set -e
  [ $code -eq 2 ] && grep -q "paper" e.err || fail "speeds with the paper model: exit $code: $(cat e.err)"
  ;;
migration-names-the-fix)
  python3 "$here/make_orchard.py" 404 m.yaml
  printf '  energy: {p_hover_w: 222, alpha: 0.2, beta: 2.0, dt_s: 0.2}\n' >> m.yaml
  set +e; "$uavplan" plan m.yaml --out o > /dev/null 2> e.err; code=$?; set -e
  [ $code -eq 2 ] && grep -q "add \`model: paper\`" e.err && [ ! -e o ] || fail "exit $code: $(cat e.err)"
  sed -i 's/  energy: {p_hover_w/  energy: {model: paper, p_hover_w/' m.yaml
  "$uavplan" plan m.yaml --out o > /dev/null 2>&1 || fail "the paper model, named"
  [ "$(json o/result.json "d['energy_model']")" = paper ] || fail "not the paper model"
  ;;
*) fail "unknown case $case" ;;
esac
echo "ok: $case"
