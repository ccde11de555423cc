#!/usr/bin/env bash
# One case of the hostile-input corpus (tests/hostile/cases.txt): runs its command in a fresh
# scratch folder and checks the exit code, that the output names what the table says (fixed
# strings), and that nothing crashed, hung or called the user's mistake an internal error.
# Usage: run_case.sh CASES_TXT NAME CSPM FIXTURE_DIR SCRATCH
set -uo pipefail
table="${1:?usage: run_case.sh CASES_TXT NAME CSPM FIXTURE_DIR SCRATCH}" name="${2:?}"
export CSPM="${3:?}" FIX="${4:?}"
scratch="${5:?}/$name"
export CASES="${table%/*}/cases"
export DECKS="$CASES/../../../share/decks"
line=$(grep -E "^$name[[:space:]]*\|" "$table")
[[ -n $line ]] || { echo "FAIL: no case '$name' in $table"; exit 1; }
IFS='|' read -r _ want fragments command <<<"$line"
want=${want//[[:space:]]/}
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 1
# A hang is a failure, not a stuck suite: 20 s is ten times the slowest case.
start=$EPOCHREALTIME
timeout -k 5 20 bash -c "$command" >out.txt 2>&1
rc=$?
elapsed=$(printf '%.2f' "$(bc <<<"$EPOCHREALTIME - $start")")
echo "\$ $command"
cat out.txt
echo "exit code $rc (expected $want), ${elapsed} s"
fail=0
[[ $rc == 124 || $rc == 137 ]] && { echo "FAIL: hang (killed after 20 s)"; fail=1; }
# A crash the table expects (a plugin's own segfault) is checked by its exit code and output.
((rc > 128 && rc != 137 && rc != want)) && { echo "FAIL: crash (signal $((rc - 128)))"; fail=1; }
[[ $rc == "$want" ]] || { echo "FAIL: exit code $rc, expected $want"; fail=1; }
if [[ $want != 1 ]] && grep -q "internal error:" out.txt; then
  echo "FAIL: an internal error for the user's input"
  fail=1
fi
# A sanitizer build's report (ASan, LSan, UBSan) fails the case whatever the exit code.
if grep -qE "ERROR: (Address|Leak)Sanitizer|runtime error:" out.txt; then
  echo "FAIL: a sanitizer finding"
  fail=1
fi
output=$(<out.txt)
fragments="$fragments ;; "
while [[ $fragments == *" ;; "* ]]; do
  f=${fragments%%" ;; "*} fragments=${fragments#*" ;; "}
  f=${f#"${f%%[![:space:]]*}"} f=${f%"${f##*[![:space:]]}"}  # trimmed
  [[ -z $f || $output == *"$f"* ]] || { echo "FAIL: the output does not contain: $f"; fail=1; }
done
((fail == 0)) && echo "PASS" && rm -rf "$scratch"
exit $fail
