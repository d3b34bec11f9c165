#!/usr/bin/env bash
# Command-line checks of the schemes after binary swap: radixk (with its
# --k factors), swap23 and hybrid on mesh shapes that are not powers of
# two, and --rle, composite the serial render exactly (frame hash) with
# the closed form's messages; a bad factor vector or threshold is bad
# input naming it. Small frames: a few seconds.
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"

json_num() { grep -o "\"$2\": [0-9.e+-]*" "$1" | head -1 | sed 's/.*: //'; }
json_str() { grep -o "\"$2\": \"[^\"]*\"" "$1" | head -1 | sed 's/.*: "//; s/"$//'; }
SZ=(--size 8 --width 128)

expect_status schemes_serial 0 "$DS" render teapot "${SZ[@]}" --json
serial=$(json_str "$TMP/out" frame_hash)

# cell NAME MESH MESSAGES ARGS...: the run's image is the serial one and
# it sends MESSAGES messages.
cell() {
    local name=$1 mesh=$2 msgs=$3; shift 3
    local p=$(( ${mesh%x*} * ${mesh#*x} ))
    expect_status "schemes_$name" 0 "$DS" run teapot "${SZ[@]}" --procs "$p" --mesh "$mesh" --json "$@"
    expect_eq "schemes_${name}_image" "$(json_str "$TMP/out" frame_hash)" "$serial"
    expect_eq "schemes_${name}_messages" "$(json_num "$TMP/out" messages)" "$msgs"
}

# radixk: P sum (k_i - 1) messages; defaults 3x4 -> 4,3; 4x6 -> 2,3,4; 5x7 -> 7,5
cell radixk_3x4 3x4 $((12 * (3 + 2))) --scheme radixk
cell radixk_3x4_k 3x4 $((12 * (1 + 2 + 1))) --scheme radixk --k 2,3,2
cell radixk_4x6 4x6 $((24 * (1 + 2 + 3))) --scheme radixk
cell radixk_5x7 5x7 $((35 * (6 + 4))) --scheme radixk
cell radixk_1x7 1x7 $((7 * 6)) --scheme radixk --k 7

# swap23: 1x7 = leaf 3 (6) + 4 = 2 + 2 (2 + 2 + 4) + the seven (12); 3x4 48
cell swap23_1x7 1x7 26 --scheme swap23
cell swap23_3x4 3x4 48 --scheme swap23
cell swap23_5x5 5x5 164 --scheme swap23

# hybrid: 2 (C - 1) + (R - 1) messages a node, at several thresholds
cell hybrid_3x4 3x4 $((12 * (6 + 2))) --scheme hybrid
cell hybrid_3x4_all 3x4 $((12 * (6 + 2))) --scheme hybrid --hybrid-box 1
cell hybrid_1x7_rle 1x7 $((7 * 12)) --scheme hybrid --rle --hybrid-box 4
expect_status schemes_hybrid_bad_box 2 "$DS" run teapot --procs 8 --scheme hybrid --hybrid-box 0

# --rle: the same image and messages, fewer bytes for the swaps' lists
cell dpfsl_rle 2x4 $(( 8 * (3 + 1) + 0 )) --scheme dpfsl --rle --buffer-pixels 100000
cell bswap_rle 2x4 24 --scheme bswap --rle
plain=$("$DS" run teapot "${SZ[@]}" --procs 8 --scheme bswap --json | grep -o '"bytes": [0-9]*')
expect_status schemes_bswap_rle_again 0 "$DS" run teapot "${SZ[@]}" --procs 8 --scheme bswap --rle --json
rle=$(grep -o '"bytes": [0-9]*' "$TMP/out")
if [ "${rle#*: }" -lt "${plain#*: }" ]; then pass schemes_rle_fewer_bytes
else fail schemes_rle_fewer_bytes "bswap --rle $rle, without $plain"; fi

# a sweep holds a scheme with and without --rle (NAME+rle), each as its run
expect_status schemes_sweep_rle 0 "$DS" sweep teapot "${SZ[@]}" --schemes bswap,bswap+rle --procs 8 --csv "$TMP/rle.csv"
expect_eq schemes_sweep_rle_rows "$(cut -d, -f2,13 "$TMP/rle.csv" | tail -n +2 | tr '\n' ' ')" \
    "bswap,${plain#*: } bswap+rle,${rle#*: } "
expect_status schemes_sweep_bad_variant 2 "$DS" sweep teapot --schemes bswap+zip --procs 8
expect_match schemes_sweep_bad_variant_msg "$TMP/err" "unknown scheme 'bswap\+zip'"

expect_status schemes_radixk_bad_product 2 "$DS" run teapot --procs 12 --mesh 3x4 --scheme radixk --k 4,4
expect_match schemes_radixk_bad_product_msg "$TMP/err" "--k 4,4: the factors' product must be the 12 nodes"
expect_status schemes_radixk_bad_k 2 "$DS" run teapot --procs 12 --mesh 3x4 --scheme radixk --k 4,one
expect_match schemes_radixk_bad_k_msg "$TMP/err" "--k '4,one'"
