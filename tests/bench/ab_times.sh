#!/usr/bin/env bash
# ab_times.sh OLD NEW ROUNDS ARGS...: the best host wall time of
# `OLD ARGS` and of `NEW ARGS` over ROUNDS rounds, each round running both
# once, alternating, so that a slow spell of a shared host hits both alike.
# For a host-side change: e.g.
#   bash tests/bench/ab_times.sh /tmp/deltasim-old ./deltasim 9 \
#       run tree --procs 512 --scheme dpfsl --json
set -u
if [ $# -lt 4 ]; then
    echo "usage: ab_times.sh OLD NEW ROUNDS ARGS..." >&2
    exit 2
fi
old=$1 new=$2 rounds=$3
shift 3
case $rounds in '' | *[!0-9]* | 0) echo "ab_times.sh: ROUNDS must be 1 or more" >&2; exit 2 ;; esac
. "$(dirname "$0")/timing.sh"
best_old= best_new=
for ((r = 0; r < rounds; r++)); do
    t=$(bench_wall old "$old" "$@") || exit 1
    best_old=$(bench_best "$best_old" "$t")
    t=$(bench_wall new "$new" "$@") || exit 1
    best_new=$(bench_best "$best_new" "$t")
done
echo "old $best_old s, new $best_new s (best of $rounds alternating): $*"
