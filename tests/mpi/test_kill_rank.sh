#!/bin/bash
# A distributed run whose rank 1 is killed (SIGKILL) mid-run ends, every rank, with an error that
# says so, within a minute: not a run that hangs in an exchange. Usage: test_kill_rank.sh CSPM
# SCRATCH DECK
set -uo pipefail
cspm=$1 scratch=$2 deck=$3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
rm -rf "$scratch" && mkdir -p "$scratch"
mpirun --oversubscribe --mca mpi_yield_when_idle 1 --mca btl self,vader -np 2 "$cspm" run "$deck" \
  -o "$scratch/run" --no-progress >"$scratch/run.log" 2>&1 &
launcher=$!
# The first frame is written once the ranks run their time loop.
for _ in $(seq 600); do
  [[ -e $scratch/run/particles_00000.pvtu ]] && break
  sleep 0.1
done
[[ -e $scratch/run/particles_00000.pvtu ]] || { echo "FAIL: no first frame"; cat "$scratch/run.log"; exit 1; }
ranks=($(pgrep -P "$launcher"))
if ((${#ranks[@]} != 2)); then
  echo "FAIL: expected the 2 ranks as children of mpirun, found: ${ranks[*]:-none}"
  exit 1
fi
kill -KILL "${ranks[1]}"
for _ in $(seq 600); do
  kill -0 "$launcher" 2>/dev/null || break
  sleep 0.1
done
if kill -0 "$launcher" 2>/dev/null; then
  echo "FAIL: the run still runs 60 s after a rank was killed"
  kill -KILL "$launcher" "${ranks[0]}" 2>/dev/null
  exit 1
fi
wait "$launcher"
code=$?
if ((code == 0)) || ! grep -q "signal 9" "$scratch/run.log"; then
  echo "FAIL: exit code $code, and the log does not name the killed rank:"
  cat "$scratch/run.log"
  exit 1
fi
for _ in $(seq 100); do kill -0 "${ranks[0]}" 2>/dev/null || break; sleep 0.1; done
kill -0 "${ranks[0]}" 2>/dev/null && { echo "FAIL: rank 0 still runs 10 s after mpirun ended"; ps -o pid,stat,cmd -p "${ranks[0]}"; exit 1; }
echo "OK: exit code $code; $(grep -m1 'signal 9' "$scratch/run.log")"
