#!/usr/bin/env bash
# test_sizes.sh: extreme sizes end as a clear refusal (exit 2 and a message
# naming the value) or as a run (exit 0), never as a crash, a signal or a
# sanitizer report. Run with the AddressSanitizer + UBSan program when the
# suite gives one ($DS_SAN), so that a wrapped product or an overrun shows
# even where it does not crash.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../cli/lib.sh"
cd "$here/../.." || exit 1
export DELTASIM_MACHINE=$PWD/machine/delta.ini
SDS=${DS_SAN:-$DS}
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
scene=tests/fixtures/tetra-s4.nff

# check NAME WANT_RC REGEX ARGS...: exit WANT_RC, its output or messages
# matching REGEX (when not empty), and no sanitizer report
check() {
    local name=$1 want=$2 re=$3; shift 3
    timeout 300 "$SDS" "$@" >"$TMP/out" 2>"$TMP/err"
    local rc=$?
    if [ "$rc" -ne "$want" ]; then
        fail "$name" "exit $rc, wanted $want: $(grep -v 'WARNING: ASan' "$TMP/err" | head -c 300)"
    elif grep -Eq 'runtime error|ERROR: [A-Za-z]*Sanitizer|LeakSanitizer' "$TMP/err"; then
        fail "$name" "sanitizer report: $(grep -E 'runtime error|ERROR' "$TMP/err" | head -3)"
    elif [ -n "$re" ] && ! cat "$TMP/out" "$TMP/err" | grep -Eq -- "$re"; then
        fail "$name" "no message matching '$re' in: $(head -c 300 "$TMP/err")"
    else pass "$name"; fi
}

# meshes and processor counts beyond an int, beyond the cap, beyond the file
check mesh_wraps_int 2 'makes 4294967296 nodes' run $scene --procs 8 --mesh 65536x65536 --scheme dpfsl
check mesh_side_too_big 2 "--mesh '4294967296x1'" run $scene --procs 8 --mesh 4294967296x1 --scheme dpfsl
check mesh_zero_side 2 "--mesh '0x8'" run $scene --procs 8 --mesh 0x8 --scheme dpfsl
check procs_beyond_int 2 'from 1 to 16777216' run $scene --procs 2147483648 --scheme dpfsl
check procs_beyond_long 2 'from 1 to 16777216' run $scene --procs 99999999999999999999 --scheme dpfsl
check procs_beyond_machine 2 'the 16x32 mesh of .* has 512 nodes' run $scene --procs 1000 --scheme dpfsl
if grep -q 'give --mesh' "$TMP/err"; then fail procs_beyond_machine_no_mesh_hint "$(cat "$TMP/err")"
else pass procs_beyond_machine_no_mesh_hint; fi
check set_mesh_wraps 2 'makes 4294967296 nodes, more than 16777216' \
    run $scene --procs 8 --scheme dpfsl --set mesh.rows=65536 --set mesh.cols=65536
check set_mesh_beyond_int 2 'rows' run $scene --procs 8 --scheme dpfsl --set mesh.rows=2147483648
check shape_not_in_file 2 'give --mesh' \
    run $scene --procs 16777216 --scheme dpfsl --set mesh.rows=4096 --set mesh.cols=4096
check biggest_mesh_memory 2 'host memory needed .*--max-host-memory' \
    run $scene --procs 16777216 --mesh 4096x4096 --scheme dpfsl --set mesh.rows=4096 --set mesh.cols=4096
check sweep_procs_beyond_cap 2 "--procs item '1000000000': expected a whole number from 1 to 16777216" \
    sweep $scene --schemes dpfsl --procs 4,1000000000
check sweep_procs_beyond_machine 2 'has 512 nodes' sweep $scene --schemes dpfsl --procs 1000
check sweep_no_shape_no_mesh_hint 2 'names no shape for it in \[partitions\]$' \
    sweep $scene --schemes dpfsl --procs 24

# images: the largest side taken, its memory estimated before anything runs
check width_beyond_cap 2 "--width '16385'" run $scene --procs 8 --scheme dpfsl --width 16385
check width_beyond_int 2 "--width '2147483648'" render $scene --width 2147483648
check run_memory_refused 2 'about 25.5 GiB of host memory needed .* limit of 4.0 GiB' \
    run $scene --procs 8 --scheme dpfsl --width 16384 --height 16384
check run_memory_small_limit 2 'limit of 1.0 KiB' \
    run $scene --procs 8 --scheme dpfsl --max-host-memory 1K
check render_memory_refused 2 'host memory needed' render $scene --width 16384 --height 16384
check sweep_memory_refused 2 "the sweep's workers: about .* host memory needed" \
    sweep $scene --schemes dpfsl --procs 8,16 --width 16384 --height 16384
check memory_limit_overflows 2 "--max-host-memory '99999999999T'" \
    run $scene --procs 8 --scheme dpfsl --max-host-memory 99999999999T
sed 's/^resolution.*/resolution 16384 16384/' $scene >"$TMP/big.nff"
check nff_resolution_memory 2 'host memory needed' run "$TMP/big.nff" --procs 8 --scheme dpfsl
sed 's/^resolution.*/resolution 4294967297 2/' $scene >"$TMP/wrap.nff"
check nff_resolution_wraps 2 'wrap.nff:8: .*4294967297' render "$TMP/wrap.nff"
{ sed -n '1,/^f /p' $scene; echo 'pp 4294967299'; echo '0 0 0'; } >"$TMP/count.nff"
check nff_vertex_count_wraps 2 'count.nff:11: .*4294967299' render "$TMP/count.nff"

# buffers, records and counts at their caps run, beyond them are refused
check buffer_at_cap_does_not_fit 0 'does not fit' \
    run $scene --procs 64 --scheme dpfs --buffer-pixels 16777216 --max-pending 1048576
check buffer_beyond_cap 2 "--buffer-pixels '4294967297'" \
    run $scene --procs 8 --scheme dpfs --buffer-pixels 4294967297
check one_pixel_buffers 0 '' run $scene --procs 64 --scheme dpfsl --buffer-pixels 1 --max-pending 1048576
check deal_at_cap 0 '' run $scene --procs 8 --scheme dpfl --deal 1000000000
check deal_beyond_long 2 "--deal '9223372036854775808'" run $scene --procs 8 --scheme dpfl --deal 9223372036854775808
check trace_max_beyond_cap 2 "--trace-max" run $scene --procs 8 --scheme dpfl --trace-max 99999999999 --trace "$TMP/t.json"
check mosaic_at_cap 0 '' run $scene --procs 8 --scheme dpfl --mosaic-width 16384 --mosaic "$TMP/m.png"

# the network: rows and columns longer than any fixed array, sizes at caps
check exchange_long_row 0 '' net exchange --procs 128 --mesh 1x128 --set mesh.cols=128 --bytes 64
check exchange_long_column 0 '' net exchange --procs 200 --mesh 200x1 --set mesh.rows=200 --bytes 16
check exchange_bytes_beyond_cap 2 "--bytes '1073741825'" net exchange --procs 8 --bytes 1073741825
check pingpong_hops_beyond_mesh 2 'the mesh has 32 columns' net pingpong --hops 99999
check pingpong_size_beyond_cap 2 'expected sizes from 0 to 1073741824' net pingpong --sizes 0,99999999999
check scene_size_beyond_range 2 "--size '2147483648'" scene tetra --size 2147483648 --nff-out "$TMP/x.nff"

# the simulated time limit reached mid-composition (a hop of 1000 s) and
# mid-render (a 1 Hz node) by every scheme: a report, exit 1, nothing
# leaked (LeakSanitizer) of what the node programs own
for s in dpf dpfl dpfs dpfsl direct bswap; do
    check "time_limit_network_$s" 1 'time limit: the run would go past 3600 s .*8 of 8 processes unfinished' \
        run $scene --procs 8 --scheme $s --set network.router_delay_ps=1000000000000000
    check "time_limit_render_$s" 1 'time limit: the run would go past 3600 s' \
        run $scene --procs 8 --scheme $s --set cpu.clock_hz=1
done
