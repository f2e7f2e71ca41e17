#!/usr/bin/env python3
"""System tests: the services end to end (the same plan as in process, comparator,
multi-host, discovery servers, forged and stray results, bad requests,
cancel, planner swap). Run through system_harness.main.

usage: system_test.py --bin DIR --examples DIR --profile FILE CASE"""
import json, os, re, signal, socket, subprocess, sys, time

from system_harness import main, Network, args, check, finish, forest_mission, full_system, orchard, result


def same_result_as_in_process(s):
    full_system(s, planners=2, islands=2)
    dds_out, local_out = os.path.join(s.dir, "dds"), os.path.join(s.dir, "local")
    t0 = time.monotonic()
    out = s.uavplan("plan", orchard(), "--via", "dds", "--seed", "3", "--out", dds_out)
    print(f"through the services: {time.monotonic() - t0:.2f} s", flush=True)
    check(out.returncode == 0, f"plan --via dds: {out.returncode} {out.stderr}")
    out = s.uavplan("plan", orchard(), "--islands", "4", "--seed", "3", "--out", local_out, dds=False)
    check(out.returncode == 0, f"plan local: {out.stderr}")
    a, b = result(dds_out), result(local_out)
    for key in ("waypoints_enu", "convergence", "evaluations", "J_total", "feasible", "collision_free", "best_island"):
        check(a[key] == b[key], f"{key} differs: dds {a[key]} vs local {b[key]}")
    check(os.path.exists(os.path.join(dds_out, "mission.waypoints")), "no mission.waypoints via dds")
    # Issue 16: the vehicle, the wind and the chosen speeds cross too.
    windy = os.path.join(s.dir, "orchard-speeds-wind.yaml")
    with open(orchard()) as f:
        text = f.read()
    text = re.sub(r"(\n  cruise_speed_mps: 3.0[^\n]*)", r"\1\n  speed_range_mps: [1, 15]", text)
    with open(windy, "w") as f:
        f.write(text.replace("\nweights:", "\nwind: {speed_mps: 6, from_deg: 70}\nweights:"))
    for out_dir, via in ((dds_out + "-wind", ["--via", "dds"]), (local_out + "-wind", ["--islands", "4"])):
        out = s.uavplan("plan", windy, *via, "--seed", "3", "--out", out_dir, dds=via[0] == "--via")
        check(out.returncode in (0, 3), f"plan {via}: {out.returncode} {out.stderr}")
    a, b = result(dds_out + "-wind"), result(local_out + "-wind")
    for key in ("waypoints_enu", "speeds_mps", "energy_J", "J_total", "flight_time_s", "within_limits", "flyable"):
        check(a[key] == b[key], f"wind: {key} differs: dds {a[key]} vs local {b[key]}")
    check(a["energy_model"] == "momentum" and len(set(a["speeds_mps"])) > 1, "no chosen speeds through the services")


def large_world(s):
    """Issue 7: a world of 20,000 trees crosses DDS both ways: the client pushes
    it (the world model served the orchard), every service takes it, and the
    plan through the pool is collision-free and equals in-process planning."""
    mission = forest_mission(s)
    full_system(s, planners=1, islands=1)
    dds_out, local_out = os.path.join(s.dir, "dds"), os.path.join(s.dir, "local")
    t0 = time.monotonic()
    out = s.uavplan("plan", mission, "--via", "dds", "--seed", "2", "--out", dds_out, timeout=120)
    elapsed = time.monotonic() - t0
    check(out.returncode == 0, f"plan of 20,000 trees through the pool: {out.returncode} {out.stderr}")
    check(", pushed" in out.stdout, f"the client did not push the world: {out.stdout}")
    for name in ("world-model", "estimator", "planner-1"):
        check(s.alive(name), f"{name} died on a 20,000-tree world")
    check(re.search(r"20000 obstacles", s.log("estimator")), "the estimator never took the 20,000-tree world")
    out = s.uavplan("plan", mission, "--seed", "2", "--out", local_out, dds=False, timeout=120)
    check(out.returncode == 0, f"in process: {out.returncode} {out.stderr}")
    a, b = result(dds_out), result(local_out)
    check(a["collision_free"] and a["flyable"], f"not flyable through the pool: {a['collision_free']} {a['flyable']}")
    for key in ("waypoints_enu", "J_total"):
        check(a[key] == b[key], f"{key} differs: pool {a[key]} vs in process {b[key]}")
    print(f"20,000 trees pushed and planned through the pool in {elapsed:.2f} s", flush=True)


def multi_host(s):
    """The system spread over three hosts: the GCS (world model, estimator,
    comparator, client) and two compute hosts of one planner each."""
    s.net = Network(s.domain, ["gcs", "compute1", "compute2"], s.dir)
    try:
        s.world_model(orchard(), host="gcs")
        s.estimator(host="gcs")
        s.comparator(host="gcs")
        s.planner("planner-1", 2, host="compute1")
        s.planner("planner-2", 2, host="compute2")
        s.wait_planners(2, timeout=20, host="gcs")
        # Islands migrate across hosts, and the result equals in-process planning.
        dds_out, local_out = os.path.join(s.dir, "dds"), os.path.join(s.dir, "local")
        out = s.uavplan("plan", orchard(), "--via", "dds", "--seed", "5", "--compare", "--out", dds_out, host="gcs")
        check(out.returncode in (0, 3), f"plan over the network: {out.returncode} {out.stderr}")
        out = s.uavplan("plan", orchard(), "--islands", "4", "--seed", "5", "--out", local_out, dds=False)
        a, b = result(dds_out), result(local_out)
        for key in ("waypoints_enu", "convergence", "J_total"):
            check(a[key] == b[key], f"{key} differs: over the network {a[key]} vs in process {b[key]}")
        check(os.path.exists(os.path.join(dds_out, "comparison.json")), "no comparison over the network")
        print(f"4 islands on 2 hosts: J_total {a['J_total']:.3f}, same as in process", flush=True)
        # A compute host cut off mid-request: the result comes from the other's islands.
        client = s.uavplan_async("plan", orchard(), "--via", "dds", "--iterations", "10000", "--out",
                                 os.path.join(s.dir, "cut"), host="gcs")
        s.wait_log("planner-2", r"request \S+: islands", count=2)
        s.net.cut("compute2")
        t0 = time.monotonic()
        client.communicate(timeout=60)
        check(client.returncode in (0, 3), f"after the cut: exit {client.returncode}")
        r = result(os.path.join(s.dir, "cut"))
        check(r["islands"] == 2 and r["best_island"] in (0, 1), f"expected planner-1's 2 islands: {r['islands']}")
        print(f"compute2 cut off: result {time.monotonic() - t0:.2f} s later from {r['islands']} islands", flush=True)
        check(s.alive("planner-2"), "planner-2 died of the partition")
    finally:
        s.stop()
        s.net.remove()


def discovery_servers(s):
    """Issue 10: a GCS network that drops multicast. Every participant is a
    client of two uavplan-discovery-servers (a primary on the GCS, a backup on
    compute1); the pool forms, plans as in process, and survives the primary's
    kill -9 (a planner that joins meanwhile is found through the backup) and
    its restart."""
    s.net = Network(s.domain, ["gcs", "compute1", "compute2"], s.dir, multicast=False, servers=["gcs", "compute1"])
    try:
        # The bridge really drops multicast: a datagram from one host to a group never arrives.
        probe = ("import socket,struct,sys;r=socket.socket(socket.AF_INET,socket.SOCK_DGRAM);r.bind(('',7411));"
                 "r.setsockopt(socket.IPPROTO_IP,socket.IP_ADD_MEMBERSHIP,struct.pack('4s4s',"
                 "socket.inet_aton('239.255.0.1'),socket.inet_aton(sys.argv[1])));r.settimeout(1.5);"
                 "print(len(r.recv(99)))")
        listener = subprocess.Popen(s.net.exec("compute2") + ["python3", "-c", probe, s.net.addresses["compute2"]],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(0.3)
        subprocess.run(s.net.exec("gcs") + ["python3", "-c", "import socket;s=socket.socket(socket.AF_INET,"
                       "socket.SOCK_DGRAM);[s.sendto(b'x',('239.255.0.1',7411)) for _ in range(5)]"], check=True)
        _, err = listener.communicate(timeout=10)
        check("timed out" in err, f"a multicast datagram crossed the bridge: {err}")
        check(s.net.multicast_dropped() >= 5, "the bridge's drop filter counted no multicast")

        server = lambda name, sid, host: s.start(name, [f"{args.bin}/uavplan-discovery-server", "--name", name,
                                                         "--server-id", str(sid)], host)
        server("discovery-0", 0, "gcs")
        server("discovery-1", 1, "compute1")
        s.world_model(orchard(), host="gcs")
        s.estimator(host="gcs")
        s.planner("planner-1", 2, host="compute1")
        s.planner("planner-2", 2, host="compute2")
        status = s.wait_planners(2, timeout=20, host="gcs")
        check(status.count("discovery-server") == 2, f"status does not show both discovery servers: {status}")
        dds_out, local_out = os.path.join(s.dir, "dds"), os.path.join(s.dir, "local")
        out = s.uavplan("plan", orchard(), "--via", "dds", "--seed", "6", "--out", dds_out, host="gcs")
        check(out.returncode == 0, f"plan through discovery servers: {out.returncode} {out.stderr}")
        out = s.uavplan("plan", orchard(), "--islands", "4", "--seed", "6", "--out", local_out, dds=False)
        a, b = result(dds_out), result(local_out)
        for key in ("waypoints_enu", "J_total", "islands"):
            check(a[key] == b[key], f"{key} differs: {a[key]} vs in process {b[key]}")
        print(f"4 islands on 2 hosts without multicast: J_total {a['J_total']:.3f}, same as in process", flush=True)

        s.kill("discovery-0")
        s.planner("planner-3", 1, host="compute2")  # joins while only the backup serves
        time.sleep(4.0)  # past the 3 s lease: what the primary's death would break is broken by now
        s.wait_planners(3, timeout=20, host="gcs")
        # 5 islands: a request gets what it asks for (issue 27), and planner-3's is the fifth.
        out = s.uavplan("plan", orchard(), "--via", "dds", "--islands", "5", "--out", os.path.join(s.dir, "backup"),
                        host="gcs")
        check(out.returncode == 0 and result(os.path.join(s.dir, "backup"))["islands"] == 5,
              f"with the primary dead: {out.returncode} {out.stderr}")
        print("primary killed: the backup kept 3 planners (5 islands) together", flush=True)

        server("discovery-0-again", 0, "gcs")
        s.kill("discovery-1")
        time.sleep(4.0)
        s.wait_planners(3, timeout=20, host="gcs")
        out = s.uavplan("plan", orchard(), "--via", "dds", "--islands", "5", "--out", os.path.join(s.dir, "restart"),
                        host="gcs")
        check(out.returncode == 0 and result(os.path.join(s.dir, "restart"))["islands"] == 5,
              f"after the primary's restart and the backup's death: {out.returncode} {out.stderr}")
        print("primary restarted, backup killed: the pool is whole", flush=True)
    finally:
        s.stop()
        s.net.remove()


def forged_result(s):
    """Issue 19: a participant that is not an energy estimator answers every
    request first, marked flyable: a straight line through the orchard's
    trees, then a path that starts 5 m from the mission's start. The client
    re-checks every path against its own mission: no vehicle file, an error
    naming the sender, and the system keeps serving."""
    full_system(s, planners=1, islands=2)
    for mode, why in (("through-trees", "sent as flyable, and is not"), ("elsewhere", "starts 5.000 m from")):
        s.start("rogue", [f"{args.bin}/rogue_answerer", "--mode", mode])
        s.wait_log("rogue", "rogue ready")
        out_dir = os.path.join(s.dir, "forged-" + mode)
        out = s.uavplan("plan", orchard(), "--via", "dds", "--out", out_dir)
        check("answered" in s.log("rogue"), f"{mode}: the rogue never saw the request")
        check(out.returncode == 4 and "'rogue-answerer'" in out.stderr and why in out.stderr,
              f"{mode}: a forged result was taken: exit {out.returncode} {out.stderr}")
        written = os.listdir(out_dir) if os.path.isdir(out_dir) else []
        check(not any(n.startswith("mission.") for n in written), f"{mode}: files for a forged path: {written}")
        s.kill("rogue", signal.SIGTERM)
    out_dir = os.path.join(s.dir, "honest")
    out = s.uavplan("plan", orchard(), "--via", "dds", "--out", out_dir)
    check(out.returncode == 0 and os.path.exists(os.path.join(out_dir, "mission.waypoints")),
          f"the system stopped serving after the forgery: {out.returncode} {out.stderr}")
    check(all(s.alive(n) for n in ("world-model", "estimator", "planner-1")), "a service died")


def stray_results(s):
    """Issue 32: results addressed to a client for a request it never sent, or a second answer to one it did,
    are counted (never taken): `plan --requests` says how many and exits 4. A rogue participant sends both
    kinds; without it, none are counted."""
    s.world_model(orchard())
    s.estimator()
    s.planner("planner-1", 1)
    s.wait_planners(1)
    # One island, 3,000 iterations: the three requests run one after the other, a few tenths of a second each,
    # so the rogue's answers to the first come while the client still waits for the last.
    small = ["--particles", "20", "--iterations", "3000", "--waypoints", "6", "--islands", "1"]
    out = s.uavplan("plan", orchard(), "--via", "dds", "--requests", "3", *small, "--out", os.path.join(s.dir, "clean"))
    check(out.returncode == 0 and "requests 3, answered 3, stray or duplicate results 0" in out.stdout,
          f"strays without a rogue: {out.returncode} {out.stdout} {out.stderr}")
    s.start("rogue", [f"{args.bin}/rogue_answerer", "--mode", "stray"])
    # Matched with the estimator: it repeats the clean run's answers from the results' history. Under CI's
    # load (ctest -j2, a docker build beside it) that took seconds, and a client gone by then saw no rogue.
    s.wait_log("rogue", "repeated", timeout=60)
    # Longer requests (about a second each) than the clean run's: the new client and the rogue discover
    # each other while it still waits.
    small[small.index("--iterations") + 1] = "10000"
    out = s.uavplan("plan", orchard(), "--via", "dds", "--requests", "3", *small, "--out", os.path.join(s.dir, "rogue"))
    print(out.stdout.strip().splitlines()[-1], flush=True)
    strays = re.search(r"requests 3, answered 3, stray or duplicate results (\d+)", out.stdout)
    check(strays and int(strays.group(1)) >= 3, f"the stray results were not counted: {out.stdout} {out.stderr}")
    check(out.returncode == 4, f"a client that got stray results exits 4: {out.returncode}")
    for i in range(3):
        check(result(os.path.join(s.dir, "rogue", f"request-{i}"))["algorithm"] == "gepso", f"request {i}: no plan")


def concurrent_clients(s):
    s.world_model(orchard())
    s.estimator()
    s.planner("planner-1", 1)
    s.planner("planner-2", 1)
    s.wait_planners(2)
    small = ["--particles", "30", "--iterations", "30", "--waypoints", "6"]
    clients = [s.uavplan_async("plan", orchard(), "--via", "dds", "--requests", "10", "--seed", str(100 * c), *small,
                               "--out", os.path.join(s.dir, f"client-{c}")) for c in range(3)]
    ids = set()
    for c, p in enumerate(clients):
        stdout, stderr = p.communicate(timeout=120)
        check(p.returncode in (0, 3), f"client {c}: exit {p.returncode}: {stderr} {stdout}")
        check("requests 10, answered 10, stray or duplicate results 0" in stdout, f"client {c}: {stdout}")
        lines = [l for l in stdout.splitlines() if l.startswith("request ")]
        check(len(lines) == 10, f"client {c}: {len(lines)} results")
        for l in lines:
            ids.add(l.split()[2])
    check(len(ids) == 30, f"{len(ids)} distinct request ids, expected 30")


def bad_requests(s):
    full_system(s, planners=1, islands=1)
    m = orchard()
    expected = {
        "nan-start": "INVALID_REQUEST", "start-in-tree": "START_OCCUPIED", "goal-outside": "GOAL_OUTSIDE_MAP",
        "unknown-algorithm": "INVALID_PLANNER", "bad-option": "INVALID_PLANNER", "too-many-params": "INVALID_REQUEST",
        "too-many-waypoints": "INVALID_REQUEST", "deadline-zero": "INVALID_REQUEST", "empty-id": "INVALID_REQUEST",
        "oversized-world": "INVALID_REQUEST", "nan-world": "INVALID_REQUEST",
        # Issue 9: what used to abort the estimator or overflow a sample count.
        "world-obstacle-height-1e308": "INVALID_REQUEST", "world-obstacle-height-2-63": "INVALID_REQUEST",
        "world-width-1e308": "INVALID_REQUEST", "world-terrain-1e308": "INVALID_REQUEST",
        "world-self-intersecting-polygon": "INVALID_REQUEST", "dt-1e-7": "INVALID_REQUEST",
        "speed-1e-300": "INVALID_REQUEST", "deadline-1e10": "INVALID_REQUEST", "weight-1e300": "INVALID_REQUEST",
        "band-1e308": "INVALID_REQUEST",
        # Issue 16: the momentum model's keys, checked like the mission file's.
        "model-7": "INVALID_REQUEST", "eta-above-1": "INVALID_REQUEST", "accel-g": "INVALID_REQUEST",
        "wind-with-paper": "INVALID_REQUEST", "speed-range-above-airspeed": "INVALID_REQUEST",
    }
    for case, code in expected.items():
        got = s.probe(m, case)
        check(got == code, f"{case}: expected {code}, got {got}")
        print(f"{case}: {got}", flush=True)
    # The world model answers clearance with FCL, cross-checked against the
    # closed form (issue 18): the probe compares with its own closed form.
    for case, answer in (("clearance-through-tree", "NONE contact (clearance as in process)"),
                         ("clearance-clear", "NONE clear (clearance as in process)"),
                         ("clearance-one-point", "INVALID_REQUEST contact")):
        got = s.probe(m, case)
        check(got == answer, f"{case}: expected {answer}, got {got}")
        print(f"{case}: {got}", flush=True)
    check("answered the cautious one" not in s.log("world-model"),
          f"FCL and the closed form disagreed: {s.log('world-model')}")
    for name in ("world-model", "estimator", "planner-1"):
        check(s.alive(name), f"{name} died on bad input")
    check(s.probe(m, "valid") in ("NONE", "NO_VALID_PATH"), "a good request after the bad ones failed")


def cancel(s):
    full_system(s, planners=1, islands=2)
    out = s.uavplan("plan", orchard(), "--via", "dds", "--iterations", "60000", "--cancel-after-ms", "800",
                    "--out", os.path.join(s.dir, "out"))
    check(out.returncode == 5 and "CANCELED" in out.stderr, f"expected CANCELED: {out.returncode} {out.stderr}")
    ms = float(re.search(r"canceled (-?[\d.]+) ms after", out.stderr).group(1))
    print(f"CANCELED {ms:.0f} ms after the cancel", flush=True)
    check(s.alive("planner-1") and s.alive("estimator"), "a service died")
    out = s.uavplan("plan", orchard(), "--via", "dds", "--out", os.path.join(s.dir, "after"))
    check(out.returncode == 0, f"plan after the cancel: {out.stderr}")


def swap_planners(s):
    state = os.path.join(s.dir, "default-planner")
    s.world_model(orchard())
    s.estimator("--state", state)
    s.planner("planner-1", 1)
    s.planner("planner-2", 1)
    s.wait_planners(2)
    out = s.uavplan("set-default-planner", "tlbo")
    check(out.returncode == 0, f"set-default-planner: {out.stderr}")
    for algorithm, expect in (("default", "tlbo"), ("pso", "pso"), ("theta-pso", "theta-pso"), ("default", "tlbo")):
        d = os.path.join(s.dir, algorithm + expect)
        out = s.uavplan("plan", orchard(), "--via", "dds", "--algorithm", algorithm, "--iterations", "30", "--out", d)
        check(out.returncode in (0, 3), f"{algorithm}: {out.stderr}")
        check(result(d)["algorithm"] == expect, f"--algorithm {algorithm} ran {result(d)['algorithm']}")
    check("default planner: tlbo" in s.uavplan("status").stdout, "status does not show the latched default")
    status = json.loads(s.uavplan("status", "--json").stdout)
    check(status["default_planner"] == "tlbo" and len(status["planners"]) == 2 and status["islands"] == 2 and
          {x["service"] for x in status["services"]} >= {"world-model", "energy-estimator"},
          f"status --json: {status}")
    # The default survives a restart of the estimator.
    s.kill("estimator", signal.SIGTERM)
    s.estimator("--state", state, name="estimator-2")
    s.wait_log("estimator-2", "default planner tlbo")
    d = os.path.join(s.dir, "after-restart")
    out = s.uavplan("plan", orchard(), "--via", "dds", "--algorithm", "default", "--iterations", "30", "--out", d)
    check(out.returncode in (0, 3) and result(d)["algorithm"] == "tlbo", f"after a restart: {out.stderr}")
    # A preset as the pool's default: its algorithm and options, recorded, and
    # the same answer as that preset in process.
    out = s.uavplan("set-default-planner", "paper")
    check(out.returncode == 0, f"set-default-planner paper: {out.stderr}")
    pool, local = os.path.join(s.dir, "paper-pool"), os.path.join(s.dir, "paper-local")
    small = ["--iterations", "30", "--seed", "7"]
    out = s.uavplan("plan", orchard(), "--via", "dds", "--algorithm", "default", *small, "--out", pool)
    check(out.returncode in (0, 3), f"plan with the paper preset as default: {out.stderr}")
    out = s.uavplan("plan", orchard(), "--preset", "paper", "--islands", "2", *small, "--out", local, dds=False)
    check(out.returncode in (0, 3), f"plan --preset paper: {out.stderr}")
    a, b = result(pool), result(local)
    check(a["preset"] == "paper" and a["algorithm"] == "gepso", f"pool ran {a['preset']} / {a['algorithm']}")
    for key in ("waypoints_enu", "J_total", "params"):
        check(a[key] == b[key], f"{key} differs: pool {a[key]} vs in process {b[key]}")
    # A plain `plan --via dds` of a mission that names no planner gets the
    # pool's default: no --algorithm default needed.
    plain = os.path.join(s.dir, "no-planner.yaml")
    text = open(orchard()).read()
    open(plain, "w").write(text[:text.index("\nplanner:")] + "\n")
    plain_out = os.path.join(s.dir, "plain-paper")
    out = s.uavplan("plan", plain, "--via", "dds", *small, "--out", plain_out)
    check(out.returncode in (0, 3), f"plain plan with the paper preset as default: {out.stderr}")
    c = result(plain_out)
    check(c["preset"] == "paper" and c["params"] == b["params"], f"a plain plan ran {c['preset']} {c['params']}")
    out = s.uavplan("set-default-planner", "tlbo")
    check(out.returncode == 0, f"set-default-planner tlbo: {out.stderr}")
    plain_out = os.path.join(s.dir, "plain-tlbo")
    out = s.uavplan("plan", plain, "--via", "dds", *small, "--out", plain_out, "--json")
    check(out.returncode in (0, 3) and result(plain_out)["algorithm"] == "tlbo", f"a plain plan: {out.stderr}")
    check(json.loads(out.stdout)["algorithm"] == "tlbo", f"--json: {out.stdout[:300]}")
    # A mission (or command line) that names its planner keeps it.
    named = os.path.join(s.dir, "named")
    out = s.uavplan("plan", orchard(), "--via", "dds", *small, "--out", named)
    check(out.returncode in (0, 3), f"plan of a mission that names gepso: {out.stderr}")
    check(result(named)["algorithm"] == "gepso" and result(named)["preset"] == "default",
          f"the mission's planner was overridden: {result(named)['algorithm']} {result(named)['preset']}")
    out = s.uavplan("set-default-planner", "no-such-planner")
    check(out.returncode == 4, f"an unknown default was taken: {out.returncode} {out.stdout}")


CASES = {"same-result-as-in-process": same_result_as_in_process, "large-world": large_world, "multi-host": multi_host, "discovery-servers": discovery_servers, "forged-result": forged_result, "stray-results": stray_results, "concurrent-clients": concurrent_clients, "bad-requests": bad_requests, "cancel": cancel, "swap-planners": swap_planners}


if __name__ == "__main__":
    sys.exit(main(CASES))
