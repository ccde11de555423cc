# pvpython script of the ParaView test (test_paraview.sh): opens a cspm run folder as a user would,
# checks its frames, arrays and walls, then views it with paraview_state.py and takes screenshots.
"""pvpython paraview_check.py RUN_DIR OUT_DIR WIDTH HEIGHT [STATE.pvsm]

1. particles.pvd: its time steps are the .pvd's and summary.json's frames, every frame has the
   summary's particle count and the documented point arrays, p and rho > 0.
2. walls.pvd (when the run has walls): the particles' time steps; each walls_NNNNN.vtu opened
   alone has its time (TimeValue), the cell and point arrays (name and treatments as strings),
   a cell of every wall of summary.json, each moving wall where its velocity and start time put
   it, and the bounds walls.pvd has at that time.
3. share/scripts/paraview_state.py run as in the GUI's Python shell (sys.argv set, exec), then
   screenshots for test_paraview.sh to compare: OUT_DIR/full.png (the last frame), with walls
   no_walls.png (the same, walls hidden), and no_particles_NNNNN.png (each frame, particles
   hidden: the reference that the script's screenshot of that frame must differ from).
4. With STATE.pvsm (saved by paraview_state.py from pvpython): a new session loads it, as
   `paraview --state=` does, and saves OUT_DIR/state.png of its last frame.
Prints one line per check; exit code 1 (and the reason) on the first that fails.
"""

import json
import math
import os
import sys
import xml.etree.ElementTree as ET

from paraview import servermanager
from paraview.simple import (Delete, FindSource, GetActiveView, GetAnimationScene, GetSources,
                             GetViews, LoadState, OpenDataFile, Render, ResetSession,
                             SaveScreenshot, XMLUnstructuredGridReader)

POINT_ARRAYS = {"velocity": 3, "rho": 1, "p": 1, "u": 1, "h": 1, "m": 1, "c": 1, "flags": 1}
STATE_SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "share",
                            "scripts", "paraview_state.py")


def fail(message):
    print(f"FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def ok(message):
    print(f"ok: {message}")


def frame_times(source):
    values = source.TimestepValues
    if values is None:
        return []
    return [float(t) for t in values] if hasattr(values, "__len__") else [float(values)]


def check_particles(run_dir, summary):
    pvd = os.path.join(run_dir, "particles.pvd")
    listed = sorted(float(d.get("timestep")) for d in ET.parse(pvd).getroot().iter("DataSet"))
    reader = OpenDataFile(pvd)
    if reader is None:
        fail(f"ParaView cannot open {pvd}")
    reader.UpdatePipelineInformation()
    times = frame_times(reader)
    if len(times) != len(listed) or any(abs(a - b) > 1e-12 for a, b in zip(times, listed)):
        fail(f"time steps {times}, the .pvd lists {listed}")
    if len(times) != summary["frames"] or abs(times[-1] - summary["t_final"]) > 1e-12:
        fail(f"time steps {times}: summary.json has {summary['frames']} frames to "
             f"t = {summary['t_final']}")
    for t in times:
        reader.UpdatePipeline(t)
        n = reader.GetDataInformation().GetNumberOfPoints()
        if n != summary["particles"]:
            fail(f"t = {t}: {n} points, summary.json has {summary['particles']} particles")
        for name, components in POINT_ARRAYS.items():
            array = reader.PointData.GetArray(name)
            if array is None:
                fail(f"t = {t}: no point array {name} (has {list(reader.PointData.keys())})")
            if array.GetNumberOfComponents() != components:
                fail(f"t = {t}: {name} has {array.GetNumberOfComponents()} components")
        for name in ("p", "rho"):
            lo, hi = reader.PointData.GetArray(name).GetRange()
            if not (lo > 0.0 and math.isfinite(hi)):
                fail(f"t = {t}: {name} range [{lo}, {hi}]")
    ok(f"particles.pvd: {len(times)} time steps {times}, {summary['particles']} points each, "
       f"arrays {sorted(POINT_ARRAYS)}")
    return times


def wall_frame(path, t, summary):
    """{wall_id: mean point} of the walls frame `path` opened alone, which must have time t (its
    TimeValue), the documented arrays and a cell of every wall of summary.json; and its
    bounds."""
    reader = XMLUnstructuredGridReader(FileName=[path])
    reader.UpdatePipelineInformation()
    name = os.path.basename(path)
    if frame_times(reader) != [t]:
        fail(f"{name} opened alone has time steps {frame_times(reader)}, walls.pvd says {t}")
    reader.UpdatePipeline(t)
    for array in ("wall_id", "name", "treatments"):
        if reader.CellData.GetArray(array) is None:
            fail(f"{name}: no cell array {array} (has {list(reader.CellData.keys())})")
    for array in ("normal", "velocity"):
        if reader.PointData.GetArray(array) is None:
            fail(f"{name}: no point array {array} (has {list(reader.PointData.keys())})")
    data = servermanager.Fetch(reader)
    bounds = reader.GetDataInformation().GetBounds()
    Delete(reader)
    ids, names = data.GetCellData().GetArray("wall_id"), data.GetCellData().GetAbstractArray("name")
    listed = [w.get("name") for w in summary.get("walls") or []]
    got = [names.GetValue(c) for c in range(data.GetNumberOfCells())]
    if got != listed:
        fail(f"{name}: walls {got}, summary.json lists {listed}")
    sums = {}
    for c in range(data.GetNumberOfCells()):
        cell_points = data.GetCell(c).GetPoints()
        for k in range(cell_points.GetNumberOfPoints()):
            p = cell_points.GetPoint(k)
            s = sums.setdefault(int(ids.GetTuple1(c)), [0.0, 0.0, 0.0, 0])
            s[0], s[1], s[2], s[3] = s[0] + p[0], s[1] + p[1], s[2] + p[2], s[3] + 1
    return {i: [s[0] / s[3], s[1] / s[3], s[2] / s[3]] for i, s in sums.items()}, bounds


def check_walls(run_dir, summary, times):
    pvd = os.path.join(run_dir, "walls.pvd")
    files = {float(d.get("timestep")): d.get("file")
             for d in ET.parse(pvd).getroot().iter("DataSet")}
    series = OpenDataFile(pvd)
    series.UpdatePipelineInformation()
    if frame_times(series) != times or sorted(files) != times:
        fail(f"walls.pvd: time steps {frame_times(series)}, lists {sorted(files)}, the particles "
             f"{times}")
    at = {}
    for t in times:
        at[t], bounds = wall_frame(os.path.join(run_dir, files[t]), t, summary)
        series.UpdatePipeline(t)
        got = series.GetDataInformation().GetBounds()
        if any(abs(a - b) > 1e-12 * (1 + abs(b)) for a, b in zip(got, bounds)):
            fail(f"walls.pvd at t = {t}: bounds {got}, {files[t]} has {bounds}")
    moving = 0
    for i, w in enumerate(summary.get("walls") or []):
        v, start = w.get("velocity") or [], w.get("start_time")
        if start is None or not any(c != 0.0 for c in v):
            continue
        moving += 1
        for t in times:  # it moves at v from its start time
            shift = max(0.0, t - start) - max(0.0, times[0] - start)
            for d, vd in enumerate(v):
                expected = at[times[0]][i][d] + vd * shift
                if abs(at[t][i][d] - expected) > 1e-9 + 1e-6 * abs(vd * shift):
                    fail(f"walls.pvd: wall {w.get('name', i)} at t = {t} is at "
                         f"{at[t][i][:len(v)]}, expected {expected} on axis {d}")
    ok(f"walls.pvd: walls {sorted(at[times[0]])} at all {len(times)} time steps, each frame "
       f"alone at its time, {moving} moving as summary.json says")


def view_with_state_script(run_dir, out_dir, size):
    """paraview_state.py as pasted in the GUI's Python shell, then screenshots: at the last
    frame with everything (full.png) and without the walls (no_walls.png), and at every frame
    without the particles (no_particles_NNNNN.png, the same time label and walls)."""
    sys.argv = ["paraview_state.py", run_dir, "--no-state", "--size", str(size[0]),
                str(size[1])]
    with open(STATE_SCRIPT, encoding="utf-8") as f:
        code = compile(f.read(), STATE_SCRIPT, "exec")
    exec(code, {"__name__": "__main__", "__file__": STATE_SCRIPT})  # noqa: S102 - the GUI way
    view = GetActiveView()
    scene = GetAnimationScene()
    particles, annotation = FindSource("particles"), FindSource("time")
    if view is None or particles is None or annotation is None:
        fail("paraview_state.py made no view, no 'particles' or no 'time' source")
    times = frame_times(particles)
    reps = {name: servermanager.GetRepresentation(proxy, view)
            for (name, _), proxy in GetSources().items()}
    walls = [r for name, r in reps.items()
             if r is not None and r.Visibility and name not in ("particles", "time")]

    def shot(name):
        Render(view)
        SaveScreenshot(os.path.join(out_dir, name), view, ImageResolution=list(size))

    scene.AnimationTime = times[-1]
    shot("full.png")
    if walls:
        for r in walls:
            r.Visibility = 0
        shot("no_walls.png")
        for r in walls:
            r.Visibility = 1
    reps["particles"].Visibility = 0
    for k, t in enumerate(times):
        scene.AnimationTime = t
        shot(f"no_particles_{k:05d}.png")
    ok(f"paraview_state.py (GUI way): {len(walls)} wall displays; screenshots in {out_dir}")


def screenshot_of_state(state, out, size):
    """A new session, the state file loaded (as `paraview --state=` does), a screenshot of its
    last frame."""
    ResetSession()
    LoadState(state)
    views = GetViews()
    if len(views) != 1:
        fail(f"{state}: {len(views)} views, expected 1")
    # loading renames the reader after its file (particles.pvd)
    particles = next((proxy for (name, _), proxy in GetSources().items()
                      if name.startswith("particles")), None)
    if particles is None:
        fail(f"{state}: no 'particles' source (has {sorted(n for n, _ in GetSources())})")
    GetAnimationScene().AnimationTime = frame_times(particles)[-1]
    Render(views[0])
    SaveScreenshot(out, views[0], ImageResolution=list(size))
    ok(f"{state} loaded: {len(GetSources())} sources; screenshot {out}")


def main():
    argv = list(sys.argv)  # view_with_state_script sets sys.argv
    if len(argv) not in (5, 6):
        fail("usage: pvpython paraview_check.py RUN_DIR OUT_DIR WIDTH HEIGHT [STATE.pvsm]")
    run_dir, out_dir = os.path.abspath(argv[1]), os.path.abspath(argv[2])
    size = [int(argv[3]), int(argv[4])]
    with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    os.makedirs(out_dir, exist_ok=True)
    times = check_particles(run_dir, summary)
    if os.path.isfile(os.path.join(run_dir, "walls.pvd")):
        check_walls(run_dir, summary, times)
    elif summary.get("walls"):
        fail("summary.json lists walls but there is no walls.pvd")
    view_with_state_script(run_dir, out_dir, size)
    if len(argv) == 6:
        screenshot_of_state(os.path.abspath(argv[5]), os.path.join(out_dir, "state.png"), size)


if __name__ == "__main__":
    main()
