#!/usr/bin/env python3
"""System tests of missions of several legs through the services (issue 30):
the orchard inspection through the pool equals it in process for one seed,
a planner killed mid-mission costs only its legs, which are sent again, one
cancel cancels every leg, and a forged mission result is refused. Run
through system_harness.main.

usage: legs_test.py --bin DIR --examples DIR --profile FILE CASE"""
import os, re, signal, sys, time

from system_harness import main, check, finish, full_system, orchard, result

# Legs that plan in well under a second each (one island).
QUICK = ["--particles", "30", "--iterations", "20", "--islands", "1"]


def inspection(s, points):
    """examples/orchard-inspection.yaml with its first `points` visit points only, in the test's folder."""
    from system_harness import args
    lines = open(os.path.join(args.examples, "orchard-inspection.yaml")).read().splitlines()
    first = next(i for i, l in enumerate(lines) if l.strip() == "points:") + 1
    rest = next(i for i, l in enumerate(lines) if l.startswith("no_fly:"))
    path = os.path.join(s.dir, f"inspection-{points}.yaml")
    open(path, "w").write("\n".join(lines[:first + points] + lines[rest:]) + "\n")
    return path


def visited_and_clear(r, what):
    """Every visit point reached, the mission flyable, nothing in the house's zone."""
    check(r["flyable"], f"{what}: not flyable")
    check(len(r["order"]) == 12, f"{what}: {len(r['order'])} points in the order, expected 12")
    for s in r["sorties"]:
        check(all(m <= 0.5 for m in s["visit_miss_m"]), f"{what}: a visit point missed: {s['visit_miss_m']}")
    for leg in r["legs"]:
        check(leg["flyable"] and leg["inside_area"], f"{what}: leg {leg['from']} -> {leg['to']} not flyable")


def legs_same_as_in_process(s):
    from system_harness import args
    mission = os.path.join(args.examples, "orchard-inspection.yaml")
    full_system(s, planners=2, islands=2)
    dds_out, local_out = os.path.join(s.dir, "dds"), os.path.join(s.dir, "local")
    t0 = time.monotonic()
    out = s.uavplan("plan", mission, "--via", "dds", "--seed", "4", "--out", dds_out, timeout=170)
    print(f"through the services: {time.monotonic() - t0:.2f} s", flush=True)
    check(out.returncode == 0, f"plan --via dds: {out.returncode} {out.stderr[-2000:]}")
    check(re.search(r"one mission request, \d+ legs planned by planner-", out.stdout), f"no 'served by' line: {out.stdout}")
    check(re.search(r"leg 1 \(start -> \S+\): J [0-9.]+ by planner-\d \(\d+ planned\)", out.stderr),
          f"no per-leg line on stderr: {out.stderr[-1500:]}")
    # One request for the mission: the estimator fanned its legs out.
    s.wait_log("estimator", r"mission \S+: NONE \(\d+ legs planned")
    check(len(re.findall(r"request leg-\d+-of-", s.log("estimator"))) >= 13, "the estimator planned no legs of its own")
    out = s.uavplan("plan", mission, "--seed", "4", "--out", local_out, dds=False, timeout=170)
    check(out.returncode == 0, f"plan local: {out.returncode} {out.stderr[-2000:]}")
    a, b = result(dds_out), result(local_out)
    check(a["order"] == b["order"], f"order differs: dds {a['order']} vs local {b['order']}")
    check(len(a["legs"]) == len(b["legs"]), "a different number of legs")
    for la, lb in zip(a["legs"], b["legs"]):
        for key in ("from", "to", "waypoints_enu", "J_total", "flyable"):
            check(la[key] == lb[key], f"leg {la['from']} -> {la['to']}: {key} differs: dds {la[key]} vs {lb[key]}")
    check(a["J_total"] == b["J_total"], f"J_total differs: {a['J_total']} vs {b['J_total']}")
    visited_and_clear(a, "through the services")
    for name in ("mission.waypoints", "mission.plan", "mission.param"):
        check(os.path.exists(os.path.join(dds_out, name)), f"no {name} through the services")
    print(f"{len(a['legs'])} legs, J_total {a['J_total']:.3f}, the same in process", flush=True)


def legs_planner_killed(s):
    from system_harness import args
    mission = os.path.join(args.examples, "orchard-inspection.yaml")
    full_system(s, planners=2, islands=2)
    out_dir = os.path.join(s.dir, "out")
    t0 = time.monotonic()
    # One island a leg: two legs in flight, one on each planner. Iterations
    # enough that planner-2 is busy with a leg when it dies.
    client = s.uavplan_async("plan", mission, "--via", "dds", "--islands", "1", "--iterations", "400", "--seed", "2",
                             "--out", out_dir)
    s.wait_log("planner-2", r"request \S+: islands", count=2)
    time.sleep(0.3)
    s.kill("planner-2")
    stdout, stderr = finish(client, 170, "a mission with a planner killed")
    print(f"mission done {time.monotonic() - t0:.2f} s after the start", flush=True)
    check(client.returncode == 0, f"client exit {client.returncode}: {stderr[-2000:]}")
    check(re.search(r"\d+ sent again", stdout), f"no leg was sent again after planner-2 died: {stdout}")
    r = result(out_dir)
    visited_and_clear(r, "with planner-2 killed")
    check(os.path.exists(os.path.join(out_dir, "mission.waypoints")), "no mission.waypoints")
    check(s.alive("planner-1") and s.alive("estimator"), "a service died")
    print(stdout.strip().splitlines()[0] if stdout.strip() else "", flush=True)


def legs_cancel(s):
    """One cancel for the mission cancels every leg in flight: the estimator answers the mission CANCELED,
    the planners stop its legs, nothing is written, and the pool plans the next mission."""
    from system_harness import args
    mission = os.path.join(args.examples, "orchard-inspection.yaml")
    full_system(s, planners=2, islands=2)
    t0 = time.monotonic()
    out = s.uavplan("plan", mission, "--via", "dds", "--islands", "1", "--iterations", "100000", "--cancel-after-ms",
                    "4000", "--out", os.path.join(s.dir, "out"), timeout=120)
    print(f"canceled mission answered {time.monotonic() - t0:.2f} s after the start", flush=True)
    check(out.returncode == 5 and "CANCELED" in out.stderr, f"expected CANCELED (5): {out.returncode} {out.stderr}")
    check(not os.path.exists(os.path.join(s.dir, "out", "result.json")), "a result for a canceled mission")
    s.wait_log("estimator", r"mission \S+: CANCELED")
    check(re.search(r"request leg-\S+: CANCELED \(its mission was canceled\)", s.log("estimator")),
          "the estimator did not cancel the legs in flight")
    s.wait_log("planner-1", r"request leg-\S+: canceled")
    check(s.alive("planner-1") and s.alive("planner-2") and s.alive("estimator"), "a service died")
    out = s.uavplan("plan", mission, "--via", "dds", "--particles", "30", "--iterations", "20", "--out",
                    os.path.join(s.dir, "after"), timeout=120)
    check(out.returncode == 0, f"a mission after the cancel: {out.returncode} {out.stderr[-1500:]}")


def legs_wait_for_turn(s):
    """An estimator at its bound of missions answers BUSY at once; the client sends the mission again while its
    queue wait lasts, so two GCS at once, with room for one mission, both get their plan."""
    from system_harness import args
    mission = os.path.join(args.examples, "orchard-inspection.yaml")
    s.world_model(orchard())
    s.estimator("--max-missions", "1")
    s.planner("planner-1", 2)
    s.wait_planners(1)
    small = ("--particles", "30", "--iterations", "20", "--seed", "3")
    first = s.uavplan_async("plan", mission, "--via", "dds", "--particles", "30", "--iterations", "300", "--out",
                            os.path.join(s.dir, "first"))
    s.wait_log("estimator", r"mission \S+ from")
    second = s.uavplan_async("plan", mission, "--via", "dds", *small, "--queue-wait", "120", "--out",
                             os.path.join(s.dir, "second"))
    out1, err1 = finish(first, 170, "the first mission")
    out2, err2 = finish(second, 170, "the mission that waited for its turn")
    check(first.returncode == 0, f"first mission: {first.returncode} {err1[-1500:]}")
    check(second.returncode == 0, f"second mission: {second.returncode} {err2[-1500:]}")
    check(re.search(r"its most missions at once \(1, --max-missions\)", s.log("estimator")), "the estimator never said BUSY")
    check("sending it again in" in err2, f"the second client did not wait for its turn: {err2[-1500:]}")
    for name in ("first", "second"):
        check(os.path.exists(os.path.join(s.dir, name, "mission.waypoints")), f"no mission.waypoints for {name}")
    check(s.alive("estimator") and s.alive("planner-1"), "a service died")


def vehicle_files(out_dir):
    return [n for n in (os.listdir(out_dir) if os.path.isdir(out_dir) else []) if n.endswith((".waypoints", ".plan"))]


def legs_forged_result(s):
    """Rule 4 for missions of several legs: a participant that is not an energy estimator keeps the
    estimator's honest answer to one mission and answers the next requests of the same mission with it at
    once, forged: a leg through a tree, a leg out of the area (both still marked flyable), then every leg as
    planned in an order they do not make. The client re-checks each leg and rebuilds the order: it refuses
    each answer (exit 4, what is wrong named), writes no vehicle file, and the system keeps serving."""
    from system_harness import args
    mission = inspection(s, 3)
    full_system(s, planners=1, islands=2)
    s.start("rogue", [f"{args.bin}/rogue_answerer", "--mode", "mission-replay", "--forge-mission", "tree", "outside",
                      "order"])
    s.wait_log("rogue", "rogue ready")
    plan = ["plan", mission, "--via", "dds", "--seed", "3", *QUICK]
    t0 = time.monotonic()
    out = s.uavplan(*plan, "--out", os.path.join(s.dir, "honest"), timeout=120)
    check(out.returncode == 0, f"the honest mission: {out.returncode} {out.stderr[-1500:]}")
    s.wait_log("rogue", "kept the mission result")
    for kind, why in (("tree", r"leg \S+ -> \S+ from 'rogue-answerer': it was sent as flyable, and is not against "
                               r"this mission; collision_free: tree 'tree-01'"),
                      ("outside", r"leg \S+ -> \S+ from 'rogue-answerer': it was sent as flyable, and is not "
                                  r"against this mission;.* inside_area: "),
                      ("order", r"its order is not the one its legs make")):
        out_dir = os.path.join(s.dir, "forged-" + kind)
        out = s.uavplan(*plan, "--out", out_dir, timeout=120)
        s.wait_log("rogue", f"forged {kind} for ")
        check(out.returncode == 4 and re.search("the mission's answer does not hold against this mission: " + why,
                                                out.stderr) and "no file is written" in out.stderr,
              f"{kind}: a forged mission result was taken: exit {out.returncode} {out.stderr[-1500:]}")
        check(not vehicle_files(out_dir), f"{kind}: vehicle files for a forged mission: {vehicle_files(out_dir)}")
        print(f"{kind}: refused: {out.stderr.strip().splitlines()[-1]}", flush=True)
    s.kill("rogue", signal.SIGTERM)
    out_dir = os.path.join(s.dir, "after")
    out = s.uavplan(*plan, "--out", out_dir, timeout=120)
    check(out.returncode == 0 and "mission.waypoints" in vehicle_files(out_dir),
          f"the system stopped serving after the forgeries: {out.returncode} {out.stderr[-1500:]}")
    check(all(s.alive(n) for n in ("world-model", "estimator", "planner-1")), "a service died")
    print(f"{time.monotonic() - t0:.1f} s from the honest mission to the last", flush=True)


if __name__ == "__main__":
    sys.exit(main({"legs-same-as-in-process": legs_same_as_in_process, "legs-planner-killed": legs_planner_killed,
                   "legs-cancel": legs_cancel, "legs-wait-for-turn": legs_wait_for_turn,
                   "legs-forged-result": legs_forged_result}))
