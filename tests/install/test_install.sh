#!/usr/bin/env bash
# Install test: installs the cspm build to a scratch prefix, builds the out-of-tree plugin example
# (share/examples/custom_motion, taken from the INSTALLED tree) against it and runs its deck.
# Usage: test_install.sh <cspm build folder> <scratch folder>
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 <cspm build folder> <scratch folder>" >&2
  exit 2
fi
build=$(cd "$1" && pwd) || { echo "FAIL: no build folder $1" >&2; exit 1; }
scratch=$2

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
step() { echo "==> $*"; }

[[ -n $scratch && $scratch != / ]] || { echo "FAIL: bad scratch folder '$scratch'" >&2; exit 1; }
step "fresh scratch folder $scratch"
rm -rf "$scratch"
mkdir -p "$scratch"
scratch=$(cd "$scratch" && pwd)
prefix=$scratch/prefix
example=$scratch/example
out=$scratch/out

step "cmake --install $build --prefix $prefix"
cmake --install "$build" --prefix "$prefix" >"$scratch/install.log" 2>&1 ||
  { cat "$scratch/install.log" >&2; fail "cmake --install failed"; }
cspm=$prefix/bin/cspm
[[ -x $cspm ]] || fail "$cspm not installed"
[[ -f $prefix/lib/cmake/cspm/cspmConfig.cmake ]] || fail "CMake package not installed"

step "$cspm --version"
"$cspm" --version || fail "installed cspm --version failed"

step "$cspm plugins (built-ins from $prefix/lib/cspm/plugins)"
plugins_out=$(env -u CSPM_PLUGIN_PATH "$cspm" plugins) || fail "installed cspm plugins failed"
searched=$(grep "Plugin folders searched:" <<<"$plugins_out") ||
  fail "'cspm plugins' did not print the folders searched:"$'\n'"$plugins_out"
echo "$searched"
[[ $searched == *"$prefix/lib/cspm/plugins"* ]] ||
  fail "installed cspm does not search its own plugin folder $prefix/lib/cspm/plugins"
[[ $searched != *"$build/lib/cspm/plugins"* ]] ||
  fail "installed cspm searches the build tree's plugin folder $build/lib/cspm/plugins"
grep -q "elastic_impact" <<<"$plugins_out" || fail "built-in boundary plugins not listed"

step "installed headers: exactly the public SDK (core/include/cspm), no internal header"
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
public=$(cd "$source_dir/core/include" && find cspm -type f \( -name '*.hpp' -o -name '*.hpp.in' \) |
  sed 's/\.in$//' | LC_ALL=C sort)
installed=$(cd "$prefix/include" && find cspm -type f | LC_ALL=C sort)
if [[ $installed != "$public" ]]; then
  diff <(echo "$public") <(echo "$installed") >&2 || true
  fail "the installed headers (>) are not the public ones (<)"
fi
while read -r internal; do
  name=$(basename "$internal")
  if find "$prefix/include" -name "$name" | grep -q .; then fail "internal header $internal is installed"; fi
done < <(cd "$source_dir/core" && find internal src -name '*.hpp' 2>/dev/null)
[[ -f $prefix/share/doc/cspm/plugin-guide.md ]] || fail "the plugin guide is not installed"

src=$prefix/share/cspm/examples/custom_motion
step "copy the installed example $src to $example"
[[ -d $src ]] || fail "example not installed at $src"
cp -r "$src" "$example"

step "configure the example against $prefix"
cmake -S "$example" -B "$example/build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release >"$scratch/configure.log" 2>&1 ||
  { cat "$scratch/configure.log" >&2; fail "configuring the example failed"; }

step "build the example"
cmake --build "$example/build" >"$scratch/build.log" 2>&1 ||
  { cat "$scratch/build.log" >&2; fail "building the example failed"; }
cat "$scratch/build.log"
if grep -q "warning:" "$scratch/build.log"; then fail "the example plugin compiles with warnings"; fi
[[ -f $example/build/cspm_accelerated.so ]] || fail "no $example/build/cspm_accelerated.so"

step "$cspm check $example/accelerated_piston.ini"
check=$("$cspm" check "$example/accelerated_piston.ini") || fail "cspm check failed"
echo "$check"
grep -q "wall left: .*accelerated from t = 0" <<<"$check" || fail "check does not list the law"

step "$cspm run $example/accelerated_piston.ini -o $out --no-progress"
rc=0
"$cspm" run "$example/accelerated_piston.ini" -o "$out" --no-progress || rc=$?
[[ $rc -eq 0 ]] || fail "cspm run exited with $rc"
summary=$out/summary.json
[[ -f $summary ]] || fail "no $summary"
grep -q '"status": "completed"' "$summary" || fail "$summary does not say \"status\": \"completed\""
grep -q '"motion": "accelerated"' "$summary" || fail "$summary does not list the wall's law"
# The piston's work: 1/2 a t^2 = 0.5 m at t = 0.5 s pushes the gas, so energy goes in.
/usr/bin/python3 - "$summary" <<'PY' || fail "the piston put no energy into the gas"
import json, sys
e = json.load(open(sys.argv[1]))["conservation"]["energy"]
print(f"energy {e['initial']} -> {e['final']}, wall work {e['wall_work']}")
sys.exit(0 if e["final"] > e["initial"] * 1.05 and e["wall_work"] < 0 else 1)
PY

step "CSPM_PLUGIN_PATH=$example/build $cspm plugins accelerated"
desc=$(CSPM_PLUGIN_PATH=$example/build "$cspm" plugins accelerated) ||
  fail "cspm plugins accelerated failed"
echo "$desc"
grep -q "^  acceleration " <<<"$desc" || fail "the acceleration parameter is not listed"

echo "PASS: installed cspm builds and runs the out-of-tree plugin example"
