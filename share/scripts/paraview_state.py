# ParaView view of a cspm run: particles.pvd as Point Gaussian discs coloured by a field (p by
# default) with a colour bar, walls.pvd as black lines moving with the time, 2D camera; screenshots.
"""ParaView (paraview.simple) script for a cspm run folder.

  pvpython share/scripts/paraview_state.py RUN_DIR [--field p] [--screenshots [DIR]]
                                                   [--size 1600 1200] [--state FILE.pvsm]

From pvpython it builds the pipeline and, unless --no-state, saves a state file
(default RUN_DIR/cspm_view.pvsm: open it with `paraview --state=RUN_DIR/cspm_view.pvsm`);
--screenshots writes DIR/<field>_NNNNN.png (default DIR = RUN_DIR/screenshots), one per frame.
In the ParaView GUI: View > Python Shell > Run Script (the run folder is then $CSPM_RUN_DIR, or
the current folder), or paste `exec(open('.../paraview_state.py').read())` after setting
sys.argv = ['paraview_state.py', 'RUN_DIR'].

The particles: discs of radius 0.55 h (h as is: no scale function), at least 3 pixels across in
a picture of --size. The walls: walls.pvd, a time series like particles.pvd (walls_NNNNN.vtu:
every wall at that frame's time, infinite ones clipped to the particles' box), so they move with
the time slider. Every wall is a black line (a dot in 1D) on a white halo, in front of the
particles.
"""

import argparse
import json
import math
import os
import sys

from paraview import servermanager
from paraview.simple import (
    AnnotateTimeFilter, ColorBy, GetActiveViewOrCreate, GetAnimationScene, GetColorTransferFunction,
    GetScalarBar, OpenDataFile, PassArrays, Render, RenameSource, ResetCamera, SaveScreenshot,
    SaveState, SetActiveSource, SetActiveView, Show)

FIELDS = {  # name -> (association, array, component or None, colour bar title)
    "p": ("POINTS", "p", None, "p [Pa]"),
    "rho": ("POINTS", "rho", None, "rho [kg/m^3]"),
    "u": ("POINTS", "u", None, "u [J/kg]"),
    "c": ("POINTS", "c", None, "c [m/s]"),
    "h": ("POINTS", "h", None, "h [m]"),
    "speed": ("POINTS", "velocity", "Magnitude", "|v| [m/s]"),
    "vx": ("POINTS", "velocity", "X", "vx [m/s]"),
    "vy": ("POINTS", "velocity", "Y", "vy [m/s]"),
}
MIN_DISC_PIXELS = 3.0  # the smallest particle disc's diameter in a screenshot [pixels]


def fail(message):
    print(f"paraview_state.py: error: {message}", file=sys.stderr)
    sys.exit(2)


def set_property(proxy, name, value):
    """Sets a property that not every ParaView version has; False if this one has not."""
    try:
        setattr(proxy, name, value)
        return True
    except (AttributeError, ValueError, TypeError):
        return False


def parse_args():
    argv = list(getattr(sys, "argv", None) or [""])
    gui = len(argv) <= 1  # Python shell of the GUI: no arguments
    parser = argparse.ArgumentParser(prog="paraview_state.py",
                                     description="ParaView view of a cspm run folder.")
    parser.add_argument("run_dir", metavar="RUN_DIR", nargs="?",
                        default=os.environ.get("CSPM_RUN_DIR", os.getcwd()),
                        help="folder written by `cspm run -o` (default: $CSPM_RUN_DIR or .)")
    parser.add_argument("--field", default="p", choices=sorted(FIELDS),
                        help="colour the particles by this field (default p)")
    parser.add_argument("--screenshots", nargs="?", const="", metavar="DIR",
                        help="save a PNG per frame (default DIR: RUN_DIR/screenshots)")
    parser.add_argument("--size", type=int, nargs=2, default=[1600, 1200], metavar=("W", "H"),
                        help="screenshot size in pixels (default 1600 1200)")
    parser.add_argument("--state", metavar="FILE", help="state file to save "
                        "(default RUN_DIR/cspm_view.pvsm when run from pvpython)")
    parser.add_argument("--no-state", action="store_true", help="do not save a state file")
    args = parser.parse_args(argv[1:])
    args.gui = gui
    return args


def read_summary(run_dir):
    path = os.path.join(run_dir, "summary.json")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def solid_colour(display, rgb):
    """One colour for a display, no colour map. Not ColorBy(display, None): in ParaView 5.11 that
    raises "invalid association string 'NONE'" on a display that is not coloured by an array."""
    display.ColorArrayName = ["POINTS", ""]
    display.AmbientColor = list(rgb)
    display.DiffuseColor = list(rgb)


def show_wall(source, name, view, dim, lift):
    """Shows a wall (a source of lines; of points in 1D) as a black line over a wider white one,
    unshaded and lifted towards the camera: it stands out on any colour of the discs (black on
    the low end of Inferno too) and is never hidden by the discs, which lie at z = 0. The lift
    exceeds the depth of the 1D dots (drawn as spheres), or the halo's would cover the core."""
    halo = PassArrays(Input=source)
    RenameSource(f"{name} (halo)", halo)
    for src, colour, width, lift_by in ((halo, [1.0, 1.0, 1.0], 7.0, lift),
                                        (source, [0.0, 0.0, 0.0], 3.0, 2.0 * lift)):
        display = Show(src, view)
        display.SetRepresentationType("Points" if dim == 1 else "Wireframe")
        solid_colour(display, colour)
        display.LineWidth = width
        display.PointSize = 4.0 * width
        set_property(display, "RenderPointsAsSpheres", 1)
        display.Ambient, display.Diffuse = 1.0, 0.0  # flat: AmbientColor as is
        display.Position = [0.0, 0.0, lift_by]


def array_range(source, name, times):
    """(min, max) of point array `name` over the given frame times, or None without it."""
    lo, hi = math.inf, -math.inf
    for t in times:
        source.UpdatePipeline(t)
        array = source.PointData.GetArray(name)
        if array is None:
            return None
        a, b = array.GetRange()
        lo, hi = min(lo, a), max(hi, b)
    return lo, hi


def disc_factor(particles, times, pixels):
    """GaussianRadius for Point Gaussian discs of radius factor x h, or None when h is missing
    or not positive.

    0.55 h: neighbours touch (h ~ 1.3 spacings in the 2D decks), as in plot_run.py; more where
    the smallest disc would be under MIN_DISC_PIXELS across at `pixels` (the picture's shorter
    side), or a fine tube's discs would be sub-pixel. The radius is taken as is (no scale
    function): through ParaView's default scale function, which maps h's range onto [0, 1], a
    constant h (the 2D wall decks) gives radius 0 and nothing is drawn."""
    b = particles.GetDataInformation().GetBounds()
    diag = math.sqrt(sum((b[2 * d + 1] - b[2 * d]) ** 2 for d in range(3))) or 1.0
    # ResetCamera fits the bounding sphere: the shorter side spans about its diameter
    # a 1D run is a single row of discs: twice as wide, or a fine tube is a hairline
    row = b[3] - b[2] == 0 and b[5] - b[4] == 0
    min_radius = 0.5 * MIN_DISC_PIXELS * (2 if row else 1) * diag / max(pixels, 1)
    h = array_range(particles, "h", [times[0], times[-1]])
    particles.UpdatePipeline(times[0])
    if h is None or not (h[0] > 0.0 and math.isfinite(h[1])):
        return None
    return max(0.55, min_radius / h[0])


def frame_times(reader):
    """The frame times of a reader (TimestepValues is a float for a single frame)."""
    values = reader.TimestepValues
    if values is None:
        return [0.0]
    if not hasattr(values, "__len__"):
        return [float(values)]
    return [float(t) for t in values] or [0.0]


def main():
    args = parse_args()
    run_dir = os.path.abspath(args.run_dir)
    pvd = os.path.join(run_dir, "particles.pvd")
    walls_pvd = os.path.join(run_dir, "walls.pvd")
    if not os.path.isdir(run_dir):
        fail(f"no run folder {run_dir}")
    if not os.path.isfile(pvd):
        fail(f"missing file {pvd}")
    summary = read_summary(run_dir)
    dim = int(summary.get("dimension", 2))
    association, array, component, title = FIELDS[args.field]

    view = GetActiveViewOrCreate("RenderView")
    SetActiveView(view)
    set_property(view, "UseColorPaletteForBackground", 0)  # ParaView >= 5.10
    view.Background = [1.0, 1.0, 1.0]
    view.OrientationAxesVisibility = 0

    # --- particles
    particles = OpenDataFile(pvd)
    RenameSource("particles", particles)
    particles.UpdatePipelineInformation()
    times = frame_times(particles)
    particles.UpdatePipeline(times[0])
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    set_property(scene, "PlayMode", "Snap To TimeSteps")

    pdisp = Show(particles, view)
    pdisp.SetRepresentationType("Point Gaussian")
    factor = disc_factor(particles, times, min(args.size))
    if factor is not None and set_property(pdisp, "ShaderPreset", "Plain circle"):
        set_property(pdisp, "UseScaleFunction", 0)
        set_property(pdisp, "ScaleByArray", 1)
        set_property(pdisp, "SetScaleArray", ["POINTS", "h"])
        set_property(pdisp, "GaussianRadius", factor)
    else:  # no Point Gaussian, or no usable h: plain points
        pdisp.SetRepresentationType("Points")
        set_property(pdisp, "PointSize", 3.0)
    if component is None:
        ColorBy(pdisp, (association, array))
    else:
        ColorBy(pdisp, (association, array, component))
    lut = GetColorTransferFunction(array)
    set_property(lut, "AutomaticRescaleRangeMode", "Never")  # one scale for the whole run
    try:
        pdisp.RescaleTransferFunctionToDataRangeOverTime()
    except AttributeError:
        pdisp.RescaleTransferFunctionToDataRange(False, True)
    try:
        lut.ApplyPreset("Inferno (matplotlib)" if args.field == "p" else "Viridis (matplotlib)",
                        True)
    except Exception:  # noqa: BLE001 - a missing preset keeps the default map
        pass
    pdisp.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title = title
    bar.ComponentTitle = ""
    set_property(bar, "TitleColor", [0.0, 0.0, 0.0])
    set_property(bar, "LabelColor", [0.0, 0.0, 0.0])

    # --- walls, a time series of their own: the scene's time picks their frame
    bounds = particles.GetDataInformation().GetBounds()
    lift = 0.05 * max(bounds[1] - bounds[0], bounds[3] - bounds[2], 1e-12)
    if os.path.isfile(walls_pvd):
        walls = OpenDataFile(walls_pvd)
        RenameSource("walls", walls)
        show_wall(walls, "walls", view, dim, lift)

    # --- time and run name
    annotation = AnnotateTimeFilter(Input=particles)
    RenameSource("time", annotation)
    major = servermanager.vtkSMProxyManager.GetVersionMajor()
    minor = servermanager.vtkSMProxyManager.GetVersionMinor()
    label = os.path.basename(run_dir)
    if (major, minor) >= (5, 10):
        annotation.Format = label + ": t = {time:.4g} s"
    else:
        annotation.Format = label + ": t = %.4g s"
    adisp = Show(annotation, view)
    set_property(adisp, "Color", [0.0, 0.0, 0.0])
    set_property(adisp, "FontSize", 14)
    # "Upper Center" since ParaView 5.11, "UpperCenter" before
    set_property(adisp, "WindowLocation", "Upper Center") or \
        set_property(adisp, "WindowLocation", "UpperCenter")

    # --- 2D camera
    view.InteractionMode = "2D"
    set_property(view, "CameraParallelProjection", 1)
    view.CameraPosition = [0.0, 0.0, 10.0]
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    ResetCamera(view)
    SetActiveSource(particles)
    Render(view)

    if args.screenshots is not None:
        out = args.screenshots or os.path.join(run_dir, "screenshots")
        os.makedirs(out, exist_ok=True)
        for k, t in enumerate(times):
            scene.AnimationTime = t
            Render(view)
            path = os.path.join(out, f"{args.field}_{k:05d}.png")
            SaveScreenshot(path, view, ImageResolution=list(args.size))
            print(f"{path} (t = {t:g})")
        scene.AnimationTime = times[0]

    if not args.no_state and (args.state or not args.gui):
        state = args.state or os.path.join(run_dir, "cspm_view.pvsm")
        SaveState(state)
        print(f"state: {state} (paraview --state={state})")


if __name__ == "__main__":
    main()
