# Shared set-up of the script tests (sourced): arguments <cspm program> <scratch folder>, fail,
# a skip (exit 77) without the Python modules, a fresh scratch folder and a PNG check.
# Sets cspm, scratch, root (the source tree) and python (${PYTHON:-/usr/bin/python3}).

if [[ $# -ne 2 ]]; then
  echo "usage: $0 <cspm program> <scratch folder>" >&2
  exit 2
fi
cspm=$1
scratch=$2
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
python=${PYTHON:-/usr/bin/python3}

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

[[ -x $cspm ]] || fail "no cspm program $cspm"
[[ -n $scratch && $scratch != / ]] || fail "bad scratch folder '$scratch'"

# require_python MODULE...: skip the test (exit 77) unless $python imports them all.
require_python() {
  local imports
  imports=$(IFS=,; echo "$*")
  if ! "$python" -c "import $imports" 2>/dev/null; then
    echo "SKIP: $python lacks one of: $*" >&2
    exit 77
  fi
}

fresh_scratch() {
  rm -rf "$scratch"
  mkdir -p "$scratch"
}

# check_png FILE [MIN_BYTES]: FILE exists, is a PNG and (if given) is larger than MIN_BYTES.
check_png() {
  [[ -f $1 ]] || fail "missing $1"
  if [[ $# -ge 2 ]]; then
    local size
    size=$(stat -c %s "$1")
    ((size > $2)) || fail "$1 is only $size bytes"
  fi
  [[ $(head -c 8 "$1" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "$1 is not a PNG"
}
