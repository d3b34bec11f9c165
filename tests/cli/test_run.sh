#!/usr/bin/env bash
# Command-line checks of `deltasim run` and `deltasim sweep`: the paper's
# scenes at their default sizes composite exactly the serial render (frame
# hash over colours and keys, and byte-identical EXR/PNG files), the time
# breakdown adds up, the paper's qualitative findings hold, a run that does
# not fit is a result, bad arguments exit 2, a sweep is ordered and atomic.
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"

# json_num FILE KEY / json_str FILE KEY: a member of a one-line JSON object.
json_num() { grep -o "\"$2\": [0-9.e+-]*" "$1" | head -1 | sed 's/.*: //'; }
json_str() { grep -o "\"$2\": \"[^\"]*\"" "$1" | head -1 | sed 's/.*: "//; s/"$//'; }
# lt A B: A < B as decimals.
lt() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a < b) }'; }

# The serial references.
for sc in teapot tree; do
    expect_status "render_$sc" 0 "$DS" render $sc --json -o "$TMP/$sc-serial.exr" \
        --png "$TMP/$sc-serial.png"
    cp "$TMP/out" "$TMP/$sc-serial.json"
done

# run NAME SCENE SCHEME P [extra...]: run with --json into $TMP/NAME.json.
run() {
    local name=$1 sc=$2 scheme=$3 p=$4; shift 4
    expect_status "run_$name" 0 "$DS" run "$sc" --procs "$p" --scheme "$scheme" --json "$@"
    cp "$TMP/out" "$TMP/$name.json"
}

# Same image as the serial render, time breakdown exact, messages sent.
check_cell() {
    local name=$1 sc=$2 f="$TMP/$1.json"
    expect_eq "${name}_image" "$(json_str "$f" frame_hash)" "$(json_str "$TMP/$sc-serial.json" frame_hash)"
    local fr rd cp id
    fr=$(json_num "$f" frame_ps); rd=$(json_num "$f" render_ps)
    cp=$(json_num "$f" compose_ps); id=$(json_num "$f" idle_ps)
    expect_eq "${name}_breakdown" "$((rd + cp + id))" "$fr"
    if [ "$(json_num "$f" messages)" -gt 0 ] && [ "$(json_num "$f" bytes)" -gt 0 ]; then
        pass "${name}_messages"; else fail "${name}_messages" "no messages or bytes"; fi
    expect_match "${name}_fits" "$f" '"fits": true'
}

for p in 8 64 512; do
    for scheme in dpfl dpfsl; do
        run "teapot_${scheme}_$p" teapot $scheme $p
        check_cell "teapot_${scheme}_$p" teapot
    done
done
run tree_dpfl_64 tree dpfl 64
check_cell tree_dpfl_64 tree
run tree_dpfsl_512 tree dpfsl 512 -o "$TMP/tree-512.exr" --png "$TMP/tree-512.png"
check_cell tree_dpfsl_512 tree
# the composited files are the serial render's, byte for byte
if cmp -s "$TMP/tree-512.exr" "$TMP/tree-serial.exr"; then pass run_exr_identical
else fail run_exr_identical "the 512-node EXR differs from the serial one"; fi
if cmp -s "$TMP/tree-512.png" "$TMP/tree-serial.png"; then pass run_png_identical
else fail run_png_identical "the 512-node PNG differs from the serial one"; fi
run teapot_dpf_64 teapot dpf 64 --mesh 4x16
check_cell teapot_dpf_64 teapot
expect_eq run_mesh_field "$(json_str "$TMP/teapot_dpf_64.json" mesh)" "4x16"
run teapot_dpfs_128 teapot dpfs 128
check_cell teapot_dpfs_128 teapot
run teapot_bswap_512 teapot bswap 512
check_cell teapot_bswap_512 teapot
run teapot_direct_64 teapot direct 64
check_cell teapot_direct_64 teapot
expect_eq run_direct_messages "$(json_num "$TMP/teapot_direct_64.json" messages)" $((64 * 63))

# Determinism: the same run twice, the same times and image.
run teapot_dpfsl_64b teapot dpfsl 64
for k in frame_ps render_ps compose_ps events bytes frame_hash; do
    a=$(grep -o "\"$k\": [^,]*" "$TMP/teapot_dpfsl_64.json"); b=$(grep -o "\"$k\": [^,]*" "$TMP/teapot_dpfsl_64b.json")
    expect_eq "run_deterministic_$k" "$a" "$b"
done

# The paper's findings with the current machine file: DPFSL beats DPFL at
# 512 nodes, and is slower (by little) at 8; its Render is smaller at 512
# (no full-frame clear and scan).
r8l=$(json_num "$TMP/teapot_dpfl_8.json" tri_per_s); r8s=$(json_num "$TMP/teapot_dpfsl_8.json" tri_per_s)
r512l=$(json_num "$TMP/teapot_dpfl_512.json" tri_per_s); r512s=$(json_num "$TMP/teapot_dpfsl_512.json" tri_per_s)
if lt "$r512l" "$r512s"; then pass run_dpfsl_wins_at_512; else fail run_dpfsl_wins_at_512 "$r512s <= $r512l"; fi
if lt "$r8s" "$r8l" && lt "$(awk -v a="$r8l" 'BEGIN{print 0.9 * a}')" "$r8s"; then pass run_dpfsl_slightly_slower_at_8
else fail run_dpfsl_slightly_slower_at_8 "DPFSL $r8s, DPFL $r8l"; fi
if lt "$(json_num "$TMP/teapot_dpfsl_512.json" render_s)" "$(json_num "$TMP/teapot_dpfl_512.json" render_s)"; then
    pass run_dpfsl_render_smaller; else fail run_dpfsl_render_smaller "render not smaller"; fi

# A run that does not fit is a result: the tree's 20 MB of triangles on one node.
expect_status run_not_fitting 0 "$DS" run tree --procs 1 --scheme dpfl --json
expect_match run_not_fitting_flag "$TMP/out" '"fits": false'
expect_match run_not_fitting_message "$TMP/out" '"does_not_fit": "does not fit: node 0 needs [0-9.]+ MB'

# The human summary.
expect_status run_text 0 "$DS" run teapot --size 8 --procs 8 --scheme dpfsl
expect_match run_text_rate "$TMP/out" 'triangles/s'

# Bad arguments: exit 2 and a clear message.
expect_status run_bad_procs 2 "$DS" run teapot --procs 3 --scheme dpfl
expect_match run_bad_procs_msg "$TMP/err" '3'
expect_status run_bad_scheme 2 "$DS" run teapot --procs 8 --scheme nosuch
expect_match run_bad_scheme_list "$TMP/err" "unknown scheme 'nosuch'.*dpf, dpfl, dpfs, dpfsl"
expect_status run_bswap_not_pow2 2 "$DS" run teapot --procs 24 --mesh 4x6 --scheme bswap
expect_match run_bswap_msg "$TMP/err" 'power-of-two'
expect_status run_bad_mesh 2 "$DS" run teapot --procs 8 --mesh 3x3 --scheme dpfl
expect_status run_no_scheme 2 "$DS" run teapot --procs 8
expect_status run_bad_option 2 "$DS" run teapot --procs 8 --scheme dpfl --bogus
expect_status run_bad_buffer 2 "$DS" run teapot --procs 8 --scheme dpfs --buffer-pixels 0
expect_status run_bad_machine 2 "$DS" run teapot --procs 8 --scheme dpfl --machine "$TMP/none.ini"
expect_status run_bad_png 1 "$DS" run teapot --size 4 --procs 2 --scheme dpfl --png "$TMP/no/dir/x.png"

# Sweep: deterministic order whatever the jobs, atomic CSV.
expect_status sweep_csv 0 "$DS" sweep teapot --size 5 --width 64 --schemes dpfl,dpfsl \
    --procs 1,8,64 --csv "$TMP/s2.csv" --jobs 2
expect_status sweep_csv_serial 0 "$DS" sweep teapot --size 5 --width 64 --schemes dpfl,dpfsl \
    --procs 1,8,64 --csv "$TMP/s1.csv" --jobs 1
expect_eq sweep_header "$(head -1 "$TMP/s2.csv")" \
    "scene,scheme,procs,tri_per_s,frame_s,render_s,compose_s,fits,machine,mesh,idle_s,messages,bytes"
expect_eq sweep_rows "$(wc -l <"$TMP/s2.csv" | tr -d ' ')" 7
expect_eq sweep_order "$(cut -d, -f2,3,10 "$TMP/s2.csv" | tail -n +2 | tr '\n' ' ')" \
    "dpfl,1,1x1 dpfl,8,2x4 dpfl,64,8x8 dpfsl,1,1x1 dpfsl,8,2x4 dpfsl,64,8x8 "
if cmp -s "$TMP/s1.csv" "$TMP/s2.csv"; then pass sweep_jobs_agree; else fail sweep_jobs_agree "CSV differs with --jobs"; fi
expect_match sweep_progress "$TMP/err" '\[6/6\]'
expect_eq sweep_no_temp "$(ls "$TMP" | grep -c 'csv.tmp')" 0
expect_status sweep_table 0 "$DS" sweep teapot --size 4 --width 32 --schemes dpf --procs 2,4
expect_match sweep_table_row "$TMP/out" '^dpf +4 +2x2'
expect_status sweep_bad_procs 2 "$DS" sweep teapot --schemes bswap --procs 8,24
expect_status sweep_bad_list 2 "$DS" sweep teapot --schemes dpfl, --procs 8
expect_match sweep_bad_list_says_why "$TMP/err" "--schemes 'dpfl,': an empty item"
expect_status sweep_empty_procs 2 "$DS" sweep teapot --schemes dpfl --procs 8,,16
expect_match sweep_empty_procs_says_why "$TMP/err" "--procs '8,,16': an empty item"

# Polls answered ahead of the clock (the DPFS family promises the quiet of
# its rendering) give the same run as every poll taking its turn, which
# is what a run with hooks does (--trace): every simulated number and the
# image are the same, with fewer events. Compared whole, less the host's
# own numbers and the event count.
strip_host() {
    sed -e 's/"events": [0-9]*, //; s/, "wall_s": [0-9.e+-]*//; s/, "host_peak_rss_mb": [0-9.e+-]*//' "$1"
}
for c in "teapot 8 dpfs 64" "teapot 8 dpfsl 8" "tree 4 dpfsl 64" "tree 8 dpfsl 512"; do
    set -- $c
    name=ahead_$1_$3_$4
    expect_status "${name}_plain" 0 "$DS" run "$1" --size "$2" --procs "$4" --scheme "$3" --json
    cp "$TMP/out" "$TMP/$name-plain.json"
    expect_status "${name}_turns" 0 "$DS" run "$1" --size "$2" --procs "$4" --scheme "$3" --json \
        --trace "$TMP/$name-trace.json" --trace-max 1000
    cp "$TMP/out" "$TMP/$name-turns.json"
    expect_eq "${name}_same" "$(strip_host "$TMP/$name-plain.json")" \
        "$(strip_host "$TMP/$name-turns.json")"
    if lt "$(json_num "$TMP/$name-plain.json" events)" "$(json_num "$TMP/$name-turns.json" events)"; then
        pass "${name}_fewer_events"
    else
        fail "${name}_fewer_events" "no poll was answered ahead"
    fi
done

# The paper commands (calibrate, table2, figures) share one option parser:
# help exits 0, an unknown option, a missing value or a bad number exits 2
# naming it, before any cell runs.
for c in calibrate table2 figures; do
    expect_status "${c}_help" 0 "$DS" $c --help
    expect_match "${c}_help_usage" "$TMP/out" "^usage: deltasim $c"
    expect_status "${c}_unknown" 2 "$DS" $c --bogus
    expect_match "${c}_unknown_named" "$TMP/err" "$c: unknown option '--bogus'"
    expect_status "${c}_missing_value" 2 "$DS" $c --machine
    expect_match "${c}_missing_named" "$TMP/err" "$c: --machine needs a value"
    expect_status "${c}_bad_jobs" 2 "$DS" $c --jobs 0
    expect_match "${c}_bad_jobs_named" "$TMP/err" "--jobs '0': expected a whole number from 1 to 64"
done
