#!/usr/bin/env bash
# test_signals.sh: workers killed and signals during writes. A sweep whose
# worker is killed once runs the lost cell again and ends whole; one whose
# workers keep dying writes the cells that finished, marks and names the
# others and exits 1; SIGTERM or SIGINT to sweep, table2 or calibrate ends
# the workers with it, by the signal, with no temporary left and the old
# output untouched; a signal during the write of a large output leaves the
# old file as it was and no temporary.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../cli/lib.sh"
cd "$here/../.." || exit 1
export DELTASIM_MACHINE=$PWD/machine/delta.ini
set -m # background jobs in their own groups, SIGINT not ignored in them
work=$TMP/sig
mkdir -p "$work"
# cells of a second or so each: long enough to be caught running
sweep=(sweep teapot --size 20 --width 1536 --height 1536 --schemes dpf,dpfl --procs 256,512)

# wait_for COUNT SECONDS CMD...: poll CMD until it prints at least COUNT
# lines (or the time is up); its output on stdout
wait_for() {
    local want=$1 tries=$(($2 * 20)) out; shift 2
    while [ "$tries" -gt 0 ]; do
        out=$("$@" 2>/dev/null)
        [ -n "$out" ] && [ "$(printf '%s\n' "$out" | wc -l)" -ge "$want" ] && break
        sleep 0.05; tries=$((tries - 1))
    done
    printf '%s\n' "$out"
}

# gone NAME PID...: none of the processes is alive (zombies excluded)
gone() {
    local name=$1 alive=; shift
    for p in "$@"; do
        st=$(ps -o stat= -p "$p" 2>/dev/null)
        [ -n "$st" ] && [ "${st#Z}" = "$st" ] && alive="$alive $p"
    done
    expect_eq "$name" "$alive" ""
}

# no_temporaries NAME DIR
no_temporaries() {
    local left; left=$(find "$2" -name '*.tmp.*' | head -3)
    expect_eq "$1" "$left" ""
}

# 1. one worker killed once: the cell runs again, the sweep ends whole
"$DS" "${sweep[@]}" --csv "$work/once.csv" 2>"$work/once.err" &
parent=$!
victim=$(wait_for 1 20 pgrep -P $parent | head -1)
sleep 0.3
[ -n "$victim" ] && kill -KILL "$victim"
wait $parent 2>/dev/null
expect_eq killed_once_exit "$?" 0
expect_match killed_once_named "$work/once.err" 'P=[0-9]+: its worker was killed by signal 9 .*; running it once more'
expect_eq killed_once_rows "$(tail -n +2 "$work/once.csv" | grep -c ',16x\(16\|32\),')" 4
if grep -q failed "$work/once.csv"; then fail killed_once_none_failed "$(cat "$work/once.csv")"
else pass killed_once_none_failed; fi

# 2. workers killed as they come: the finished cells kept, the rest marked
"$DS" "${sweep[@]}" --csv "$work/many.csv" 2>"$work/many.err" &
parent=$!
wait_for 1 60 grep -F '[1/4]' "$work/many.err" >/dev/null
while kill -0 $parent 2>/dev/null; do
    pkill -KILL -P $parent 2>/dev/null
    sleep 0.05
done
wait $parent 2>/dev/null
expect_eq killed_many_exit "$?" 1
# (whichever cell finished first: under load it need not be the smallest)
expect_match killed_many_kept "$work/many.csv" '^teapot,dpfl?,(256|512),[^,]*,[^,]*,[^,]*,[^,]*,(yes|no),.*,16x(16|32),[0-9]'
expect_match killed_many_marked "$work/many.csv" ',failed,.*,,,,$'
expect_match killed_many_named "$work/many.err" 'P=[0-9]+: its worker was killed by signal 9 \(Killed: out of host memory, perhaps\)$'
expect_match killed_many_summary "$work/many.err" 'cells failed.*the others are written, these marked failed'
no_temporaries killed_many_no_temporaries "$work"

# 3. a signal to the parent: the workers end too, the old output stays.
# signalled NAME SIG FILE CMD...: CMD started with workers, sent SIG once
# they run, ends by SIG with its workers and leaves FILE as it was
signalled() {
    local name=$1 sig=$2 file=$3 before; shift 3
    before=$(cksum <"$file")
    "$@" >/dev/null 2>&1 &
    local parent=$!
    local workers; workers=$(wait_for 2 30 pgrep -P $parent)
    kill -"$sig" $parent
    wait $parent 2>/dev/null
    expect_eq "${name}_exit" "$?" $((128 + $(kill -l "$sig")))
    sleep 0.2
    # shellcheck disable=SC2086
    gone "${name}_workers_gone" $workers
    expect_eq "${name}_old_output" "$(cksum <"$file")" "$before"
    no_temporaries "${name}_no_temporaries" "$work"
}
echo "old results" >"$work/keep.csv"
for sig in TERM INT HUP; do
    signalled "sweep_$sig" $sig "$work/keep.csv" "$DS" "${sweep[@]}" --csv "$work/keep.csv"
done
# table2 and calibrate, whose cells are the paper's
echo "old table" >"$work/t2.csv"
signalled table2_term TERM "$work/t2.csv" "$DS" table2 --csv "$work/t2.csv"
cp machine/delta.ini machine/calibrate.ini "$work/"
signalled calibrate_int INT "$work/delta.ini" "$DS" calibrate --machine "$work/delta.ini"

# 4. a signal while large outputs are being written (a 4096 x 4096 frame
# as OpenEXR and PNG: seconds of encoding): the old files stay
for sig in TERM INT; do
    echo "old exr" >"$work/big.exr"
    echo "old png" >"$work/big.png"
    "$DS" render teapot --size 20 --width 4096 --height 4096 -o "$work/big.exr" \
        --png "$work/big.png" >/dev/null 2>&1 &
    parent=$!
    tmp=$(wait_for 1 60 find "$work" -name 'big.*.tmp.*')
    kill -$sig $parent
    wait $parent 2>/dev/null
    rc=$?
    if [ -z "$tmp" ]; then fail "write_${sig}_caught" "no temporary seen while the frame was written"
    else pass "write_${sig}_caught"; fi
    expect_eq "write_${sig}_exit" "$rc" $((128 + $(kill -l $sig)))
    expect_eq "write_${sig}_old_files" "$(cat "$work/big.exr" "$work/big.png")" "old exr
old png"
    no_temporaries "write_${sig}_no_temporaries" "$work"
done
