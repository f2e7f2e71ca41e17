#!/usr/bin/env python3
"""System tests: the real services as processes, on loopback, each test on
its own random DDS domain id with deploy/fastdds/loopback-udp.xml (UDP on
127.0.0.1 only: see docs/results.md on kill -9 and shared memory), or the
--profile given (system.kill-planner-mid-request-shm: loopback.xml).

usage: system_test.py --bin DIR --examples DIR --profile FILE CASE"""
import argparse, json, os, pty, random, re, resource, secrets, select, shutil, signal, socket, subprocess, sys
import tempfile, threading, time
import xml.etree.ElementTree as ET

args = None


class System:
    """Processes of one test run, all on one random domain."""

    def __init__(self, avoid=()):
        # `avoid`: the domains of systems still running in the same test (a
        # second system on the first one's domain would see its traffic).
        self.domain = random.SystemRandom().choice([d for d in range(10, 231) if d not in avoid])
        self.dir = tempfile.mkdtemp(prefix=f"uavplan-d{self.domain}-")
        self.procs = {}
        # process name -> Fast DDS profile, when each has its own (DDS Security); per
        # System: a second System in the same test is plain unless told otherwise
        self.identity = {}
        print(f"domain {self.domain}, logs in {self.dir}", flush=True)

    net = None  # a Network when the processes run on hosts of their own

    def common(self, host=None, profile=None):
        profile = profile or (self.net.profile(host) if self.net else args.profile)
        return ["--domain", str(self.domain), "--profile", profile]

    def command(self, argv, host=None, dds=True, profile=None):
        """argv with the DDS options, run on `host` (a network namespace) if given."""
        prefix = self.net.exec(host) if self.net and host else []
        return prefix + argv + (self.common(host, profile) if dds else [])

    def start(self, name, argv, host=None):
        log = open(os.path.join(self.dir, name + ".log"), "w")
        self.procs[name] = subprocess.Popen(self.command(argv, host, profile=self.identity.get(name)), stdout=log,
                                            stderr=subprocess.STDOUT)
        return self.procs[name]

    def world_model(self, world=None, name="world-model", host=None):
        extra = ["--world", world] if world else []
        return self.start(name, [f"{args.bin}/uavplan-world-model", "--name", name] + extra, host)

    def estimator(self, *extra, name="estimator", host=None):
        return self.start(name, [f"{args.bin}/uavplan-energy-estimator", "--name", name, *extra], host)

    def comparator(self, *extra, name="comparator", host=None):
        return self.start(name, [f"{args.bin}/uavplan-comparator", "--name", name, *extra], host)

    def planner(self, name, islands=2, host=None):
        return self.start(name, [f"{args.bin}/uavplan-planner", "--name", name, "--islands", str(islands)], host)

    def uavplan(self, *argv, timeout=60, dds=True, host=None, profile=None):
        cmd = self.command([f"{args.bin}/uavplan", *argv], host, dds, profile or self.identity.get("gcs"))
        return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)

    def uavplan_async(self, *argv, host=None):
        return subprocess.Popen(self.command([f"{args.bin}/uavplan", *argv], host), stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)

    def probe(self, mission, case):
        out = subprocess.run(self.command([f"{args.bin}/request_probe", mission, case]), capture_output=True,
                             text=True, timeout=60)
        check(out.returncode == 0, f"probe {case} failed: {out.stderr}")
        return out.stdout.strip()

    def wait_planners(self, n, timeout=15, host=None, profile=None):
        out = self.uavplan("status", "--wait-planners", str(n), "--wait", str(timeout), timeout=timeout + 10,
                           host=host, profile=profile)
        check(out.returncode == 0, f"{n} planner(s) not live: {out.stdout}")
        return out.stdout

    def alive(self, name):
        return self.procs[name].poll() is None

    def kill(self, name, sig=signal.SIGKILL):
        self.procs[name].send_signal(sig)
        self.procs[name].wait(timeout=10)

    def stop(self):
        for p in self.procs.values():
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for name, p in self.procs.items():
            try:
                code = p.wait(timeout=10)
                if code not in (0, -signal.SIGKILL, -signal.SIGTERM):
                    print(f"{name} exited with {code}", flush=True)
            except subprocess.TimeoutExpired:
                p.kill()
                fail(f"{name} did not stop on SIGTERM")

    def log(self, name):
        return open(os.path.join(self.dir, name + ".log")).read()

    def wait_log(self, name, pattern, timeout=15, count=1):
        """Waits until the log of `name` matches `pattern` (a regex) `count` times."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if len(re.findall(pattern, self.log(name))) >= count:
                return
            time.sleep(0.02)
        fail(f"{name} never logged /{pattern}/")


class Network:
    """Hosts of a GCS network, each a network namespace with one veth on a
    bridge (in a namespace of its own): 10.231.N.0/24, multicast routed to
    the bridge. The test makes it and removes it; nothing leaves it. Each
    host gets deploy/fastdds/lan.xml rendered for its address, without shared
    memory: the namespaces share /dev/shm, and every sample must cross the
    network."""

    def __init__(self, tag, hosts, directory, multicast=True, servers=()):
        """multicast=False: the bridge drops every multicast datagram (tc),
        and each host's profile is discovery-server.xml, with `servers` (host
        names: a primary and a backup) as its discovery servers."""
        self.names = {h: f"uvp{tag}-{h}" for h in hosts}
        self.switch = f"uvp{tag}-sw"
        self.addresses, self.profiles = {}, {}
        self.ip("netns", "add", self.switch)
        self.ip("-n", self.switch, "link", "add", "br0", "type", "bridge")
        self.ip("-n", self.switch, "link", "set", "br0", "up")
        for i, host in enumerate(hosts):
            ns, address = self.names[host], f"10.231.{tag}.{i + 1}"
            self.ip("netns", "add", ns)
            self.ip("link", "add", "eth0", "netns", ns, "type", "veth", "peer", "name", host, "netns", self.switch)
            self.ip("-n", self.switch, "link", "set", host, "master", "br0", "up")
            self.ip("-n", ns, "addr", "add", f"{address}/24", "dev", "eth0")
            self.ip("-n", ns, "link", "set", "eth0", "up")
            self.ip("-n", ns, "link", "set", "lo", "up")
            self.ip("-n", ns, "route", "add", "224.0.0.0/4", "dev", "eth0")
            self.addresses[host] = address
        if not multicast:  # the bridge forwards no IPv4 multicast (ARP broadcasts still pass)
            self.ebtables("-A", "FORWARD", "-p", "IPv4", "--ip-dst", "224.0.0.0/4", "-j", "DROP")
        for host in hosts:
            self.profiles[host] = os.path.join(directory, f"profile-{host}.xml")
            profile = args.lan_profile if multicast else args.discovery_profile
            extra = [a for h in servers for a in ("--server", self.addresses[h])]
            rendered = subprocess.run([args.render_profile, profile, "--address", self.addresses[host], "--no-shm",
                                       *extra], capture_output=True, text=True, check=True).stdout
            open(self.profiles[host], "w").write(rendered)

    def ebtables(self, *argv):
        out = subprocess.run(["ip", "netns", "exec", self.switch, "ebtables", *argv], capture_output=True, text=True)
        check(out.returncode == 0, f"ebtables {' '.join(argv)}: {out.stderr.strip()}")
        return out.stdout

    def multicast_dropped(self):
        """Multicast datagrams the bridge dropped so far."""
        return sum(int(n) for n in re.findall(r"pcnt = (\d+)", self.ebtables("-L", "FORWARD", "--Lc")))

    @staticmethod
    def ip(*argv):
        out = subprocess.run(["ip", *argv], capture_output=True, text=True)
        check(out.returncode == 0, f"ip {' '.join(argv)}: {out.stderr.strip()}")

    def exec(self, host):
        return ["ip", "netns", "exec", self.names[host]]

    def profile(self, host):
        check(host is not None, "on a Network every process needs a host")
        return self.profiles[host]

    def cut(self, host):
        """Unplugs `host` from the bridge: a network partition."""
        self.ip("-n", self.switch, "link", "set", host, "down")

    def remove(self):
        for ns in [*self.names.values(), self.switch]:
            subprocess.run(["ip", "netns", "del", ns], capture_output=True)


def fail(why):
    raise AssertionError(why)


def check(cond, why):
    if not cond:
        fail(why)


def result(path):
    return json.load(open(os.path.join(path, "result.json")))


def orchard():
    return os.path.join(args.examples, "orchard.yaml")


def full_system(s, planners=2, islands=2, world=True):
    if world:
        s.world_model(orchard())
    s.estimator()
    for i in range(planners):
        s.planner(f"planner-{i + 1}", islands)
    if planners:
        s.wait_planners(planners)


# ---------------------------------------------------------------- the cases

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


def kill_planner_mid_request(s):
    full_system(s, planners=2, islands=2)
    out_dir = os.path.join(s.dir, "out")
    t0 = time.monotonic()
    # Long enough (about 10^7 evaluations) that planner-2 is still busy when
    # it dies, short enough that planner-1 finishes well inside the deadline.
    client = s.uavplan_async("plan", orchard(), "--via", "dds", "--iterations", "10000", "--out", out_dir)
    s.wait_log("planner-2", r"request \S+: islands")
    # Into the computing, not the first writes: a kill -9 inside a Fast DDS
    # shared-memory push can leave the receiving port inoperative (Fast DDS
    # issue 5469), and that is Fast DDS's failure, not the one tested here.
    time.sleep(0.3)
    s.kill("planner-2")
    stdout, stderr = client.communicate(timeout=60)
    elapsed = time.monotonic() - t0
    check(client.returncode in (0, 3), f"client exit {client.returncode}: {stderr}")
    # Not at the deadline: the estimator stopped waiting for planner-2's 2
    # islands when its heartbeats stopped, and answered with all it still
    # waited for.
    s.wait_log("estimator", r"planner-2 silent for -?\d+ ms: no longer waiting for its island", count=2)
    s.wait_log("estimator", r"from planner-1 island \d+ \(2 of 4 islands\)")
    r = result(out_dir)
    check(r["islands"] == 2, f"expected the 2 islands of planner-1, got {r['islands']}")
    check(r["best_island"] in (0, 1), f"best island {r['best_island']} was planner-2's")
    # Issue 27: labelled partial, with the islands that answered.
    check(r["stop_reason"] == "partial" and r["islands_answered"] == [0, 1],
          f"a partial answer not labelled so: {r['stop_reason']} {r.get('islands_answered')}")
    check("partial: 2 of 4 islands answered (0, 1)" in stdout, f"the client does not say it is partial: {stdout}")
    print(f"result in {elapsed:.2f} s from {r['islands']} islands ({r['stop_reason']})", flush=True)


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
    for row in ("J_total", "length_m", "energy_J", "feasible", "collision_free", "planning time", "first solution"):
        check(re.search(rf"^  {row}", out.stdout, re.M), f"no '{row}' row side by side: {out.stdout}")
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
    e = c["energy_ignored"]  # the same request, energy-ignored, through the pool
    check(e["feasible"] is not None and isinstance(c["energy_saving_percent"], float), f"energy-ignored side: {e}")
    print(f"gepso {c['planned']['J_total']:.3f} vs rrtstar {b['J_total']:.3f} at {c['budget_s']:.3f} s", flush=True)
    # A request that does not ask gets no report; a bad one gets its error and the service stays up.
    out = s.uavplan("plan", orchard(), "--via", "dds", "--out", os.path.join(s.dir, "plain"))
    check(out.returncode == 0 and "comparison" not in out.stdout, f"plain plan: {out.stdout} {out.stderr}")
    check(s.probe(orchard(), "compare-start-in-tree") == "START_OCCUPIED START_OCCUPIED", "a bad compared request")
    check(s.alive("comparator"), "the comparator died on a bad request")
    check(s.log("comparator").count("rrtstar J_total") == 1, "the comparator compared a request that did not ask")


def finish(client, timeout, what):
    """client.communicate(timeout): a client still running then is killed, and the test fails (a liveness
    check: how long it took is printed, never asserted)."""
    try:
        return client.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        client.kill()
        client.communicate()
        fail(f"{what}: the client was still waiting after {timeout} s")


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
    said = f"uavplan: comparison: RRT* found no path in its {c['budget_s']:.3f} s budget (seed 1); the plan stands"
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


def frozen_mid_request(s):
    """docs/architecture.md: a client never waits past the request deadline plus 5 s. Once a `--deadline 3`
    request is out, the energy estimator is frozen (SIGSTOP): no result ever comes, and the client gives up
    with TIMEOUT, exit 4, writing nothing. Then every planner is frozen instead: the estimator stops waiting
    for the silent member and answers TIMEOUT, exit 4. Each thawed (SIGCONT), the system serves again within
    the DDS lease and a second (issue 27, Recovery): the first plan, sent then, is answered with every island.
    (Fast DDS never re-sent the endpoints of a peer dropped by lease: NO_PLANNERS after the thaw, every
    try, until each Node joined again after its own stall.)"""
    full_system(s, planners=1, islands=2)
    for frozen, why in (("estimator", "has not been heard from for"),
                        ("planner-1", r"NO_PLANNERS: every planner running its islands went silent|"
                                      r"TIMEOUT: no island answered before the deadline")):
        out_dir = os.path.join(s.dir, "frozen-" + frozen)
        seen = len(re.findall(r"request \S+: islands", s.log("planner-1")))
        client = s.uavplan_async("plan", orchard(), "--via", "dds", "--iterations", "1000000", "--deadline", "3",
                                 "--out", out_dir)
        s.wait_log("planner-1", r"request \S+: islands", count=seen + 1)
        s.procs[frozen].send_signal(signal.SIGSTOP)
        t0 = time.monotonic()
        try:
            stdout, stderr = finish(client, 60, f"plan --deadline 3 with the {frozen} frozen")
        finally:
            s.procs[frozen].send_signal(signal.SIGCONT)
            thawed = time.monotonic()
        print(f"{frozen} frozen: the client gave up {time.monotonic() - t0:.1f} s later (deadline 3 s): "
              f"{stderr.strip().splitlines()[-1:]}", flush=True)
        check(client.returncode == 4, f"{frozen} frozen: expected exit 4: {client.returncode} {stderr}")
        check(re.search(why, stderr), f"{frozen} frozen: no message that says why: {stderr}")
        check(not os.path.exists(os.path.join(out_dir, "result.json")), f"{frozen} frozen: files without a result")
        check(s.alive("estimator") and s.alive("planner-1"), "a service died")
        # Frozen for longer than the profile's 3 s lease, the process was
        # dropped by its peers and joins again as a new participant.
        s.wait_planners(1)
        time.sleep(max(0.0, thawed + 4.0 - time.monotonic()))  # the lease and a second
        after, sent = os.path.join(s.dir, "after-" + frozen), time.monotonic() - thawed
        out = s.uavplan("plan", orchard(), "--via", "dds", "--out", after)
        print(f"after the {frozen} thawed: a plan sent {sent:.1f} s later, exit {out.returncode} "
              f"{time.monotonic() - thawed:.1f} s after the thaw", flush=True)
        check(out.returncode == 0 and result(after)["islands"] == 2,
              f"not served 4 s after the {frozen} thawed: {out.returncode} {out.stderr}")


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


def make_identities(s, directory, *identities):
    out = subprocess.run([args.make_security, directory, *identities], capture_output=True, text=True)
    check(out.returncode == 0, f"make-security: {out.stderr}")


def secure_profile(s, directory, identity, name=None):
    """The loopback profile with DDS Security, as `identity` of `directory`."""
    path = os.path.join(s.dir, f"profile-{name or identity}.xml")
    out = subprocess.run([args.render_profile, args.profile, "--security", directory, "--identity", identity],
                         capture_output=True, text=True)
    check(out.returncode == 0, f"render-profile --security: {out.stderr}")
    open(path, "w").write(out.stdout)
    return path


# Who may publish each topic: docs/security.md ("Permissions follow the
# roles"), by role. Every topic of services/common/topics.hpp has a row.
WRITERS = {
    "uavplan/world/set": {"gcs"}, "uavplan/plan/request": {"gcs"}, "uavplan/plan/cancel": {"gcs"},
    "uavplan/pool/set_default": {"gcs"}, "uavplan/clearance/request": {"gcs"},
    "uavplan/world": {"world-model"}, "uavplan/world/set_reply": {"world-model"},
    "uavplan/clearance/reply": {"world-model"},
    "uavplan/plan/assignment": {"estimator"}, "uavplan/plan/result": {"estimator"}, "uavplan/plan/status": {"estimator"},
    "uavplan/pool/default": {"estimator"},
    "uavplan/compare/report": {"comparator"},
    "uavplan/plan/migrants": {"planner"}, "uavplan/plan/candidate": {"planner"}, "uavplan/plan/feedback": {"planner"},
    "uavplan/pool/status": {"planner"},
    "uavplan/service/status": {"world-model", "estimator", "comparator", "discovery-server"},
}
# make-security's default identities and their roles
ROLES = {"gcs": "gcs", "world-model": "world-model", "estimator": "estimator", "comparator": "comparator",
         "planner-1": "planner", "planner-2": "planner", "planner-3": "planner", "discovery-1": "discovery-server",
         "discovery-2": "discovery-server"}


def granted_writes(directory, identity):
    """The topics the grant in DIR/identity/permissions.p7s lets it publish,
    the signature verified against DIR/ca.pem."""
    path = os.path.join(directory, identity, "permissions.p7s")
    out = subprocess.run(["openssl", "smime", "-verify", "-text", "-CAfile", os.path.join(directory, "ca.pem"), "-in",
                          path], capture_output=True, text=True)
    check(out.returncode == 0, f"{path} does not verify against the CA: {out.stderr.strip()}")
    grants = ET.fromstring(out.stdout.encode()).findall("permissions/grant")
    check(len(grants) == 1 and grants[0].findtext("subject_name") == f"CN={identity},O=uavplan" and
          grants[0].findtext("default") == "DENY",
          f"{path}: expected one grant to CN={identity},O=uavplan, default DENY: {out.stdout}")
    check(not grants[0].findall("deny_rule"), f"{path}: a deny rule, which this test does not read: {out.stdout}")
    return {t.text for t in grants[0].findall("allow_rule/publish/topics/topic")}


def no_core():
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def refused_writer(s, profile, identity, argv, topic, why):
    """`argv` run as `identity` (its rendered `profile`): DDS access control
    refuses its writer on `topic`, the first it creates, and it exits. Its
    line that says so, from "cannot create"."""
    p = subprocess.Popen(s.command(argv, profile=profile), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, cwd=s.dir, preexec_fn=no_core)  # rogue_answerer aborts: no core file
    try:
        out, _ = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()
        out, _ = p.communicate()
        fail(f"{why}: {os.path.basename(argv[0])} as {identity} still runs after 30 s, its writer on {topic} "
             f"not refused: {out[-600:]}")
    check(p.returncode != 0 and "access control refused" in out and f"cannot create a writer on {topic}:" in out,
          f"{why}: {os.path.basename(argv[0])} as {identity}: exit {p.returncode}, expected its writer on {topic} "
          f"refused by access control: {out[-600:]}")
    line = [l for l in out.splitlines() if "access control refused" in l][0]
    return line[line.index("cannot create"):]


class Sniffer:
    """The UDP datagrams to the DDS ports of one domain on the loopback
    interface, as anyone with a raw socket on the host captures them (root:
    AF_PACKET), read in a thread."""

    def __init__(self, domain):
        base = 7400 + 250 * domain  # Fast DDS's ports: PB 7400, DG 250 per domain, all of a domain below PB + 250
        self.ports = range(base, base + 250)
        self.datagrams = []
        try:
            self.sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
        except PermissionError as e:
            fail(f"a raw socket on lo needs root (CAP_NET_RAW): {e}")
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 32 << 20)
        self.sock.bind(("lo", 0))
        self.sock.settimeout(0.1)
        self.done = threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        while not self.done.is_set():
            try:
                frame, (_, _, kind, _, _) = self.sock.recvfrom(1 << 17)
            except socket.timeout:
                continue
            # On lo each packet shows twice, outgoing and incoming: keep one. An
            # Ethernet header, IPv4 (0x0800), UDP (17), not a later fragment.
            if (kind == socket.PACKET_OUTGOING or len(frame) < 42 or frame[12:14] != b"\x08\x00" or frame[23] != 17
                    or int.from_bytes(frame[20:22], "big") & 0x1FFF):
                continue
            udp = 14 + (frame[14] & 0x0F) * 4
            if int.from_bytes(frame[udp + 2:udp + 4], "big") in self.ports:
                self.datagrams.append(frame[udp + 8:])

    def stop(self):
        self.done.set()
        self.thread.join()
        self.sock.close()
        return self.datagrams


def secure_submessage(datagram):
    """True when an RTPS datagram carries a DDS Security submessage
    (SEC_PREFIX 0x31 or SRTPS_PREFIX 0x33)."""
    if not datagram.startswith(b"RTPS"):
        return False
    at = 20  # after the RTPS header
    while at + 4 <= len(datagram):
        kind, flags = datagram[at], datagram[at + 1]
        length = int.from_bytes(datagram[at + 2:at + 4], "little" if flags & 1 else "big")
        if kind in (0x31, 0x33):
            return True
        if length == 0:  # the last submessage: to the end of the datagram
            break
        at += 4 + length
    return False


def pool_plan(s, *argv):
    """`plan --via dds ARGV` on a secured system. A new client authenticates
    with each participant in turn: on a loaded host it may not have the
    estimator's heartbeat within the client's 6 s, and then it sent no
    request; it tries again then, 3 times at most."""
    for attempt in range(3):
        out = s.uavplan("plan", *argv, "--via", "dds")
        if "no energy estimator answers" not in out.stderr:
            break
        print(f"try {attempt + 1}: {out.stderr.strip().splitlines()[-1][:100]}", flush=True)
    return out


def served_world(s):
    """The world `status` shows, tried 5 times. A new secured client
    authenticates with each participant first, and a handshake that went out
    before the other side had discovered it is resent only seconds later: so
    each try listens 6 s, not the default 1.5 s (in CI 1.5 s missed it 5
    times in a row once)."""
    for _ in range(5):
        world = re.search(r"world '[^']*' v\d+", s.uavplan("status", "--listen", "6").stdout)
        if world:
            return world.group(0)
    fail("status shows no world, 5 times")


def sniffed_plan(s, mission, name):
    """`plan --via dds` of `mission` while a Sniffer captures s's domain: the datagrams."""
    sniffer = Sniffer(s.domain)
    try:
        out = pool_plan(s, mission, "--iterations", "5", "--out", os.path.join(s.dir, name))
    finally:
        datagrams = sniffer.stop()
    check(out.returncode == 0, f"{name}: plan of the marked mission: {out.returncode} {out.stderr}")
    return datagrams


def security(s):
    """Issue 10: DDS Security (PKI-DH, access control, AES-GCM) on every
    participant. The secured system plans as in process; a participant
    without credentials sees and changes nothing; no role may write a topic
    of another (the signed grants are the table of docs/security.md, and
    Fast DDS refuses a writer of each role outside it: the system keeps
    serving); an expired or foreign certificate, a key that is not the
    certificate's, a grant out of date or to someone else, or no permissions
    file are refused with a line that names the file; and what a mission
    carries crosses loopback in clear on a plain system and is nowhere in the
    secured one's datagrams. The overhead is uavplan_bench_dds's."""
    sec = os.path.join(s.dir, "security")
    make_identities(s, sec)
    for name, identity in (("world-model", "world-model"), ("estimator", "estimator"), ("planner-1", "planner-1"),
                           ("planner-2", "planner-2"), ("gcs", "gcs")):
        s.identity[name] = secure_profile(s, sec, identity)
    full_system(s, planners=2, islands=2)
    # Authentication runs pairwise: the client may see both planners before
    # the estimator does, and a request then runs on the islands it sees.
    warm = os.path.join(s.dir, "warm")
    for _ in range(20):
        out = s.uavplan("plan", orchard(), "--via", "dds", "--iterations", "5", "--out", warm)
        if out.returncode == 0 and result(warm)["islands"] == 4:
            break
        time.sleep(0.5)
    check(result(warm)["islands"] == 4, "the estimator never saw both secured planners")
    dds_out, local_out = os.path.join(s.dir, "dds"), os.path.join(s.dir, "local")
    out = pool_plan(s, orchard(), "--seed", "3", "--out", dds_out)
    check(out.returncode == 0, f"secured plan: {out.returncode} {out.stderr}")
    out = s.uavplan("plan", orchard(), "--islands", "4", "--seed", "3", "--out", local_out, dds=False)
    a, b = result(dds_out), result(local_out)
    for key in ("waypoints_enu", "J_total", "convergence"):
        check(a[key] == b[key], f"{key} differs: secured {a[key]} vs in process {b[key]}")
    world_before = served_world(s)

    # No credentials: nothing seen, nothing accepted.
    plain = args.profile
    out = s.uavplan("status", "--listen", "2", profile=plain)
    check(out.returncode == 0 and "0 planner(s)" in out.stdout and "world-model" not in out.stdout,
          f"a participant without credentials saw the system: {out.stdout}")
    out = s.uavplan("plan", os.path.join(args.examples, "enu-field.yaml"), "--via", "dds", "--out",
                    os.path.join(s.dir, "rogue"), profile=plain)
    check(out.returncode == 4 and "no energy estimator" in out.stderr,
          f"a participant without credentials got an answer: {out.returncode} {out.stderr}")
    print(f"no credentials: {out.stderr.strip().splitlines()[-1]}", flush=True)
    check(re.search(r"participant\(s\) are on it, and \d+ of them use DDS Security", out.stderr),
          f"a client without credentials is not told why: {out.stderr}")
    refused = [n for n in ("world-model", "estimator", "planner-1") if "refused participant" in s.log(n)]
    print(f"logged the refusal: {refused}", flush=True)
    check(refused, "no service log says a participant was refused")
    # A credentialed planner may not push a world: access control refuses its writer.
    out = s.uavplan("plan", os.path.join(args.examples, "enu-field.yaml"), "--via", "dds", "--out",
                    os.path.join(s.dir, "planner-push"), profile=s.identity["planner-1"])
    check(out.returncode != 0 and "access control refused" in out.stderr and "uavplan/world/set" in out.stderr,
          f"a planner identity pushed a world: {out.returncode} {out.stderr}")

    # Every other role, writing what only another may: each program's first
    # writer is refused, and it exits (the client's first is world/set,
    # rogue_answerer's plan/result, each service's its own output).
    rogue = [f"{args.bin}/rogue_answerer"]
    for identity, argv, topic, why in (
            ("gcs", rogue, "uavplan/plan/result", "a GCS client answers requests"),
            ("gcs", [f"{args.bin}/uavplan-planner", "--name", "gcs-as-planner", "--islands", "1"],
             "uavplan/pool/status", "a GCS client sends planner heartbeats"),
            ("world-model", rogue, "uavplan/plan/result", "the world model answers requests"),
            ("estimator", [f"{args.bin}/uavplan-world-model", "--name", "estimator-as-world-model", "--world",
                           orchard()], "uavplan/world", "the estimator serves a world"),
            ("estimator", [f"{args.bin}/uavplan", "plan", orchard(), "--via", "dds", "--out",
                           os.path.join(s.dir, "estimator-push")], "uavplan/world/set", "the estimator pushes a world"),
            ("comparator", rogue, "uavplan/plan/result", "the comparator answers requests"),
            ("planner-2", rogue, "uavplan/plan/result", "a planner answers requests"),
            ("discovery-1", [f"{args.bin}/uavplan", "status"], "uavplan/world/set",
             "a discovery server's identity acts as a GCS client")):
        line = refused_writer(s, s.identity.get(identity) or secure_profile(s, sec, identity), identity, argv, topic,
                              why)
        print(f"{identity} as {os.path.basename(argv[0])}: {line.split(' (')[0]}", flush=True)
    # The control: the same rogue as the estimator, whose grant has plan/result, gets its writer.
    s.identity["rogue-as-estimator"] = s.identity["estimator"]
    s.start("rogue-as-estimator", rogue)
    s.wait_log("rogue-as-estimator", "rogue ready", timeout=30)
    s.kill("rogue-as-estimator", signal.SIGTERM)
    # The system keeps serving, the world as it was, and nobody answered in the estimator's place.
    out = pool_plan(s, orchard(), "--seed", "3", "--out", os.path.join(s.dir, "after-rogues"))
    check(out.returncode == 0 and result(os.path.join(s.dir, "after-rogues"))["islands"] == 4,
          f"the secured system stopped serving after the refused writers: {out.returncode} {out.stderr}")
    check(result(os.path.join(s.dir, "after-rogues"))["J_total"] == a["J_total"],
          "after the refused writers, a plan of the same seed differs")
    for name in ("world-model", "estimator", "planner-1", "planner-2"):
        check(s.alive(name), f"{name} died")
    world_now = served_world(s)
    check(world_now == world_before, f"the served world changed: {world_before}, then {world_now}")
    served = re.findall(r"serving world|rejected world", s.log("world-model"))
    check(served == ["serving world"], f"the world model took a push: {served}")
    # What the Fast DDS refusals above come from: each signed grant is the
    # role's row of WRITERS, no more (the rules the programs above cannot
    # reach, such as a planner's plan/request behind the client's world/set).
    with open(os.path.join(os.path.dirname(os.path.abspath(args.examples)), "services", "common", "topics.hpp")) as f:
        topics = set(re.findall(r'"(uavplan/[^"]+)"', f.read()))
    check(topics == set(WRITERS), f"topics.hpp has {sorted(topics - set(WRITERS))} without a row in WRITERS, "
                                  f"WRITERS {sorted(set(WRITERS) - topics)} not in topics.hpp")
    for identity, role in ROLES.items():
        writes, expected = granted_writes(sec, identity), {t for t, roles in WRITERS.items() if role in roles}
        check(writes == expected, f"{identity} ({role}) may publish {sorted(writes - expected)} beyond its role and "
                                  f"not {sorted(expected - writes)} of it")

    # Expired, or signed by another CA: refused, with the file named.
    expired = os.path.join(s.dir, "expired")
    shutil.copytree(sec, expired, ignore=shutil.ignore_patterns("*.xml"))
    subprocess.run(["openssl", "req", "-new", "-key", f"{expired}/gcs/key.pem", "-subj", "/O=uavplan/CN=gcs", "-out",
                    f"{expired}/gcs.csr"], check=True, capture_output=True)
    subprocess.run(["openssl", "x509", "-req", "-in", f"{expired}/gcs.csr", "-CA", f"{sec}/ca/ca.pem", "-CAkey",
                    f"{sec}/ca/ca.key", "-days", "0", "-out", f"{expired}/gcs/cert.pem"], check=True, capture_output=True)
    time.sleep(1.1)
    out = s.uavplan("status", "--listen", "0.5", profile=secure_profile(s, expired, "gcs", "expired"))
    check(out.returncode == 2 and "certificate has expired" in out.stderr and "cert.pem" in out.stderr,
          f"an expired certificate: {out.returncode} {out.stderr}")
    print(f"expired: {out.stderr.strip().splitlines()[-1]}", flush=True)
    # A grant out of date, signed by the right CA: Fast DDS refuses it
    # silently; uavplan's own check names the dates (issue 19).
    stale = os.path.join(s.dir, "stale-grant")
    shutil.copytree(sec, stale, ignore=shutil.ignore_patterns("*.xml", "ca"))
    grant = subprocess.run(["openssl", "smime", "-verify", "-noverify", "-text", "-in", f"{sec}/gcs/permissions.p7s"],
                           check=True, capture_output=True, text=True).stdout
    sign = lambda xml, to: subprocess.run(["openssl", "smime", "-sign", "-text", "-in", xml, "-out", to, "-signer",
                                           f"{sec}/ca/ca.pem", "-inkey", f"{sec}/ca/ca.key"], check=True,
                                          capture_output=True)
    open(f"{stale}/gcs.xml", "w").write(
        re.sub(r"<not_after>[^<]*</not_after>", "<not_after>2020-01-02T00:00:00</not_after>",
               re.sub(r"<not_before>[^<]*</not_before>", "<not_before>2020-01-01T00:00:00</not_before>", grant)))
    sign(f"{stale}/gcs.xml", f"{stale}/gcs/permissions.p7s")
    for command in (["status", "--listen", "0.5"], ["plan", orchard(), "--via", "dds", "--out",
                                                    os.path.join(s.dir, "stale-out")]):
        out = s.uavplan(*command, profile=secure_profile(s, stale, "gcs", "stale"))
        check(out.returncode == 2 and "the grant to 'CN=gcs,O=uavplan' is valid from 2020-01-01T00:00:00" in out.stderr
              and "expired" in out.stderr, f"{command[0]}: an expired grant: {out.returncode} {out.stderr}")
    print(f"stale grant: {out.stderr.strip().splitlines()[-1]}", flush=True)
    # Permissions signed by the right CA that grant nothing to the certificate's subject.
    no_grant = os.path.join(s.dir, "no-grant")
    shutil.copytree(sec, no_grant, ignore=shutil.ignore_patterns("*.xml", "ca"))
    other = grant.replace("<subject_name>CN=gcs,O=uavplan</subject_name>",
                          "<subject_name>CN=nobody,O=uavplan</subject_name>").replace('grant name="gcs"',
                                                                                      'grant name="nobody"')
    check("CN=gcs" not in other, f"the gcs grant has a subject this test does not know: {grant}")
    open(f"{no_grant}/gcs.xml", "w").write(other)
    sign(f"{no_grant}/gcs.xml", f"{no_grant}/gcs/permissions.p7s")
    out = s.uavplan("status", "--listen", "0.5", profile=secure_profile(s, no_grant, "gcs", "no-grant"))
    why = (f"permissions {no_grant}/gcs/permissions.p7s grant nothing to 'CN=gcs,O=uavplan', the identity "
           f"certificate's subject (they name: CN=nobody,O=uavplan)")
    check(out.returncode == 2 and why in out.stderr, f"a grant to someone else: {out.returncode} {out.stderr}")
    print(f"no grant: {out.stderr.strip().splitlines()[-1]}", flush=True)
    # No permissions file at all (gone after the profile was rendered; render-profile refuses it too).
    missing = os.path.join(s.dir, "no-permissions")
    shutil.copytree(sec, missing, ignore=shutil.ignore_patterns("*.xml", "ca"))
    profile = secure_profile(s, missing, "gcs", "no-permissions")
    os.remove(f"{missing}/gcs/permissions.p7s")
    out = s.uavplan("status", "--listen", "0.5", profile=profile)
    why = f"{missing}/gcs/permissions.p7s (dds.sec.access.builtin.Access-Permissions.permissions) does not exist"
    check(out.returncode == 2 and why in out.stderr, f"no permissions file: {out.returncode} {out.stderr}")
    print(f"no permissions: {out.stderr.strip().splitlines()[-1]}", flush=True)
    out = subprocess.run([args.render_profile, args.profile, "--security", missing, "--identity", "gcs"],
                         capture_output=True, text=True)
    check(out.returncode == 2 and f"{missing}/gcs/permissions.p7s does not exist" in out.stderr and not out.stdout,
          f"render-profile without permissions: {out.returncode} {out.stderr}")
    # A private key that is not the certificate's own (planner-1's in the gcs
    # bundle): refused, key and certificate named, by the client and a service.
    wrong_key = os.path.join(s.dir, "wrong-key")
    shutil.copytree(sec, wrong_key, ignore=shutil.ignore_patterns("*.xml", "ca"))
    shutil.copy(f"{sec}/planner-1/key.pem", f"{wrong_key}/gcs/key.pem")
    profile = secure_profile(s, wrong_key, "gcs", "wrong-key")
    why = f"private key {wrong_key}/gcs/key.pem is not the key of {wrong_key}/gcs/cert.pem"
    out = s.uavplan("status", "--listen", "0.5", profile=profile)
    check(out.returncode == 2 and why in out.stderr, f"a key not the certificate's: {out.returncode} {out.stderr}")
    print(f"wrong key: {out.stderr.strip().splitlines()[-1]}", flush=True)
    out = subprocess.run(s.command([f"{args.bin}/uavplan-planner", "--name", "wrong-key", "--islands", "1"],
                                   profile=profile), capture_output=True, text=True, timeout=30)
    check(out.returncode == 2 and why in out.stdout + out.stderr,
          f"a planner with a key that is not its certificate's: {out.returncode} {out.stdout} {out.stderr}")
    foreign = os.path.join(s.dir, "foreign")
    make_identities(s, foreign, "gcs:gcs")
    mixed = os.path.join(s.dir, "mixed")
    shutil.copytree(sec, mixed, ignore=shutil.ignore_patterns("*.xml"))
    for f in ("cert.pem", "key.pem"):
        shutil.copy(f"{foreign}/gcs/{f}", f"{mixed}/gcs/{f}")
    out = s.uavplan("status", "--listen", "0.5", profile=secure_profile(s, mixed, "gcs", "mixed"))
    check(out.returncode == 2 and "identity certificate" in out.stderr and "identity CA" in out.stderr,
          f"a certificate of another CA: {out.returncode} {out.stderr}")
    print(f"foreign CA: {out.stderr.strip().splitlines()[-1]}", flush=True)
    # A whole other network's identity (its own CA, consistent): it starts, and sees nothing.
    out = s.uavplan("status", "--listen", "2", profile=secure_profile(s, foreign, "gcs", "foreign"))
    check(out.returncode == 0 and "0 planner(s)" in out.stdout and "world-model" not in out.stdout,
          f"another network's identity saw the system: {out.stdout}")
    for name in ("world-model", "estimator", "planner-1", "planner-2"):
        check(s.alive(name), f"{name} died")

    # Encryption on the wire: a mission named by a random marker, planned
    # while a raw socket on lo captures the domain's UDP datagrams. Its name
    # travels in the pushed world, the served one and the request. The
    # control first: a plain system (the same profile without the security
    # properties: UDP only, no data sharing) sends it in clear. Then the
    # secured one, which serves that world: the marker is in none of its
    # datagrams, which carry DDS Security submessages.
    marker = f"wire-marker-{secrets.token_hex(8)}"
    mission = os.path.join(s.dir, "marked.yaml")
    text, n = re.subn(r"(?m)^name: .*$", f"name: {marker}", open(orchard()).read(), count=1)
    check(n == 1, f"{orchard()} has no top-level name")
    open(mission, "w").write(text)
    s2 = System(avoid={s.domain})
    try:
        full_system(s2, planners=1, islands=1)
        clear = sniffed_plan(s2, mission, "wire-plain")
    finally:
        s2.stop()
    seen = sum(marker.encode() in d for d in clear)
    check(seen > 0, f"the control failed: {marker} is in none of the {len(clear)} UDP datagrams of a plain system")
    check(not any(secure_submessage(d) for d in clear), "the plain system sent DDS Security submessages")
    secured = sniffed_plan(s, mission, "wire-secured")
    check(re.search(rf"serving world '{marker}'", s.log("world-model")), "the secured system never served the marker")
    leaked = [d for d in secured if marker.encode() in d]
    protected = sum(secure_submessage(d) for d in secured)
    print(f"{marker}: in {seen} of {len(clear)} plain datagrams, {len(leaked)} of {len(secured)} secured ones "
          f"({protected} with DDS Security submessages)", flush=True)
    check(protected > 0, f"none of the {len(secured)} datagrams of the secured system has a DDS Security submessage")
    check(not leaked, f"{marker} crossed in clear on the secured system, in {len(leaked)} of {len(secured)} "
                      f"datagrams, e.g. {leaked[0][:160] if leaked else b''!r}")
    shutil.rmtree(s2.dir, ignore_errors=True)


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


def read_pty(fd, until, timeout):
    """What the terminal `fd` shows until `until` (bytes) is in it, EOF, or timeout seconds."""
    seen, deadline = b"", time.monotonic() + timeout
    while (until is None or until not in seen) and time.monotonic() < deadline:
        ready, _, _ = select.select([fd], [], [], 0.5)
        if ready:
            try:
                chunk = os.read(fd, 4096)
            except OSError:  # EIO: the other side closed
                break
            if not chunk:
                break
            seen += chunk
    return seen


def ctrl_c(s):
    """README: `plan --via dds` shows a progress bar, and Ctrl-C cancels it.
    Run in a terminal (a pty) as a user runs it: the bar is drawn, SIGINT
    (what Ctrl-C sends) cancels the request, the client exits 5 having said
    CANCELED, writes no vehicle file, and the services go on."""
    full_system(s, planners=1, islands=2)
    out_dir = os.path.join(s.dir, "ctrl-c")
    argv = s.command([f"{args.bin}/uavplan", "plan", orchard(), "--via", "dds", "--iterations", "1000000",
                      "--deadline", "120", "--out", out_dir])
    pid, fd = pty.fork()
    if pid == 0:
        os.execv(argv[0], argv)
    shown = read_pty(fd, b"best", 60)
    check(re.search(rb"\r\S.*\[[#= .-]*\] \d+/1000000  best \d", shown) is not None,
          f"no progress bar on the terminal: {shown[-300:]!r}")
    os.kill(pid, signal.SIGINT)
    shown += read_pty(fd, None, 30)
    _, status = os.waitpid(pid, 0)
    os.close(fd)
    code = os.waitstatus_to_exitcode(status)
    check(code == 5 and b"CANCELED" in shown, f"Ctrl-C: exit {code}: {shown[-400:]!r}")
    check(not os.path.exists(os.path.join(out_dir, "mission.waypoints")), "a vehicle file for a canceled plan")
    s.wait_log("estimator", r"CANCEL|cancel")
    out = s.uavplan("plan", orchard(), "--via", "dds", "--out", os.path.join(s.dir, "after"))
    check(out.returncode == 0, f"the services stopped serving after Ctrl-C: {out.returncode} {out.stderr}")


def late_planner_and_no_planners(s):
    full_system(s, planners=1, islands=2)
    s.planner("planner-late", islands=1)
    s.wait_planners(2)
    out_dir = os.path.join(s.dir, "out")
    out = s.uavplan("plan", orchard(), "--via", "dds", "--out", out_dir)
    check(out.returncode in (0, 3), f"plan: {out.stderr}")
    check(result(out_dir)["islands"] == 3, f"the late planner did not take part: {result(out_dir)['islands']} islands")
    s.kill("planner-1")
    s.kill("planner-late")
    time.sleep(3.5)  # heartbeats stop; members count as gone after 3 s
    t0 = time.monotonic()
    out = s.uavplan("plan", orchard(), "--via", "dds", "--out", out_dir)
    elapsed = time.monotonic() - t0
    check(out.returncode == 4 and "NO_PLANNERS" in out.stderr, f"expected NO_PLANNERS: {out.returncode} {out.stderr}")
    print(f"NO_PLANNERS after {elapsed:.2f} s", flush=True)


def late_estimator(s):
    """The client waits for the estimator's heartbeat: one started 3 s after the
    client still gets the request (it used to drop it as older than itself)."""
    s.world_model(orchard())
    s.comparator()  # a reader of the request topic that is not the estimator
    s.planner("planner-1", 2)
    out_dir = os.path.join(s.dir, "out")
    client = s.uavplan_async("plan", orchard(), "--via", "dds", "--out", out_dir)
    time.sleep(3.0)
    s.estimator()
    _, err = client.communicate(timeout=60)
    check(client.returncode in (0, 3), f"plan with a late estimator: {client.returncode} {err}")
    check(result(out_dir)["islands"] == 2, "no result from the pool")


def world_model_restart_and_no_world(s):
    full_system(s, planners=1, islands=1)
    out_dir = os.path.join(s.dir, "out")
    check(s.uavplan("plan", orchard(), "--via", "dds", "--out", out_dir).returncode == 0, "first plan")
    s.kill("world-model")
    print(f"killed the world model at {time.time():.3f}", flush=True)
    s.world_model(orchard(), name="world-model-2")
    out = s.uavplan("plan", orchard(), "--via", "dds", "--seed", "2", "--out", out_dir)
    check(out.returncode == 0, f"after the restart: {out.returncode} {out.stderr}")
    # A system that never had a world model.
    s2 = System(avoid={s.domain})
    try:
        s2.estimator()
        s2.planner("planner-1", 1)
        s2.wait_planners(1)
        out = s2.uavplan("plan", orchard(), "--via", "dds", "--out", out_dir)
        check(out.returncode == 4 and "NO_WORLD" in out.stderr, f"expected NO_WORLD: {out.returncode} {out.stderr}")
    finally:
        s2.stop()


def forest_mission(s, trees=20000):
    """A 2 km forest of `trees` trees (seeded), written into the test's folder."""
    rng = random.Random(trees)
    path = os.path.join(s.dir, f"forest-{trees}.yaml")
    rows = [f"  - {{id: t{i}, x: {rng.uniform(20, 1980):.3f}, y: {rng.uniform(20, 1980):.3f}, radius_m: 0.8, "
            f"height_m: 6}}" for i in range(trees)]
    open(path, "w").write(f"name: forest-{trees}\nframe: enu\narea: {{size_m: [2000, 2000], height_m: 30}}\n"
                          "start: {x: 5, y: 5, agl_m: 2}\ngoal: {x: 1995, y: 1995, agl_m: 2}\nobstacles:\n" +
                          "\n".join(rows) + "\nplanner: {islands: 1, particles: 40, iterations: 40, waypoints: auto}\n")
    return path


def kill_world_model_mid_push(s):
    """Issue 9: a world model killed with kill -9 as it publishes a 20,000-tree
    world (a 2 MB sample, fragmented, to the estimator and the planners): the
    next world model's world is taken, and the next request is served."""
    full_system(s, planners=2, islands=1)
    out = s.uavplan("plan", orchard(), "--via", "dds", "--out", os.path.join(s.dir, "before"))
    check(out.returncode == 0, f"first plan: {out.returncode} {out.stderr}")
    s.kill("world-model")
    s.world_model(forest_mission(s), name="world-model-big")
    s.wait_log("world-model-big", r"serving world", timeout=30)
    s.kill("world-model-big")  # at once: the snapshot is still going out
    print(f"killed the world model as it published at {time.time():.3f}", flush=True)
    s.world_model(orchard(), name="world-model-3")
    t0 = time.monotonic()
    out = s.uavplan("plan", orchard(), "--via", "dds", "--seed", "2", "--out", os.path.join(s.dir, "after"))
    check(out.returncode == 0, f"after the kill mid-push: {out.returncode} {out.stderr}")
    check(result(os.path.join(s.dir, "after"))["islands"] == 2, "not every planner took part")
    for name in ("estimator", "planner-1", "planner-2"):
        check(s.alive(name), f"{name} died")
    print(f"served {time.monotonic() - t0:.2f} s after the restart", flush=True)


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


HELPERS = {"System", "Network", "fail", "check", "result", "orchard", "full_system", "main", "make_identities",
           "forest_mission", "secure_profile", "granted_writes", "no_core", "refused_writer", "Sniffer",
           "secure_submessage", "sniffed_plan", "pool_plan", "served_world", "finish", "read_pty"}
CASES = {name.replace("_", "-"): fn for name, fn in list(globals().items())
         if callable(fn) and fn.__module__ == "__main__" and name not in HELPERS}


def main(cases=None):
    """Runs the command line's case of `cases` (default: this file's) on a fresh System; the exit code.
    load_test.py and worlds_test.py run theirs through here too."""
    global args
    cases = cases or CASES
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin", required=True)
    parser.add_argument("--examples", required=True)
    parser.add_argument("--profile", required=True)
    parser.add_argument("--render-profile", help="deploy/render-profile (multi-host)")
    parser.add_argument("--lan-profile", help="deploy/fastdds/lan.xml (multi-host)")
    parser.add_argument("--discovery-profile", help="deploy/fastdds/discovery-server.xml (discovery-servers)")
    parser.add_argument("--make-security", help="deploy/security/make-security (security)")
    parser.add_argument("case", choices=sorted(cases))
    args = parser.parse_args()
    s = System()
    try:
        cases[args.case](s)
    except AssertionError as e:
        print(f"FAIL: {e}", flush=True)
        for name in s.procs:
            print(f"--- {name}.log (tail)\n" + "\n".join(s.log(name).splitlines()[-15:]), flush=True)
        s.stop()
        return 1
    s.stop()
    shutil.rmtree(s.dir, ignore_errors=True)
    print(f"ok: {args.case}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
