#!/usr/bin/env bash
# Runs the shipped studies (share/studies/*.ini, or those named) with `cspm study` and copies
# their charts to docs/images/study_<name>_<chart>.png; cached cases are not rerun.
# Usage: share/scripts/run_studies.sh [CSPM] [STUDY ...]   (CSPM default: build/bin/cspm)
# Environment: JOBS (default 2), OUT (default build/studies).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cspm=${1:-$root/build/bin/cspm}
shift || true
out=${OUT:-$root/build/studies}
studies=("$@")
((${#studies[@]})) || studies=("$root"/share/studies/*.ini)
mkdir -p "$root/docs/images"
for study in "${studies[@]}"; do
  name=$(basename "$study" .ini)
  echo "==> $name"
  /usr/bin/time -f "$name: %e s" "$cspm" study "$study" --jobs "${JOBS:-2}" -o "$out/$name"
  for png in "$out/$name"/*.png; do
    cp "$png" "$root/docs/images/study_${name}_$(basename "$png")"
  done
done
