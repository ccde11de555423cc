#!/usr/bin/python3
# Where a 1D tube run's density error is (per region of the wave pattern) and how its fan sits:
# each fan level fitted as x = x0 + S (t - t0) (METHOD.md Eq. F1-F2, validation/accuracy_tube.md).
"""Region errors and the rarefaction fan's virtual centre of a cspm shock-tube run.

Usage:
  /usr/bin/python3 share/scripts/tube_startup.py RUN_DIR [RUN_DIR ...]

Reads RUN_DIR/final.csv and RUN_DIR/summary.json (t_final, the scene's states: regions of a
left state, then of a right one; gamma, the [verify] window), solves the Riemann problem
exactly (Toro 2009, ch. 4; a left rarefaction and a right shock, as on Liu's tube) and prints:
- the mean |rho - rho_exact| over the window's particles (summary.json's l1_rho) and its part
  from each region of the pattern at t = 0.2 s on Liu's tube (x: -0.25..-0.20 rarefaction head,
  -0.20..-0.10 fan, -0.10..0.05 tail and left plateau, 0.05..0.12 left plateau, 0.12..0.20
  contact, 0.20..0.28 right plateau, 0.28..0.31 shock), summed over the window;
- the fan: every particle left of the jump whose density lies in the middle 60 % of the fan's range
  is an isentropic simple-wave level with speed S = u - c (exact: x = S t); the fit
  x = x0 + S (t - t0) gives the fan's virtual centre (x0, t0), with its residual, and the
  one-parameter fits (a shift in x only, t0 = 0; a delay only, x0 = 0) with theirs;
- the same error in the particles' own terms: each particle's position against the exact path of
  the fluid it started at (the scene's layout from the deck: two regions, counts, centred), the
  largest and smallest x - x_path of the left gas inside the window in left spacings, and of its
  last particle before the jump (a rest state left of the head has none).
Exit codes: 0 done, 2 bad arguments or input.
"""

import csv
import json
import math
import sys

REGIONS = [(-0.25, -0.20), (-0.20, -0.10), (-0.10, 0.05), (0.05, 0.12), (0.12, 0.20),
           (0.20, 0.28), (0.28, 0.31)]
FAN_MIDDLE = 0.2  # the fan's levels within this fraction of its density range of either end


class Riemann:
    """Exact solution of a Riemann problem with a left rarefaction and a right shock."""

    def __init__(self, left, right, x0, gamma):
        self.g, self.x0 = gamma, x0
        (self.rl, self.ul, self.pl), (self.rr, self.ur, self.pr) = left, right
        self.cl = math.sqrt(gamma * self.pl / self.rl)
        self.cr = math.sqrt(gamma * self.pr / self.rr)
        p = 0.5 * (self.pl + self.pr)
        for _ in range(100):  # Newton on f_L(p) + f_R(p) + u_R - u_L = 0 (Toro Eq. 4.5)
            f1, d1 = self.f(p, self.rl, self.pl, self.cl)
            f2, d2 = self.f(p, self.rr, self.pr, self.cr)
            step = (f1 + f2 + self.ur - self.ul) / (d1 + d2)
            p = max(1e-14, p - step)
            if abs(step) < 1e-15 * p:
                break
        self.ps = p
        self.us = 0.5 * (self.ul + self.ur) + 0.5 * (self.f(p, self.rr, self.pr, self.cr)[0] -
                                                     self.f(p, self.rl, self.pl, self.cl)[0])
        if not (self.ps < self.pl and self.ps > self.pr):
            raise ValueError("only a left rarefaction and a right shock are handled")
        self.r3 = self.rl * (self.ps / self.pl) ** (1 / gamma)

    def f(self, p, rho, pk, ck):
        g = self.g
        if p > pk:
            a, b = 2 / ((g + 1) * rho), (g - 1) / (g + 1) * pk
            return (p - pk) * math.sqrt(a / (p + b)), math.sqrt(a / (b + p)) * (1 - (p - pk) /
                                                                                 (2 * (b + p)))
        q = p / pk
        return (2 * ck / (g - 1) * (q ** ((g - 1) / (2 * g)) - 1),
                q ** (-(g + 1) / (2 * g)) / (rho * ck))

    def rho(self, x, t):
        g, s = self.g, (x - self.x0) / t
        if s <= self.us:
            if s <= self.ul - self.cl:
                return self.rl
            if s > self.us - self.cl * (self.ps / self.pl) ** ((g - 1) / (2 * g)):
                return self.r3
            c = 2 / (g + 1) * (self.cl + (g - 1) / 2 * (self.ul - s))
            return self.rl * (c / self.cl) ** (2 / (g - 1))
        q = self.ps / self.pr
        if s >= self.ur + self.cr * math.sqrt((g + 1) / (2 * g) * q + (g - 1) / (2 * g)):
            return self.rr
        return self.rr * (q + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * q + 1)

    def path(self, x0, t):
        """x at time t of the fluid that started at x0 (a gas at rest on either side)."""
        g, cl = self.g, self.cl
        if self.ul != 0 or self.ur != 0:
            raise ValueError("paths: both states at rest only")
        if x0 >= self.x0:  # right gas: at rest until the shock passes, then at u*
            q = self.ps / self.pr
            speed = self.cr * math.sqrt((g + 1) / (2 * g) * q + (g - 1) / (2 * g))
            return x0 + max(0.0, self.us * (t - (x0 - self.x0) / speed))
        th = (self.x0 - x0) / cl  # the head arrives; in the fan u = a (c_L + (x - x_d)/t),
        if t <= th:               # whose paths are x - x_d = C t^a + k c_L t, k = a/(1 - a)
            return x0
        a = 2 / (g + 1)
        k = a / (1 - a)
        c = (x0 - self.x0 - k * cl * th) / th ** a
        tail = self.us - cl * (self.ps / self.pl) ** ((g - 1) / (2 * g))  # u* - c*
        t_tail = ((tail - k * cl) / c) ** (1 / (a - 1))
        if t <= t_tail:
            return self.x0 + c * t ** a + k * cl * t
        return self.x0 + tail * t_tail + self.us * (t - t_tail)

    def fan_speed(self, rho):
        """S = u - c of the fan level with density rho (the left simple wave's invariant)."""
        g = self.g
        c = self.cl * (rho / self.rl) ** ((g - 1) / 2)
        return self.ul + 2 / (g - 1) * (self.cl - c) - c


def fail(message):
    print("tube_startup.py: " + message, file=sys.stderr)
    sys.exit(2)


def layout(deck):
    """The shock_tube scene's initial positions in id order (two regions), or None."""
    edges = [float(v) for v in deck["scene.edges"].split()]
    counts = [float(v) for v in deck.get("scene.particles", "").split()]
    rho = [float(v) for v in deck["scene.rho"].split()]
    if len(edges) != 3 or not counts:
        return None
    if len(counts) == 1:  # equal masses: the right count from the left's mass
        counts.append(rho[1] * (edges[2] - edges[1]) * counts[0] / (rho[0] * (edges[1] - edges[0])))
    centred = deck.get("scene.centred", "false").lower() in ("true", "on", "yes", "1")
    xs = []
    for r in range(2):
        n = round(counts[r])
        dx = (edges[r + 1] - edges[r]) / n
        offset = 0.5 if centred else 0.0 if r == 0 else 1.0
        xs += [edges[r] + (q + offset) * dx for q in range(n)]
    return xs, (edges[1] - edges[0]) / round(counts[0])


def analyse(run_dir):
    """The run's mean error, its parts per region and the fan's fits, as a dict."""
    try:
        summary = json.load(open(run_dir + "/summary.json"))
        rows = list(csv.DictReader(open(run_dir + "/final.csv")))
    except (OSError, ValueError) as e:
        fail(f"{run_dir}: {e}")
    deck = summary["deck_values"]
    edges = [float(v) for v in deck["scene.edges"].split()]
    rho = [float(v) for v in deck["scene.rho"].split()]
    pres = [float(v) for v in deck["scene.p"].split()]
    vel = [float(v) for v in deck.get("scene.v", "0").split()] or [0.0]
    if len(vel) == 1:
        vel = vel * len(rho)
    states = list(zip(rho, vel, pres))
    # One jump: regions of the left state, then of the right (a layout graded in regions).
    jumps = [k for k in range(len(states) - 1) if states[k] != states[k + 1]]
    if len(edges) != len(states) + 1 or len(jumps) != 1:
        fail(f"{run_dir}: expected a tube with one jump between two states")
    ex = Riemann(states[0], states[-1], edges[jumps[0] + 1], float(deck.get("eos.gamma", "1.4")))
    t = summary["t_final"]
    # The comparison's window; a tube of more regions has no exact_riemann part: the deck's.
    window = summary.get("exact_riemann", {}).get("window") or deck.get("verify.window", "").split()
    if len(window) != 2:
        fail(f"{run_dir}: no comparison window (summary.json exact_riemann, [verify] window)")
    lo, hi = (float(v) for v in window)
    xs = [float(r["x"]) for r in rows]
    rhos = [float(r["rho"]) for r in rows]
    inside = [i for i in range(len(xs)) if lo <= xs[i] <= hi]
    err = {i: abs(rhos[i] - ex.rho(xs[i], t)) for i in inside}
    n = len(inside)
    out = {"t": t, "l1": sum(err.values()) / n,
           "regions": [sum(err[i] for i in inside if a <= xs[i] < b) / n for a, b in REGIONS]}
    start = layout(deck) if "id" in rows[0] else None
    if start and ex.ul == 0 and ex.ur == 0 and len(start[0]) == len(rows):
        x_start, dx_left = start
        offsets = {}
        for i in inside:
            k = int(rows[i]["id"])
            if x_start[k] < ex.x0:
                offsets[x_start[k]] = (xs[i] - ex.path(x_start[k], t)) / dx_left
        if offsets:
            out["lagrangian"] = {"max": max(offsets.values()), "min": min(offsets.values()),
                                 "last": offsets[max(offsets)]}
    span = ex.rl - ex.r3
    speeds, offsets = [], []
    for i in inside:
        if xs[i] < ex.x0 and ex.r3 + FAN_MIDDLE * span < rhos[i] < ex.rl - FAN_MIDDLE * span:
            s = ex.fan_speed(rhos[i])
            speeds.append(s)
            offsets.append(xs[i] - ex.x0 - s * t)  # x - x_exact of the particle's level
    m = len(speeds)
    if m < 3:
        return out
    ms, mo = sum(speeds) / m, sum(offsets) / m
    slope = (sum((s - ms) * (o - mo) for s, o in zip(speeds, offsets)) /
             sum((s - ms) ** 2 for s in speeds))
    x0 = mo - slope * ms  # offset = x0 - S t0: slope = -t0
    rms = lambda model: math.sqrt(sum((o - model(s)) ** 2 for s, o in zip(speeds, offsets)) / m)
    delay = sum(s * o for s, o in zip(speeds, offsets)) / sum(s * s for s in speeds)
    out["fan"] = {"particles": m, "x0": x0, "t0": -slope, "residual": rms(lambda s: x0 + slope * s),
                  "shift": mo, "shift_residual": rms(lambda s: mo), "delay": -delay,
                  "delay_residual": rms(lambda s: delay * s)}
    return out


def report(run_dir, r):
    print(f"{run_dir}: t = {r['t']:g}, mean |rho - rho_exact| {r['l1']:.3e}; regions " +
          " ".join(f"{v:.1e}" for v in r["regions"]))
    lag = r.get("lagrangian")
    if lag:
        print(f"   left gas against its exact paths: x - x_path from {lag['min']:+.3f} to "
              f"{lag['max']:+.3f} left spacings, {lag['last']:+.3f} at its last particle")
    f = r.get("fan")
    if not f:
        print("   fan: fewer than 3 particles in its middle")
        return
    print(f"   fan ({f['particles']} particles): centre x0 {f['x0']:+.2e} m, t0 {f['t0']:+.2e} s, "
          f"residual {f['residual']:.1e} m; shift only {f['shift']:+.2e} m (residual "
          f"{f['shift_residual']:.1e}); delay only t0 {f['delay']:+.2e} s (residual "
          f"{f['delay_residual']:.1e})")


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0 if len(argv) >= 2 else 2)
    for d in argv[1:]:
        report(d, analyse(d))


if __name__ == "__main__":
    main(sys.argv)
