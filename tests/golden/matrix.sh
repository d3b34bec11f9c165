#!/usr/bin/env bash
# matrix.sh: the golden cases, one line each: NAME TIER COMMAND...
#
#   DS=./deltasim bash tests/golden/matrix.sh
#
# TIER is "quick" for the reduced matrix every build configuration runs
# (make golden-all) and "full" for the rest; make golden-check runs both.
# COMMAND starts with the word deltasim, which the harness replaces by $DS;
# words never contain spaces. The list of composition schemes is asked of
# the program itself (deltasim run --help), so that a newly registered
# scheme gets cases here, and then has no golden file until someone runs
# make golden-update: check.sh reports that as a failure.
# Exits 1 (and says why on stderr) when the program cannot be asked.
set -u
DS=${DS:-./deltasim}

case_() { echo "$*"; }

# ---- scene statistics: triangle counts, bounding boxes, views
case_ scene-teapot-s8    quick deltasim scene teapot --size 8 --json
case_ scene-tree-s4      quick deltasim scene tree --size 4 --json
case_ scene-teapot       full  deltasim scene teapot --json
case_ scene-tree         full  deltasim scene tree --json
case_ scene-teapot-s8-board quick deltasim scene teapot --size 8 --board --two-sided --json

# ---- serial renders: pipeline counts, the frame's hash and the decoded
#      pixels of the EXR it writes (@TMP@: see run_case.sh)
case_ render-teapot-s8   quick deltasim render teapot --size 8 -o @TMP@/frame.exr --json
case_ render-tree-s4     quick deltasim render tree --size 4 -o @TMP@/frame.exr --json
case_ render-tree-s4-ground quick deltasim render tree --size 4 --ground on --json
case_ render-teapot-s8-128x96 full deltasim render teapot --size 8 --width 128 --height 96 --json

# ---- network benchmarks on the machine file
case_ net-pingpong       quick deltasim net pingpong --json
case_ net-pingpong-h12   quick deltasim net pingpong --hops 12 --json
case_ net-exchange-p16   quick deltasim net exchange --procs 16 --json
case_ net-exchange-p8-1x8 full deltasim net exchange --procs 8 --mesh 1x8 --json
case_ net-exchange-p8-4x2 full deltasim net exchange --procs 8 --mesh 4x2 --json
case_ net-exchange-p512  full  deltasim net exchange --procs 512 --json

# ---- composition runs: every registered scheme
# The schemes are the "schemes:" line of `deltasim run --help` (the unknown-
# scheme message lists the same names); no run command, no run cases.
if "$DS" run --help >/dev/null 2>&1; then
    schemes=$("$DS" run --help 2>&1 | sed -n 's/^ *schemes: *//p' | tr -d ' ' | tr ',' ' ')
    [ -n "$schemes" ] || schemes=$("$DS" run teapot --size 1 --procs 1 --scheme '?' 2>&1 |
        sed -n 's/.*(known: \(.*\)).*/\1/p' | tr -d ' ' | tr ',' ' ')
    if [ -z "$schemes" ]; then
        echo "matrix.sh: cannot read the schemes from '$DS run --help'" >&2
        exit 1
    fi
    for s in $schemes; do
        case $s in *[!a-z0-9_-]*) echo "matrix.sh: odd scheme name '$s'" >&2; exit 1 ;; esac
        # one scheme's larger cases join the quick matrix of make golden-all
        tier=full; [ "$s" = dpfsl ] && tier=quick
        # P = 8 writes the composited image: its decoded pixels are golden
        case_ "run-teapot-s8-p1-$s"  full  deltasim run teapot --size 8 --procs 1 --scheme "$s" --json
        case_ "run-teapot-s8-p8-$s"  quick deltasim run teapot --size 8 --procs 8 --scheme "$s" -o @TMP@/frame.exr --json
        case_ "run-teapot-s8-p64-$s" quick deltasim run teapot --size 8 --procs 64 --scheme "$s" --json
        case_ "run-tree-s4-p1-$s"    full  deltasim run tree --size 4 --procs 1 --scheme "$s" --json
        case_ "run-tree-s4-p8-$s"    quick deltasim run tree --size 4 --procs 8 --scheme "$s" -o @TMP@/frame.exr --json
        case_ "run-tree-s4-p64-$s"   full  deltasim run tree --size 4 --procs 64 --scheme "$s" --json
        # two more mesh shapes for 8 nodes (the default is 2x4), and all 512
        case_ "run-teapot-s8-p8-1x8-$s" $tier deltasim run teapot --size 8 --procs 8 --mesh 1x8 --scheme "$s" --json
        case_ "run-teapot-s8-p8-4x2-$s" full deltasim run teapot --size 8 --procs 8 --mesh 4x2 --scheme "$s" --json
        # the ground plane reaches behind the eye: the only clipped triangles
        case_ "run-tree-s4-ground-p8-$s" $tier deltasim run tree --size 4 --ground on --procs 8 --scheme "$s" --json
        case_ "run-teapot-s8-p512-$s" $tier deltasim run teapot --size 8 --procs 512 --scheme "$s" --json
    done
fi

# ---- compressed pixels (--rle): the encode and decode costs and the
# encoded bytes, on a scheme that appends while rasterizing and one that
# swaps sorted lists
if "$DS" run --help 2>&1 | grep -q -- '--rle'; then
    case_ run-teapot-s8-p64-dpfsl-rle  quick deltasim run teapot --size 8 --procs 64 --scheme dpfsl --rle --json
    case_ run-tree-s4-p8-radixk-rle    quick deltasim run tree --size 4 --procs 8 --scheme radixk --rle -o @TMP@/frame.exr --json
fi

# ---- a sweep on two host jobs: the same cells as single runs, in order
if "$DS" sweep --help >/dev/null 2>&1; then
    case_ sweep-teapot-s8 quick deltasim sweep teapot --size 8 --schemes dpfsl,dpf --procs 8,64 --jobs 2 --csv @TMP@/sweep.csv
fi
