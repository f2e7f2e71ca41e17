#!/usr/bin/env python3
"""A mission and path mutator for `uavplan plan` and `uavplan evaluate`.

Every input must end in exit 0 (a plan), 2 (one line on stderr, "uavplan:
...", as the README promises) or 3 (no flyable path): never a signal, never
a hang (a run still going 15 s past its deadline is killed and counted as
one: a generous bound, not a speed check), never past the memory bound
(RLIMIT_AS, 4 GiB). First every file in regressions/ is run, then random
mutations of the examples until --seconds have passed.
Failures are copied to --keep (default: a temp folder) for the regression
folder.

usage: fuzz_missions.py --uavplan BIN --examples DIR [--seconds N] [--seed S]"""
import argparse, os, random, resource, shutil, subprocess, sys, tempfile, time

from fuzz_verdict import defect

EXTREMES = ["1e308", "-1e308", "9223372036854775808", "1e-300", "-1e-300", ".nan", ".inf", "-.inf", "0", "-0",
            "-1", "1e15", "2e9", "''", "[]", "{}", "~", "x" * 300, "1" * 5000]
MEMORY_BYTES = 4 << 30
DEADLINE_S = 5
HANG_S = DEADLINE_S + 15  # generous: on a loaded machine a run may take well past its deadline


def limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_BYTES, MEMORY_BYTES))


def mutate(text, rng):
    lines = text.split("\n")
    for _ in range(rng.randint(1, 3)):
        kind = rng.randrange(7)
        i = rng.randrange(len(lines))
        if kind <= 2:  # a number (or a value) becomes an extreme one
            tokens = [t for t in lines[i].replace(",", " ").replace("[", " ").replace("]", " ").replace("}", " ").split()
                      if any(c.isdigit() for c in t)]
            if tokens:
                lines[i] = lines[i].replace(rng.choice(tokens), rng.choice(EXTREMES), 1)
        elif kind == 3:
            lines.insert(i, lines[rng.randrange(len(lines))])  # a duplicate key
        elif kind == 4:
            del lines[i]
        elif kind == 5:
            lines[i] = lines[i][: rng.randrange(len(lines[i]) + 1)]  # truncated
        else:
            lines.insert(i, rng.choice(["---", "name: \"a'.system('true').'\"", "\t", "%YAML 9", "&a [*a]",
                                        "obstacles: !!binary AAAA", "? [x]\n: 1"]))
    return "\n".join(lines)


def run(cmd, cwd):
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, errors="replace",
                           timeout=HANG_S, preexec_fn=limit_memory)
    except subprocess.TimeoutExpired:
        return "hang", time.monotonic() - t0, ""
    return defect(p.returncode, p.stderr), time.monotonic() - t0, p.stderr


def check(args, mission_text, work):
    path = os.path.join(work, "m.yaml")
    with open(path, "w", errors="replace") as f:
        f.write(mission_text)
    for cmd in ([args.uavplan, "plan", path, "--deadline", str(DEADLINE_S), "--out", os.path.join(work, "o")],
                [args.uavplan, "evaluate", path, os.path.join(work, "p.csv")]):
        problem, _, err = run(cmd, work)
        if problem:
            return problem, cmd[1], err
    return None, None, None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--uavplan", required=True)
    ap.add_argument("--examples", required=True)
    ap.add_argument("--seconds", type=float, default=60)
    ap.add_argument("--seed", type=int, default=int(time.time()))
    ap.add_argument("--keep", default=None)
    args = ap.parse_args()
    args.uavplan = os.path.abspath(args.uavplan)
    rng = random.Random(args.seed)
    here = os.path.dirname(os.path.abspath(__file__))
    work = tempfile.mkdtemp(prefix="uavplan-fuzz-")
    keep = args.keep or tempfile.mkdtemp(prefix="uavplan-fuzz-failures-")
    with open(os.path.join(work, "p.csv"), "w") as f:
        f.write("2,2,2\n20,15,1e300\nnan,1,1\n")
    failures, runs = 0, 0
    regressions = sorted(os.path.join(here, "regressions", n) for n in os.listdir(os.path.join(here, "regressions")))
    for r in regressions:
        with open(r, errors="replace") as f:
            problem, what, err = check(args, f.read(), work)
        runs += 1
        if problem:
            failures += 1
            print(f"FAIL regression {os.path.basename(r)}: {what}: {problem}\n{err[-500:]}")
    seeds = [os.path.join(args.examples, n) for n in sorted(os.listdir(args.examples)) if n.endswith(".yaml")]
    # The examples' terrain grids must resolve from the work folder.
    for n in os.listdir(args.examples):
        if n.endswith(".asc"):
            shutil.copy(os.path.join(args.examples, n), work)
    texts = [open(s).read() for s in seeds]
    end = time.monotonic() + args.seconds
    while time.monotonic() < end:
        text = mutate(rng.choice(texts), rng)
        problem, what, err = check(args, text, work)
        runs += 1
        if problem:
            failures += 1
            name = os.path.join(keep, f"failure-{failures}.yaml")
            with open(name, "w") as f:
                f.write(text)
            print(f"FAIL {what}: {problem}: kept as {name}\n{err[-500:]}")
    shutil.rmtree(work, ignore_errors=True)
    print(f"fuzz: seed {args.seed}, {len(regressions)} regressions and {runs - len(regressions)} mutations")
    print(f"{runs - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
