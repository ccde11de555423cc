# Compares two final.csv files row by row in particle-id order: the largest relative difference
# of any value must be at most the tolerance (argv[3]). Exit 1 with the worst entry otherwise.
import csv
import sys


def rows(path):
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = next(r)
        body = [list(map(float, row)) for row in r]
    k = head.index("id")
    return head, sorted(body, key=lambda row: row[k])


a_head, a = rows(sys.argv[1])
b_head, b = rows(sys.argv[2])
tol = float(sys.argv[3])
if a_head != b_head or len(a) != len(b):
    sys.exit(f"FAIL: {sys.argv[2]}: columns or particle count differ ({len(b)} vs {len(a)})")
worst, where = 0.0, None
for ra, rb in zip(a, b):
    for name, x, y in zip(a_head, ra, rb):
        d = abs(x - y) / max(abs(x), abs(y), 1e-300) if x != y else 0.0
        if d > worst:
            worst, where = d, (name, ra[a_head.index("id")], x, y)
print(f"{sys.argv[2]}: {len(b)} particles, largest relative difference {worst:.3g}")
if worst > tol:
    sys.exit(f"FAIL: more than {tol:g}: {where}")
