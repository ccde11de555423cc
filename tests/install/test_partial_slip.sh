#!/usr/bin/env bash
# Builds the out-of-tree plugin partial_slip (written from docs/plugin-guide.md alone) against an
# installed cspm and checks it with the installed binary: friction = 0 changes nothing (final.csv
# byte-identical to the run without it); friction = 1 removes the tangential velocity at the wall.
# Usage: test_partial_slip.sh <cspm build folder> <scratch folder>
set -u
if [ $# -ne 2 ]; then echo "usage: $0 <cspm build folder> <scratch folder>" >&2; exit 2; fi
build=$(cd "$1" && pwd) || exit 2
scratch=$2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
failures=0
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

rm -rf "$scratch" && mkdir -p "$scratch" && scratch=$(cd "$scratch" && pwd) || exit 2
prefix=$scratch/prefix
unset CSPM_PLUGIN_PATH  # only the prefix's plugins and the deck's library

# 1. Install, then configure and build the plugin against the prefix only.
if ! cmake --install "$build" --prefix "$prefix" >"$scratch/install.log" 2>&1; then
  cat "$scratch/install.log"; fail "cmake --install $build --prefix $prefix"; exit 1
fi
pass "installed to $prefix"
if ! cmake -S "$here/partial_slip" -B "$scratch/plugin" -DCMAKE_BUILD_TYPE=Release \
       -DCMAKE_PREFIX_PATH="$prefix" >"$scratch/plugin.log" 2>&1 ||
   ! cmake --build "$scratch/plugin" >>"$scratch/plugin.log" 2>&1; then
  cat "$scratch/plugin.log"; fail "building the plugin against $prefix"; exit 1
fi
lib=$scratch/plugin/cspm_partial_slip.so
[ -f "$lib" ] && pass "built $lib" || { fail "no $lib"; exit 1; }
cspm=$prefix/bin/cspm
if CSPM_PLUGIN_PATH=$scratch/plugin "$cspm" plugins partial_slip 2>&1 | grep -q friction; then
  pass "cspm plugins partial_slip lists it"
else
  fail "cspm plugins partial_slip"
fi

# 2. A short, coarse 2D explosion next to the infinite wall x = wall_x (gas on its left): the
# spacing 0.05 puts the first column half a spacing from the wall, inside the contact reach.
cp "$here/../../share/decks/explosion_2d_infinite_wall.ini" "$scratch/deck.ini" || exit 2
wall_x=0.7
common=(--set simulation.t_end=0.2 --set scene.spacing=0.05 --set scene.wall_x=$wall_x
        --set output.times= --no-progress -q)
slip=(--set plugins.libraries="$lib" --set "boundaries.list=zero_normal_velocity partial_slip")
run() {  # run OUT_NAME ARGS...: a completed run, or a FAIL line
  local out=$scratch/$1; shift
  if "$cspm" run "$scratch/deck.ini" "${common[@]}" "$@" -o "$out" >"$out.log" 2>&1; then
    return 0
  fi
  cat "$out.log"; fail "cspm run $* (exit code in $out.log)"; return 1
}
run plain && run free "${slip[@]}" --set boundary.partial_slip.friction=0 &&
  run stick "${slip[@]}" --set boundary.partial_slip.friction=1 || exit 1

# (1) friction = 0: free slip, the state is the one without the treatment.
if cmp "$scratch/plain/final.csv" "$scratch/free/final.csv"; then
  pass "friction = 0: final.csv byte-identical to the run without partial_slip"
else
  fail "friction = 0: final.csv differs from the run without partial_slip"
fi

# (2) friction = 1: mean |v_y| (tangential; the wall is at rest) of the particles in contact
# with the wall (closer than 1 x dn = sqrt(m/rho)) at the end.
mean_vt() {  # columns x,y,vx,vy,rho,p,u,h,m
  awk -F, -v wx=$wall_x 'NR == 1 { next }
    { d = wx - $1; if (d < sqrt($9 / $5)) { s += ($4 < 0 ? -$4 : $4); n++ } }
    END { if (n < 10) print "nan"; else printf "%.6g\n", s / n }' "$1"
}
vt_free=$(mean_vt "$scratch/free/final.csv")
vt_stick=$(mean_vt "$scratch/stick/final.csv")
contacts=$(grep -o '"partial_slip_contacts": *[0-9.e+]*' "$scratch/stick/summary.json" |
           grep -o '[0-9.e+]*$')
echo "mean |v_t| at the wall: friction 0: $vt_free, friction 1: $vt_stick; contacts: $contacts"
if awk -v a="$vt_free" -v b="$vt_stick" 'BEGIN { exit !(a != "nan" && b != "nan" &&
                                                       a > 0.01 && b < 0.01 * a) }'; then
  pass "friction = 1: tangential velocity at the wall $vt_stick << $vt_free (friction = 0)"
else
  fail "friction = 1: tangential velocity at the wall $vt_stick vs $vt_free (friction = 0)"
fi
if awk -v c="${contacts:-0}" 'BEGIN { exit !(c > 0) }'; then
  pass "summary.json partial_slip_contacts = $contacts"
else
  fail "summary.json has no partial_slip_contacts > 0"
fi

[ $failures -eq 0 ] && echo "PASS: all partial_slip checks" || echo "FAIL: $failures check(s)"
exit $((failures > 0))
