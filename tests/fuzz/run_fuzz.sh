#!/usr/bin/env bash
# Runs the deck fuzzer (cspm_fuzz_deck of a CSPM_FUZZ=ON build) for SECONDS, seeded with the
# shipped decks, the hostile corpus's base decks and XML twins of all of them; a finding (a
# crash, a sanitizer report, an internal error, a timeout, out of memory) fails with its input
# kept in WORK/findings. Usage: run_fuzz.sh BUILD_DIR SECONDS [WORK] [more libFuzzer options]
set -euo pipefail
build="${1:?usage: run_fuzz.sh BUILD_DIR SECONDS [WORK] [libFuzzer options]}"
seconds="${2:?}" work="${3:-$build/fuzz}"
shift $(($# < 3 ? $# : 3))
src="$(cd "$(dirname "$0")/../.." && pwd)"
mkdir -p "$work/seeds" "$work/corpus" "$work/findings"
# An INI deck's XML twin: sections become elements under <cspm>, keys their children.
ini_to_xml() {
  awk 'BEGIN { print "<cspm>" }
       { sub(/[ \t]+[;#].*/, ""); sub(/^[ \t]+/, ""); sub(/[ \t\r]+$/, "") }
       /^[;#]/ || $0 == "" { next }
       /^\[/ { if (s != "") print "</" s ">"; s = substr($0, 2, length($0) - 2); print "<" s ">"; next }
       { k = $0; sub(/[ \t]*=.*/, "", k); v = $0; sub(/^[^=]*=[ \t]*/, "", v)
         print "<" k ">" v "</" k ">" }
       END { if (s != "") print "</" s ">"; print "</cspm>" }' "$1"
}
for f in "$src"/share/decks/*.ini "$src"/share/decks/*.xml "$src"/share/decks/scaling/*.ini \
  "$src"/tests/hostile/cases/*.ini "$src"/tests/hostile/cases/*.xml; do
  name=$(basename "$(dirname "$f")")_$(basename "$f")
  cp "$f" "$work/seeds/$name"
  [[ $f == *.ini ]] && ini_to_xml "$f" >"$work/seeds/${name%.ini}.xml"
done
# One worker; -timeout: an input answered in more than 30 s is a hang (a deck takes < 1 s).
exec "$build/bin/cspm_fuzz_deck" -max_total_time="$seconds" -timeout=30 -print_final_stats=1 \
  -dict="$src/tests/fuzz/deck.dict" -artifact_prefix="$work/findings/" "$@" \
  "$work/corpus" "$work/seeds"
