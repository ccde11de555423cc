#!/usr/bin/env bash
# Puts Debian's ParaView (packages paraview, python3-paraview) into a folder, unpacked, for the
# ParaView test: installing python3-paraview would remove libvtk9-dev (via python3-vtk9).
# Usage: get_paraview.sh DEST
#   apt-get download + dpkg -x of both packages into DEST (DEST/usr/bin/pvpython), once: a DEST
#   that holds them already is kept. libvtk9-dev brings the libraries they link (Qt, GDAL, HDF5,
#   ...) but libXcursor; rendering needs Xvfb too: .ci/run installs xvfb xauth libxcursor1.
#   Exit code 1 when the packages cannot be downloaded (no registry, no apt-get update yet).
set -euo pipefail

if [[ $# -ne 1 || -z $1 ]]; then
  echo "usage: $0 DEST" >&2
  exit 2
fi
dest=$1
packages=(paraview python3-paraview)
stamp=$dest/.cspm-unpacked  # written last: a DEST without it is incomplete

if [[ -f $stamp && -x $dest/usr/bin/pvpython ]]; then
  echo "ParaView already in $dest: $(tr '\n' ' ' <"$stamp")"
  exit 0
fi
if ! command -v apt-get >/dev/null || ! command -v dpkg-deb >/dev/null; then
  echo "get_paraview.sh: no apt-get/dpkg-deb (not Debian)" >&2
  exit 1
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# apt-get download runs as the _apt user when it can: let it write the folder
chmod 0777 "$work"
if ! (cd "$work" && apt-get download "${packages[@]}") >"$work/download.log" 2>&1; then
  echo "get_paraview.sh: apt-get download ${packages[*]} failed:" >&2
  tail -5 "$work/download.log" >&2
  exit 1
fi

rm -rf "$dest.partial" "$dest"
mkdir -p "$dest.partial"
versions=()
for deb in "$work"/*.deb; do
  dpkg -x "$deb" "$dest.partial"
  versions+=("$(dpkg-deb -f "$deb" Package)=$(dpkg-deb -f "$deb" Version)")
done
if [[ ! -x $dest.partial/usr/bin/pvpython ]]; then
  echo "get_paraview.sh: no pvpython in ${packages[*]}" >&2
  exit 1
fi
printf '%s\n' "${versions[@]}" >"$dest.partial/.cspm-unpacked"
mv "$dest.partial" "$dest"
echo "ParaView unpacked in $dest: ${versions[*]}"
