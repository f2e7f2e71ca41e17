#!/usr/bin/env python3
"""System tests of uavplan-comparator (--compare through the services): the report end to end, where no
report can be made, and a forged one (rule 4). Run through system_harness.py, one case per process."""
import json, os, re, signal, subprocess, sys, time

from system_harness import main, args, check, finish, full_system, orchard, result


def comparator_end_to_end(s):
    full_system(s, planners=2, islands=1)
    # Without a comparator, --compare fails at once and plans nothing.
    out = s.uavplan("plan", orchard(), "--via", "dds", "--compare", "--out", os.path.join(s.dir, "none"))
    check(out.returncode == 4 and "no uavplan-comparator" in out.stderr, f"no comparator: {out.returncode} {out.stderr}")
    check(not os.path.exists(os.path.join(s.dir, "none", "result.json")), "planned although --compare could not be met")
    s.comparator()
    out_dir = os.path.join(s.dir, "out")
    out = s.uavplan("plan", orchard(), "--via", "dds", "--compare", "--seed", "4", "--out", out_dir)
    check(out.returncode == 0, f"plan --compare: {out.returncode} {out.stderr}")
    check(re.search(r"^  side +J_total +length_m +energy_J +flight_s +flyable +feasible +coll_free +clear_m +time_s "
                    r"+first_s$", out.stdout, re.M), f"no side-by-side table: {out.stdout}")
    c = json.load(open(os.path.join(out_dir, "comparison.json")))
    r = result(out_dir)
    check(c["planned"]["algorithm"] == "gepso" and c["baseline"]["algorithm"] == "rrtstar", f"sides: {c}")
    check(c["planned"]["J_total"] == r["J_total"], "the planned side is not the pool's result")
    check(abs(c["budget_s"] - r["wall_time_s"]) < 1e-9, f"budget {c['budget_s']} is not the pool's {r['wall_time_s']}")
    b = c["baseline"]
    check(b["collision_free"] and b["feasible"], f"RRT* path not feasible: {b}")
    check(0 <= b["time_to_first_solution_s"] <= b["planning_time_s"], f"first solution: {b}")
    check(b["waypoints_enu"][0] == r["waypoints_enu"][0] and b["waypoints_enu"][-1] == r["waypoints_enu"][-1],
          "RRT* did not plan from the same start to the same goal")
    check(c["seed"] == 4 and c["lower_cost"] in ("gepso", "rrtstar"), f"seed or winner: {c}")
    # Issue 29: RRT* again in the trees widened by the margin the plan kept, scored in the real world and
    # re-checked where it landed (rule 4).
    w = c["baseline_with_margin"]
    check(c["margin_m"] > 0 and w is not None and w["found"] and w["collision_free"], f"RRT* with the margin: {c}")
    check(w["min_clearance_m"] > b["min_clearance_m"], f"the margin kept no more room: {w} vs {b}")
    check(re.search(r"^  rrtstar \+[\d.]+m ", out.stdout, re.M), f"no row for RRT* with the margin: {out.stdout}")
    # ... and informed RRT* and BIT* the same way: each side present, re-scored here in the real world (what
    # `uavplan evaluate` gives its waypoints and speeds), flyable or not as scored.
    check([b["algorithm"] for b in c["baselines"]] == ["rrtstar", "informed-rrtstar", "bitstar"], f"{c['baselines']}")
    for base in c["baselines"]:
        for side in (base["world"], base["with_margin"]):
            check(side is not None and side["found"], f"{base['algorithm']}: a side is missing or has no path: {base}")
            check(side["waypoints_enu"][0] == r["waypoints_enu"][0], f"{base['algorithm']} did not start at the start")
            check_rescored(s, side, f"{base['algorithm']}")
        check(base["with_margin"]["min_clearance_m"] > base["world"]["min_clearance_m"],
              f"no more room with the margin: {base}")
        check(re.search(rf"^  {re.escape(base['algorithm'])} +{base['world']['J_total']:.4f} ", out.stdout, re.M),
              f"no row for {base['algorithm']}: {out.stdout}")
    e = c["energy_ignored"]  # the same request, energy-ignored, through the pool
    check(e["feasible"] is not None and isinstance(c["energy_saving_percent"], float), f"energy-ignored side: {e}")
    print(f"gepso {c['planned']['J_total']:.3f} vs rrtstar {b['J_total']:.3f} at {c['budget_s']:.3f} s", flush=True)
    # A request that does not ask gets no report; a bad one gets its error and the service stays up.
    out = s.uavplan("plan", orchard(), "--via", "dds", "--out", os.path.join(s.dir, "plain"))
    check(out.returncode == 0 and "comparison" not in out.stdout, f"plain plan: {out.stdout} {out.stderr}")
    check(s.probe(orchard(), "compare-start-in-tree") == "START_OCCUPIED START_OCCUPIED", "a bad compared request")
    check(s.alive("comparator"), "the comparator died on a bad request")
    check(s.log("comparator").count(", rrtstar J_total") == 1, "the comparator compared a request that did not ask")


def check_rescored(s, side, name):
    """`uavplan evaluate` of the side's waypoints and speeds in the real world gives the figures the client
    wrote for it (and exit 3 for a path that is not flyable)."""
    csv = os.path.join(s.dir, "side.csv")
    with open(csv, "w") as f:
        for i, p in enumerate(side["waypoints_enu"]):
            speed = "," + repr(side["speeds_mps"][i]) if i < len(side["speeds_mps"]) else ""
            f.write(",".join(map(repr, p)) + speed + "\n")
    e = s.uavplan("evaluate", orchard(), csv, dds=False)
    check(e.returncode == (0 if side["flyable"] else 3), f"{name}: evaluate exit {e.returncode}, flyable {side['flyable']}")
    e = json.loads(e.stdout)
    for k in ("J_total", "min_clearance_m", "flyable", "collision_free"):
        check(e[k] == side[k], f"{name}: {k} {side[k]} in comparison.json, {e[k]} re-scored")


def compare_without_a_report(s):
    """--compare through the pool where no comparison can be made (docs/architecture.md, exit codes): RRT* in
    the comparator finds no path in a maze the pool threads at once (as in process, cli.compare-when-rrtstar-
    finds-no-path: the plan stands, exit 0, stderr and comparison.json say RRT* found none); and a comparator killed with kill -9 after the request went out:
    no report comes, the plan's files are still written, stderr says so, exit 4."""
    full_system(s, planners=1, islands=2)
    s.comparator()
    maze = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "maze-9-walls.yaml")
    out_dir = os.path.join(s.dir, "maze")
    out = s.uavplan("plan", maze, "--via", "dds", "--compare", "--seed", "1", "--out", out_dir, timeout=90)
    check(out.returncode == 0, f"maze --compare through the pool: {out.returncode} {out.stderr}")
    r, c = result(out_dir), json.load(open(os.path.join(out_dir, "comparison.json")))
    check(r["flyable"] and os.path.exists(os.path.join(out_dir, "report.html")), "the maze plan is not flyable")
    b = c["baseline"]
    check(b["algorithm"] == "rrtstar" and b["time_to_first_solution_s"] is None and b["feasible"] is False,
          f"RRT* found a path in the maze after all: {b['time_to_first_solution_s']} {b['feasible']}")
    # Said as in process: one stderr line, "found": false with no path, and
    # no plot draws one (the comparator sends no waypoints for it).
    unfound = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cli", "unfound_line.py")
    said = subprocess.run([sys.executable, unfound, os.path.join(out_dir, "comparison.json")], capture_output=True,
                          text=True).stdout.strip()  # every OMPL side that found none, RRT* first
    check(said.startswith("uavplan: comparison: RRT* "), f"RRT* is not among those that found none: {said}")
    check(said in out.stderr.splitlines(), f"stderr does not say RRT* found no path: {out.stderr}")
    check(b["found"] is False and b["waypoints_enu"] == [] and b["J_total"] is None,
          f"comparison.json: a path or figures RRT* never found: {b['found']} {b['waypoints_enu']} {b['J_total']}")
    top = open(os.path.join(out_dir, "top-view.svg")).read()
    check("rrtstar: no path" in top and "rrtstar (same wall time)" not in top, "the top view draws an RRT* path")
    print(f"maze: RRT* found no path in {c['budget_s'] * 1000:.1f} ms; the pool's plan stands", flush=True)

    out_dir = os.path.join(s.dir, "no-report")
    seen = len(re.findall(r"request \S+: islands", s.log("planner-1")))  # the maze's requests (and its twin's)
    # 10,000 iterations run into the 3 s deadline: time to kill the comparator
    # before the pool's result, after which it would run RRT*.
    client = s.uavplan_async("plan", orchard(), "--via", "dds", "--compare", "--iterations", "10000", "--deadline",
                             "3", "--out", out_dir)
    s.wait_log("planner-1", r"request \S+: islands", count=seen + 1)
    s.kill("comparator")
    t0 = time.monotonic()
    stdout, stderr = finish(client, 90, "--compare with the comparator killed")
    print(f"the client ended {time.monotonic() - t0:.1f} s after the kill: {stderr.strip().splitlines()[-1:]}",
          flush=True)
    check(client.returncode == 4, f"expected exit 4 (no report came): {client.returncode} {stderr}")
    check("no comparison report came" in stderr, f"the user is not told: {stderr}")
    for f in ("result.json", "report.html", "mission.waypoints", "mission.plan", "mission.kml", "top-view.svg"):
        check(os.path.exists(os.path.join(out_dir, f)), f"no {f}: the plan's files must still be written")
    check(not os.path.exists(os.path.join(out_dir, "comparison.json")), "a comparison.json without a report")
    check(result(out_dir)["flyable"], "the plan written is not flyable")
    out = s.uavplan("plan", orchard(), "--via", "dds", "--out", os.path.join(s.dir, "after"))
    check(out.returncode == 0, f"the pool stopped serving: {out.returncode} {out.stderr}")


def forged_comparison(s):
    """Issue 29: a participant posing as the comparator reports each compared request with the pool's own
    (flyable) path on every OMPL side but one, forged: the straight line through the orchard's trees, claimed
    flyable, as RRT* with the margin, then as BIT* with the margin. The client re-checks every path of the
    report where it lands: it takes none of it, names the side and the sender, writes no comparison.json,
    exit 4; the plan's own files stand."""
    full_system(s, planners=1, islands=2)
    for forge, side in (("baseline_with_margin", "the baseline with the margin"),
                        ("bitstar_with_margin", "the bitstar baseline with the margin")):
        s.start("rogue", [f"{args.bin}/rogue_answerer", "--mode", "forged-comparison", "--forge", forge])
        s.wait_log("rogue", "rogue ready")
        out_dir = os.path.join(s.dir, "forged-" + forge)
        out = s.uavplan("plan", orchard(), "--via", "dds", "--compare", "--out", out_dir)
        check("reported" in s.log("rogue"), f"{forge}: the rogue never reported: {s.log('rogue')}")
        said = f"uavplan: comparison: {side} from 'rogue-answerer' does not hold against this mission: " \
               "it was sent as flyable, and is not against this mission"
        check(out.returncode == 4 and said in out.stderr.splitlines(),
              f"{forge}: a forged report was taken: exit {out.returncode} {out.stderr}")
        check(not os.path.exists(os.path.join(out_dir, "comparison.json")), f"{forge}: comparison.json written")
        check(result(out_dir)["flyable"] and os.path.exists(os.path.join(out_dir, "mission.waypoints")),
              f"{forge}: the plan's own files are not written")
        s.kill("rogue", signal.SIGTERM)
    check(all(s.alive(n) for n in ("world-model", "estimator", "planner-1")), "a service died")


CASES = {"comparator-end-to-end": comparator_end_to_end, "compare-without-a-report": compare_without_a_report,
         "forged-comparison": forged_comparison}


if __name__ == "__main__":
    sys.exit(main(CASES))
