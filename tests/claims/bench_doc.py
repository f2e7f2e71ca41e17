#!/usr/bin/env python3
"""docs/bench-orchard.md is what `uavplan bench examples/orchard.yaml` prints,
not figures typed in (issue 31: the doc said 92.72 where bench printed 93.19).

  bench_doc.py --uavplan BIN --root DIR --write   regenerates the doc
  bench_doc.py --uavplan BIN --root DIR           re-runs bench and checks it

The check compares every figure that does not depend on the machine: the
swarms' rows (costs, length ratio, feasible, flyable, convergence,
evaluations) and the energy table, exactly as printed. The sampling planners
run for a wall-clock budget and every wall time is the machine's: their
rows are checked to be there, their figures not."""
import argparse, os, re, subprocess, sys, tempfile

FOOTER = ("\n(Produced by `scripts/bench-orchard`: `uavplan bench examples/orchard.yaml`, then this file is its "
          "table.md. `docs.bench-orchard` re-runs it and fails when a figure that does not depend on the machine "
          "differs. Wall times, and with them the sampling planners' budget and results, are the machine's.)\n")
TIMED = ("RRT*", "informed RRT*", "BIT*")


def run_bench(uavplan, root):
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([uavplan, "bench", os.path.join(root, "examples", "orchard.yaml"), "--out", out], check=True,
                       stdout=subprocess.DEVNULL, cwd=out)
        return open(os.path.join(out, "table.md")).read()


def rows(text):
    """The table rows by their first two cells (algorithm, options), each a list of cells."""
    out = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and len(cells) > 2 and not set(cells[0]) <= {"-"}:
            out[(cells[0], cells[1])] = cells
    return out


def comparable(key, cells, header):
    """The cells that do not depend on the machine."""
    if key[0] in TIMED:
        return []
    return [c for c, h in zip(cells, header) if "wall time" not in h]


def check(doc, fresh):
    problems = []
    doc_rows, new_rows = rows(doc), rows(fresh)
    header = next(cells for key, cells in new_rows.items() if key[0] == "Algorithm")
    for key, cells in new_rows.items():
        if key not in doc_rows:
            problems.append(f"row {key} is not in the doc")
            continue
        head = header if len(cells) == len(header) else cells  # the energy table has its own header row
        if comparable(key, cells, head) != comparable(key, doc_rows[key], head):
            problems.append(f"row {key}: doc {doc_rows[key]} but bench prints {cells}")
    problems += [f"row {key} is in the doc but bench prints none" for key in doc_rows if key not in new_rows]
    return problems


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--uavplan", required=True)
    p.add_argument("--root", required=True)
    p.add_argument("--write", action="store_true")
    a = p.parse_args()
    a.uavplan, a.root = os.path.abspath(a.uavplan), os.path.abspath(a.root)
    doc_path = os.path.join(a.root, "docs", "bench-orchard.md")
    fresh = run_bench(a.uavplan, a.root)
    if a.write:
        with open(doc_path + ".tmp", "w") as f:
            f.write(fresh.rstrip("\n") + "\n" + FOOTER)
        os.replace(doc_path + ".tmp", doc_path)
        print(f"wrote {doc_path}")
        return 0
    problems = check(open(doc_path).read(), fresh)
    for line in problems:
        print(line)
    if problems:
        print("docs/bench-orchard.md is stale: run scripts/bench-orchard")
        return 1
    print(f"docs/bench-orchard.md: {len(rows(fresh))} rows as bench prints them")
    return 0


if __name__ == "__main__":
    sys.exit(main())
