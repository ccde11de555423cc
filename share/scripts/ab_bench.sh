#!/usr/bin/env bash
# Compares two builds on a host whose speed drifts: alternates `cspm bench` of OLD and NEW (two
# cspm executables, each from its own build tree) round by round, prints each round's minimum
# wall times of --repeat 5, then the medians over the rounds and NEW/OLD.
# Usage: ab_bench.sh OLD NEW DECK [ROUNDS [BENCH ARGS...]], e.g.
#   ab_bench.sh ../before/build/bin/cspm build/bin/cspm share/decks/scaling/explosion_2d_1e4.ini 7 --threads 1
set -euo pipefail
old="${1:?usage: ab_bench.sh OLD NEW DECK [ROUNDS [BENCH ARGS...]]}"
new="${2:?usage: ab_bench.sh OLD NEW DECK [ROUNDS [BENCH ARGS...]]}"
deck="${3:?usage: ab_bench.sh OLD NEW DECK [ROUNDS [BENCH ARGS...]]}"
rounds="${4:-7}"
shift $(($# < 4 ? $# : 4))
# shellcheck source=bench_lib.sh
source "$(dirname "$0")/bench_lib.sh"
olds=() news=()
for r in $(seq "$rounds"); do
  a="$(min_wall "$old" bench "$deck" --repeat 5 --log-level warn "$@")"
  b="$(min_wall "$new" bench "$deck" --repeat 5 --log-level warn "$@")"
  [ -n "$a" ] && [ -n "$b" ] || { echo "ab_bench.sh: no wall time in cspm bench's output" >&2; exit 1; }
  echo "round $r: old $a s, new $b s"
  olds+=("$a") news+=("$b")
done
median() { printf '%s\n' "$@" | sort -g | awk '{v[NR] = $1} END {print NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
mo="$(median "${olds[@]}")" mn="$(median "${news[@]}")"
awk -v a="$mo" -v b="$mn" 'BEGIN { printf "median: old %.4f s, new %.4f s, new/old %.3f\n", a, b, b / a }'
