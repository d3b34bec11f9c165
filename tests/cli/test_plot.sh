#!/usr/bin/env bash
# test_plot.sh: `deltasim plot` draws what sweep and table2 write: one
# line per scene, scheme and machine (with its overrides), every --y,
# PNG or SVG, its data beside it; a CSV that is not theirs is refused at
# its line, naming the value.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
cd "$here/../.." || exit 1
export DELTASIM_MACHINE=$PWD/machine/delta.ini
CHECK=${VIZ_CHECK:-}
KEY=network.channel_bandwidth
"$DS" sweep teapot --size 3 --width 64 --schemes dpfl,dpfsl --procs 4,8,16 \
    --set-sweep "$KEY=12500000,25000000" --csv "$TMP/sw.csv" 2>/dev/null
expect_eq plot_sweep_made "$?" 0
for y in rate speedup frame compose; do
    expect_status "plot_$y" 0 "$DS" plot "$TMP/sw.csv" --y "$y" -o "$TMP/$y.png"
    [ -s "$TMP/$y.png" ] && pass "plot_${y}_png" || fail "plot_${y}_png" "no picture"
    if [ -n "$CHECK" ]; then
        expect_eq "plot_${y}_size" "$("$CHECK" png "$TMP/$y.png")" "900 700"
    fi
    # four series (2 schemes x 2 values), three points each, their titles first
    expect_eq "plot_${y}_series" "$(grep -c '^"teapot dpfs\?l, ' "$TMP/$y.dat")" 4
    expect_eq "plot_${y}_points" "$(grep -c '^[0-9]' "$TMP/$y.dat")" 12
done
# speedup: every series starts at its smallest P, at P itself
expect_eq plot_speedup_base "$(awk '/^4 / { print $2 }' "$TMP/speedup.dat" | sort -u)" 4
# frame, in ms, is the CSV's frame_s times 1000
want=$(awk -F, 'NR == 2 { printf "%.6g", $5 * 1000 }' "$TMP/sw.csv")
got=$(awk 'NR == 3 { printf "%.6g", $2 }' "$TMP/frame.dat")
expect_eq plot_frame_ms "$got" "$want"
expect_status plot_svg 0 "$DS" plot "$TMP/sw.csv" -o "$TMP/sw.svg"
expect_match plot_svg_is_svg "$TMP/sw.svg" '<svg'
expect_status plot_default_name 0 "$DS" plot "$TMP/sw.csv"
[ -s "$TMP/sw.png" ] && [ -s "$TMP/sw.dat" ] && pass plot_default_png || fail plot_default_png missing
# Table 2's CSV, with cells that do not fit: gaps, not errors
"$DS" table2 --csv "$TMP/t2.csv" >/dev/null 2>&1
expect_status plot_table2 0 "$DS" plot "$TMP/t2.csv" --y speedup -o "$TMP/t2.png"
expect_eq plot_table2_series "$(grep -c '^"' "$TMP/t2.dat")" 8
expect_match plot_table2_gap "$TMP/t2.dat" '^8 \?$'
# a machine named with quotes and code: its title is data
sed 's/^name *=.*/name = a"b`touch RAN`/' machine/delta.ini >"$TMP/odd.ini"
"$DS" sweep teapot --size 3 --width 64 --schemes dpfsl --procs 4,8 --machine "$TMP/odd.ini" \
    --csv "$TMP/odd.csv" 2>/dev/null
ds=$(cd "$(dirname "$DS")" && pwd)/$(basename "$DS")
(cd "$TMP" && "$ds" plot odd.csv -o odd.png) >/dev/null 2>"$TMP/err"
expect_eq plot_odd_name "$?" 0
[ -e "$TMP/RAN" ] && fail plot_odd_name_ran "a name ran" || pass plot_odd_name_ran
# not a sweep's CSV
printf 'a,b\n1,2\n' >"$TMP/bad.csv"
expect_status plot_bad_header 2 "$DS" plot "$TMP/bad.csv"
expect_match plot_bad_header_msg "$TMP/err" 'bad.csv:1: expected the header of `deltasim sweep --csv`'
sed '3s/,yes,/,maybe,/' "$TMP/sw.csv" >"$TMP/bad.csv"
expect_status plot_bad_fits 2 "$DS" plot "$TMP/bad.csv"
expect_match plot_bad_fits_msg "$TMP/err" "bad.csv:3: fits 'maybe': expected yes, no or failed"
sed '2s/^teapot,dpfl,4,/teapot,dpfl,four,/' "$TMP/sw.csv" >"$TMP/bad.csv"
expect_status plot_bad_procs 2 "$DS" plot "$TMP/bad.csv"
expect_match plot_bad_procs_msg "$TMP/err" "bad.csv:2: procs 'four'"
expect_status plot_bad_y 2 "$DS" plot "$TMP/sw.csv" --y area
expect_match plot_bad_y_msg "$TMP/err" "--y 'area': expected rate, speedup, frame or compose"
expect_status plot_same_file 2 "$DS" plot "$TMP/sw.csv" -o "$TMP/sw.csv"
# two machine files: their sweeps concatenated, headers and all, draw as one
"$DS" sweep teapot --size 3 --width 64 --schemes dpfsl --procs 4,8,16 --machine machine/paragon.ini \
    --csv "$TMP/para.csv" 2>/dev/null
cat "$TMP/sw.csv" "$TMP/para.csv" >"$TMP/both.csv"
expect_status plot_two_machines 0 "$DS" plot "$TMP/both.csv" -o "$TMP/both.png"
expect_eq plot_two_machines_series "$(grep -c '^"' "$TMP/both.dat")" 5
expect_match plot_two_machines_paragon "$TMP/both.dat" '^"teapot dpfsl, .*Paragon'
