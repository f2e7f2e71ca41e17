#!/usr/bin/env python3
"""The harness of the system tests: the real services as processes, on
loopback, each test on its own random DDS domain id with
deploy/fastdds/loopback-udp.xml (UDP on 127.0.0.1 only: see docs/results.md
on kill -9 and shared memory), or the --profile given
(system.kill-planner-mid-request-shm: loopback.xml); the helpers the cases
share, and main(). The cases are in system_test.py, faults_test.py,
security_test.py, load_test.py and worlds_test.py."""
import argparse, json, os, random, re, shutil, signal, subprocess, tempfile, time

# The command line (main() fills it in place, so that `from system_harness import args` sees it).
args = argparse.Namespace()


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
        # A name started again (a restart) while its first process still runs: the first is kept under
        # another key, so that stop() ends it too and no service outlives its test.
        if name in self.procs and self.procs[name].poll() is None:
            self.procs[f"{name}#{len(self.procs)}"] = self.procs.pop(name)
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
        # A restarted name's first process is kept as "name#N": one log file for both (start opened it anew).
        return open(os.path.join(self.dir, name.split("#")[0] + ".log")).read()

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


def finish(client, timeout, what):
    """client.communicate(timeout): a client still running then is killed, and the test fails (a liveness
    check: how long it took is printed, never asserted)."""
    try:
        return client.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        client.kill()
        client.communicate()
        fail(f"{what}: the client was still waiting after {timeout} s")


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


def main(cases=None):
    """Runs the command line's case of `cases` on a fresh System; the exit code. Every *_test.py here
    runs its cases through this."""
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin", required=True)
    parser.add_argument("--examples", required=True)
    parser.add_argument("--profile", required=True)
    parser.add_argument("--render-profile", help="deploy/render-profile (multi-host)")
    parser.add_argument("--lan-profile", help="deploy/fastdds/lan.xml (multi-host)")
    parser.add_argument("--discovery-profile", help="deploy/fastdds/discovery-server.xml (discovery-servers)")
    parser.add_argument("--make-security", help="deploy/security/make-security (security)")
    parser.add_argument("case", choices=sorted(cases))
    vars(args).update(vars(parser.parse_args()))  # in place: the test files hold this same object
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
