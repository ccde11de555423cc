#!/usr/bin/env bash
# Prints the checksum of the plugin contract: the installed headers (core/include/cspm) with
# comments and all whitespace taken out, so that only a change of their code changes it.
# Usage: abi_checksum.sh [SOURCE_DIR]   (record the result in core/plugin_abi.sha256)
# The compiler that strips the comments is $CXX, or g++.
set -euo pipefail
src="${1:-$(dirname "$0")/../..}"
cxx="${CXX:-g++}"
cd "$src/core/include"
headers=$(find cspm -name '*.hpp' -o -name '*.hpp.in' | LC_ALL=C sort)
for header in $headers; do
  echo "== $header"
  # -fpreprocessed: comments removed, nothing expanded. The version header's ABI number is the
  # record itself, so it does not count.
  "$cxx" -std=c++20 -w -fpreprocessed -dD -E -P -x c++ "$header" |
    grep -v '^#define CSPM_PLUGIN_ABI_VERSION ' | tr -d ' \t\n'
  echo
done | sha256sum | cut -d' ' -f1
