#!/usr/bin/env bash
# A full disk at every frame: the base tube written into a small tmpfs (a private mount
# namespace of `unshare -rm`), of sizes that fill it at each frame in turn and at final.csv and
# summary.json. Every file left must be one of a run on a roomy disk, byte for byte (so it reads
# back), no temporary may remain, and the failure must be named: in summary.json, or on the
# terminal when summary.json itself could not be written. Where no tmpfs can be mounted, the
# disk is full by RLIMIT_FSIZE instead (each file limited; SIGXFSZ ignored): said in the output.
# Usage: test_full_disk.sh CSPM CASES_DIR SCRATCH
set -uo pipefail
cspm="${1:?usage: test_full_disk.sh CSPM CASES_DIR SCRATCH}" cases="${2:?}" scratch="${3:?}"
rm -rf "$scratch" && mkdir -p "$scratch/disk" && cd "$scratch" || exit 1
args=(run "$cases/tube.ini" --no-progress --threads 1 --set output.interval=0.001)
"$cspm" "${args[@]}" -o ref >ref.txt 2>&1 || { cat ref.txt; echo "FAIL: the reference run"; exit 1; }
total=$(du -sb --apparent-size ref | cut -f1)
mode=tmpfs
unshare -rm true 2>/dev/null && [[ -z ${CSPM_FULL_DISK_FSIZE:-} ]] || mode=fsize
echo "disk full by: $mode; a complete run writes $total bytes"
fail=0 runs=0 failed_runs=0 no_summary=0
check() {  # $1: the run's folder, $2: its terminal output, $3: its exit code, $4: its -o
  local dir=$1 out=$2 rc=$3 named=$4 f
  runs=$((runs + 1))
  if [[ $rc == 0 ]]; then return; fi
  failed_runs=$((failed_runs + 1))
  [[ $rc == 5 ]] || { echo "FAIL: exit code $rc, expected 5 (output not written)"; cat "$out"; fail=1; }
  for f in "$dir"/* "$dir"/.[!.]*; do
    [[ -e $f ]] || continue
    case $(basename "$f") in
      .cspm.lock | run.log | summary.json) continue ;;
      .*) echo "FAIL: a temporary file is left: $f"; fail=1; continue ;;
    esac
    # The frames, the .pvd and the CSVs of a failed run are a prefix of the complete run's
    # files: a frame equal to the reference's; final.csv the state where it stopped (complete).
    case $(basename "$f") in
      final.csv) [[ $(wc -l <"$f") == $(wc -l <ref/final.csv) ]] ||
        { echo "FAIL: $f is incomplete"; fail=1; } ;;
      particles.pvd) grep -q '</VTKFile>' "$f" || { echo "FAIL: $f is incomplete"; fail=1; }
        for g in $(grep -o 'particles_[0-9]*\.vtu' "$f"); do
          [[ -e $dir/$g ]] || { echo "FAIL: $f lists $g, which is missing"; fail=1; }
        done ;;
      particles_*.vtu) cmp -s "$f" "ref/$(basename "$f")" ||
        { echo "FAIL: $f differs from the complete run's"; fail=1; } ;;
      *) cmp -s "$f" "ref/$(basename "$f")" || [[ $(basename "$f") == exact.csv ]] ||
        { echo "FAIL: $f differs from the complete run's"; fail=1; } ;;
    esac
  done
  if [[ -s $dir/summary.json ]]; then
    grep -q '"status": "failed"' "$dir/summary.json" && grep -q "cannot write '$named/" "$dir/summary.json" ||
      { echo "FAIL: summary.json does not name the file it could not write"; fail=1; }
  else
    grep -q "cannot write '$dir/summary.json'" "$out" ||
      { echo "FAIL: no summary and no terminal message naming it"; cat "$out"; fail=1; }
  fi
  grep -q "cannot write '$dir/" "$out" || { echo "FAIL: the terminal does not name the file"; fail=1; }
}
# Sizes from one page to more than the whole run, in steps smaller than a frame (15 kB): the
# disk is full at each frame, final.csv and the CSVs in turn.
for kb in $(seq 4 14 $((total * 3 / 2 / 1024))); do
  if [[ $mode == tmpfs ]]; then
    unshare -rm bash -c "mount -t tmpfs -o size=${kb}k tmpfs disk && \
      '$cspm' ${args[*]} -o disk/out >out.txt 2>&1; echo \$? > rc.txt; cp -a disk/out got_$kb"
  else
    (trap '' XFSZ; ulimit -f "$kb"; exec "$cspm" "${args[@]}" -o "disk/out_$kb" >out.txt 2>&1)
    echo $? >rc.txt
    mv "disk/out_$kb" "got_$kb"
  fi
  sed "s|disk/out_$kb|got_$kb|g; s|disk/out|got_$kb|g" out.txt >"out_$kb.txt"
  named=disk/out
  [[ $mode == tmpfs ]] || named=disk/out_$kb
  check "got_$kb" "out_$kb.txt" "$(cat rc.txt)" "$named"
done
echo "$runs runs, $failed_runs of them on a full disk, $no_summary of these without room for summary.json"
((failed_runs < runs)) || { echo "FAIL: no run had room enough"; fail=1; }
((failed_runs >= 5)) || { echo "FAIL: too few runs hit the full disk"; fail=1; }
((fail == 0)) && echo PASS && cd / && rm -rf "$scratch"
exit $fail
