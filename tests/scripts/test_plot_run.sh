#!/usr/bin/env bash
# Test of share/scripts/plot_run.py: short 2D and 3D explosion (with a finite wall) and 1D tube
# runs, plotted per time and as a grid; checks the PNGs, the exact solution on the 1D plot at
# t_final (exact.csv), the warning for a time that is not a frame's, and exit code 2 on bad input.
# Usage: test_plot_run.sh <cspm program> <scratch folder>
# Needs /usr/bin/python3 with numpy, matplotlib and vtk (or $PYTHON); exits 77 (skip) without.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
script=$root/share/scripts/plot_run.py
step() { echo "==> $*"; }

[[ -f $script ]] || fail "no $script"
require_python numpy matplotlib vtk
fresh_scratch

# the command must fail with exit code 2 and say why
expect_exit2() {
  local rc=0
  "$python" "$script" "$@" >"$scratch/err.out" 2>"$scratch/err.txt" || rc=$?
  ((rc == 2)) || fail "plot_run.py $* gave exit code $rc, expected 2"
  grep -q "error" "$scratch/err.txt" || fail "plot_run.py $*: no error message"
}

short=(--no-progress --set simulation.t_end=0.02 --set output.times=0.01)

step "2D explosion (finite wall), 1D shock tube"
"$cspm" run "$root/share/decks/explosion_2d_free.ini" -o "$scratch/ex2d" "${short[@]}" \
  --set scene.spacing=0.06 --set scene.wall=finite >"$scratch/ex2d.log" 2>&1 ||
  fail "2D run failed: $(tail -3 "$scratch/ex2d.log")"
"$cspm" run "$root/share/decks/shock_tube_1d.ini" -o "$scratch/tube" "${short[@]}" \
  >"$scratch/tube.log" 2>&1 || fail "1D run failed: $(tail -3 "$scratch/tube.log")"

for run in ex2d tube; do
  step "plot $run at t = 0.01 0.02 with --grid"
  "$python" "$script" "$scratch/$run" --times 0.01 0.02 --fields p speed rho --grid \
    --out "$scratch/plots_$run" || fail "plot_run.py on $run failed"
  for field in p speed rho; do
    for t in 0.01 0.02; do
      check_png "$scratch/plots_$run/${field}_t$t.png" 10000
    done
  done
  check_png "$scratch/plots_$run/grid.png" 10000

  step "plot $run from final.csv (default fields, into the run folder)"
  "$python" "$script" "$scratch/$run" || fail "plot_run.py on $run (final.csv) failed"
  check_png "$scratch/$run/p_t0.02.png" 10000
  check_png "$scratch/$run/speed_t0.02.png" 10000
done

step "3D explosion (finite wall), plotted as the slice z = 0"
"$cspm" run "$root/share/decks/explosion_3d_finite_wall.ini" -o "$scratch/ex3d" "${short[@]}" \
  --set scene.spacing=0.2 --set simulation.dt=0.005 >"$scratch/ex3d.log" 2>&1 ||
  fail "3D run failed: $(tail -3 "$scratch/ex3d.log")"
"$python" "$script" "$scratch/ex3d" --times 0.01 0.02 --fields p --grid --out "$scratch/plots_ex3d" \
  >"$scratch/ex3d_plot.out" || fail "plot_run.py on ex3d failed"
for png in p_t0.01.png p_t0.02.png grid.png; do check_png "$scratch/plots_ex3d/$png" 10000; done
"$python" "$script" "$scratch/ex3d" --fields speed || fail "plot_run.py on ex3d (final.csv) failed"
check_png "$scratch/ex3d/speed_t0.02.png" 10000

# red_pixels PNG: the number of pixels of the exact solution's colour (tab:red, #d62728);
# nothing else on a 1D plot is red.
red_pixels() {
  "$python" - "$1" <<'PY'
import sys
import matplotlib.image
import numpy as np
img = matplotlib.image.imread(sys.argv[1])[..., :3]
print(int((np.abs(img - np.array([0xD6, 0x27, 0x28]) / 255).max(axis=2) < 0.08).sum()))
PY
}

step "1D: the exact solution (exact.csv) on the plots at t_final only; none in 2D"
[[ -f $scratch/tube/exact.csv ]] || fail "the 1D run wrote no exact.csv"
[[ $(head -1 "$scratch/tube/exact.csv") == x,rho,v,p,u ]] || fail "exact.csv header"
(($(wc -l <"$scratch/tube/exact.csv") > 1000)) || fail "exact.csv is not a fine grid"
[[ ! -e $scratch/ex2d/exact.csv ]] || fail "the 2D run wrote an exact.csv"
for png in "$scratch/tube/p_t0.02.png" "$scratch/plots_tube/rho_t0.02.png" \
  "$scratch/plots_tube/grid.png"; do
  red=$(red_pixels "$png")
  ((red > 200)) || fail "no exact solution drawn on $png ($red red pixels)"
done
red=$(red_pixels "$scratch/plots_tube/p_t0.01.png")
((red == 0)) || fail "an exact solution drawn at t = 0.01, not t_final ($red red pixels)"
"$python" "$script" "$scratch/tube" --fields rho --out "$scratch/plots_exact" \
  >"$scratch/exact.out" 2>&1 || fail "plot_run.py on tube: $(cat "$scratch/exact.out")"
grep -q "exact solution from .*exact.csv (t = 0.02): drawn" "$scratch/exact.out" ||
  fail "plot_run.py does not say it drew exact.csv: $(cat "$scratch/exact.out")"

step "an exact.csv that summary.json does not vouch for (an earlier run's) is not drawn"
cp -r "$scratch/tube" "$scratch/stale"
"$python" - "$scratch/stale/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["exact_riemann"]["valid"] = False
json.dump(s, open(sys.argv[1], "w"))
PY
"$python" "$script" "$scratch/stale" --fields p --out "$scratch/plots_stale" \
  >"$scratch/stale.out" 2>&1 || fail "plot_run.py on stale: $(cat "$scratch/stale.out")"
grep -q "warning: .*exact.csv not drawn" "$scratch/stale.out" ||
  fail "no warning for the stale exact.csv: $(cat "$scratch/stale.out")"
red=$(red_pixels "$scratch/plots_stale/p_t0.02.png")
((red == 0)) || fail "a stale exact.csv was drawn ($red red pixels)"

step "a time that is not a frame's: a warning names the frame plotted"
"$python" "$script" "$scratch/tube" --times 0.013 --fields p --out "$scratch/plots_near" \
  >"$scratch/near.out" 2>"$scratch/near.err" || fail "plot_run.py --times 0.013 failed"
grep -q "^plot_run.py: warning: t = 0.013 is not a frame's time: plotted the closest frame, \
t = 0.01 (particles_00001.vtu)$" "$scratch/near.err" ||
  fail "no warning naming the frame: $(cat "$scratch/near.err")"
check_png "$scratch/plots_near/p_t0.01.png" 10000
"$python" "$script" "$scratch/tube" --times 0.01 --fields p --out "$scratch/plots_exact_time" \
  >/dev/null 2>"$scratch/exact_time.err" || fail "plot_run.py --times 0.01 failed"
[[ ! -s $scratch/exact_time.err ]] || fail "a warning for a frame's own time: $(cat "$scratch/exact_time.err")"

step "errors give exit code 2"
expect_exit2 "$scratch/no_such_run"
expect_exit2 "$scratch/ex2d" --times 0.5 --out "$scratch/plots_err"
mkdir -p "$scratch/empty"
expect_exit2 "$scratch/empty"
expect_exit2 "$scratch/empty" --times 0.01
[[ ! -e $scratch/plots_err ]] || [[ -z $(ls -A "$scratch/plots_err") ]] ||
  fail "a failed plot wrote files"

echo "PASS"
