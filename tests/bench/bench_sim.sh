#!/usr/bin/env bash
# Host cost of a simulated frame against the serial render it contains:
# `deltasim render tree` and a 512-node DPFSL frame of the tree, both timed
# whole (scene generation included) on the host. Prints both wall times,
# their ratio (target <= 2) and the run's peak memory (target < 1 GiB).
# Then the same pair with glibc's malloc on transparent huge pages
# (GLIBC_TUNABLES=glibc.malloc.hugetlb=1): where first-touch page faults
# are dear (a virtual machine), they are most of `render`'s time, and this
# second ratio is the one closer to a host where they are cheap.
# Each time is the best of BENCH_ROUNDS (default 5) rounds, each round
# running the four commands once, so that a slow spell of a shared host
# hits them alike.
set -u
DS=${DS:-./deltasim}
rounds=${BENCH_ROUNDS:-5}
case $rounds in '' | *[!0-9]* | 0) echo "bench-sim: BENCH_ROUNDS must be 1 or more" >&2; exit 2 ;; esac

. "$(dirname "$0")/timing.sh"

run_json=$("$DS" run tree --procs 512 --scheme dpfsl --json) || exit 1
render_s= run_s= render_h= run_h=
for ((r = 0; r < rounds; r++)); do
    t=$(bench_wall render "$DS" render tree --json) || exit 1
    render_s=$(bench_best "$render_s" "$t")
    t=$(bench_wall run "$DS" run tree --procs 512 --scheme dpfsl --json) || exit 1
    run_s=$(bench_best "$run_s" "$t")
    t=$(GLIBC_TUNABLES=glibc.malloc.hugetlb=1 bench_wall "huge-page render" \
        "$DS" render tree --json) || exit 1
    render_h=$(bench_best "$render_h" "$t")
    t=$(GLIBC_TUNABLES=glibc.malloc.hugetlb=1 bench_wall "huge-page run" \
        "$DS" run tree --procs 512 --scheme dpfsl --json) || exit 1
    run_h=$(bench_best "$run_h" "$t")
done
rss=$(printf '%s\n' "$run_json" | grep -o '"host_peak_rss_mb": [0-9.e+]*' | sed 's/.*: //')
events=$(printf '%s\n' "$run_json" | grep -o '"events": [0-9]*' | sed 's/.*: //')
ratio=$(awk -v a="$run_s" -v b="$render_s" 'BEGIN { printf "%.2f", a / b }')
ratio_h=$(awk -v a="$run_h" -v b="$render_h" 'BEGIN { printf "%.2f", a / b }')
thp=$(sed -n 's/.*\[\(.*\)\].*/\1/p' /sys/kernel/mm/transparent_hugepage/enabled 2>/dev/null)
echo "best of $rounds rounds"
echo "render tree (serial):         $render_s s host"
echo "run tree, 512 nodes, dpfsl:   $run_s s host ($events events)"
echo "ratio run / render:           $ratio (target <= 2)"
echo "run peak memory:              $(printf '%.0f' "$rss") MB (target < 1024)"
echo "malloc on huge pages (glibc.malloc.hugetlb=1, kernel THP: ${thp:-unknown}):"
echo "  render $render_h s, run $run_h s, ratio $ratio_h"
