#!/bin/bash
# Checkpoints on several ranks (docs/user/running-on-mpi.md): a run on 2 ranks stopped by SIGTERM
# to one rank after its first checkpoint (status interrupted, exit 4 on every rank, the command
# that continues it in the message), resumed on 4 ranks; another killed with SIGKILL, resumed in
# one process. Both end with the uninterrupted single process's final.csv (tolerance 0: the
# checkpoint holds every rank's particles, and the sums do not depend on the cut) and results.
# Usage: test_resume.sh CSPM SCRATCH DECK [--set ...]  (DECK an absolute path: the checkpoint's)
set -uo pipefail
cspm=$1 scratch=$2 deck=$3
shift 3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
mpi=(mpirun --oversubscribe --mca mpi_yield_when_idle 1 --mca btl self,vader)
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$scratch" && mkdir -p "$scratch"
fail() {
  echo "FAIL: $*"
  exit 1
}
every=(--set output.checkpoint_interval=0.02)  # in the reference too: the same deck values
"$cspm" run "$deck" "$@" "${every[@]}" -o "$scratch/ref" --no-progress >"$scratch/ref.log" 2>&1 ||
  fail "the single process failed: $(tail -3 "$scratch/ref.log")"

# stopped NAME SIGNAL: a run on 2 ranks, SIGNAL to its rank 1 once a checkpoint exists.
stopped() {
  local name=$1 sig=$2 rc=0 pid
  local dir=$scratch/$name
  shift 2
  "${mpi[@]}" -np 2 "$cspm" run "$deck" "$@" "${every[@]}" -o "$dir" --no-progress >"$dir.log" 2>&1 &
  local mpirun=$!
  while kill -0 $mpirun 2>/dev/null && [[ ! -f $dir/checkpoint.cspm ]]; do sleep 0.02; done
  pid=$(pgrep -P $mpirun -f "cspm run" | tail -1)  # a rank (mpirun starts them)
  [[ -n $pid ]] && kill "-$sig" "$pid"
  wait $mpirun || rc=$?
  echo "$name: mpirun exit $rc after SIG$sig to process $pid"
  [[ -f $dir/checkpoint.cspm ]] || fail "$name: no checkpoint"
}
stopped term TERM "$@"
grep -q '"status": "interrupted"' "$scratch/term/summary.json" ||
  fail "SIGTERM: not interrupted: $(tail -3 "$scratch/term.log")"
grep -q "mpirun -np 2 cspm resume $scratch/term" "$scratch/term.log" ||
  fail "SIGTERM: the log does not say how to continue: $(tail -3 "$scratch/term.log")"
"${mpi[@]}" -np 4 "$cspm" resume "$scratch/term" --no-progress >"$scratch/term.resume.log" 2>&1 ||
  fail "the resume on 4 ranks failed: $(tail -5 "$scratch/term.resume.log")"

stopped kill KILL "$@"
"$cspm" resume "$scratch/kill" --no-progress >"$scratch/kill.resume.log" 2>&1 ||
  fail "the resume in one process failed: $(tail -5 "$scratch/kill.resume.log")"

bad=0
for run in term kill; do
  /usr/bin/python3 "$here/compare_final.py" "$scratch/ref/final.csv" "$scratch/$run/final.csv" 0 &&
    /usr/bin/python3 "$here/compare_summary.py" "$scratch/ref/summary.json" \
      "$scratch/$run/summary.json" || bad=1
done
((bad == 0)) || fail "a resumed run differs from the uninterrupted one"
echo "OK: $deck stopped on 2 ranks, resumed on 4 and on 1"
