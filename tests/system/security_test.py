#!/usr/bin/env python3
"""System test of DDS Security: identities, permissions, refused writers and
what a sniffer on the wire can read. Run through system_harness.main.

usage: security_test.py --bin DIR --examples DIR --profile FILE CASE"""
import os, re, resource, secrets, shutil, signal, socket, subprocess, sys, threading, time
import xml.etree.ElementTree as ET

from system_harness import main, System, args, check, fail, full_system, orchard, result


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
    "uavplan/world/set": {"gcs"}, "uavplan/plan/request": {"gcs"}, "uavplan/plan/cancel": {"gcs", "estimator"},
    "uavplan/mission/request": {"gcs"}, "uavplan/mission/result": {"estimator"},
    "uavplan/mission/progress": {"estimator"},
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


CASES = {"security": security}


if __name__ == "__main__":
    sys.exit(main(CASES))
