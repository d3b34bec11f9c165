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
# hits them alike. Last, a 4,096-node DPFSL frame of the tree on the
# hypothetical 64x64 mesh (machine/delta-64x64.ini), best of
# BENCH_BIG_ROUNDS (default 3), against the same serial render (target
# <= 15), with the events the engine counted per simulated message for
# both frames: what grows with P when the host cost per message does.
# With BENCH_HUGE=1, last a 16,384-node frame on the hypothetical 128x128
# mesh (machine/delta-128x128.ini), best of BENCH_HUGE_ROUNDS (default 3),
# against the same render (target <= 150) with its peak memory (target
# < 1 GiB).
set -u
DS=${DS:-./deltasim}
rounds=${BENCH_ROUNDS:-5}
case $rounds in '' | *[!0-9]* | 0) echo "bench-sim: BENCH_ROUNDS must be 1 or more" >&2; exit 2 ;; esac

. "$(dirname "$0")/timing.sh"
big_rounds=${BENCH_BIG_ROUNDS:-3}
case $big_rounds in '' | *[!0-9]* | 0) echo "bench-sim: BENCH_BIG_ROUNDS must be 1 or more" >&2; exit 2 ;; esac
big_machine=$(dirname "$0")/../../machine/delta-64x64.ini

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
big_json=$("$DS" run tree --procs 4096 --scheme dpfsl --machine "$big_machine" --json) || exit 1
big_s=
for ((r = 0; r < big_rounds; r++)); do
    t=$(bench_wall "run 4096" "$DS" run tree --procs 4096 --scheme dpfsl --machine "$big_machine" \
        --json) || exit 1
    big_s=$(bench_best "$big_s" "$t")
done
# field NAME JSON: a number of a run's JSON
field() { printf '%s\n' "$2" | grep -o "\"$1\": [0-9.e+]*" | sed 's/.*: //'; }
rss=$(field host_peak_rss_mb "$run_json")
events=$(field events "$run_json")
per_msg=$(awk -v e="$events" -v m="$(field messages "$run_json")" 'BEGIN { printf "%.1f", e / m }')
big_rss=$(field host_peak_rss_mb "$big_json")
big_events=$(field events "$big_json")
big_per_msg=$(awk -v e="$big_events" -v m="$(field messages "$big_json")" 'BEGIN { printf "%.1f", e / m }')
big_ratio=$(awk -v a="$big_s" -v b="$render_s" 'BEGIN { printf "%.2f", a / b }')
ratio=$(awk -v a="$run_s" -v b="$render_s" 'BEGIN { printf "%.2f", a / b }')
ratio_h=$(awk -v a="$run_h" -v b="$render_h" 'BEGIN { printf "%.2f", a / b }')
thp=$(sed -n 's/.*\[\(.*\)\].*/\1/p' /sys/kernel/mm/transparent_hugepage/enabled 2>/dev/null)
echo "best of $rounds rounds"
echo "render tree (serial):         $render_s s host"
echo "run tree, 512 nodes, dpfsl:   $run_s s host ($events events, $per_msg a message)"
echo "ratio run / render:           $ratio (target <= 2)"
echo "run peak memory:              $(printf '%.0f' "$rss") MB (target < 1024)"
echo "malloc on huge pages (glibc.malloc.hugetlb=1, kernel THP: ${thp:-unknown}):"
echo "  render $render_h s, run $run_h s, ratio $ratio_h"
echo "run tree, 4096 nodes (hypothetical 64x64 mesh), dpfsl, best of $big_rounds:"
echo "  $big_s s host ($big_events events, $big_per_msg a message), ratio to render $big_ratio (target <= 15),"
echo "  peak memory $(printf '%.0f' "$big_rss") MB"
if [ "${BENCH_HUGE:-0}" = 1 ]; then
    huge_machine=$(dirname "$0")/../../machine/delta-128x128.ini
    huge_json=$("$DS" run tree --procs 16384 --scheme dpfsl --machine "$huge_machine" --json) ||
        exit 1
    huge_rounds=${BENCH_HUGE_ROUNDS:-3}
    case $huge_rounds in '' | *[!0-9]* | 0)
        echo "bench-sim: BENCH_HUGE_ROUNDS must be 1 or more" >&2
        exit 2
        ;;
    esac
    huge_s=
    for ((r = 0; r < huge_rounds; r++)); do
        t=$(bench_wall "run 16384" "$DS" run tree --procs 16384 --scheme dpfsl \
            --machine "$huge_machine" --json) || exit 1
        huge_s=$(bench_best "$huge_s" "$t")
    done
    huge_events=$(field events "$huge_json")
    huge_per_msg=$(awk -v e="$huge_events" -v m="$(field messages "$huge_json")" \
        'BEGIN { printf "%.1f", e / m }')
    huge_ratio=$(awk -v a="$huge_s" -v b="$render_s" 'BEGIN { printf "%.1f", a / b }')
    huge_mib=$(awk -v m="$(field host_peak_rss_mb "$huge_json")" 'BEGIN { printf "%.0f", m }')
    echo "run tree, 16384 nodes (hypothetical 128x128 mesh), dpfsl, best of $huge_rounds:"
    echo "  $huge_s s host ($huge_events events, $huge_per_msg a message), ratio to render $huge_ratio (target <= 150),"
    echo "  peak memory $huge_mib MB (target < 1024)"
fi
