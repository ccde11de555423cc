#!/usr/bin/env bash
# ABI test: the plugin contract's checksum (share/scripts/abi_checksum.sh) must be the one
# core/plugin_abi.sha256 records for the current CSPM_PLUGIN_ABI_VERSION, and CHANGELOG.md must
# have an entry for that version. A changed public header without a bump fails here.
# Usage: test_abi_checksum.sh SOURCE_DIR
set -euo pipefail
src="${1:?usage: test_abi_checksum.sh SOURCE_DIR}"
abi=$(sed -n 's/^#define CSPM_PLUGIN_ABI_VERSION \([0-9]*\).*/\1/p' "$src/core/include/cspm/version.hpp.in")
[[ -n $abi ]] || { echo "FAIL: no CSPM_PLUGIN_ABI_VERSION in core/include/cspm/version.hpp.in"; exit 1; }
read -r recorded_abi recorded_sum <"$src/core/plugin_abi.sha256"
sum=$("$src/share/scripts/abi_checksum.sh" "$src")
echo "plugin ABI $abi, public headers' checksum $sum"
if [[ $sum != "$recorded_sum" || $abi != "$recorded_abi" ]]; then
  cat <<MSG
FAIL: the public headers (core/include/cspm) changed since ABI $recorded_abi was recorded
(recorded checksum $recorded_sum). If a plugin built against the old headers could break,
bump CSPM_PLUGIN_ABI_VERSION in core/include/cspm/version.hpp.in and add a CHANGELOG.md entry
"Plugin ABI N" saying what changed; then record the new pair:
  echo "\$(sed -n 's/^#define CSPM_PLUGIN_ABI_VERSION //p' core/include/cspm/version.hpp.in) \$(share/scripts/abi_checksum.sh)" > core/plugin_abi.sha256
(docs/developer/abi-policy.md)
MSG
  exit 1
fi
grep -q "Plugin ABI $abi\b" "$src/CHANGELOG.md" ||
  { echo "FAIL: CHANGELOG.md has no entry 'Plugin ABI $abi'"; exit 1; }
echo "PASS"
