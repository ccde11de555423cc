#!/usr/bin/env bash
# Checkpoint and restart (docs/user/outputs.md, "Checkpoints and restarts"): runs killed with
# SIGKILL at random moments, then resumed (several kills per run), end with the files of an
# uninterrupted run, byte for byte: final.csv, summary.json without its timings and run facts, the .pvd files, the
# frames and the CSV series; for a 1D tube, a free piston (a motion law with state), a wall set
# moving by the shock and a 2D explosion against a finite wall. Also: SIGTERM (exit 4, status
# interrupted, a checkpoint), a changed deck, a truncated checkpoint, no checkpoint.
# Usage: test_restart.sh <cspm program> <scratch folder>. The delays come from $RANDOM, seeded
# by $CSPM_TEST_SEED if set (printed, to replay a failure).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
fresh_scratch
# Two threads on a loaded machine spin without passive waiting (the results do not depend on it).
export OMP_WAIT_POLICY=passive
seed=${CSPM_TEST_SEED:-$$}
RANDOM=$seed
echo "seed $seed"

# The files two runs of one deck must share byte for byte: every file but run.log, the lock,
# the checkpoint and summary.json (compared without its timings and run facts).
compare_runs() {
  local ref=$1 got=$2 f
  for f in $(cd "$ref" && ls | grep -v -e '^run\.log$' -e '^summary\.json$' -e '^checkpoint'); do
    cmp -s "$ref/$f" "$got/$f" || fail "$got/$f differs from the uninterrupted run's"
  done
  for f in $(cd "$got" && ls); do
    [[ -e $ref/$f || $f == checkpoint.cspm ]] || fail "$got/$f: not in the uninterrupted run"
  done
  "$python" - "$ref/summary.json" "$got/summary.json" <<'EOF' || fail "$got/summary.json differs"
import json, sys
def strip(j):  # timings and the facts of who ran it when: not results
    if isinstance(j, dict):
        return {k: strip(v) for k, v in j.items()
                if k not in ("run", "threads", "wall_seconds", "phase_seconds")
                and "per_second" not in k}
    return [strip(v) for v in j] if isinstance(j, list) else j
a, b = (strip(json.load(open(p))) for p in sys.argv[1:])
if a != b:
    for k in a:
        if a.get(k) != b.get(k): print("differs:", k, a.get(k), b.get(k), file=sys.stderr)
    sys.exit(1)
EOF
}

# kill_and_resume NAME DECK KILLS THREADS ARGS...: the uninterrupted run, then one killed up to
# KILLS times (each at a random moment after a checkpoint exists) and resumed (on THREADS
# threads) each time; again with shorter delays while no kill came before the run's end.
kill_and_resume() {
  local name=$1 deck=$2 kills=$3 threads=$4
  shift 4
  local ref=$scratch/$name.ref dir=$scratch/$name start end
  start=$(date +%s%N)
  "$cspm" run "$deck" -o "$ref" --no-progress "$@" >"$scratch/$name.ref.log" 2>&1 ||
    fail "$name: the uninterrupted run failed: $(tail -3 "$scratch/$name.ref.log")"
  end=$(date +%s%N)
  local bound=$(((end - start) / 1000000 / (kills + 1) + 1)) k=0 rc pid delay attempt
  for attempt in 1 2 3 4 5 6; do
    rm -rf "$dir"
    local cmd=("$cspm" run "$deck" -o "$dir" --no-progress "$@")
    k=0
    while true; do
      "${cmd[@]}" >>"$scratch/$name.log" 2>&1 &
      pid=$!
      if ((k < kills)); then
        # A random moment of the run's remaining part, once its folder has a checkpoint.
        while kill -0 $pid 2>/dev/null && [[ ! -f $dir/checkpoint.cspm ]]; do sleep 0.01; done
        delay=$((RANDOM % bound))
        sleep "$(printf '%d.%03d' $((delay / 1000)) $((delay % 1000)))"
        kill -9 $pid 2>/dev/null || true
      fi
      rc=0
      wait $pid || rc=$?
      ((rc == 0)) && break
      # Killed after its summary said completed (its last file): the run is done, and resume
      # would refuse it.
      ((rc == 137)) && grep -q '"status": "completed"' "$dir/summary.json" 2>/dev/null && break
      ((rc == 137)) || fail "$name: run ended with exit code $rc: $(tail -3 "$scratch/$name.log")"
      k=$((k + 1))
      cmd=("$cspm" resume "$dir" --no-progress --threads "$threads")  # the --set are stored
    done
    ((k > 0)) && break
    bound=$((bound / 2 + 1))  # the run ended before its kill: kill sooner
  done
  ((k > 0)) || fail "$name: no kill came before the run's end in 6 attempts"
  compare_runs "$ref" "$dir"
  echo "$name: killed $k time(s) and resumed, identical to the uninterrupted run (at ${SECONDS} s)"
}

tube=(--set simulation.t_end=0.1 --set output.times="0.03 0.06" --set scene.particles=400
  --set output.checkpoint_interval=0.01)
kill_and_resume tube "$root/share/decks/shock_tube_1d.ini" 3 1 "${tube[@]}"
piston=(--set wall.left.velocity=0 --set wall.right.motion=free_piston --set wall.right.mass=1
  --set simulation.t_end=0.3 --set output.times="0.1 0.2" --set scene.particles=400
  --set output.checkpoint_interval=0.03)
kill_and_resume piston "$root/share/decks/piston_1d.ini" 3 2 "${piston[@]}"
# A wall that starts moving when the shock arrives (the constant law's start, reflection_probe).
moving=(--set output.checkpoint_interval=0.06)
kill_and_resume moving "$root/share/decks/shock_tube_1d_moving_wall_0p2.ini" 2 1 "${moving[@]}"
grep -q "starts moving" "$scratch/moving.ref.log" || fail "moving: the wall never started moving"
ex2d=(--set simulation.t_end=0.02 --set output.times=0.01 --set scene.spacing=0.05
  --set output.checkpoint_interval=0.004 --threads 1)
kill_and_resume ex2d "$root/share/decks/explosion_2d_finite_wall.ini" 3 2 "${ex2d[@]}"

echo "==> SIGTERM: exit code 4, status interrupted, a checkpoint, resumed to the same result"
term=(--set simulation.t_end=0.2 --set output.times=0.025 --set simulation.dt=1e-5)  # ~1 s: the signal comes within 0.25 s of the first frame
dir=$scratch/term
"$cspm" run "$root/share/decks/shock_tube_1d.ini" -o "$dir" --no-progress "${term[@]}" \
  >"$scratch/term.log" 2>&1 &
pid=$!
while kill -0 $pid 2>/dev/null && [[ ! -f $dir/particles_00000.vtu ]]; do sleep 0.01; done
sleep "$(printf "0.%02d" $((RANDOM % 20 + 5)))"
kill -TERM $pid 2>/dev/null || true
rc=0
wait $pid || rc=$?
((rc == 4)) || fail "SIGTERM: exit code $rc, expected 4: $(tail -3 "$scratch/term.log")"
grep -q '"status": "interrupted"' "$dir/summary.json" || fail "SIGTERM: summary not interrupted"
grep -q "checkpoint written, .cspm resume $dir. continues the run" "$scratch/term.log" ||
  fail "SIGTERM: the message does not say how to continue: $(tail -3 "$scratch/term.log")"
[[ -f $dir/checkpoint.cspm ]] || fail "SIGTERM: no checkpoint"
"$cspm" resume "$dir" --no-progress --threads 2 >>"$scratch/term.log" 2>&1 ||
  fail "SIGTERM: resume failed: $(tail -3 "$scratch/term.log")"
"$cspm" run "$root/share/decks/shock_tube_1d.ini" -o "$scratch/term.ref" --no-progress \
  "${term[@]}" >/dev/null 2>&1 || fail "SIGTERM: the uninterrupted run failed"
compare_runs "$scratch/term.ref" "$dir"
echo "SIGTERM: exit 4, interrupted, resumed, identical (at ${SECONDS} s)"

echo "==> a changed deck, a truncated checkpoint, no checkpoint, an ended run, no folder: clear errors (exit 2)"
expect_error() {  # expect_error PATTERN COMMAND...
  local pattern=$1 rc=0
  shift
  "$@" >"$scratch/err.out" 2>"$scratch/err.txt" || rc=$?
  ((rc == 2)) || fail "$* gave exit code $rc, expected 2"
  grep -q -- "$pattern" "$scratch/err.txt" || fail "$*: expected '$pattern' in: $(cat "$scratch/err.txt")"
}
cp -r "$scratch/tube" "$scratch/bad"
"$cspm" run "$root/share/decks/shock_tube_1d.ini" -o "$scratch/ck" --no-progress "${tube[@]}" \
  --set simulation.t_end=0.03 >/dev/null 2>&1 || fail "a short run with a checkpoint failed"
# A completed run keeps its last checkpoint, but continuing it would repeat its end.
expect_error "ck: the run ended completed at t = 0.03 (.*summary.json): there is nothing to continue" \
  "$cspm" resume "$scratch/ck" --no-progress
cp "$scratch/ck/checkpoint.cspm" "$scratch/bad/"
sed -i 's/"status": "completed"/"status": "interrupted"/' "$scratch/bad/summary.json"
expect_error "\[scene\] particles = \[400.0\] in the checkpoint, \[300.0\] now" \
  "$cspm" resume "$scratch/bad" --no-progress --set scene.particles=300
[[ -f $scratch/bad/summary.json ]] || fail "a restart that failed its checks removed files"
size=$(stat -c %s "$scratch/bad/checkpoint.cspm")
truncate -s $((size / 2)) "$scratch/bad/checkpoint.cspm"
expect_error "checkpoint.cspm: the checkpoint is $((size / 2)) bytes, its header says $size" \
  "$cspm" resume "$scratch/bad" --no-progress
rm "$scratch/bad/checkpoint.cspm"
expect_error "checkpoint.cspm: no checkpoint" "$cspm" resume "$scratch/bad" --no-progress
expect_error "none: no such folder" "$cspm" resume "$scratch/none" --no-progress
echo "PASS"
