#!/usr/bin/env bash
# Test of share/scripts/plot_study.py through `cspm study`: a tiny tube study (two methods x two
# resolutions x two CFL numbers, t = 0.03 s) charted as Pareto, convergence and stability map.
# Usage: test_plot_study.sh <cspm program> <scratch folder>
# Needs /usr/bin/python3 with numpy and matplotlib (or $PYTHON); exits 77 (skip) without.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
require_python numpy matplotlib
fresh_scratch

cat >"$scratch/tiny.ini" <<INI
[study]
deck = $root/share/decks/shock_tube_1d.ini
set = simulation.t_end=0.03 | output.times= | simulation.dt=
axes = method n courant

[axis.method]
cspm-av = stabilizers.list=initial_smoothing artificial_viscosity
none = stabilizers.list=none | integrator.type=euler | simulation.h_factor=1

[axis.n]
200 = scene.particles=160 40
400 = scene.particles=320 80

[axis.courant]
key = simulation.cfl
values = 0.2 0.4

[charts]
kinds = pareto convergence stability
resolution = n
multiplier = courant
error = l1_rho
INI

PYTHON=$python "$cspm" study "$scratch/tiny.ini" -o "$scratch/out" --jobs 2 >"$scratch/study.log" 2>&1 ||
  fail "study failed: $(tail -5 "$scratch/study.log")"
for chart in pareto convergence stability; do check_png "$scratch/out/$chart.png"; done
grep -q "^cspm-av 0.2,[0-9.]*,2$" "$scratch/out/convergence.csv" ||
  fail "no fitted order in convergence.csv: $(cat "$scratch/out/convergence.csv")"
grep -q "^none 400,$" "$scratch/out/stability.csv" ||
  fail "the unstable run is not in stability.csv: $(cat "$scratch/out/stability.csv")"
grep -q "^cspm-av 200,0.4$" "$scratch/out/stability.csv" ||
  fail "largest stable courant of cspm-av: $(cat "$scratch/out/stability.csv")"

# a bad chart request is exit code 2 with a message
rc=0
"$python" "$root/share/scripts/plot_study.py" "$scratch/out/study.csv" --kinds pareto \
  --resolution nope >"$scratch/err.txt" 2>&1 || rc=$?
((rc == 2)) && grep -q "not an axis" "$scratch/err.txt" || fail "bad --resolution: exit $rc"
echo "PASS"
