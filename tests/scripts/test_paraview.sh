#!/usr/bin/env bash
# Test of cspm's outputs in the real ParaView (Debian's 5.11, pvpython under xvfb-run), as a user
# opens them: short runs of the shipped decks, checked and viewed with paraview_state.py.
# Usage: test_paraview.sh <cspm program> <scratch folder> [DECK...] (default: share/decks/*)
# $CSPM_PARAVIEW_DIR: the unpacked ParaView; tests/scripts/get_paraview.sh fills it when empty.
# Per deck: the run opened by paraview_check.py (time steps, arrays, walls, the state script run
# the GUI's way, its state file loaded), `pvpython paraview_state.py RUN --screenshots` as the
# docs say, and every PNG must show the particles (and the walls) over the background.
# Exits 77 (skip) where ParaView, Xvfb or their libraries cannot be had, but fails under CI=true.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "$1" "$2"
shift 2
cspm=$(realpath "$cspm")  # the test runs in $scratch
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
pv=${CSPM_PARAVIEW_DIR:-}
size=(800 600)
step() { echo "==> $*"; }

# unavailable REASON: skip (exit 77), or fail where CI must run this test
unavailable() {
  [[ ${CI:-} != true ]] || fail "$* (CI=true: this test must run; .ci/run installs what it needs)"
  echo "SKIP: $*" >&2
  exit 77
}

[[ -n $pv ]] || fail "CSPM_PARAVIEW_DIR is not set"
"$python" -c "import numpy, matplotlib" 2>/dev/null ||
  unavailable "$python lacks numpy or matplotlib (apt-get install python3-matplotlib)"
fresh_scratch
step "ParaView in $pv"
got=$scratch/get_paraview.log
bash "$here/get_paraview.sh" "$pv" >"$got" 2>&1 ||
  unavailable "Debian's ParaView could not be had: $(tail -2 "$got" | tr '\n' ' ')"
cat "$got"
for tool in xvfb-run Xvfb xauth; do
  command -v "$tool" >/dev/null ||
    unavailable "no $tool (apt-get install -y --no-install-recommends xvfb xauth)"
done
# pv_python LOG ARGS...: pvpython ARGS under a new X server, once more if X did not come up.
# -noreset: Xvfb resets when its last client leaves and drops connections meanwhile, and ParaView
# closes a probe connection just before it opens its own (without it one run in ten failed).
# --dr: no user settings (~/.config/ParaView), so that the pictures do not depend on them.
pv_python() {
  local log=$1 attempt rc
  shift
  for attempt in 1 2; do
    rc=0
    PYTHONPATH=$pv/usr/lib/python3/dist-packages \
      xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" "$pv/usr/bin/pvpython" --dr "$@" \
      >"$log" 2>&1 || rc=$?
    ((rc != 0)) || return 0
    if ((attempt == 1)) && grep -q -e "Xvfb failed to start" -e "bad X server connection" \
      -e "cannot open display" "$log"; then
      echo "    (the X server did not come up: once more)"
      continue
    fi
    if grep -q "cannot open shared object file" "$log"; then  # libvtk9-dev brings them
      unavailable "ParaView's libraries missing: $(grep -o '[^ :]*\.so[^ :]*: cannot open' "$log" |
        sort -u | tr '\n' ' ')"
    fi
    sed 's/^/    | /' "$log" | tail -25 >&2
    return "$rc"
  done
}

# png MIN_PERCENT [--against REF [--on-drawn]] PNG...: each PNG differs from REF (or the
# background) on at least MIN_PERCENT % of its pixels (tests/scripts/png_check.py)
png() { "$python" "$here/png_check.py" "$@" | sed 's/^/    /'; return "${PIPESTATUS[0]}"; }

decks=()
for deck in "$@"; do decks+=("$(realpath "$deck")"); done
cd "$scratch"  # the paths printed are relative to it
((${#decks[@]})) || decks=("$root"/share/decks/*.ini "$root"/share/decks/*.xml)
start=$SECONDS
for deck in "${decks[@]}"; do
  name=$(basename "${deck%.*}")_$(basename "${deck##*.}")
  run=runs/$name
  out=$name
  args=(--no-progress --set simulation.t_end=0.02 --set output.times=0.01)
  # 2D: a coarse lattice (3D: 20^3 particles); moving walls: moving from t = 0 (the decks start
  # them when the shock arrives, after a short run's end)
  if grep -Eq '^dimension *= *3' "$deck"; then
    args+=(--set scene.spacing=0.15)
  elif grep -Eq '^type *= *explosion' "$deck"; then
    args+=(--set scene.spacing=0.06)
  fi
  if grep -Eq '^wall_velocity' "$deck"; then args+=(--set "scene.wall_start=0 0"); fi
  step "$name: cspm run ${args[*]:1}"
  "$cspm" run "$deck" -o "$run" "${args[@]}" >"$name.run.log" 2>&1 ||
    fail "$deck: run failed: $(tail -3 "$name.run.log")"
  read -r dim frames has_walls < <("$python" -c 'import json, sys
s = json.load(open(sys.argv[1]))
print(s["dimension"], s["frames"], 1 if s.get("walls") else 0)' "$run/summary.json")
  # The smallest share of the pixels that the particles must change (sound pictures: 1D, a line
  # of discs, 0.85-1.9 %, or 0.5 % when the fine side's discs are under 3 pixels across; 2D,
  # the square, ~28 %, and 0 % with a constant h through ParaView's scale function), and that
  # the walls must change over the particles (1D 0.03-0.05 %, 2D 0.8-1.1 %; black walls with
  # no white halo, hidden in the discs: 0.01 % and 0.3 %).
  if ((dim == 1)); then min_particles=0.6 min_walls=0.02; else min_particles=10 min_walls=0.5; fi

  step "$name: pvpython paraview_state.py RUN --screenshots"
  pv_python "$name.state.log" "$root/share/scripts/paraview_state.py" "$run" \
    --screenshots "$out" --size "${size[@]}" --state "$out/view.pvsm" ||
    fail "$name: paraview_state.py failed"
  shots=("$out"/p_*.png)
  ((${#shots[@]} == frames)) || fail "$name: ${#shots[@]} screenshots for $frames frames"

  step "$name: paraview_check.py (data, the GUI's way, the state file)"
  pv_python "$name.check.log" "$here/paraview_check.py" "$run" "$out/check" \
    "${size[@]}" "$out/view.pvsm" || fail "$name: paraview_check.py failed"
  sed 's/^/    /' "$name.check.log" | grep -E '^ +ok:'

  shown=particles
  ((has_walls)) && shown+=" and the walls"
  step "$name: the pictures show the $shown"
  # each screenshot against the same frame without the particles (time label, bar, walls)
  last=$(printf '%05d' $((frames - 1)))
  for ((k = 0; k < frames; k++)); do
    frame=$(printf '%05d' "$k")
    png "$min_particles" --against "$out/check/no_particles_$frame.png" "$out/p_$frame.png" ||
      fail "$name: $out/p_$frame.png does not show the particles"
  done
  png "$min_particles" --against "$out/check/no_particles_$last.png" "$out/check/full.png" \
    "$out/check/state.png" || fail "$name: a picture does not show the particles"
  if ((has_walls)); then
    [[ -f $out/check/no_walls.png ]] || fail "$name: the run has walls, the view shows none"
    png "$min_walls" --against "$out/check/no_walls.png" --on-drawn "$out/check/full.png" ||
      fail "$name: the walls do not stand out over the particles"
  fi
  # the check itself: a picture without particles must fail it
  ref=$out/check/no_particles_$last.png
  if png "$min_particles" --against "$ref" "$ref" >/dev/null; then
    fail "png_check.py passes a picture without particles"
  fi
done
echo "PNGs in $scratch/<deck>/ ($((SECONDS - start)) s for ${#decks[@]} decks)"
echo "PASS"
