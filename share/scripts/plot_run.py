#!/usr/bin/python3
# Plots a cspm run folder: per time and field a PNG (2D, and 3D as the slice 0 <= z < a spacing:
# particles coloured by the field, walls as black lines; 1D: the profile vs x, with the exact
# solution of exact.csv at t_final), or with --grid one PNG of fields x times too.
"""Plot the particles of a cspm run (the folder given to `cspm run -o`).

Usage:
  /usr/bin/python3 share/scripts/plot_run.py RUN_DIR [--times T ...] [--fields F ...]
                                             [--out DIR] [--grid]

Without --times the particles of RUN_DIR/final.csv (t_final of summary.json) are plotted;
with --times, for each time the frame of RUN_DIR/particles.pvd closest to it (read with the
vtk module; a warning names the frame when a time is not a frame's). Writes
OUT/<field>_t<time>.png (time = that of the plotted frame, %g) and, with --grid, OUT/grid.png
(rows = fields, columns = times, one colour scale per row). A 1D plot at t_final also draws the
exact solution of RUN_DIR/exact.csv (written by the exact_riemann postprocessor when its
comparison is valid) and the comparison window of summary.json. A 3D run is drawn in the plane
z = 0: the particles of the layer 0 <= z < their own spacing (m/rho)^(1/3) (the cubic lattice's
first layer, z = s/2), with the cross sections of the walls by that plane.
Exit codes: 0 done, 2 bad arguments or input (missing folder/file, time outside the run).
"""

import argparse
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

PROG = "plot_run.py"

# field -> (label for colour bars and axes, units, colour map)
FIELDS = {
    "p": ("pressure p", "Pa", "inferno"),
    "speed": ("speed |v|", "m/s", "viridis"),
    "rho": ("density \u03c1", "kg/m\u00b3", "cividis"),
    "u": ("internal energy u", "J/kg", "magma"),
}


class InputError(Exception):
    """A problem with the arguments or the run folder: reported, exit code 2."""


def fail(message):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(2)


def warn(message):
    print(f"{PROG}: warning: {message}", file=sys.stderr)


def time_tag(t):
    return format(t, ".6g")


# ----------------------------------------------------------------------------------------------
# Reading a run


def read_summary(run_dir):
    path = os.path.join(run_dir, "summary.json")
    if not os.path.isfile(path):
        return None
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        warn(f"cannot read {path}: {e}")
        return None


def import_vtk():
    try:
        from vtkmodules.util import numpy_support  # noqa: F401
        from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader  # noqa: F401
    except ImportError:
        try:
            import vtk  # noqa: F401
            from vtk.util import numpy_support  # noqa: F401
            vtkXMLUnstructuredGridReader = vtk.vtkXMLUnstructuredGridReader  # noqa: N806
        except ImportError as e:
            raise InputError(
                f"the vtk Python module is needed to read .vtu files ({e}); "
                "use /usr/bin/python3 (python3-vtk9), or omit --times to plot final.csv") from e
    return vtkXMLUnstructuredGridReader, numpy_support


def read_vtu(path):
    """The unstructured grid of a .vtu file, or InputError."""
    if not os.path.isfile(path):
        raise InputError(f"missing file {path}")
    reader_class, _ = import_vtk()
    reader = reader_class()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    if reader.GetErrorCode() != 0 or grid is None:
        raise InputError(f"cannot read {path} (not a VTK XML unstructured grid?)")
    return grid


def read_pvd(run_dir, name="particles.pvd"):
    """[(time, path)] of the frames in RUN_DIR/NAME, sorted by time."""
    path = os.path.join(run_dir, name)
    if not os.path.isfile(path):
        raise InputError(f"missing file {path} (was the run made with output.frames = false?)")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise InputError(f"cannot parse {path}: {e}") from e
    frames = []
    for ds in root.iter("DataSet"):
        try:
            frames.append((float(ds.get("timestep")), os.path.join(run_dir, ds.get("file"))))
        except (TypeError, ValueError) as e:
            raise InputError(f"{path}: bad DataSet entry {ds.attrib}") from e
    if not frames:
        raise InputError(f"{path} lists no frames")
    frames.sort(key=lambda f: f[0])
    return frames


def frame_from_vtu(path, time, dim):
    """Particle arrays of one frame: dict with x (N x dim), v (N x dim), rho, p, u, h, m."""
    grid = read_vtu(path)
    _, ns = import_vtk()
    n = grid.GetNumberOfPoints()
    pts = grid.GetPoints()
    x = ns.vtk_to_numpy(pts.GetData()).reshape(n, 3) if pts is not None and n else np.zeros((0, 3))
    pd = grid.GetPointData()
    data = {"x": np.asarray(x[:, :dim], dtype=float), "t": time, "source": path}
    arrays = {}
    for name in ("velocity", "rho", "p", "u", "h", "m"):
        a = pd.GetArray(name)
        if a is None:
            raise InputError(f"{path}: no point data array '{name}'")
        arrays[name] = np.asarray(ns.vtk_to_numpy(a), dtype=float)
    data["v"] = arrays.pop("velocity").reshape(n, 3)[:, :dim]
    data.update(arrays)
    return data


def frame_from_csv(run_dir, dim_hint):
    """Particle arrays of RUN_DIR/final.csv and the run's dimension."""
    path = os.path.join(run_dir, "final.csv")
    if not os.path.isfile(path):
        raise InputError(f"missing file {path}")
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    try:
        table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except ValueError as e:
        raise InputError(f"cannot read {path}: {e}") from e
    col = {name: i for i, name in enumerate(header)}
    pos = [c for c in ("x", "y", "z") if c in col]
    vel = [c for c in ("vx", "vy", "vz") if c in col]
    missing = [c for c in ("x", "vx", "rho", "p", "u", "h", "m") if c not in col]
    if missing or len(pos) != len(vel):
        raise InputError(f"{path}: unexpected header {','.join(header)}")
    dim = len(pos)
    if dim_hint and dim_hint != dim:
        warn(f"final.csv has {dim} coordinates but summary.json says dimension {dim_hint}")
    data = {
        "x": table[:, [col[c] for c in pos]],
        "v": table[:, [col[c] for c in vel]],
        "source": path,
    }
    for name in ("rho", "p", "u", "h", "m"):
        data[name] = table[:, col[name]]
    return data, dim


def read_exact(run_dir, summary):
    """The exact solution of RUN_DIR/exact.csv (x, rho, v, p, u at t_final, from the
    exact_riemann postprocessor) with its time and the comparison window, or None. Only when
    summary.json vouches for it: an exact.csv without a valid exact_riemann comparison is an
    earlier run's (frames are removed at a run's start; exact.csv is only ever overwritten)."""
    path = os.path.join(run_dir, "exact.csv")
    if not os.path.isfile(path):
        return None
    comparison = (summary or {}).get("exact_riemann") or {}
    t_final = (summary or {}).get("t_final")
    if not comparison.get("valid") or t_final is None:
        warn(f"{path} not drawn: summary.json has no valid exact_riemann comparison "
             "(the file of an earlier run in this folder?)")
        return None
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    if header != ["x", "rho", "v", "p", "u"]:
        raise InputError(f"{path}: unexpected header {','.join(header)} (expected x,rho,v,p,u)")
    try:
        table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except ValueError as e:
        raise InputError(f"cannot read {path}: {e}") from e
    if table.shape[0] < 2 or table.shape[1] != 5:
        raise InputError(f"{path}: expected rows of 5 values (x,rho,v,p,u)")
    exact = {name: table[:, k] for k, name in enumerate(header)}
    exact["v"] = exact["v"].reshape(-1, 1)  # as a frame's velocities (N x dim)
    exact["t"] = float(t_final)
    exact["window"] = comparison.get("window")
    exact["source"] = path
    return exact


def same_time(a, b):
    return math.isfinite(a) and math.isfinite(b) and abs(a - b) <= 1e-9 + 1e-6 * abs(b)


def field_values(frame, field):
    if field == "speed":
        return frame["speed"] if "speed" in frame else np.linalg.norm(frame["v"], axis=1)
    return frame[field]


class Walls:
    """The walls of a run at any time: the outlines of the RUN_DIR/walls.pvd frame closest to
    it (walls_NNNNN.vtu, read when first asked for) and, for the walls listed in summary.json
    that frame has no cell of (or all of them without walls frames: a run with frames = false),
    infinite lines moved by the velocity and start time summary.json gives."""

    def __init__(self, run_dir, summary, need_vtk):
        self.need_vtk = need_vtk
        self.frames = []  # (time, path) of walls.pvd
        self.read = {}  # path -> (wall ids, [(points N x 3, velocity 3)]), one per wall cell
        self.lines = {}  # wall index -> (point 2, normal 2, velocity 2, start_time)
        if os.path.isfile(os.path.join(run_dir, "walls.pvd")):
            self.frames = read_pvd(run_dir, "walls.pvd")
        for i, w in enumerate((summary or {}).get("walls") or []):
            try:
                point = np.array(w["point"], dtype=float)
                normal = np.array(w["normal"], dtype=float)
                velocity = np.array(w.get("velocity") or np.zeros_like(point), dtype=float)
            except (KeyError, TypeError, ValueError):
                continue
            start = w.get("start_time")
            start = math.inf if start is None else float(start)
            if point.shape == (2,) and normal.shape == (2,) and np.linalg.norm(normal) > 0:
                self.lines[i] = (point, normal / np.linalg.norm(normal), velocity, start)

    def _frame(self, t):
        """(frame time, wall ids, cells) of the walls frame closest to t; None without one."""
        if not self.frames:
            return None
        best, path = (max(self.frames) if not math.isfinite(t)
                      else min(self.frames, key=lambda f: abs(f[0] - t)))
        if path not in self.read:
            try:
                self.read[path] = self._read(path)
            except InputError as e:
                if self.need_vtk:
                    raise
                warn(f"walls frames not read: {e}")
                self.frames = []
                return None
        return (best,) + self.read[path]

    @staticmethod
    def _read(path):
        grid = read_vtu(path)
        _, ns = import_vtk()
        n_cells = grid.GetNumberOfCells()
        if n_cells == 0:
            return set(), []
        pts = ns.vtk_to_numpy(grid.GetPoints().GetData()).reshape(-1, 3)
        cd, pd = grid.GetCellData(), grid.GetPointData()
        if cd.GetArray("wall_id") is None:
            raise InputError(f"{path}: no cell data 'wall_id'")
        ids = ns.vtk_to_numpy(cd.GetArray("wall_id"))
        vel = pd.GetArray("velocity")
        vel = ns.vtk_to_numpy(vel).reshape(-1, 3) if vel is not None else np.zeros_like(pts)
        cells = []
        for i in range(n_cells):
            cell = grid.GetCell(i)
            pid = [cell.GetPointId(k) for k in range(cell.GetNumberOfPoints())]
            cells.append((pts[pid], vel[pid[0]]))
        return set(int(k) for k in ids), cells

    def outlines(self, t):
        """Outlines (N x 3 point arrays) at time t: those of the closest walls frame, moved on
        by their velocity over the difference (final.csv of a stopped run)."""
        frame = self._frame(t)
        if frame is None:
            return []
        best, _, cells = frame
        dt = t - best if math.isfinite(t) else 0.0
        return [p + v * dt for p, v in cells]

    def infinite_lines(self, t):
        """(point, tangent) of the walls drawn as infinite lines, at time t."""
        frame = self._frame(t)
        drawn = frame[1] if frame is not None else set()
        out = []
        for i, (q, n, v, start) in self.lines.items():
            if i in drawn:
                continue
            moved = t - start if math.isfinite(t) and t > start else 0.0
            out.append((q + v * moved, np.array([-n[1], n[0]])))
        return out


def slice_frame(frame):
    """A 3D frame as a 2D one: the particles with 0 <= z < their spacing (m/rho)^(1/3), x and y
    only (the speed keeps all three velocity components)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        spacing = np.cbrt(frame["m"] / frame["rho"])
    z = frame["x"][:, 2]
    keep = (z >= 0) & (z < spacing)
    if not keep.any():
        raise InputError(f"{frame['source']}: no particle in the slice 0 <= z < spacing")
    out = {k: (v[keep] if isinstance(v, np.ndarray) else v) for k, v in frame.items()}
    out["speed"] = np.linalg.norm(frame["v"][keep], axis=1)
    out["spacing"] = spacing[keep]
    out["x"] = out["x"][:, :2]
    out["v"] = out["v"][:, :2]
    return out


def plane_section(polygon, z0=0.0):
    """The segment (2 x 3) where the plane z = z0 cuts a closed polygon (N x 3), or None (it
    misses it, or the polygon lies in it)."""
    pts = []
    n = len(polygon)
    for k in range(n):
        a, b = polygon[k], polygon[(k + 1) % n]
        da, db = a[2] - z0, b[2] - z0
        if da == 0 and db == 0:
            continue  # an edge in the plane: its ends are found by the neighbouring edges
        if da == 0:
            pts.append(a)
        elif da * db < 0:
            pts.append(a + (b - a) * (da / (da - db)))
    unique = []
    for p in pts:
        if all(np.linalg.norm(p - q) > 1e-12 for q in unique):
            unique.append(p)
    return np.array(unique[:2]) if len(unique) >= 2 else None


class SlicedWalls:
    """The walls of a 3D run cut by the plane z = 0: segments, as a 2D run's walls."""

    def __init__(self, walls):
        self.walls = walls

    def outlines(self, t):
        cuts = (plane_section(p) for p in self.walls.outlines(t) if len(p) > 2)
        return [c for c in cuts if c is not None]

    def infinite_lines(self, t):
        return []  # the walls frames clip every infinite 3D wall to the particles' box


# ----------------------------------------------------------------------------------------------
# Drawing


def clip_line(q, tangent, lo, hi):
    """The segment of the line q + s tangent inside the box [lo, hi] (2D), or None."""
    s0, s1 = -math.inf, math.inf
    for d in range(2):
        if tangent[d] == 0.0:
            if not lo[d] <= q[d] <= hi[d]:
                return None
            continue
        a, b = (lo[d] - q[d]) / tangent[d], (hi[d] - q[d]) / tangent[d]
        s0, s1 = max(s0, min(a, b)), min(s1, max(a, b))
    return (q + s0 * tangent, q + s1 * tangent) if s0 < s1 else None


def colour_limits(values):
    """(vmin, vmax, extend) of the colour scale: the full range, unless a few outliers (an
    unstable run) would squash it: then the 0.1-99.9 % range, the colour bar saying so."""
    v = values[np.isfinite(values)]
    if v.size == 0:
        return 0.0, 1.0, "neither"
    lo, hi = float(v.min()), float(v.max())
    if v.size >= 100:
        plo, phi = (float(x) for x in np.percentile(v, [0.1, 99.9]))
        full = hi - lo
        if full > 0 and (phi - plo) < 0.5 * full:
            ext = {(True, True): "both", (True, False): "min", (False, True): "max"}.get(
                (plo > lo, phi < hi), "neither")
            return plo, phi, ext
    return lo, hi, "neither"


def colour_label(field, values, vmin, vmax, extend):
    label, units, _ = FIELDS[field]
    text = f"{label} [{units}]"
    v = values[np.isfinite(values)]
    if extend != "neither" and v.size:
        text += f"\n(scale clipped; range {v.min():.3g} to {v.max():.3g})"
    return text


def setup_2d(ax, frame, walls):
    """Limits (particles, finite walls, infinite walls next to them), equal aspect and the walls
    (black lines) of a 2D axes; the particles come later (draw_particles), once the layout is
    final."""
    x, t = frame["x"], frame["t"]
    outlines = walls.outlines(t)
    xs = np.concatenate([x[:, 0]] + [p[:, 0] for p in outlines])
    ys = np.concatenate([x[:, 1]] + [p[:, 1] for p in outlines])
    finite = np.isfinite(xs) & np.isfinite(ys)
    if not finite.any():
        raise InputError(f"{frame['source']}: no particle has a finite position")
    lo = np.array([xs[finite].min(), ys[finite].min()])
    hi = np.array([xs[finite].max(), ys[finite].max()])
    margin = 0.1 * max(hi[0] - lo[0], hi[1] - lo[1], 1e-12)
    lines = []
    for q, tangent in walls.infinite_lines(t):
        grow = margin * np.abs(np.array([tangent[1], tangent[0]]))  # along the wall's normal
        seg = clip_line(q, tangent, lo - grow, hi + grow)
        if seg is not None:
            lines.append((q, tangent))
            lo = np.minimum(lo, np.minimum(*seg))
            hi = np.maximum(hi, np.maximum(*seg))
    pad = 0.02 * max(hi[0] - lo[0], hi[1] - lo[1], 1e-12)
    lo, hi = lo - pad, hi + pad
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    segments = [p[:, :2] for p in outlines if len(p) == 2]
    segments += [np.vstack([p, p[:1]])[:, :2] for p in outlines if len(p) > 2]
    for q, tangent in lines:
        seg = clip_line(q, tangent, lo, hi)
        if seg is not None:
            segments.append(np.array(seg))
    if segments:
        from matplotlib.collections import LineCollection
        ax.add_collection(LineCollection(segments, colors="black", linewidths=2.0, zorder=3))
    for p in outlines:
        if len(p) == 1:
            ax.plot(p[0, 0], p[0, 1], "ks", zorder=3)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def draw_particles(ax, frame, field, norm):
    """The particles as discs of 1.5 times their own spacing sqrt(m/rho) (1.5 > sqrt 2: they
    cover a square lattice, and a stretched one), the highest values on top. Call once the
    figure's layout is final (after a canvas draw)."""
    fig = ax.figure
    bbox = ax.get_window_extent()
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    points_per_metre = min(bbox.width / (x1 - x0), bbox.height / (y1 - y0)) * 72.0 / fig.dpi
    with np.errstate(divide="ignore", invalid="ignore"):
        spacing = frame["spacing"] if "spacing" in frame else np.sqrt(frame["m"] / frame["rho"])
    spacing = np.where(np.isfinite(spacing) & (spacing > 0), spacing, frame["h"] / 1.3)
    areas = (1.5 * spacing * points_per_metre) ** 2
    values = field_values(frame, field)
    order = np.argsort(values)
    x = frame["x"]
    ax.scatter(x[order, 0], x[order, 1], c=values[order], s=areas[order], cmap=FIELDS[field][2],
               norm=norm, linewidths=0, zorder=2)


def colour_bar(fig, axes, field, values, shrink):
    """Colour bar of a field (before the particles are drawn) and its norm."""
    import matplotlib.cm
    import matplotlib.colors
    vmin, vmax, extend = colour_limits(values)
    if not vmax > vmin:
        vmin, vmax = vmin - 0.5 * max(abs(vmin), 1e-12), vmax + 0.5 * max(abs(vmax), 1e-12)
    norm = matplotlib.colors.Normalize(vmin=vmin, vmax=vmax)
    mappable = matplotlib.cm.ScalarMappable(norm=norm, cmap=FIELDS[field][2])
    fig.colorbar(mappable, ax=axes, shrink=shrink, extend=extend,
                 label=colour_label(field, values, vmin, vmax, extend))
    return norm


def plot_1d(ax, frame, field, walls, exact):
    """The particles' profile; with `exact` at the frame's time, the exact solution (red) and
    the comparison window (dotted) too."""
    x = frame["x"][:, 0]
    values = field_values(frame, field)
    order = np.argsort(x)
    ax.plot(x[order], values[order], "-", color="tab:blue", linewidth=1.2, marker=".",
            markersize=2.5, label="particles")
    if exact is not None and same_time(frame["t"], exact["t"]):
        ax.plot(exact["x"], field_values(exact, field), "-", color="tab:red", linewidth=1.0,
                label="exact", zorder=3)
        window = exact.get("window") or []
        for k, xw in enumerate(window[:2]):
            ax.axvline(float(xw), color="grey", linewidth=0.8, linestyle=":",
                       label="comparison window" if k == 0 else None)
        ax.legend(fontsize=8, loc="best")
    for p in walls.outlines(frame["t"]):
        for xw in p[:, 0]:
            ax.axvline(xw, color="black", linewidth=2.0)
    label, units, _ = FIELDS[field]
    ax.set_xlabel("x [m]")
    ax.set_ylabel(f"{label} [{units}]")
    ax.grid(True, alpha=0.3)


def title_of(field, t, run_name):
    return f"{FIELDS[field][0]} at t = {t:.4g} s \u2014 {run_name}"


def save_single(plt, frame, field, dim, walls, exact, run_name, out_dir):
    if dim == 2:
        fig, ax = plt.subplots(figsize=(8.0, 7.0), dpi=120)
        setup_2d(ax, frame, walls)
        norm = colour_bar(fig, ax, field, field_values(frame, field), 0.85)
        ax.set_title(title_of(field, frame["t"], run_name))
        fig.canvas.draw()  # the final layout: the marker sizes follow from it
        draw_particles(ax, frame, field, norm)
    else:
        fig, ax = plt.subplots(figsize=(9.0, 5.0), dpi=120)
        plot_1d(ax, frame, field, walls, exact)
        ax.set_title(title_of(field, frame["t"], run_name))
    path = os.path.join(out_dir, f"{field}_t{time_tag(frame['t'])}.png")
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)
    return path


def save_grid(plt, frames, fields, dim, walls, exact, run_name, out_dir):
    rows, cols = len(fields), len(frames)
    size = (4.6, 4.0) if dim == 2 else (5.0, 3.2)
    fig, axes = plt.subplots(rows, cols, figsize=(size[0] * cols + 1.0, size[1] * rows), dpi=110,
                             squeeze=False, constrained_layout=True)
    norms = {}
    for r, field in enumerate(fields):
        for c, frame in enumerate(frames):
            if dim == 2:
                setup_2d(axes[r, c], frame, walls)
            else:
                plot_1d(axes[r, c], frame, field, walls, exact)
            axes[r, c].set_title(f"{FIELDS[field][0]}, t = {frame['t']:.4g} s", fontsize=10)
        if dim == 2:  # one colour scale per row
            values = np.concatenate([field_values(f, field) for f in frames])
            norms[field] = colour_bar(fig, list(axes[r, :]), field, values, 0.9)
    fig.suptitle(run_name)
    if dim == 2:
        fig.canvas.draw()  # the final layout: the marker sizes follow from it
        for r, field in enumerate(fields):
            for c, frame in enumerate(frames):
                draw_particles(axes[r, c], frame, field, norms[field])
    path = os.path.join(out_dir, "grid.png")
    fig.savefig(path)
    plt.close(fig)
    return path


# ----------------------------------------------------------------------------------------------


def select_frames(frames, times):
    """For each requested time the (time, path) of the closest frame; InputError outside."""
    t_first, t_last = frames[0][0], frames[-1][0]
    tol = 1e-9 + 1e-6 * max(abs(t_first), abs(t_last))
    chosen = []
    for t in times:
        if not math.isfinite(t) or t < t_first - tol or t > t_last + tol:
            raise InputError(f"time {t:g} is outside the run's frames "
                             f"[{t_first:g}, {t_last:g}] (particles.pvd)")
        best = min(frames, key=lambda f: abs(f[0] - t))
        if abs(best[0] - t) > tol:
            warn(f"t = {t:g} is not a frame's time: plotted the closest frame, t = {best[0]:g} "
                 f"({os.path.basename(best[1])})")
        if any(best[1] == c[1] for c in chosen):
            warn(f"t = {t:g} gives the same frame as an earlier time: plotted once")
            continue
        chosen.append(best)
    return chosen


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog=PROG, description="Plot the particles of a cspm run folder (PNG files).")
    parser.add_argument("run_dir", metavar="RUN_DIR", help="folder written by `cspm run -o`")
    parser.add_argument("--times", type=float, nargs="+", metavar="T",
                        help="frame times to plot (closest frame of particles.pvd); "
                             "default: final.csv")
    parser.add_argument("--fields", nargs="+", default=["p", "speed"], choices=sorted(FIELDS),
                        help="fields to plot (default: p speed)")
    parser.add_argument("--out", metavar="DIR", help="output folder (default: RUN_DIR)")
    parser.add_argument("--grid", action="store_true",
                        help="also write OUT/grid.png: rows = fields, columns = times")
    args = parser.parse_args(argv)

    run_dir = args.run_dir
    if not os.path.isdir(run_dir):
        fail(f"no run folder {run_dir}")
    run_name = os.path.basename(os.path.normpath(os.path.abspath(run_dir)))
    fields = list(dict.fromkeys(args.fields))
    try:
        summary = read_summary(run_dir)
        dim = int(summary["dimension"]) if summary and "dimension" in summary else 0
        if summary and summary.get("status") not in (None, "completed"):
            warn(f"the run's status is '{summary.get('status')}'"
                 + (f": {summary['message']}" if summary.get("message") else ""))

        frames = []
        if args.times:
            available = read_pvd(run_dir)
            if dim == 0:  # no summary: the header of final.csv tells
                if not os.path.isfile(os.path.join(run_dir, "final.csv")):
                    raise InputError(f"{run_dir} has no summary.json or final.csv: "
                                     "cannot tell the run's dimension")
                _, dim = frame_from_csv(run_dir, 0)
            if dim not in (1, 2, 3):
                raise InputError(f"the run's dimension is {dim}: 1, 2 or 3 expected")
            for t, path in select_frames(available, args.times):
                frames.append(frame_from_vtu(path, t, dim))
        else:
            frame, dim = frame_from_csv(run_dir, dim)
            t_final = summary.get("t_final") if summary else None
            if t_final is None:
                warn("no t_final in summary.json: final.csv labelled t = nan")
                t_final = float("nan")
            frame["t"] = float(t_final)
            frames.append(frame)
        if dim not in (1, 2, 3):
            raise InputError(f"the run's dimension is {dim}: 1, 2 or 3 expected")
        walls = Walls(run_dir, summary, need_vtk=bool(args.times))
        if dim == 3:  # drawn as the slice z = 0
            frames = [slice_frame(f) for f in frames]
            walls = SlicedWalls(walls)
            run_name += " (slice z = 0)"
            dim = 2
        exact = read_exact(run_dir, summary) if dim == 1 else None
        if exact is not None:
            drawn = sum(same_time(f["t"], exact["t"]) for f in frames)
            print(f"{PROG}: exact solution from {exact['source']} (t = {exact['t']:g}): "
                  + ("drawn" if drawn else "no plotted time is t_final, not drawn"))

        out_dir = args.out or run_dir
        try:
            os.makedirs(out_dir, exist_ok=True)
        except OSError as e:
            raise InputError(f"cannot create output folder {out_dir}: {e}") from e

        for frame in frames:
            if frame["x"].shape[0] == 0:
                raise InputError(f"{frame['source']} has no particles")
        import matplotlib  # here: the checks above answer without its start-up time
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        for frame in frames:
            for field in fields:
                print(save_single(plt, frame, field, dim, walls, exact, run_name, out_dir))
        if args.grid:
            print(save_grid(plt, frames, fields, dim, walls, exact, run_name, out_dir))
    except InputError as e:
        fail(str(e))
    return 0


if __name__ == "__main__":
    sys.exit(main())
