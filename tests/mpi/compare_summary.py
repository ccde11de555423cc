# Compares the results in two summary.json files: everything but timings, the run's facts and the
# plugins' own counters (on several ranks, rank 0's), plus the walls' contact events among those
# counters (counted by the core on every rank). Exit 1 naming what differs.
# Usage: compare_summary.py REF GOT
import json
import sys

EVENTS = ("_impacts", "_positions_mirrored", "_particles_put_back_on_wall")


def results(path):
    j = json.load(open(path))
    events = {k: v for k, v in j.get("statistics", {}).items() if k.endswith(EVENTS)}
    for k in ("run", "threads", "wall_seconds", "phase_seconds", "statistics"):
        j.pop(k, None)
    return j, events


(a, ea), (b, eb) = results(sys.argv[1]), results(sys.argv[2])
bad = [k for k in a if a[k] != b.get(k)] + [k for k in ea if ea[k] != eb.get(k)]
for k in bad:
    print(f"  {sys.argv[2]}: {k}: {b.get(k, eb.get(k))}, expected {a.get(k, ea.get(k))}")
sys.exit(1 if bad else 0)
