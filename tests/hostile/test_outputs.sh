#!/usr/bin/env bash
# test_outputs.sh: every writer against every kind of target (the rule of
# io/outfile.h). A regular file is replaced whole, keeping its mode; a
# symbolic link is followed and its target replaced (the link stays a
# link); a device, a FIFO, "-" and /dev/stdout are written in place and
# stay what they are; /dev/full fails with exit 1 and stays a device; a
# missing directory fails and creates nothing; a failure leaves the old
# file and no temporary.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../cli/lib.sh"
cd "$here/../.." || exit 1
export DELTASIM_MACHINE=$PWD/machine/delta.ini

# The writers: a name, then the command with @ where the target goes.
writers=(
    "render-exr|render teapot --size 2 --width 32 -o @"
    "render-png|render teapot --size 2 --width 32 --png @"
    "run-exr|run teapot --size 2 --width 32 --procs 4 --scheme dpfsl -o @"
    "run-png|run teapot --size 2 --width 32 --procs 4 --scheme dpfsl --png @"
    "run-trace|run teapot --size 2 --width 32 --procs 4 --scheme dpfsl --trace @"
    "run-timeline|run teapot --size 2 --width 32 --procs 4 --scheme dpfsl --timeline @"
    "run-links|run teapot --size 2 --width 32 --procs 4 --scheme dpfsl --links @"
    "run-links-csv|run teapot --size 2 --width 32 --procs 4 --scheme dpfsl --links-csv @"
    "run-mosaic|run teapot --size 2 --width 32 --procs 4 --scheme dpfsl --mosaic @"
    "run-report|run teapot --size 2 --width 32 --procs 4 --scheme dpfsl --report @"
    "plot|plot tests/fixtures/plot-sweep.csv -o @"
    "scene-nff|scene teapot --size 2 --nff-out @"
    "sweep-csv|sweep teapot --size 2 --width 32 --schemes dpfsl --procs 4 --csv @"
    "traffic-csv|net traffic --mesh 1x2 --load 0.01 --warmup 10 --window 200 --drain 100 --csv @"
    "traffic-png|net traffic --mesh 1x2 --load 0.01 --warmup 10 --window 200 --drain 100 --png @"
    "sweep-plan|sweep teapot --size 2 --width 32 --schemes dpfsl --procs 4,8 --plan @"
    "sweep-slurm|sweep teapot --size 2 --width 32 --schemes dpfsl --procs 4,8 --slurm @"
    "merge-csv|merge $TMP/cells --csv @"
)
# the cell merge-csv reads (a sweep of one cell)
"$DS" sweep teapot --size 2 --width 32 --schemes dpfsl --procs 4 --outdir "$TMP/cells" --cell 1 \
    2>/dev/null

# run_writer SPEC TARGET: the writer's command with TARGET; status in $rc,
# standard output in $TMP/out, errors in $TMP/err.
run_writer() {
    local cmd=${1#*|} words=() w
    for w in $cmd; do [ "$w" = @ ] && words+=("$2") || words+=("$w"); done
    "$DS" "${words[@]}" >"$TMP/out" 2>"$TMP/err"
    rc=$?
}

# no_temporaries NAME DIR: nothing "*.tmp.*" left in DIR.
no_temporaries() {
    if compgen -G "$2/*.tmp.*" >/dev/null; then fail "$1" "a temporary left: $(ls "$2" | grep tmp)"
    else pass "$1"; fi
}

for spec in "${writers[@]}"; do
    name=${spec%%|*}
    d=$TMP/$name
    mkdir -p "$d"

    # a new name: written, mode 0666 less the umask
    run_writer "$spec" "$d/new"
    if [ "$rc" -eq 0 ] && [ -f "$d/new" ] && [ -s "$d/new" ]; then pass "${name}_new"
    else fail "${name}_new" "exit $rc, $(head -c 200 "$TMP/err")"; fi
    expect_eq "${name}_new_mode" "$(stat -c %a "$d/new")" "$(printf '%o' $((0666 & ~0$(umask))))"

    # a regular file: replaced, its mode kept
    echo old >"$d/old" && chmod 640 "$d/old"
    run_writer "$spec" "$d/old"
    if [ "$rc" -eq 0 ] && [ "$(head -c 4 "$d/old")" != "old" ]; then pass "${name}_replaced"
    else fail "${name}_replaced" "exit $rc or still the old content"; fi
    expect_eq "${name}_mode_kept" "$(stat -c %a "$d/old")" 640

    # a symbolic link: still a link, its target replaced
    echo old >"$d/target" && ln -sf target "$d/link"
    run_writer "$spec" "$d/link"
    if [ "$rc" -eq 0 ] && [ -L "$d/link" ] && [ "$(head -c 4 "$d/target")" != "old" ]; then
        pass "${name}_symlink_followed"
    else fail "${name}_symlink_followed" "exit $rc; link $(stat -c %F "$d/link")"; fi
    # a dangling one: its target made
    ln -sf made "$d/dangling"
    run_writer "$spec" "$d/dangling"
    if [ "$rc" -eq 0 ] && [ -L "$d/dangling" ] && [ -s "$d/made" ]; then pass "${name}_dangling"
    else fail "${name}_dangling" "exit $rc"; fi

    # /dev/null: written in place, still a device
    run_writer "$spec" /dev/null
    if [ "$rc" -eq 0 ] && [ -c /dev/null ]; then pass "${name}_dev_null"
    else fail "${name}_dev_null" "exit $rc, $(stat -c %F /dev/null)"; fi

    # /dev/full: a write error, exit 1, the device untouched (as root too)
    run_writer "$spec" /dev/full
    if [ "$rc" -eq 1 ] && [ -c /dev/full ] && grep -q "/dev/full" "$TMP/err"; then
        pass "${name}_dev_full"
    else fail "${name}_dev_full" "exit $rc, $(stat -c %F /dev/full), $(head -c 200 "$TMP/err")"; fi

    # a FIFO: its reader gets the whole output, the FIFO stays a FIFO
    mkfifo "$d/fifo"
    cat "$d/fifo" >"$d/from-fifo" &
    reader=$!
    run_writer "$spec" "$d/fifo"
    # a writer that failed before opening it leaves the reader waiting:
    # open it once for writing, which ends the reader at once
    if kill -0 "$reader" 2>/dev/null && [ "$rc" -ne 0 ]; then : >"$d/fifo"; fi
    wait "$reader"
    if [ "$rc" -eq 0 ] && [ -p "$d/fifo" ] && cmp -s "$d/from-fifo" "$d/new"; then
        pass "${name}_fifo"
    else fail "${name}_fifo" "exit $rc, $(stat -c %F "$d/fifo"), same as a file: $(cmp "$d/from-fifo" "$d/new" 2>&1)"; fi

    # "-" and /dev/stdout: standard output, whole, before anything the
    # command prints about its run
    for out in - /dev/stdout; do
        run_writer "$spec" "$out"
        if [ "$rc" -eq 0 ] && cmp -s <(head -c "$(stat -c %s "$d/new")" "$TMP/out") "$d/new"; then
            pass "${name}_stdout_${out//\//_}"
        else fail "${name}_stdout_${out//\//_}" "exit $rc, $(head -c 200 "$TMP/err")"; fi
    done

    # a directory that does not exist: an error naming it, nothing made
    run_writer "$spec" "$d/no/such/dir/f"
    if [ "$rc" -ne 0 ] && grep -q "no/such/dir/f" "$TMP/err" && [ ! -e "$d/no" ]; then
        pass "${name}_missing_dir"
    else fail "${name}_missing_dir" "exit $rc"; fi

    # a directory as the target: an error, the directory as it was
    mkdir -p "$d/adir"
    run_writer "$spec" "$d/adir"
    if [ "$rc" -ne 0 ] && [ -d "$d/adir" ] && [ -z "$(ls -A "$d/adir")" ]; then pass "${name}_directory"
    else fail "${name}_directory" "exit $rc"; fi

    no_temporaries "${name}_no_temporaries" "$d"
done
