#!/usr/bin/env bash
# docs/reference/plugins.md is `cspm plugins --format markdown` of this build: fails with the
# difference and the command that regenerates it when the checked-in copy is stale (a plugin, a
# parameter or a description changed, or a family was added).
# Usage: test_plugin_reference.sh <cspm program> <checked-in plugins.md>
set -euo pipefail
if [[ $# -ne 2 ]]; then
  echo "usage: $0 <cspm program> <checked-in plugins.md>" >&2
  exit 2
fi
cspm=$1
reference=$2
[[ -x $cspm ]] || { echo "FAIL: no cspm program $cspm" >&2; exit 1; }
[[ -f $reference ]] || { echo "FAIL: no checked-in reference $reference" >&2; exit 1; }

# Only the plugins of this build: no extra folders from the environment.
generated=$(mktemp)
trap 'rm -f "$generated"' EXIT
env -u CSPM_PLUGIN_PATH "$cspm" plugins --format markdown >"$generated" ||
  { echo "FAIL: cspm plugins --format markdown failed" >&2; exit 1; }

if ! diff -u --label "$reference (checked in)" --label "cspm plugins --format markdown" \
  "$reference" "$generated"; then
  echo >&2
  echo "FAIL: $reference is stale. Regenerate it with:" >&2
  echo "  env -u CSPM_PLUGIN_PATH $cspm plugins --format markdown > $reference" >&2
  exit 1
fi
echo "$reference is up to date"
