#!/usr/bin/python3
"""Charts of a cspm study (study.csv from `cspm study`): error against wall time with the Pareto
front, error against particle count with the fitted order, p2/p1 against resolution, stability map.

Usage: plot_study.py STUDY_CSV [--out DIR] [--title T] [--kinds pareto convergence reflection
       stability] [--resolution AXIS] [--multiplier AXIS] [--scene AXIS]
       [--error COLUMN] [--reference FILE.csv]
A line (pareto, convergence, reflection) or a row (stability) is one value of every axis but
the resolution (or multiplier) axis. The convergence order is the least-squares slope of
log(error) against log(particles) (1D: order in the spacing; 2D: halved, since N ~ h^-2).
--reference adds other codes' results to the Pareto chart: a CSV with the columns name,
particles, seconds, error (one row per run; the rows of a name joined as a line, each point
labelled with its particle count). They are not part of the front, which is cspm's.
Writes DIR/pareto.png, convergence.png (+ convergence.csv), reflection.png, stability.png
(+ stability.csv: the largest stable multiplier of each row and over all scenes).
A chart with no data (no completed case with a positive value of the error column, say, when
that column is empty) is an error: the others are drawn, its old files removed, exit code 2.
Exit codes: 0 done, 2 bad arguments or CSV or a chart with no data, 77 matplotlib or numpy
missing.
"""
import argparse
import csv
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:  # the study goes on without charts
    print(f"plot_study.py: {e}", file=sys.stderr)
    sys.exit(77)


def fail(msg):
    print(f"plot_study.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


class NoData(Exception):
    """A chart with nothing to draw: reported after the other charts, exit code 2."""


# The files each chart writes: removed when it has no data, so that none of an earlier run stays.
OUTPUTS = {
    "pareto": ["pareto.png"],
    "convergence": ["convergence.png", "convergence.csv"],
    "reflection": ["reflection.png"],
    "stability": ["stability.png", "stability.csv"],
}


def no_data(kind, rows, column):
    """NoData for a chart that found no completed case with a positive value of `column`."""
    completed = [r for r in rows if r["status"] == "completed"]
    filled = [r for r in completed if (r.get(column) or "").strip()]
    why = (f"the column {column} is empty" if not filled
           else f"no value of {column} is a positive number")
    if not rows:
        why = "study.csv has no rows"
    elif not completed:
        why = "no case completed"
    return NoData(f"{kind}: no data to draw: {why} ({len(rows)} case(s), {len(completed)} "
                  f"completed, {len(filled)} with a value of {column})")


def read_reference(path):
    """Rows of a --reference CSV: [(name, particles, seconds, error)]; fails on a bad file."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            header = [h.strip() for h in reader.fieldnames or []]
            reader.fieldnames = header
            rows = list(reader)
    except OSError as e:
        fail(f"--reference: cannot read {path}: {e}")
    missing = [c for c in ("name", "particles", "seconds", "error") if c not in header]
    if missing:
        fail(f"--reference {path}: no column {', '.join(missing)} (the columns are name, "
             f"particles, seconds, error; the header is {','.join(header)})")
    out = []
    for line, r in enumerate(rows, start=2):
        name = (r["name"] or "").strip()
        values = [number(r[c]) for c in ("particles", "seconds", "error")]
        if not name or any(v is None or not v > 0 or not math.isfinite(v) for v in values):
            fail(f"--reference {path}:{line}: expected a name and positive numbers of particles, "
                 f"seconds and error, got {','.join((r[c] or '') for c in header)}")
        out.append((name, *values))
    if not out:
        fail(f"--reference {path}: no rows")
    return out


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def read(path):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            header = reader.fieldnames or []
            rows = list(reader)
    except OSError as e:
        fail(f"cannot read {path}: {e}")
    if "case" not in header or "status" not in header:
        fail(f"{path} is not a study.csv (no case/status columns)")
    axes = header[header.index("case") + 1 : header.index("status")]
    return axes, rows


def order_key(values):
    """The distinct values: numeric ones in numeric order, others in the order first seen."""
    values = list(dict.fromkeys(values))
    if all(number(v) is not None for v in values):
        return sorted(values, key=float)
    return values


def group(rows, axes, skip):
    others = [a for a in axes if a not in skip]
    lines = {}
    for r in rows:
        lines.setdefault(" ".join(r[a] for a in others) or "all", []).append(r)
    return lines


def fit_order(xs, ys, dimension):
    if len(xs) < 2:
        return None
    slope = np.polyfit(np.log(xs), np.log(ys), 1)[0]
    return -slope * dimension


def points(rows, xcol, ycol):
    pts = [(number(r[xcol]), number(r[ycol])) for r in rows if r["status"] == "completed"]
    return sorted((x, y) for x, y in pts if x and y and x > 0 and y > 0)


def pareto(args, axes, rows):
    fig, ax = plt.subplots(figsize=(8, 5.5))
    allpts = []
    for name, rs in group(rows, axes, {args.resolution}).items():
        pts = sorted(
            (number(r["particles"]), number(r["wall_seconds"]), number(r[args.error]))
            for r in rs
            if r["status"] == "completed" and number(r[args.error]) and number(r["wall_seconds"])
        )
        if not pts:
            continue
        ax.loglog([p[1] for p in pts], [p[2] for p in pts], "o-", label=name)
        allpts += [(p[1], p[2], name) for p in pts]
    if not allpts:
        plt.close(fig)
        raise no_data("pareto", rows, args.error)
    draw_reference(ax, args.reference_rows)
    front, best = [], math.inf
    for t, e, name in sorted(allpts):
        if e < best:
            front.append((t, e))
            best = e
    if front:
        ax.step([p[0] for p in front], [p[1] for p in front], "k--", where="post", lw=1)
        ax.plot([p[0] for p in front], [p[1] for p in front], "o", mfc="none", mec="k",
                ms=12, label="Pareto front")
    finish(fig, ax, args, "wall time per case [s] (one thread)", args.error,
           f"{args.title}: error against cost", "pareto.png")


def draw_reference(ax, reference):
    """Other codes' points (--reference): a dashed line of stars per name, each point labelled
    with its particle count."""
    by_name = {}
    for name, particles, seconds, error in reference:
        by_name.setdefault(name, []).append((seconds, error, particles))
    for name, pts in by_name.items():
        pts.sort()
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], "*--", ms=11, lw=1,
                  label=f"{name} (reference)")
        for seconds, error, particles in pts:
            ax.annotate(f"{name}, N={particles:g}", (seconds, error), textcoords="offset points",
                        xytext=(6, 4), fontsize=7)


def convergence(args, axes, rows):
    fig, ax = plt.subplots(figsize=(8, 5.5))
    table = []
    for name, rs in group(rows, axes, {args.resolution}).items():
        pts = points(rs, "particles", args.error)
        if not pts:
            continue
        dim = int(number(rs[0]["dimension"]) or 1)
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        q = fit_order(xs, ys, dim)
        label = name + (f" (order {q:.2f})" if q is not None else "")
        ax.loglog(xs, ys, "o-", label=label)
        table.append((name, "" if q is None else f"{q:.3f}", len(pts)))
    if not table:
        plt.close(fig)
        raise no_data("convergence", rows, args.error)
    finish(fig, ax, args, "particles", args.error,
           f"{args.title}: convergence (order fitted by least squares, log-log)", "convergence.png")
    with open(os.path.join(args.out, "convergence.csv"), "w") as f:
        f.write("line,order,points\n")
        for name, q, n in table:
            f.write(f"{name},{q},{n}\n")


def reflection(args, axes, rows):
    fig, ax = plt.subplots(figsize=(8, 5.5))
    exact = sorted({r["p2_p1_exact"] for r in rows if number(r["p2_p1_exact"])})
    drawn = False
    for name, rs in group(rows, axes, {args.resolution}).items():
        pts = points(rs, "particles", "p2_p1")
        if pts:
            ax.semilogx([p[0] for p in pts], [p[1] for p in pts], "o-", label=name)
            drawn = True
    if not drawn:
        plt.close(fig)
        raise no_data("reflection", rows, "p2_p1")
    for e in exact:
        ax.axhline(float(e), color="k", ls="--", lw=1, label=f"exact {float(e):.4f}")
    finish(fig, ax, args, "particles", "p2 / p1", f"{args.title}: reflected shock strength",
           "reflection.png")


def stability(args, axes, rows):
    mult = args.multiplier
    if mult not in axes:
        fail(f"--multiplier {mult}: not an axis of the study ({', '.join(axes)})")
    if not rows:
        raise no_data("stability", rows, "status")
    cols = order_key([r[mult] for r in rows])
    skip = {mult}
    lines = group(rows, axes, skip)
    names = list(lines)
    fig, ax = plt.subplots(figsize=(max(7.0, 2.2 + 1.25 * len(cols)), 1.4 + 0.42 * len(names)))
    colour = {"completed": 1.0, "unstable": 0.0}
    grid = np.full((len(names), len(cols)), 0.5)
    largest = []
    for i, name in enumerate(names):
        by = {r[mult]: r for r in lines[name]}
        ok = None
        for j, c in enumerate(cols):
            r = by.get(c)
            if r is None:
                grid[i, j] = np.nan
                continue
            grid[i, j] = colour.get(r["status"], 0.5)
            if r["unstable_check"]:
                text = f"t={float(r['unstable_time']):.3g}\n{r['unstable_check']}"
            else:
                text = "ok" if r["status"] == "completed" else r["status"]
            ax.text(j, i, text, ha="center", va="center", fontsize=7)
        for c in cols:  # the largest value below which every value is stable
            if by.get(c, {}).get("status") != "completed":
                break
            ok = c
        largest.append((name, lines[name][0], ok))
    cmap = matplotlib.colors.ListedColormap(["#e8a0a0", "#d8d8d8", "#a8d8a8"])
    ax.imshow(grid, cmap=cmap, vmin=0, vmax=1, aspect="auto")
    ax.set_xticks(range(len(cols)), [f"{mult} {c}" for c in cols], fontsize=8)
    ax.set_yticks(range(len(names)), names, fontsize=8)
    ax.set_title(f"{args.title}: stable (green) / unstable (red: when, which check) / failed (grey)",
                 fontsize=10)
    save(fig, args, "stability.png")
    with open(os.path.join(args.out, "stability.csv"), "w") as f:
        f.write(f"row,largest_stable_{mult}\n")
        for name, _, ok in largest:
            f.write(f"{name},{ok or ''}\n")
        if args.scene and args.scene in axes:
            rest = [a for a in axes if a not in (mult, args.scene)]
            over = {}
            for name, first, ok in largest:
                key = " ".join(first[a] for a in rest) or "all"
                val = float(ok) if ok is not None and number(ok) is not None else 0.0
                over[key] = min(over.get(key, math.inf), val)
            for key, val in over.items():
                f.write(f"{key} (every {args.scene}),{val:g}\n" if val > 0 else f"{key} (every {args.scene}),\n")


def finish(fig, ax, args, xlabel, ylabel, title, name):
    """Labels, grid and legend of a line chart, then saves it."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, args, name)


def save(fig, args, name):
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, name), dpi=110)
    plt.close(fig)
    print(f"wrote {os.path.join(args.out, name)}")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("csv")
    p.add_argument("--out")
    p.add_argument("--title", default="study")
    p.add_argument("--kinds", nargs="+", default=["pareto", "convergence"],
                   choices=["pareto", "convergence", "reflection", "stability"])
    p.add_argument("--resolution", default="particles")
    p.add_argument("--multiplier", default="cfl")
    p.add_argument("--scene")
    p.add_argument("--error", default="l1_rho")
    p.add_argument("--reference", metavar="FILE.csv",
                   help="other codes' points on the Pareto chart: columns name, particles, "
                        "seconds, error")
    args = p.parse_args()
    args.out = args.out or os.path.dirname(os.path.abspath(args.csv))
    axes, rows = read(args.csv)
    # Every argument is checked before any chart is drawn.
    args.reference_rows = []
    if args.reference:
        if "pareto" not in args.kinds:
            fail(f"--reference {args.reference}: drawn on the Pareto chart, but --kinds has no "
                 "pareto")
        args.reference_rows = read_reference(args.reference)
    for kind in args.kinds:
        if kind != "stability" and args.resolution not in axes:
            fail(f"--resolution {args.resolution}: not an axis of the study ({', '.join(axes)})")
        if rows and args.error not in rows[0]:
            fail(f"--error {args.error}: not a column of {args.csv}")
    os.makedirs(args.out, exist_ok=True)
    empty = []
    for kind in args.kinds:
        try:
            globals()[kind](args, axes, rows)
        except NoData as e:
            empty.append(str(e))
            for name in OUTPUTS[kind]:
                path = os.path.join(args.out, name)
                if os.path.exists(path):
                    os.remove(path)
    if args.reference_rows and "pareto" in args.kinds and not any(
            e.startswith("pareto:") for e in empty):
        print(f"pareto: {len(args.reference_rows)} reference point(s) from {args.reference}")
    for message in empty:
        print(f"plot_study.py: error: {message}", file=sys.stderr)
    if empty:
        sys.exit(2)


if __name__ == "__main__":
    main()
