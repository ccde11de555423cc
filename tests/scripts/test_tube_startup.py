# share/scripts/tube_startup.py on synthetic run folders: a fan placed from a chosen virtual
# centre (x0, t0) is fitted back to it, and the exact solution itself has no error.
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


def write_run(folder, xs, rhos):
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump({"t_final": T, "deck_values": DECK,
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
    print("tube_startup.py: ok")


main()
