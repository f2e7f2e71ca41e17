#!/usr/bin/env python3
"""Load tests (issue 27): the system under a GCS network's load, on loopback,
each case on its own random DDS domain (system_harness.py's System). Counts
and correctness are asserted; times are printed, never asserted: the
machine's two cores are shared.

usage: load_test.py --bin DIR --examples DIR --profile FILE CASE"""
import json, os, re, signal, subprocess, sys, time

import system_harness as st
from system_harness import check, full_system, orchard, result

SMALL = ["--particles", "20", "--iterations", "20", "--waypoints", "6", "--islands", "1"]


def load_client(s, *argv, mission=None):
    """load_client on s's domain (argv: its options) for `mission` (the orchard's), started; its stdout is the
    summary."""
    return subprocess.Popen(s.command([f"{st.args.bin}/load_client", mission or orchard(), *argv]),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def summary(p, timeout, what):
    out, err = st.finish(p, timeout, what)
    lines = [l for l in out.splitlines() if l.startswith("{")]
    check(lines, f"{what}: no summary: {out} {err}")
    return json.loads(lines[-1]), p.returncode


def no_aborts(s):
    for name, p in s.procs.items():
        check(p.poll() is None, f"{name} died: {p.returncode}")
        check("Assertion" not in s.log(name), f"{name} asserted: {s.log(name)[-500:]}")


def sixteen_clients(s):
    """16 `uavplan plan --via dds` at once (16 participants) on 2 planners: each answered once, and each
    answer the plan in-process planning makes of the same mission, seed and island count."""
    full_system(s, planners=2, islands=1)
    t0 = time.monotonic()
    clients = [s.uavplan_async("plan", orchard(), "--via", "dds", *SMALL, "--seed", str(c + 1), "--out",
                               os.path.join(s.dir, f"dds-{c}")) for c in range(16)]
    outs = [st.finish(p, 180, f"client {c}") for c, p in enumerate(clients)]
    print(f"16 clients answered in {time.monotonic() - t0:.1f} s", flush=True)
    for c, (p, (out, err)) in enumerate(zip(clients, outs)):
        check(p.returncode == 0, f"client {c}: exit {p.returncode}: {err}")
        check("answered no request it sent" not in err, f"client {c}: stray results: {err}")
    for c in range(16):
        local = os.path.join(s.dir, f"local-{c}")
        out = s.uavplan("plan", orchard(), *SMALL, "--seed", str(c + 1), "--out", local, dds=False)
        check(out.returncode == 0, f"in process {c}: {out.stderr}")
        a, b = result(os.path.join(s.dir, f"dds-{c}")), result(local)
        for key in ("waypoints_enu", "J_total", "flyable"):
            check(a[key] == b[key], f"client {c}: {key} differs: pool {a[key]} vs in process {b[key]}")
    no_aborts(s)


def flood(s):
    """One client floods 500 requests in 10 s; each is answered exactly once (a plan or BUSY), and a
    normal client that plans meanwhile is served within its deadline."""
    full_system(s, planners=2, islands=1)
    t0 = time.monotonic()
    # 30,000 iterations: a plan takes about 0.6 s of an island, far longer than the 20 ms between two
    # requests, so the queue fills.
    flooder = load_client(s, "--count", "500", "--over", "10", "--iterations", "30000", "--deadline", "10",
                          "--queue-wait", "5")
    time.sleep(3)
    normal = os.path.join(s.dir, "normal")
    t1 = time.monotonic()
    out = s.uavplan("plan", orchard(), "--via", "dds", *SMALL, "--out", normal, timeout=120)
    print(f"the normal client: exit {out.returncode} in {time.monotonic() - t1:.1f} s during the flood", flush=True)
    check(out.returncode == 0, f"the normal client was not served: {out.returncode} {out.stderr}")
    check(result(normal)["stop_reason"] == "completed", f"not within its deadline: {result(normal)['stop_reason']}")
    got, code = summary(flooder, 300, "the flood")
    print(f"flood: {got} ({time.monotonic() - t0:.1f} s)", flush=True)
    check(got["sent"] == 500 and got["answered"] == 500 and got["unanswered"] == 0 and got["stray_or_duplicate"] == 0,
          f"not every request answered exactly once: {got}")
    check(set(got["codes"]) <= {"NONE", "NO_VALID_PATH", "BUSY"}, f"answers other than a plan or BUSY: {got}")
    check(got["codes"].get("BUSY", 0) > 0, f"a flood of 500 in 10 s on 2 islands was never told BUSY: {got}")
    check(code == 0, f"load_client exit {code}")
    no_aborts(s)


def estimator_stall(s):
    """The estimator stopped (SIGSTOP) for 10 s while requests come in: every request is answered exactly
    once, and the system serves again within the DDS lease (3 s) and a second of the estimator's thaw."""
    full_system(s, planners=2, islands=1)
    traffic = load_client(s, "--count", "60", "--over", "15", "--deadline", "10")
    time.sleep(3)
    s.procs["estimator"].send_signal(signal.SIGSTOP)
    time.sleep(10)
    s.procs["estimator"].send_signal(signal.SIGCONT)
    thawed = time.monotonic()
    time.sleep(4)  # the lease and a second
    after = os.path.join(s.dir, "after")
    out = s.uavplan("plan", orchard(), "--via", "dds", *SMALL, "--out", after, timeout=120)
    print(f"a plan 4 s after the thaw: exit {out.returncode}, answered {time.monotonic() - thawed:.1f} s after "
          f"the thaw", flush=True)
    check(out.returncode == 0, f"not served after the thaw: {out.returncode} {out.stderr}")
    got, code = summary(traffic, 300, "the traffic")
    print(f"traffic through the stall: {got}", flush=True)
    check(got["sent"] == 60 and got["unanswered"] == 0 and got["stray_or_duplicate"] == 0 and code == 0,
          f"not every request answered exactly once: {got}")
    no_aborts(s)


def client_stall(s):
    """A client stopped (SIGSTOP) for 5 s, past the DDS lease, while its requests run: it joins the domain
    again when it thaws, and gets every answer exactly once: those written while it was away come from the
    estimator's history, none it already had is counted as a stray, and requests the estimator never got
    are sent again."""
    full_system(s, planners=2, islands=1)
    traffic = load_client(s, "--count", "30", "--over", "6", "--deadline", "10")
    time.sleep(2)
    traffic.send_signal(signal.SIGSTOP)
    time.sleep(5)
    traffic.send_signal(signal.SIGCONT)
    got, code = summary(traffic, 120, "the stalled client")
    print(f"a client stalled 5 s: {got['codes']}, {got['stray_or_duplicate']} stray, {got['total_s']:.1f} s",
          flush=True)
    check(got["sent"] == 30 and got["answered"] == 30 and got["unanswered"] == 0 and got["stray_or_duplicate"] == 0
          and code == 0, f"not every request answered exactly once: {got}")
    check(set(got["codes"]) <= {"NONE", "NO_VALID_PATH"}, f"answers other than a plan: {got['codes']}")
    no_aborts(s)


def churn(s):
    """48 client participants at once, each one request, coming and going (Fast DDS 2.9.1 used to abort at
    PDP.cpp:1140): every one answered exactly once, no process dies."""
    full_system(s, planners=2, islands=1)
    t0 = time.monotonic()
    clients = [load_client(s, "--count", "1", "--seed", str(c + 1)) for c in range(48)]
    codes = {}
    for c, p in enumerate(clients):
        got, code = summary(p, 300, f"client {c}")
        check(code == 0 and got["answered"] == 1, f"client {c}: {got}")
        for k, n in got["codes"].items():
            codes[k] = codes.get(k, 0) + n
    print(f"48 clients: {codes} in {time.monotonic() - t0:.1f} s", flush=True)
    no_aborts(s)


def rss_kb(pid, field="VmRSS"):
    """A process's resident memory (or another /proc status field in kB, e.g. VmSize: what it has mapped)."""
    with open(f"/proc/{pid}/status") as f:
        return int(re.search(field + r":\s+(\d+) kB", f.read()).group(1))


def memory(s):
    """2,000 plans one after the other: the services' memory is flat (what grows per plan is bounded)."""
    full_system(s, planners=2, islands=1)
    names = ("world-model", "estimator", "planner-1", "planner-2")
    p = subprocess.Popen(s.command([f"{st.args.bin}/load_client", orchard(), "--count", "2000", "--sequential",
                                    "--particles", "10", "--iterations", "5", "--waypoints", "4"]),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    samples = {}
    t0 = time.monotonic()
    for line in p.stderr:
        m = re.match(r"done (\d+)", line)
        if m:
            samples[int(m.group(1))] = {n: rss_kb(s.procs[n].pid) for n in names}
    got, code = summary(p, 600, "2,000 plans")
    print(f"2,000 plans in {time.monotonic() - t0:.1f} s: {got['codes']}", flush=True)
    check(code == 0 and got["answered"] == 2000, f"not every plan answered once: {got}")
    for n in names:
        series = [samples[k][n] for k in sorted(samples)]
        print(f"{n}: RSS kB at 100..2000 plans: {series}", flush=True)
        # Histories fill (KEEP_LAST depths) in the first few hundred plans; after that what grows is the ids
        # kept against replays (~100-200 B a plan, dds::RecentIds, for a minute and more, bounded). The
        # planner used to grow 2 kB a plan (1.6 MB over these 1,500): those ids, allocated among each job's
        # buffers, pinned the heap between them.
        growth = samples[2000][n] - samples[500][n]
        check(growth < 768, f"{n} grew {growth} kB over plans 500..2000")
    no_aborts(s)


def mission_flood(s):
    """The estimator's bound of 8 missions at once (--max-missions, default 8), flooded: 40 mission requests
    from one client at once, three times over. Each is answered exactly once (none dropped, none left
    waiting): a plan, or BUSY, saying the bound, for those beyond it; the estimator's memory does not grow
    from flood to flood; a mission planned normally afterwards is served; no process dies."""
    from legs_test import inspection
    mission = inspection(s, 2)
    # A share of 4 waiting requests a client (32 by default) on 4 islands: the 8 missions' legs (3 a batch,
    # up to 4 in flight each) overflow it, as 8 missions of 12 points do the default share on 16 islands.
    # Those legs wait in their missions; sent into the queue they came back BUSY and failed their missions.
    s.world_model(orchard())
    s.estimator("--max-per-client", "4")
    s.planner("planner-1", 2)
    s.planner("planner-2", 2)
    s.wait_planners(2)
    floods, rss, mapped = 5, [], []
    t0 = time.monotonic()
    for f in range(floods):
        flooder = load_client(s, "--missions", "--count", "40", *SMALL, "--wait", "60", mission=mission)
        got, code = summary(flooder, 120, f"mission flood {f + 1}")
        rss.append(rss_kb(s.procs["estimator"].pid))
        mapped.append(rss_kb(s.procs["estimator"].pid, "VmSize"))
        print(f"flood {f + 1}: {got['codes']} in {got['total_s']:.1f} s, estimator RSS {rss[-1]} kB, mapped "
              f"{mapped[-1]} kB", flush=True)
        check(got["sent"] == 40 and got["answered"] == 40 and got["unanswered"] == 0
              and got["stray_or_duplicate"] == 0 and code == 0, f"flood {f + 1}: not every mission answered once: {got}")
        check(set(got["codes"]) <= {"NONE", "BUSY"}, f"flood {f + 1}: answers other than a plan or BUSY: {got}")
        # All 40 arrive within milliseconds, long before a mission of legs can end: 8 planned, the rest BUSY.
        check(got["codes"].get("NONE", 0) >= 8 and got["codes"].get("BUSY", 0) >= 24,
              f"flood {f + 1}: not 8 missions planned and the rest told BUSY: {got['codes']}")
        check(all("its most missions at once (8, --max-missions)" in why for why in got["busy_why"]),
              f"flood {f + 1}: BUSY for another reason than the bound: {got['busy_why']}")
        no_aborts(s)
    # The first flood fills the histories and the heap; what a later one adds must be next to nothing
    # (measured: 0.1-0.5 MB resident, nothing mapped). A mission thread never joined keeps its 8 MB stack
    # mapped and ~30 kB of it resident: 64 MB mapped a flood. The slack is two late malloc arenas (64 MB
    # each, reserved).
    check(rss[-1] - rss[1] < 2048, f"the estimator grew {rss[-1] - rss[1]} kB from flood 2 to flood {floods}: {rss}")
    check(mapped[-1] - mapped[1] < 160 * 1024,
          f"the estimator mapped {mapped[-1] - mapped[1]} kB more from flood 2 to flood {floods}: {mapped}")
    out = s.uavplan("plan", mission, "--via", "dds", *SMALL, "--out", os.path.join(s.dir, "after"), timeout=120)
    check(out.returncode == 0 and os.path.exists(os.path.join(s.dir, "after", "mission.waypoints")),
          f"no mission served after the floods: {out.returncode} {out.stderr[-1500:]}")
    no_aborts(s)
    print(f"{floods} floods and a mission in {time.monotonic() - t0:.1f} s", flush=True)


def mission_refused_whole(s):
    """A mission from DDS that a mission file could not say (its first visit point twice) is refused by the
    mission file's own rules before any leg is planned: INVALID_REQUEST naming the repeated point, no leg
    request, the estimator serving on."""
    from legs_test import inspection
    mission = inspection(s, 2)
    full_system(s, planners=1, islands=1)
    got, code = summary(load_client(s, "--missions", "--repeat-first-visit", "--count", "1", *SMALL, "--wait", "30",
                                    mission=mission), 60, "a mission with a point twice")
    check(got["answered"] == 1 and got["codes"] == {"INVALID_REQUEST": 1}, f"not refused as invalid: {got}")
    check(any("is where visit.points[0]" in why for why in got["other_why"]), f"the refusal does not say why: {got}")
    check("request leg-" not in s.log("estimator"), "the estimator planned legs of a mission it refuses")
    out = s.uavplan("plan", mission, "--via", "dds", *SMALL, "--out", os.path.join(s.dir, "after"), timeout=120)
    check(out.returncode == 0, f"no mission served after the refusal: {out.returncode} {out.stderr[-1500:]}")
    no_aborts(s)


CASES = {"sixteen-clients": sixteen_clients, "flood": flood, "estimator-stall": estimator_stall,
         "client-stall": client_stall, "churn": churn,
         "memory": memory, "mission-flood": mission_flood, "mission-refused-whole": mission_refused_whole}


if __name__ == "__main__":
    sys.exit(st.main(CASES))
