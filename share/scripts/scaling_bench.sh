#!/usr/bin/env bash
# Runs `cspm bench` over the scaling decks (share/decks/scaling/): the 1D tube from 400 to 12800
# particles, the 2D explosion at ~1e4, 1e5, 1e6 particles and the 3D one at ~1e4, 1e5.
# Usage: scaling_bench.sh [CSPM] [ARGS] (CSPM defaults to build/bin/cspm; ARGS are passed on,
# e.g. --threads 1 --repeat 5).
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
cspm="${1:-$here/build/bin/cspm}"
shift || true
for n in 400 800 1600 3200 6400 12800; do
  "$cspm" bench "$here/share/decks/scaling/shock_tube_1d_$n.ini" --log-level warn "$@"
done
for n in 1e4 1e5 1e6; do
  repeat=3
  [ "$n" = 1e6 ] && repeat=1
  "$cspm" bench "$here/share/decks/scaling/explosion_2d_$n.ini" --repeat "$repeat" --log-level warn "$@"
done
for n in 1e4 1e5; do
  "$cspm" bench "$here/share/decks/scaling/explosion_3d_$n.ini" --repeat 3 --log-level warn "$@"
done
