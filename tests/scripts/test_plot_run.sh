#!/usr/bin/env bash
# Test of share/scripts/plot_run.py: short 2D explosion (with a finite wall) and 1D tube runs,
# plotted per time and as a grid; checks the PNGs, and exit code 2 on bad folders and times.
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

step "errors give exit code 2"
expect_exit2 "$scratch/no_such_run"
expect_exit2 "$scratch/ex2d" --times 0.5 --out "$scratch/plots_err"
mkdir -p "$scratch/empty"
expect_exit2 "$scratch/empty"
expect_exit2 "$scratch/empty" --times 0.01
[[ ! -e $scratch/plots_err ]] || [[ -z $(ls -A "$scratch/plots_err") ]] ||
  fail "a failed plot wrote files"

echo "PASS"
