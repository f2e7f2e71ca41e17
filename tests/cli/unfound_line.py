"""The stderr line `plan --compare` says for the OMPL sides of a comparison.json that found no path
(planning::unfound_note): the world sides first, then those with the margin. Prints it, or nothing."""
import json
import sys

NAMES = {"rrtstar": "RRT*", "informed-rrtstar": "informed RRT*", "bitstar": "BIT*"}


def listed(items):
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


c = json.load(open(sys.argv[1]))
none = [NAMES[b["algorithm"]] for b in c["baselines"] if not b["world"]["found"]]
none += [NAMES[b["algorithm"]] + " with the margin" for b in c["baselines"] if b["with_margin"] and not b["with_margin"]["found"]]
if none:
    print(f"uavplan: comparison: {listed(none)} found no path in {'its' if len(none) == 1 else 'their'} "
          f"{c['budget_s']:.3f} s budget (seed {c['seed']}); the plan stands")
