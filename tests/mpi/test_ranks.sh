#!/bin/bash
# Distributed runs (docs/developer/distributed.md): DECK on 1, 2 and 4 ranks against the single
# process, final.csv compared by particle id; with --pvtu, the frames read back with VTK's parallel
# reader. Usage: test_ranks.sh CSPM SCRATCH DECK [--pvtu] [--set ...]
set -euo pipefail
cspm=$1 scratch=$2 deck=$3
shift 3
pvtu=0
if [[ ${1:-} == --pvtu ]]; then
  pvtu=1
  shift
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
# Ranks that wait yield the core (4 ranks on the 2 of a CI machine), no network interface needed.
mpi=(mpirun --oversubscribe --mca mpi_yield_when_idle 1 --mca btl self,vader)
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$scratch" && mkdir -p "$scratch"
"$cspm" run "$deck" "$@" -o "$scratch/single" --no-progress >"$scratch/single.log" 2>&1
for n in 1 2 4; do
  if ! timeout 120 "${mpi[@]}" -np "$n" "$cspm" run "$deck" "$@" -o "$scratch/np$n" --no-progress \
    >"$scratch/np$n.log" 2>&1; then
    echo "FAIL: $n ranks:"
    tail -20 "$scratch/np$n.log"
    exit 1
  fi
  # Identical: every row of every neighbour list is summed in the single process's order and
  # every reduction that feeds the state is a minimum (the tolerance is 0, not a round-off).
  /usr/bin/python3 "$here/compare_final.py" "$scratch/single/final.csv" "$scratch/np$n/final.csv" 0
  if ((pvtu)); then
    /usr/bin/python3 "$here/read_pvtu.py" "$scratch/np$n" "$n"
  fi
done
echo "OK: $deck on 1, 2 and 4 ranks"
