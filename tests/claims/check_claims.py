#!/usr/bin/env python3
"""Checks docs/claims.md against the tests ctest knows: every row of its
`| claim | tests |` table must name at least one test, each a backticked
ctest name that `ctest -N` lists in the build folder. A row whose tests are
`none` (a promise nobody checks yet) fails, and so does a name ctest does not
know, a malformed row, or a claim listed twice. It prints every problem, and
the claims without a test, before it fails.

`ctest -N` only lists (it runs nothing), so running it from inside ctest is
safe. GoogleTest cases are listed once the unit test binary is built; a
value-parametrized one is listed with a "  # GetParam() = ..." comment,
and its name before that comment is taken too.

Two other kinds of entry name what checks a claim that no ctest test may:
`bench:NAME`, a Google Benchmark the bench binaries list (a speed or a
measured figure: speed is never asserted in a test), and `script:PATH`, a
script of the repository that checks or measures it (`.ci/run`, the CI job
that runs the README's test command on a fresh clone as root;
scripts/quality-sweep).

usage: check_claims.py --ctest-dir BUILD_DIR [--bench-dir BIN_DIR] [--ctest CTEST] [--claims docs/claims.md]"""
import argparse, os, re, subprocess, sys

HEADER = ["claim", "tests"]
NAME = re.compile(r"`([^`\s]+)`")


def ctest_names(ctest, build_dir):
    """The test names `ctest -N` lists in build_dir."""
    out = subprocess.run([ctest, "-N"], cwd=build_dir, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"check_claims: {ctest} -N in {build_dir} failed: {out.stderr.strip()}")
    listed = [m.group(1).rstrip() for m in re.finditer(r"^\s*Test\s+#\d+: (.+)$", out.stdout, re.M)]
    if not listed:
        sys.exit(f"check_claims: {ctest} -N in {build_dir} lists no tests")
    # A parametrized case is taken without its GetParam() comment too.
    return listed, set(listed) | {name.split("  # ", 1)[0] for name in listed}


def bench_names(bench_dir):
    """The benchmark names every uavplan_bench* binary in bench_dir lists (it runs none)."""
    names = set()
    for b in sorted(os.listdir(bench_dir)) if bench_dir and os.path.isdir(bench_dir) else []:
        if b.startswith("uavplan_bench"):
            out = subprocess.run([os.path.join(bench_dir, b), "--benchmark_list_tests"], capture_output=True,
                                 text=True, timeout=60)
            names |= {line.strip() for line in out.stdout.splitlines() if line.strip()}
    return names


def bench_listed(name, listed):
    """NAME is a listed benchmark, or the start of one up to a '/' (plan_forest/10000 names plan_forest/10000/iterations:3)."""
    return any(b == name or b.startswith(name + "/") for b in listed)


def cells(line):
    """The cells of a markdown table row (no escaped '|' in claims.md)."""
    return [c.strip() for c in line.strip().strip("|").split("|")]


def read_claims(path):
    """[(line number, claim, tests cell)] of the table, and the problems of its form."""
    rows, problems, in_table = [], [], False
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    for number, line in enumerate(lines, 1):
        if not line.lstrip().startswith("|"):
            if in_table:
                break  # the table ends at its first line that is not a row
            continue
        row = cells(line)
        if not in_table:
            if row != HEADER:
                problems.append(f"{path}:{number}: a table that is not | claim | tests |")
                continue
            in_table = True
            continue
        if all(re.fullmatch(r":?-+:?", c) for c in row):
            continue  # the separator
        if len(row) != 2 or not row[0]:
            problems.append(f"{path}:{number}: expected | claim | tests |, got {len(row)} cells: {line.strip()}")
            continue
        rows.append((number, row[0], row[1]))
    if not in_table:
        problems.append(f"{path}: no | claim | tests | table")
    elif not rows:
        problems.append(f"{path}: the table has no claims")
    return rows, problems


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("--ctest-dir", required=True, help="the build folder ctest lists the tests of")
    ap.add_argument("--ctest", default="ctest")
    ap.add_argument("--bench-dir", help="where the uavplan_bench* binaries are (for bench: entries)")
    ap.add_argument("--claims", default=os.path.normpath(os.path.join(here, "..", "..", "docs", "claims.md")))
    args = ap.parse_args()

    listed, known = ctest_names(args.ctest, args.ctest_dir)
    benchmarks = bench_names(args.bench_dir)
    repo = os.path.normpath(os.path.join(here, "..", ".."))
    rows, problems = read_claims(args.claims)
    untested, seen, named = [], {}, 0
    for number, claim, tests in rows:
        where = f"{args.claims}:{number}"
        if claim in seen:
            problems.append(f"{where}: the claim of line {seen[claim]} again: {claim}")
        seen.setdefault(claim, number)
        if tests == "none":
            untested.append(f"{where}: {claim}")
            continue
        names = NAME.findall(tests)
        rest = NAME.sub("", tests).replace(",", "").strip()
        if not names or rest:
            problems.append(f"{where}: tests must be `none` or backticked ctest names separated by commas, "
                            f"got: {tests}")
            continue
        for name in names:
            named += 1
            if name.startswith("bench:"):
                if not bench_listed(name[6:], benchmarks):
                    problems.append(f"{where}: no benchmark is named {name[6:]} (--bench-dir {args.bench_dir})")
                continue
            if name.startswith("script:"):
                if not os.path.isfile(os.path.join(repo, name[7:])):
                    problems.append(f"{where}: {name[7:]} does not exist")
                continue
            if name not in known:
                hint = (" (the unit tests are not built: ctest lists uavplan_unit_tests_NOT_BUILT)"
                        if any(k.endswith("_NOT_BUILT") for k in listed) else "")
                problems.append(f"{where}: no ctest test is named {name}{hint}")

    for p in problems:
        print(f"FAIL {p}")
    if untested:
        print(f"{len(untested)} claim(s) without a test:")
        for u in untested:
            print(f"  {u}")
    print(f"{len(rows)} claims, {named} test names checked against {len(listed)} ctest tests, "
          f"{len(problems)} problem(s), {len(untested)} claim(s) without a test")
    return 1 if problems or untested else 0


if __name__ == "__main__":
    sys.exit(main())
