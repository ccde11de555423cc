#!/usr/bin/env bash
# Prints the checksum of the plugin contract: the installed headers (core/include/cspm) with
# comments and whitespace taken out, so that only a change of their code changes it.
# Usage: abi_checksum.sh [SOURCE_DIR]   (record the result in core/plugin_abi.sha256)
set -euo pipefail
src="${1:-$(dirname "$0")/../..}"
cd "$src/core/include"
find cspm -name '*.hpp' -o -name '*.hpp.in' | LC_ALL=C sort | while read -r header; do
  echo "== $header"
  # -fpreprocessed: comments removed, nothing expanded; the version header's ABI number and its
  # history comment are the record itself, so only its code counts.
  g++ -std=c++20 -fpreprocessed -dD -E -P -x c++ "$header" 2>/dev/null |
    grep -v '^#define CSPM_PLUGIN_ABI_VERSION ' | tr -s ' \t\n' '   '
  echo
done | sha256sum | cut -d' ' -f1
