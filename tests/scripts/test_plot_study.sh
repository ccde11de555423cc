#!/usr/bin/env bash
# Test of share/scripts/plot_study.py through `cspm study`: a tiny tube study (two methods x two
# resolutions x two CFL numbers, t = 0.03 s) charted as Pareto, convergence and stability map;
# other codes' reference points on the Pareto chart; a chart with no data is an error.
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
plot_study=$root/share/scripts/plot_study.py
# expect_exit2 MESSAGE ARGS...: plot_study.py ARGS exits with 2 and prints MESSAGE (grep -E).
expect_exit2() {
  local message=$1 rc=0
  shift
  "$python" "$plot_study" "$@" >"$scratch/err.txt" 2>&1 || rc=$?
  ((rc == 2)) && grep -Eq "$message" "$scratch/err.txt" ||
    fail "plot_study.py $*: exit $rc, expected 2 and '$message': $(cat "$scratch/err.txt")"
}

# Reference points of other codes (name, particles, seconds, error) on the Pareto chart, from
# [charts] reference (relative to the study file); the cases are cached, so this is quick.
cat >"$scratch/ref.csv" <<CSV
name,particles,seconds,error
fv-muscl,200,0.002,0.02
fv-muscl,400,0.004,0.009
fv-muscl,800,0.01,0.004
other code,400,0.05,0.005
CSV
cp "$scratch/out/pareto.png" "$scratch/pareto_plain.png"
sed 's/^error = l1_rho$/error = l1_rho\nreference = ref.csv/' "$scratch/tiny.ini" >"$scratch/ref.ini"
grep -q "^reference = ref.csv$" "$scratch/ref.ini" || fail "no reference key in ref.ini"
PYTHON=$python "$cspm" study "$scratch/ref.ini" -o "$scratch/out" >"$scratch/ref.log" 2>&1 ||
  fail "study with reference points failed: $(tail -5 "$scratch/ref.log")"
grep -q "^pareto: 4 reference point(s) from $scratch/ref.csv$" "$scratch/out/charts.log" ||
  fail "the reference points were not drawn: $(cat "$scratch/out/charts.log")"
check_png "$scratch/out/pareto.png"
cmp -s "$scratch/out/pareto.png" "$scratch/pareto_plain.png" &&
  fail "pareto.png is the same with reference points"
# bad reference files, and a reference with no Pareto chart to draw it on
printf 'name,particles,seconds\nx,1,2\n' >"$scratch/ref_columns.csv"
printf 'name,particles,seconds,error\nx,100,fast,0.1\n' >"$scratch/ref_value.csv"
printf 'name,particles,seconds,error\n' >"$scratch/ref_empty.csv"
csv=$scratch/out/study.csv
expect_exit2 "no column error" "$csv" --resolution n --reference "$scratch/ref_columns.csv"
expect_exit2 "ref_value.csv:2: expected a name and positive numbers" "$csv" --resolution n \
  --reference "$scratch/ref_value.csv"
expect_exit2 "ref_empty.csv: no rows" "$csv" --resolution n --reference "$scratch/ref_empty.csv"
expect_exit2 "cannot read" "$csv" --resolution n --reference "$scratch/no_such.csv"
expect_exit2 "no pareto" "$csv" --kinds convergence --resolution n --reference "$scratch/ref.csv"
sed 's/^reference = ref.csv$/reference = missing.csv/' "$scratch/ref.ini" >"$scratch/ref_missing.ini"
rc=0
"$cspm" study "$scratch/ref_missing.ini" -o "$scratch/out" --dry-run >"$scratch/err.txt" 2>&1 || rc=$?
((rc == 2)) && grep -q "reference file '.*missing.csv' does not exist" "$scratch/err.txt" ||
  fail "study with a missing reference file: exit $rc: $(cat "$scratch/err.txt")"

# A chart with no data is an error: radial_p_error is empty for a 1D tube. The chart's files of
# an earlier run are removed; the other charts are still drawn.
mkdir -p "$scratch/empty"
cp "$scratch/out/pareto.png" "$scratch/out/convergence.png" "$scratch/empty/"
expect_exit2 "pareto: no data to draw: the column radial_p_error is empty \(8 case\(s\), 6 completed" \
  "$csv" --kinds pareto convergence stability --resolution n --multiplier courant \
  --error radial_p_error --out "$scratch/empty"
grep -q "convergence: no data to draw" "$scratch/err.txt" || fail "convergence: $(cat "$scratch/err.txt")"
[[ ! -e $scratch/empty/pareto.png && ! -e $scratch/empty/convergence.png ]] ||
  fail "an old chart stayed next to a chart with no data"
check_png "$scratch/empty/stability.png"
# ... and through cspm study: the charts fail (exit 1), and it says why.
sed 's/^error = l1_rho$/error = radial_p_error/' "$scratch/tiny.ini" >"$scratch/no_data.ini"
rc=0
PYTHON=$python "$cspm" study "$scratch/no_data.ini" -o "$scratch/out" >"$scratch/err.txt" 2>&1 || rc=$?
((rc == 1)) && grep -q "cspm study: plot_study.py: error: pareto: no data to draw" "$scratch/err.txt" ||
  fail "study with an empty error column: exit $rc: $(cat "$scratch/err.txt")"
echo "PASS"
