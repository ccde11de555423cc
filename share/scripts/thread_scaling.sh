#!/usr/bin/env bash
# Two-thread scaling of a deck, told apart from the host's own limits: per round, `cspm bench`
# on 1 thread pinned to core 0, pinned to core 1, then on 2 threads (minimum wall time of
# --repeat runs each); the speed-up against each core, the bound 1 + T0/T1 that two cores of
# those speeds allow (against core 0), and the efficiency T_ideal / T_2 with T_ideal =
# 1 / (1/T0 + 1/T1). Usage: thread_scaling.sh [-c CSPM] DECK [ROUNDS [BENCH ARGS...]]
# (CSPM defaults to build/bin/cspm; e.g. thread_scaling.sh share/decks/scaling/explosion_2d_1e4.ini 5).
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
cspm="$here/build/bin/cspm"
if [ "${1:-}" = -c ]; then cspm="$2"; shift 2; fi
deck="${1:?usage: thread_scaling.sh [-c CSPM] DECK [ROUNDS [BENCH ARGS...]]}"
rounds="${2:-3}"
shift $(($# < 2 ? $# : 2))
[ "$(nproc)" -ge 2 ] || { echo "thread_scaling.sh: needs 2 cores, this machine has $(nproc)" >&2; exit 1; }
# shellcheck source=bench_lib.sh
source "$(dirname "$0")/bench_lib.sh"
for r in $(seq "$rounds"); do
  t0="$(min_wall taskset -c 0 "$cspm" bench "$deck" --repeat 5 --threads 1 --log-level warn "$@")"
  t1="$(min_wall taskset -c 1 "$cspm" bench "$deck" --repeat 5 --threads 1 --log-level warn "$@")"
  t2="$(min_wall "$cspm" bench "$deck" --repeat 5 --threads 2 --log-level warn "$@")"
  [ -n "$t0" ] && [ -n "$t1" ] && [ -n "$t2" ] || { echo "thread_scaling.sh: no wall time in cspm bench's output" >&2; exit 1; }
  awk -v a="$t0" -v b="$t1" -v c="$t2" -v r="$r" 'BEGIN {
    ideal = 1 / (1 / a + 1 / b)
    printf "round %d: core0 %.4f s, core1 %.4f s (%.3fx), 2 threads %.4f s: %.2fx core0, %.2fx core1; bound %.2fx; efficiency %.2f\n",
      r, a, b, b / a, c, a / c, b / c, a / ideal, ideal / c }'
done
