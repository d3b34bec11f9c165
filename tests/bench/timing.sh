# timing.sh: host wall-clock helpers for the bench scripts (sourced).

# bench_wall LABEL CMD...: host seconds of one run of CMD (stdout
# discarded); a failing CMD stops the script with LABEL named.
bench_wall() {
    local label=$1 t0 t1
    shift
    t0=$(date +%s.%N)
    "$@" >/dev/null || { echo "bench: '$label' failed" >&2; exit 1; }
    t1=$(date +%s.%N)
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }'
}

# bench_best OLD NEW: the smaller of two times (OLD empty: NEW).
bench_best() {
    awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", (a != "" && a + 0 < b + 0) ? a : b }'
}
