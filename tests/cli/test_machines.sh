#!/usr/bin/env bash
# test_machines.sh: the hypothetical bigger meshes of Delta nodes
# (machine/delta-64x64.ini, delta-128x128.ini) keep every node and link
# figure of delta.ini, give a default shape to every power of two up to
# their size, and run a partition of the Delta's size to the Delta's
# numbers (docs/machine.md, "Beyond the Delta").
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
cd "$here/../.." || exit 1

for m in 64x64 128x128; do
    f=machine/delta-$m.ini
    # from [cpu] on, byte for byte the Delta's
    if cmp -s <(sed -n '/^\[cpu\]/,$p' "$f") <(sed -n '/^\[cpu\]/,$p' machine/delta.ini); then
        pass "machines_${m}_delta_figures"
    else
        fail "machines_${m}_delta_figures" "$f differs from delta.ini from [cpu] on"
    fi
    expect_match "machines_${m}_says_hypothetical" "$f" '^name = .*hypothetical'
    rows=${m%x*} cols=${m#*x}
    expect_match "machines_${m}_rows" "$f" "^rows = $rows\$"
    expect_match "machines_${m}_cols" "$f" "^cols = $cols\$"
done

# every power of two from 1 to the mesh's size has a default shape: ask
# for each (a shape the file lacks is an error before anything runs)
check_shapes() { # name machine largest
    local bad= p=1
    while [ "$p" -le "$3" ]; do
        "$DS" sweep teapot --size 1 --schemes dpfsl --procs "$p" --machine "$2" \
            --width 8 --max-host-memory 64G --plan "$TMP/p$p.plan" >"$TMP/out" 2>"$TMP/err" ||
            bad="$bad $p"
        p=$((p * 2))
    done
    expect_eq "$1" "$bad" ""
}
check_shapes machines_64x64_shapes machine/delta-64x64.ini 4096
check_shapes machines_128x128_shapes machine/delta-128x128.ini 16384
expect_status machines_64x64_has_no_8192 2 "$DS" run teapot --size 1 --procs 8192 --scheme dpfsl \
    --machine machine/delta-64x64.ini --width 8
expect_match machines_64x64_8192_named "$TMP/err" '8192'

# a Delta-sized partition: the Delta's numbers, only the name differs,
# once the big file's header window is set to the Delta file's (none)
strip_host() { sed 's/"machine": "[^"]*"//; s/"wall_s": [^,]*//; s/"host_peak_rss_mb": [^,]*//'; }
"$DS" run teapot --size 2 --procs 64 --scheme dpfsl --width 64 --json \
    --machine machine/delta.ini | strip_host >"$TMP/d.json"
"$DS" run teapot --size 2 --procs 64 --scheme dpfsl --width 64 --json \
    --machine machine/delta-128x128.ini --set simulation.header_window_ps=0 | strip_host >"$TMP/b.json"
if [ -s "$TMP/d.json" ] && cmp -s "$TMP/d.json" "$TMP/b.json"; then
    pass machines_delta_partition_same_numbers
else
    fail machines_delta_partition_same_numbers "$(diff "$TMP/d.json" "$TMP/b.json" | head -c 300)"
fi
# and with the window, a 1,024-node frame within 0.5 % of the stepwise one
frame_of() { "$DS" run tree --procs 1024 --scheme dpfsl --machine machine/delta-64x64.ini --json "$@" |
    sed -n 's/.*"frame_ps": \([0-9]*\).*/\1/p'; }
f_step=$(frame_of --set simulation.header_window_ps=0)
f_win=$(frame_of)
if [ -n "$f_step" ] && [ -n "$f_win" ] &&
    awk -v a="$f_step" -v b="$f_win" 'BEGIN { d = (b - a) / a; exit !(d < 0.005 && d > -0.005) }'; then
    pass machines_header_window_frame_close
else
    fail machines_header_window_frame_close "stepwise $f_step ps, with the window $f_win ps"
fi

# the BookSim2 reference file has the Delta's nodes: from [nx] on it is
# delta.ini without the calibration record
f=machine/booksim-mesh16.ini
if cmp -s <(sed -n '/^\[nx\]/,$p' "$f") \
    <(sed -n '/^\[nx\]/,$p' machine/delta.ini | sed '/^; >>> calibration/,/^; <<< calibration/d'); then
    pass machines_booksim_delta_nodes
else
    fail machines_booksim_delta_nodes "$f differs from delta.ini from [nx] on"
fi
