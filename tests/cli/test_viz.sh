#!/usr/bin/env bash
# Command-line checks of what observes a frame: `deltasim run --trace`
# (Chrome trace events), --timeline, --links / --links-csv (channel loads)
# and --mosaic (each node's sub-image beside the composited frame). The
# observers must not change the run; the trace must be valid JSON with a
# track per node whose state slices tile the frame, slices nested, time
# never going backwards, flows paired; the CSV has one row per channel;
# the pictures have the sizes of their layout. The checker is a small C
# program (tests/cli/viz_check.c) that the Makefile builds (make helpers)
# and names in $VIZ_CHECK.
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"

json_num() { grep -o "\"$2\": [0-9.e+-]*" "$1" | head -1 | sed 's/.*: //'; }
json_str() { grep -o "\"$2\": \"[^\"]*\"" "$1" | head -1 | sed 's/.*: "//; s/"$//'; }

CHECK=${VIZ_CHECK:-}
if [ -x "$CHECK" ]; then
    pass viz_checker_builds
else
    fail viz_checker_builds "no checker: run through make (make test-cli), which builds it"
    exit 0
fi

SMALL=(teapot --size 8 --width 64)

# The observers change nothing simulated: same times, messages and image.
# A run with hooks takes every node turn (a poll answered ahead of the
# clock would reach the hooks out of time order), so only the count of
# events may grow.
for scheme in dpfl dpfsl; do
    expect_status "viz_plain_$scheme" 0 "$DS" run "${SMALL[@]}" --procs 8 --mesh 2x4 \
        --scheme $scheme --json
    cp "$TMP/out" "$TMP/plain-$scheme.json"
    expect_status "viz_observed_$scheme" 0 "$DS" run "${SMALL[@]}" --procs 8 --mesh 2x4 \
        --scheme $scheme --json --trace "$TMP/$scheme.json" --timeline "$TMP/$scheme-tl.png" \
        --links "$TMP/$scheme-links.png" --links-csv "$TMP/$scheme-links.csv" \
        --mosaic "$TMP/$scheme-mosaic.png"
    cp "$TMP/out" "$TMP/obs-$scheme.json"
    for k in frame_ps render_ps compose_ps idle_ps messages bytes polls; do
        expect_eq "viz_same_${scheme}_$k" "$(json_num "$TMP/obs-$scheme.json" $k)" \
            "$(json_num "$TMP/plain-$scheme.json" $k)"
    done
    if [ "$(json_num "$TMP/plain-$scheme.json" events)" -le \
         "$(json_num "$TMP/obs-$scheme.json" events)" ]; then
        pass "viz_events_${scheme}"
    else
        fail "viz_events_${scheme}" "an observed run executed fewer events"
    fi
    expect_eq "viz_same_${scheme}_image" "$(json_str "$TMP/obs-$scheme.json" frame_hash)" \
        "$(json_str "$TMP/plain-$scheme.json" frame_hash)"

    # The trace: valid, one track per node, slices tile the frame; the
    # slowest node's state totals are the run's breakdown to the picosecond.
    slow=$(json_num "$TMP/plain-$scheme.json" slowest_node)
    if "$CHECK" trace "$TMP/$scheme.json" 8 "$slow" >"$TMP/check.out" 2>"$TMP/check.err"; then
        pass "viz_trace_valid_$scheme"
    else
        fail "viz_trace_valid_$scheme" "$(cat "$TMP/check.err")"
    fi
    expect_eq "viz_trace_breakdown_$scheme" "$(sed -n 's/^node [0-9]* //p' "$TMP/check.out")" \
        "render $(json_num "$TMP/plain-$scheme.json" render_ps) compose $(json_num \
        "$TMP/plain-$scheme.json" compose_ps) idle $(json_num "$TMP/plain-$scheme.json" idle_ps)"
    # every message is a flow, both ends
    msgs=$(json_num "$TMP/plain-$scheme.json" messages)
    expect_match "viz_trace_flows_$scheme" "$TMP/check.out" "flows $msgs/$msgs "
    if command -v jq >/dev/null; then
        if jq -e '.traceEvents | length > 0' "$TMP/$scheme.json" >/dev/null; then
            pass "viz_trace_jq_$scheme"; else fail "viz_trace_jq_$scheme" "jq rejects it"; fi
    fi

    # The CSV: header, one row per channel of the 2x4 mesh (2*2*3 + 2*4*1 = 20).
    expect_eq "viz_csv_header_$scheme" "$(head -1 "$TMP/$scheme-links.csv")" "from,to,bytes,busy_s"
    expect_eq "viz_csv_rows_$scheme" "$(($(wc -l <"$TMP/$scheme-links.csv") - 1))" 20
    expect_match "viz_csv_row_$scheme" "$TMP/$scheme-links.csv" '^"0,0","0,1",[0-9]+,[0-9]+\.[0-9]{12}$'
    total=$(awk -F, 'NR > 1 { s += $(NF-1) } END { print s + 0 }' "$TMP/$scheme-links.csv")
    if [ "$total" -gt 0 ]; then pass "viz_csv_bytes_$scheme"; else
        fail "viz_csv_bytes_$scheme" "no bytes on any channel"; fi

    # Pictures: the sizes of their layouts; the mosaic's
    # (margin 8, gap 4, separation 24: 8 + 4*64 + 3*4 + 24 + 64 + 8 wide).
    # timeline: 1200 x (160 + 10 a node); heat map: 140 px a node + 380 x 140 (the colour bar)
    expect_eq "viz_png_tl_$scheme" "$("$CHECK" png "$TMP/$scheme-tl.png")" "1200 240"
    expect_eq "viz_png_links_$scheme" "$("$CHECK" png "$TMP/$scheme-links.png")" "940 420"
    expect_eq "viz_mosaic_size_$scheme" "$("$CHECK" png "$TMP/$scheme-mosaic.png")" "372 148"
done

# A mesh of one row has no vertical channels: 2 * 7 rows.
expect_status viz_csv_1x8 0 "$DS" run "${SMALL[@]}" --procs 8 --mesh 1x8 --scheme dpf \
    --links-csv "$TMP/row.csv" --links "$TMP/row.png" --links-metric busy
expect_eq viz_csv_1x8_rows "$(($(wc -l <"$TMP/row.csv") - 1))" 14

# The mosaic's composited panel is the --png image, pixel for pixel, at
# its place (x = 8 + 2*64 + 4 + 24, y = 8 + (132 - 64) / 2).
expect_status viz_mosaic_4 0 "$DS" run "${SMALL[@]}" --procs 4 --scheme dpfsl \
    --png "$TMP/final.png" --mosaic "$TMP/m4.png"
expect_eq viz_mosaic_4_size "$("$CHECK" png "$TMP/m4.png")" "236 148"
expect_status viz_mosaic_4_final 0 "$CHECK" sub "$TMP/m4.png" 164 42 "$TMP/final.png"
# within a width: the largest tiles that fit 150 pixels are 25 across
expect_status viz_mosaic_narrow 0 "$DS" run "${SMALL[@]}" --procs 4 --scheme dpfl \
    --mosaic "$TMP/m4n.png" --mosaic-width 150
expect_eq viz_mosaic_narrow_size "$("$CHECK" png "$TMP/m4n.png")" "148 70"

# The cap: room for the state slices only leaves the rest out, says so,
# and the trace stays valid with every state slice.
"$CHECK" trace "$TMP/dpfsl.json" 8 >"$TMP/full.out"
states=$(sed -n 's/.*states \([0-9]*\).*/\1/p' "$TMP/full.out")
meta=$(sed -n 's/.*meta \([0-9]*\).*/\1/p' "$TMP/full.out")
expect_status viz_cap 0 "$DS" run "${SMALL[@]}" --procs 8 --mesh 2x4 --scheme dpfsl \
    --trace "$TMP/cap.json" --trace-max $((states + meta))
expect_match viz_cap_message "$TMP/err" "exceed the cap of $((states + meta)).*left out .*message flows"
if "$CHECK" trace "$TMP/cap.json" 8 >"$TMP/cap.out" 2>"$TMP/cap.err"; then pass viz_cap_valid
else fail viz_cap_valid "$(cat "$TMP/cap.err")"; fi
expect_match viz_cap_states "$TMP/cap.out" "states $states calls 0 instants 0 flows 0/0 counters 0 "

# Bad values exit 2 and write nothing; an unwritable trace exits 1 and
# leaves no temporary file.
expect_status viz_bad_metric 2 "$DS" run "${SMALL[@]}" --procs 4 --scheme dpfl \
    --links "$TMP/x.png" --links-metric hops
expect_status viz_bad_cap 2 "$DS" run "${SMALL[@]}" --procs 4 --scheme dpfl \
    --trace "$TMP/x.json" --trace-max 0
expect_status viz_bad_width 2 "$DS" run "${SMALL[@]}" --procs 4 --scheme dpfl \
    --mosaic "$TMP/x.png" --mosaic-width 10
expect_status viz_unwritable 1 "$DS" run "${SMALL[@]}" --procs 4 --scheme dpfl \
    --trace "$TMP/no-such-dir/t.json"
expect_eq viz_nothing_left "$(ls "$TMP" | grep -c '^x\.\|\.tmp\.')" 0

# A compressed trace: gzip of the same JSON, the same bytes every run.
expect_status viz_gz_run 0 "$DS" run "${SMALL[@]}" --procs 16 --scheme dpfsl --trace "$TMP/z.json.gz"
"$DS" run "${SMALL[@]}" --procs 16 --scheme dpfsl --trace "$TMP/plain.json" >/dev/null 2>&1
if gzip -t "$TMP/z.json.gz" 2>/dev/null; then pass viz_gz_is_gzip; else fail viz_gz_is_gzip "not gzip"; fi
if zcat "$TMP/z.json.gz" | cmp -s - "$TMP/plain.json"; then pass viz_gz_same_json
else fail viz_gz_same_json "the uncompressed trace differs"; fi
cp "$TMP/z.json.gz" "$TMP/z1.json.gz"
"$DS" run "${SMALL[@]}" --procs 16 --scheme dpfsl --trace "$TMP/z.json.gz" >/dev/null 2>&1
if cmp -s "$TMP/z.json.gz" "$TMP/z1.json.gz"; then pass viz_gz_same_bytes
else fail viz_gz_same_bytes "two runs, two compressed files"; fi

# A window of the trace and of the timeline: what overlaps it, cut to it.
"$DS" run "${SMALL[@]}" --procs 16 --scheme dpfsl --json >"$TMP/w.json" 2>/dev/null
frame_ps=$(json_num "$TMP/w.json" frame_ps)
mid=$((frame_ps / 2000000000)) # ms, whole
expect_status viz_window 0 "$DS" run "${SMALL[@]}" --procs 16 --scheme dpfsl \
    --trace "$TMP/w.trace.json" --trace-window "$mid:$((mid + 2))" \
    --timeline "$TMP/w.png" --timeline-window "${mid}ms:$((mid + 2))ms"
if "$CHECK" trace "$TMP/w.trace.json" 16 >"$TMP/check.out" 2>"$TMP/check.err"; then
    pass viz_window_valid; else fail viz_window_valid "$(cat "$TMP/check.err")"; fi
expect_match viz_window_said "$TMP/w.trace.json" "\"window_us\":\"${mid}000\.000000:$((mid + 2))000\.000000\""
bad_ts=$(grep -o '"ts":[0-9.]*' "$TMP/w.trace.json" | cut -d: -f2 |
    awk -v a="${mid}000" -v b="$((mid + 2))000" '$1 + 0 < a + 0 || $1 + 0 > b + 0' | head -1)
expect_eq viz_window_inside "$bad_ts" ""
if [ "$(stat -c %s "$TMP/w.trace.json")" -lt "$(stat -c %s "$TMP/plain.json")" ]; then
    pass viz_window_smaller; else fail viz_window_smaller "not smaller than the whole trace"; fi
expect_eq viz_window_png "$("$CHECK" png "$TMP/w.png")" "1200 320"
for w in 20:10 10:10 abc 10: :20 1x:2 -1:3; do
    expect_status "viz_window_bad_$w" 2 "$DS" run "${SMALL[@]}" --procs 4 --scheme dpfsl \
        --trace "$TMP/bad.json" --trace-window "$w"
    expect_match "viz_window_bad_${w}_msg" "$TMP/err" "--trace-window '$w': expected T0:T1"
done
