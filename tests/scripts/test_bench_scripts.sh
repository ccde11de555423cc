#!/usr/bin/env bash
# share/scripts/thread_scaling.sh and ab_bench.sh on the 400-particle tube: one round each must
# print its figures, and a deck that does not exist must fail. Skipped (77) without 2 cores or
# taskset. Usage: test_bench_scripts.sh CSPM
set -euo pipefail
cspm="$1"
here="$(cd "$(dirname "$0")/../.." && pwd)"
deck="$here/share/decks/scaling/shock_tube_1d_400.ini"
if [ "$(nproc)" -lt 2 ] || ! command -v taskset > /dev/null; then exit 77; fi
out="$(bash "$here/share/scripts/thread_scaling.sh" -c "$cspm" "$deck" 1)"
echo "$out"
grep -Eq '^round 1: core0 [0-9.]+ s, core1 [0-9.]+ s \([0-9.]+x\), 2 threads [0-9.]+ s: .*efficiency [0-9.]+$' <<<"$out"
out="$(bash "$here/share/scripts/ab_bench.sh" "$cspm" "$cspm" "$deck" 2 --threads 1)"
echo "$out"
[ "$(grep -c '^round [12]: old [0-9.]* s, new [0-9.]* s$' <<<"$out")" = 2 ]
grep -Eq '^median: old [0-9.]+ s, new [0-9.]+ s, new/old [0-9.]+$' <<<"$out"
if bash "$here/share/scripts/ab_bench.sh" "$cspm" "$cspm" "$here/no_such_deck.ini" 1 2> /dev/null; then
  echo "ab_bench.sh did not fail on a missing deck" >&2
  exit 1
fi
echo OK
