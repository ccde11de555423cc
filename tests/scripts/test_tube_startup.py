# share/scripts/tube_startup.py on synthetic run folders: a fan placed from a chosen virtual
# centre (x0, t0) is fitted back to it, the exact solution itself has no error, and the exact
# particle paths conserve mass (their spacing is rho_0 / rho of the exact solution).
import csv
import json
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "share", "scripts"))
import tube_startup as ts  # noqa: E402

DECK = {"scene.edges": "-0.6 0 0.6", "scene.rho": "1 0.25", "scene.p": "1 0.1795",
        "scene.v": "0 0", "eos.gamma": "1.4"}
T = 0.2


def write_run(folder, xs, rhos, deck=DECK):
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump({"t_final": T, "deck_values": deck,
                   "exact_riemann": {"window": [-0.35, 0.35]}}, f)
    with open(os.path.join(folder, "final.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["x", "vx", "rho", "p", "u", "h", "m", "id"])
        for i, (x, r) in enumerate(zip(xs, rhos)):
            w.writerow([repr(x), 0, repr(r), 0, 0, 0, 0, i])


def check(cond, what):
    if not cond:
        print("FAILED: " + what)
        sys.exit(1)


def main():
    ex = ts.Riemann((1, 0, 1), (0.25, 0, 0.1795), 0.0, 1.4)
    # Toro's star state of Liu's tube (METHOD.md section 2: p* = 0.42935, u* = 0.67310).
    check(abs(ex.ps - 0.42935) < 1e-5 and abs(ex.us - 0.67310) < 1e-5, "star state")
    xs = [-0.35 + 0.7 * k / 400 for k in range(401)]
    with tempfile.TemporaryDirectory() as d:
        write_run(d, xs, [ex.rho(x, T) for x in xs])
        r = ts.analyse(d)
        check(r["l1"] == 0 and all(v == 0 for v in r["regions"]), "exact profile has no error")
        f = r["fan"]
        check(abs(f["x0"]) < 1e-12 and abs(f["t0"]) < 1e-12, f"exact fan centre {f}")
        # A fan from (x0, t0) = (0.01 m, -0.012 s): each level at x = x0 + S (T - t0). Levels
        # chosen by density, so the fit sees them as the script's fan particles.
        x0, t0 = 0.01, -0.012
        levels = [ex.r3 + (1 - ex.r3) * (0.05 + 0.9 * k / 60) for k in range(61)]
        fx = [x0 + ex.fan_speed(r) * (T - t0) for r in levels]
        write_run(d, fx, levels)
        f = ts.analyse(d)["fan"]
        check(abs(f["x0"] - x0) < 1e-12 and abs(f["t0"] - t0) < 1e-12 and f["residual"] < 1e-12,
              f"fitted centre {f}")
        check(f["shift_residual"] > 1e-3 and f["delay_residual"] > 1e-3,
              "a shift or a delay alone does not describe it")
        # The fan speed is the exact solution's: the level at x = S t has the density rho.
        for rho in levels:
            s = ex.fan_speed(rho)
            check(math.isclose(ex.rho(s * T, T), rho, rel_tol=1e-12), f"fan_speed({rho})")
    # Exact paths: a particle's neighbours' spacing is rho_0 / rho (mass), the fan's particles
    # move on (u_L = 0 ahead of the head), the right gas at u* behind the shock.
    for x0 in (-0.3, -0.2, -0.12, -0.05, -0.01, 0.05, 0.2, 0.4):
        step = 1e-6
        x, rho0 = ex.path(x0, T), 1.0 if x0 < 0 else 0.25
        stretch = (ex.path(x0 + step, T) - ex.path(x0 - step, T)) / (2 * step)
        check(math.isclose(stretch, rho0 / ex.rho(x, T), rel_tol=1e-6), f"path spacing at {x0}")
    speed = lambda x0: (ex.path(x0, T + 1e-6) - ex.path(x0, T - 1e-6)) / 2e-6
    check(ex.path(-0.3, T) == -0.3 and math.isclose(speed(-0.01), ex.us, rel_tol=1e-9) and
          math.isclose(speed(0.2), ex.us, rel_tol=1e-9), "path ahead of the fan / on the plateaus")
    # A run on the exact paths has no Lagrangian offset; one particle moved by 0.2 spacings has.
    deck = dict(DECK, **{"scene.particles": "320 80", "scene.centred": "true"})
    x_start, dx = ts.layout(deck)
    check(len(x_start) == 400 and math.isclose(x_start[319], -0.5 * dx) and dx == 0.6 / 320 and
          math.isclose(x_start[320], 0.5 * 0.6 / 80), "layout")
    moved = [ex.path(x, T) for x in x_start]
    with tempfile.TemporaryDirectory() as d:
        write_run(d, moved, [ex.rho(x, T) for x in moved], deck)
        lag = ts.analyse(d)["lagrangian"]
        check(max(abs(lag["max"]), abs(lag["min"])) < 1e-12, f"exact paths {lag}")
        moved[300] += 0.2 * dx
        write_run(d, moved, [ex.rho(x, T) for x in moved], deck)
        lag = ts.analyse(d)["lagrangian"]
        check(abs(lag["max"] - 0.2) < 1e-9 and abs(lag["min"]) < 1e-12, f"one moved {lag}")
    print("tube_startup.py: ok")


main()
