#!/usr/bin/env bash
# --compare: the plan against RRT* (and RRT* with the plan's margin), side by side,
# and where RRT* finds no path.
# Usage: compare_test.sh UAVPLAN EXAMPLES DATA CASE
set -euo pipefail
uavplan=$1 examples=$2 data=$3 case=$4
. "$(dirname "$0")/cli_work_lib.sh"

case $case in
plan-compare-writes-comparison)
  expect_exit 0 "$uavplan" plan "$examples/orchard.yaml" --islands 1 --iterations 60 --seed 5 --param init_line=0.1 --compare --out "$work/o"
  c="$work/o/comparison.json"
  [ "$(json "$c" "d['planned']['algorithm'], d['baseline']['algorithm'], d['seed']")" = "gepso rrtstar 5" ] || fail "sides"
  [ "$(json "$c" "d['budget_s'] == json.load(open('$work/o/result.json'))['wall_time_s']")" = True ] || fail "budget is not the plan's wall time"
  [ "$(json "$c" "d['baseline']['collision_free'] and d['baseline']['time_to_first_solution_s'] >= 0")" = True ] || fail "baseline"
  grep -q "^comparison  OMPL planners with a .* s budget each, seed 5" "$work/out" && grep -q "^  side  *J_total " "$work/out" ||
    fail "no side-by-side table"
  grep -q "rrtstar (same wall time)" "$work/o/top-view.svg" && grep -q "energy-ignored" "$work/o/top-view.svg" ||
    fail "RRT* or energy-ignored path not in the top view"
  # The energy-ignored twin, scored by the full cost model, and the saving it gives.
  [ "$(json "$c" "d['energy_ignored']['algorithm'] == 'gepso' and d['energy_ignored']['J_total'] >= d['energy_ignored']['length_m']")" = True ] ||
    fail "energy-ignored side"
  [ "$(json "$c" "abs(d['energy_saving_percent'] - 100 * (1 - d['planned']['energy_J'] / d['energy_ignored']['energy_J'])) < 1e-9")" = True ] ||
    fail "energy saving"
  grep -q "^energy      the plan uses" "$work/out" || fail "no energy line"
  # Issue 29: RRT*, informed RRT* and BIT*, each also in the trees widened by the margin the plan kept; every
  # side scored in the real world: `uavplan evaluate` of its waypoints and speeds gives its figures, flyable or not.
  python3 - "$c" "$work/out" "$uavplan" "$examples/orchard.yaml" "$work" <<'PY'
import json, re, subprocess, sys
c, out = json.load(open(sys.argv[1])), open(sys.argv[2]).read()
uavplan, mission, work = sys.argv[3:6]
assert 0 < c["margin_m"] <= 1, c["margin_m"]
assert [b["algorithm"] for b in c["baselines"]] == ["rrtstar", "informed-rrtstar", "bitstar"], c["baselines"]
assert c["baselines"][0]["world"] == c["baseline"] and c["baselines"][0]["with_margin"] == c["baseline_with_margin"]
rows = {l[2:25].strip(): l[25:].split() for l in out.splitlines() if l.startswith("  ") and len(l) > 25}
for b in c["baselines"]:
    for key, name in (("world", b["algorithm"]), ("with_margin", f"{b['algorithm']} +{c['margin_m']:.1f}m")):
        s = b[key]
        assert s and s["found"] and s["planning_time_s"] >= 0.9 * c["budget_s"], (name, s)  # its whole budget
        with open(f"{work}/path.csv", "w") as f:
            for i, p in enumerate(s["waypoints_enu"]):
                f.write(",".join(map(repr, p)) + ("," + repr(s["speeds_mps"][i]) if i < len(s["speeds_mps"]) else "") + "\n")
        e = subprocess.run([uavplan, "evaluate", mission, f"{work}/path.csv"], capture_output=True, text=True)
        assert e.returncode == (0 if s["flyable"] else 3), (name, e.returncode, s["flyable"], e.stderr[-300:])
        e = json.loads(e.stdout)
        for k in ("J_total", "min_clearance_m", "flyable", "collision_free"):
            assert e[k] == s[k], (name, k, e[k], s[k])
        assert name in rows and rows[name][0] == f"{s['J_total']:.4f}", (name, rows.get(name))
        assert rows[name][4] == ("yes" if s["flyable"] else "NO"), (name, rows[name])
    # With the margin, more room than without it.
    assert b["with_margin"]["min_clearance_m"] > b["world"]["min_clearance_m"], b
    print(f"{b['algorithm']}: J {b['world']['J_total']:.3f} at {b['world']['min_clearance_m']:.2f} m; "
          f"with the margin {b['with_margin']['J_total']:.3f} at {b['with_margin']['min_clearance_m']:.2f} m")
PY
  # report.html: a row a side, each J_total as comparison.json has it.
  python3 - "$c" "$work/o/report.html" <<'PY'
import json, re, sys
c, page = json.load(open(sys.argv[1])), open(sys.argv[2]).read()
assert "<h2>Comparison</h2>" in page, "report.html has no comparison section"
rows = dict(re.findall(r'<tr><td>([^<]+)</td><td class="num">([\d.]+)</td>', page))
names = {"rrtstar": "RRT*", "informed-rrtstar": "informed RRT*", "bitstar": "BIT*"}
for b in c["baselines"]:
    for name, s in ((names[b["algorithm"]], b["world"]), (f"{names[b['algorithm']]}, trees +{c['margin_m']:.1f} m", b["with_margin"])):
        assert rows.get(name) == f"{s['J_total']:.4f}", (name, rows.get(name), s["J_total"])
assert rows.get("gepso (the plan)") == f"{c['planned']['J_total']:.4f}", rows
PY
  # Issue 31: a lower J for a baseline says when it comes with less clearance than the plan keeps.
  python3 - "$c" "$work/out" <<'PY'
import json, sys
c, out = json.load(open(sys.argv[1])), open(sys.argv[2]).read()
p = c["planned"]
closer = [b["algorithm"] for b in c["baselines"]
          if b["world"]["J_total"] < p["J_total"] and b["world"]["min_clearance_m"] < p["min_clearance_m"] - 0.01]
note = c["clearance_note"]
assert (note is not None) == bool(closer), (note, closer)
if note:
    assert "beyond r + r_safe" in note and f"clearance   {note}" in out, (note, out[-600:])
    assert all(f"{a}'s" in note for a in closer), (note, closer)
print("clearance note:", note)
PY
  ;;
compare-when-rrtstar-finds-no-path)
  # --compare where RRT* gets no path: tests/data/maze-9-walls.yaml, nine
  # walls of overlapping poles across a 100 m x 21 m field, each with one gap
  # 1 m wide between the safety margins (poles 6 m apart, r 2 + r_safe 0.5
  # each side), at the north and south ends in turn. The routes take GEPSO
  # through in milliseconds; RRT*, given GEPSO's wall time, finds nothing
  # (its first solution takes 1.3-2.7 s, seeds 1-3, against a budget of
  # about 15 ms). The plan stands: exit 0 and every file; stderr says in one
  # line that RRT* found no path in its budget, comparison.json says
  # "found": false with no path and no figures (not the straight line,
  # scored), the table has no figures for it, and no plot draws a path for
  # it (the legend says "rrtstar: no path"). The same with --json.
  expect_exit 0 "$uavplan" plan "$data/maze-9-walls.yaml" --compare --out "$work/o"
  for f in result.json comparison.json report.html top-view.png top-view.svg altitude.svg power.svg; do
    [ -s "$work/o/$f" ] || fail "no $f"
  done
  # One stderr line names every OMPL side that found none, RRT* first.
  said=$(python3 "$(dirname "$0")/unfound_line.py" "$work/o/comparison.json")
  [ "$(grep -c "RRT\*" "$work/err")" -eq 1 ] && grep -qxF "$said" "$work/err" ||
    fail "stderr does not say in one line that RRT* found no path ($said): $(cat "$work/err")"
  for plot in top-view altitude power; do
    ! grep -q "rrtstar (same wall time)" "$work/o/$plot.svg" || fail "$plot draws a path RRT* never found"
    grep -q "rrtstar: no path" "$work/o/$plot.svg" || fail "$plot: the legend does not say RRT* found no path"
  done
  python3 - "$work/o" "$work/out" <<'PY'
import json, os, sys
out, summary = sys.argv[1], open(sys.argv[2]).read()
r = json.load(open(os.path.join(out, "result.json")))
c = json.load(open(os.path.join(out, "comparison.json")))
assert r["flyable"] and r["collision_free"], "the plan itself is not flyable"
# The plan threads each gap: where it crosses wall k (x = 10 (k + 1)), y is
# inside the gap, 1 m between the margins of the poles either side of it.
for k in range(9):
    x = 10.0 * (k + 1)
    lo, hi = (15 + 2.5, 21 - 2.5) if k % 2 == 0 else (0 + 2.5, 6 - 2.5)
    for (x0, y0, _), (x1, y1, _) in zip(r["waypoints_enu"], r["waypoints_enu"][1:]):
        if x0 <= x <= x1 and x1 > x0:
            y = y0 + (y1 - y0) * (x - x0) / (x1 - x0)
            assert lo - 1e-9 <= y <= hi + 1e-9, f"the plan crosses wall {k} at y {y:.3f}, not in its gap {lo}..{hi}"
b = c["baseline"]
assert b["algorithm"] == "rrtstar" and c["budget_s"] == r["wall_time_s"], (b["algorithm"], c["budget_s"])
assert b["time_to_first_solution_s"] is None, f"RRT* found a path after all: {b['time_to_first_solution_s']} s"
assert b["found"] is False and c["planned"]["found"] is True and c["energy_ignored"]["found"] is True, b
assert b["waypoints_enu"] == [] and b["speeds_mps"] == [], f"a path RRT* never found: {b['waypoints_enu']}"
assert all(b[k] is None for k in ("J_total", "length_m", "energy_J", "min_clearance_m")), b
assert b["feasible"] is False and b["collision_free"] is False and b["flyable"] is False, b
assert c["planned"]["feasible"] is True and c["lower_cost"] == "gepso", (c["planned"]["feasible"], c["lower_cost"])
assert c["J_total_ratio_baseline_to_planned"] is None, c["J_total_ratio_baseline_to_planned"]
rows = {l[2:25].strip(): l[25:].split() for l in summary.splitlines() if l.startswith("  ") and len(l) > 25}
assert rows["gepso"][5] == rows["energy-ignored"][5] == "yes" and rows["rrtstar"][5] == "NO", rows
assert rows["rrtstar"][:4] == ["-"] * 4 and rows["rrtstar"][-1] == "-", rows["rrtstar"]  # no figures, no first solution
# With the margin the plan kept RRT* plans again in the wider trees (a row of its own): no path either.
w = c["baseline_with_margin"]
assert w is None or (w["found"] is False and w["J_total"] is None and w["waypoints_enu"] == []), w
# Informed RRT* and BIT*: each side found none, or a path re-scored here and in its row.
for b in c["baselines"]:
    for s in filter(None, (b["world"], b["with_margin"])):
        assert s["found"] == (s["J_total"] is not None) == bool(s["waypoints_enu"]), s
print("found:", [(b["algorithm"], b["world"]["found"], (b["with_margin"] or {}).get("found")) for b in c["baselines"]])
print(f"RRT* found no path in {c['budget_s'] * 1000:.1f} ms; the plan threads all 9 gaps, {r['length_m']:.2f} m")
PY
  expect_exit 0 "$uavplan" plan "$data/maze-9-walls.yaml" --compare --json --out "$work/oj"
  grep -q "^uavplan: comparison: RRT\*.* found no path in \(its\|their\) .* s budget (seed 1); the plan stands$" "$work/err" ||
    fail "--json: stderr does not say RRT* found no path: $(cat "$work/err")"
  [ "$(json "$work/out" "d['comparison']['baseline']['found'], d['comparison']['baseline']['waypoints_enu']")" = \
    "False []" ] || fail "--json: the comparison does not say RRT* found no path"
  ;;
*) fail "unknown case $case" ;;
esac
echo "ok: $case"
