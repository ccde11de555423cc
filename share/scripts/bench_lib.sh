# Shared by thread_scaling.sh and ab_bench.sh (sourced, not run).
# min_wall CMD...: runs a `cspm bench` command and prints its minimum wall time [s] (from its
# "median wall time ... (min X, max Y)" line); its output goes to stderr if it fails.
min_wall() {
  local out
  out="$("$@" 2>&1)" || { echo "$out" >&2; return 1; }
  sed -n 's/^median wall time.*(min \([0-9.e+-]*\),.*/\1/p' <<<"$out"
}
