#!/usr/bin/env python3
"""Worlds by content (issue 27), on loopback, on a random DDS domain: a
world's version is its content; pushing the same world changes nothing;
several fields are served side by side, bounded; and a world the world
model owns (its file, an operator's update) is not replaced by a client's
copy: plans of the field use it (docs/architecture.md, "Worlds").

usage: worlds_test.py --bin DIR --examples DIR --profile FILE CASE"""
import math, os, re, sys

import system_harness as st
from system_harness import check, orchard, result

SMALL = ["--particles", "20", "--iterations", "20", "--islands", "1"]


def served(s):
    """The world model's line of `uavplan status`."""
    out = s.uavplan("status", "--listen", "2").stdout
    line = [l for l in out.splitlines() if "world-model" in l]
    check(line, f"status shows no world model: {out}")
    return line[0]


def version_of(stdout):
    m = re.search(r"\(world v(\d+)", stdout)
    check(m, f"no 'served by ... (world vN' line: {stdout}")
    return m.group(1)


def field(s, name, shift):
    """enu-field.yaml as another field: its name, and its masts moved by `shift` m."""
    text = open(os.path.join(st.args.examples, "enu-field.yaml")).read().replace("name: enu-field", f"name: {name}")
    text = re.sub(r"\{id: mast-1, x: 15.0", f"{{id: mast-1, x: {15.0 + shift:.1f}", text)
    path = os.path.join(s.dir, f"{name}.yaml")
    open(path, "w").write(text)
    return path


def by_content(s):
    """The same world is one version wherever it comes from; pushing it again is a no-op; fields side by side."""
    st.full_system(s, planners=2, islands=1)
    out = s.uavplan("plan", orchard(), "--via", "dds", *SMALL, "--out", os.path.join(s.dir, "o1"))
    check(out.returncode == 0 and ", pushed" not in out.stdout, f"the served orchard was pushed: {out.stdout}")
    owned = version_of(out.stdout)
    check(f"v{owned}" in served(s), f"the client's version is not the served one: {owned} vs {served(s)}")
    other = field(s, "field-a", 0)
    first = s.uavplan("plan", other, "--via", "dds", *SMALL, "--out", os.path.join(s.dir, "a1"))
    again = s.uavplan("plan", other, "--via", "dds", *SMALL, "--out", os.path.join(s.dir, "a2"))
    check(first.returncode == 0 and ", pushed" in first.stdout, f"a new field was not pushed: {first.stdout}")
    check(again.returncode == 0 and ", pushed" not in again.stdout, f"the same field pushed again: {again.stdout}")
    check(version_of(first.stdout) == version_of(again.stdout), "one world, two versions")
    check(served(s).count("world '") == 1 and "1 more" in served(s), f"not side by side: {served(s)}")
    # Both fields at once, each planned in its own world.
    pa = s.uavplan_async("plan", orchard(), "--via", "dds", *SMALL, "--out", os.path.join(s.dir, "o2"))
    pb = s.uavplan_async("plan", other, "--via", "dds", *SMALL, "--out", os.path.join(s.dir, "a3"))
    for p, what in ((pa, "orchard"), (pb, "field-a")):
        out_, err = st.finish(p, 120, what)
        check(p.returncode == 0, f"{what} beside the other: {p.returncode} {err}")
    check(result(os.path.join(s.dir, "o2"))["mission"] == "nha-trang-orchard" and
          result(os.path.join(s.dir, "a3"))["mission"] == "field-a", "a plan in the wrong world")
    # Bounded: 9 more fields, at most MAX_WORLDS (8) served; a client world goes first, never the owned one.
    for i in range(9):
        out = s.uavplan("plan", field(s, f"field-{i}", 0.1 * (i + 1)), "--via", "dds", *SMALL, "--out",
                        os.path.join(s.dir, f"f{i}"))
        check(out.returncode == 0, f"field-{i}: {out.returncode} {out.stderr}")
    line = served(s)
    print(f"after 11 fields: {line.strip()}", flush=True)
    check("nha-trang-orchard" in line and "7 more" in line, f"not bounded to 8, or the owned one went: {line}")
    check(len(re.findall(r"no longer serving world", s.log("world-model"))) == 3, "not 3 client worlds given up")


def owned_not_replaced(s):
    """A world model restarted with a changed orchard (a tree on the route) is not overwritten by the next
    client's copy: the plan is made in the changed world, and the client says so. An operator's update
    (`uavplan set-world`) is what replaces it; a path planned in it that does not hold in the client's copy is
    refused, naming that cause."""
    st.full_system(s, planners=2, islands=1)
    before = os.path.join(s.dir, "before")
    check(s.uavplan("plan", orchard(), "--via", "dds", *SMALL, "--out", before).returncode == 0, "first plan")
    route = result(before)
    mid = len(route["waypoints_enu"]) // 2
    x, y = route["waypoints_enu"][mid][:2]
    lat, lon = route["waypoints_geodetic"][mid][:2]
    text = open(orchard()).read().replace(
        "  - {id: tree-01,", f"  - {{id: tree-new, lat: {lat:.9f}, lon: {lon:.9f}, radius_m: 1.0, height_m: 9.0}}\n"
                            "  - {id: tree-01,")
    changed = os.path.join(s.dir, "orchard-changed.yaml")
    open(changed, "w").write(text)
    s.kill("world-model")
    s.world_model(changed, name="world-model-2")
    s.wait_log("world-model-2", "serving world")
    after = os.path.join(s.dir, "after")
    out = s.uavplan("plan", orchard(), "--via", "dds", *SMALL, "--out", after)
    print(out.stderr.strip().splitlines()[-1:], flush=True)
    check(out.returncode == 0, f"plan after the change: {out.returncode} {out.stderr}")
    check("planned in the world model's world" in out.stderr and "only served: 'tree-new'" in out.stderr,
          f"the client was not told: {out.stderr}")
    path = result(after)["waypoints_enu"]
    gap = min(segment_distance((x, y), a[:2], b[:2]) for a, b in zip(path, path[1:]))
    check(gap > 1.0, f"the plan flew through the new tree ({gap:.2f} m from its centre): not planned in its world")
    check("tree-new" not in open(orchard()).read() and "world 'nha-trang-orchard'" in served(s), "served world lost")
    # The operator's update: the original again, as the world model's own; plans of it are not told otherwise.
    out = s.uavplan("set-world", orchard())
    check(out.returncode == 0 and "is the world model's own" in out.stdout, f"set-world: {out.returncode} {out.stderr}")
    out = s.uavplan("plan", orchard(), "--via", "dds", *SMALL, "--out", os.path.join(s.dir, "updated"))
    check(out.returncode == 0 and "planned in the world model's world" not in out.stderr,
          f"after the operator's update: {out.returncode} {out.stderr}")
    # A copy never served (the pool keeps worlds by content, and the changed one above is still in the world
    # model's history): a tree on the route again, under another id.
    text = text.replace("id: tree-new,", "id: tree-on-route,")
    changed = os.path.join(s.dir, "orchard-changed-again.yaml")
    open(changed, "w").write(text)
    # The other way round: the client's copy has tree-new on the route, the world model's own does not. The path
    # planned in the served world goes through it and is refused here (rule 4), naming the mismatched world as
    # the cause, not a rogue participant.
    out = s.uavplan("plan", changed, "--via", "dds", *SMALL, "--out", os.path.join(s.dir, "mismatch"))
    print(out.stderr.strip().splitlines()[-1:], flush=True)
    check(out.returncode == 4 and "does not hold against this mission" in out.stderr, f"{out.returncode} {out.stderr}")
    check("uavplan set-world" in out.stderr and "not a uavplan service" not in out.stderr,
          f"the mismatched world is not named as the cause: {out.stderr}")
    check(not os.path.exists(os.path.join(s.dir, "mismatch", "mission.waypoints")), "a vehicle file was written")
    # The same for a mission of several legs: out to the goal as a visit point and back. Its legs are seeded
    # apart from the single plan and may pass beside the tree: then they hold, and only the note is said.
    legs = os.path.join(s.dir, "orchard-changed-legs.yaml")
    open(legs, "w").write(re.sub(r"^goal: +(\{.*\})$", lambda g: "goal: start", text, flags=re.M) +
                          "visit:\n  points:\n    - {id: far-end, lat: 12.233411, lon: 109.115187, agl_m: 2.0}\n")
    out = s.uavplan("plan", legs, "--via", "dds", *SMALL, "--out", os.path.join(s.dir, "mismatch-legs"), timeout=120)
    print(out.stderr.strip().splitlines()[-1:], flush=True)
    check("planned in the world model's world" in out.stderr, f"legs: the world planned in is not said: {out.stderr}")
    if out.returncode != 0:
        check(out.returncode == 4 and "does not hold against this mission" in out.stderr, f"legs: {out.returncode} "
              f"{out.stderr}")
        check("uavplan set-world" in out.stderr and "not a uavplan service" not in out.stderr,
              f"legs: the mismatched world is not named as the cause: {out.stderr}")
        check(not os.path.exists(os.path.join(s.dir, "mismatch-legs", "mission.waypoints")), "a vehicle file")
    print(f"legs in the mismatched world: exit {out.returncode}", flush=True)


def segment_distance(p, a, b):
    ax, ay = a
    bx, by = b
    dx, dy = bx - ax, by - ay
    t = 0.0 if dx == dy == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / (dx * dx + dy * dy)))
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)


CASES = {"by-content": by_content, "owned-not-replaced": owned_not_replaced}


if __name__ == "__main__":
    sys.exit(st.main(CASES))
