#!/bin/bash
# What distributed runs do not support yet is refused on several ranks before the run starts,
# with the deck's key and "not yet supported on several ranks": a symmetry plane, a checkpoint,
# a viscosity switch, an unchecked stabilizer. Usage: test_refused.sh CSPM SCRATCH DECKS_DIR
set -uo pipefail
cspm=$1 scratch=$2 decks=$3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
rm -rf "$scratch" && mkdir -p "$scratch"
fail=0
refused() {  # KEY DECK [--set ...]: the run must end with exit 2 and name KEY
  local key=$1 deck=$2
  shift 2
  mpirun --oversubscribe --mca btl self,vader -np 2 "$cspm" run "$decks/$deck" "$@" \
    -o "$scratch/run" --no-progress >"$scratch/log" 2>&1
  local code=$?
  if ((code == 0)) || ! grep -q "$key.* is not yet supported on several ranks" "$scratch/log" ||
    [[ -e $scratch/run/summary.json ]]; then
    echo "FAIL: $deck $*: exit $code, expected a refusal naming '$key':"
    cat "$scratch/log"
    fail=1
  else
    echo "refused: $(grep -m1 'not yet supported' "$scratch/log")"
  fi
}
refused "\[scene\] symmetry" explosion_2d_free_quarter.ini
refused "\[output\] checkpoint_interval" shock_tube_1d.ini --set output.checkpoint_interval=0.1
refused "\[stabilizer.artificial_viscosity\] switch" shock_tube_1d.ini \
  --set stabilizer.artificial_viscosity.switch=morris_monaghan
refused "\[stabilizers\] list" shock_tube_1d.ini --set stabilizers.list=reconstructed_viscosity
exit $fail
