#!/usr/bin/env bash
# test_inputs.sh: inputs that are not what they claim. Endless or huge
# files are refused at their bound; CR-only and CRLF lines read as lines;
# an empty machine file, a light beyond the cap, a bad Table 2 cell are
# refused naming the file, line and value; every command that prints ends
# with exit 1 when standard output cannot take it; two outputs naming one
# file, and an option given twice, are refused before anything runs.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../cli/lib.sh"
cd "$here/../.." || exit 1
export DELTASIM_MACHINE=$PWD/machine/delta.ini
scene=tests/fixtures/tetra-s4.nff
run=(run $scene --procs 8 --scheme dpfsl)

# refused NAME REGEX ARGS...: exit 2 with a message matching REGEX
refused() {
    local name=$1 re=$2; shift 2
    expect_status "$name" 2 "$DS" "$@"
    expect_match "${name}_message" "$TMP/err" "$re"
}

# endless files: each reader stops at its bound
refused machine_endless 'deltasim: /dev/zero: larger than 1048576 bytes: not a machine file' \
    "${run[@]}" --machine /dev/zero
refused set_on_endless '/dev/zero: larger than 1048576 bytes' "${run[@]}" --machine /dev/zero --set mesh.rows=2
refused fit_endless '/dev/zero: larger than 1048576 bytes: not a fit file' \
    calibrate --dry-run --fit /dev/zero
refused bands_endless '/dev/zero: larger than 1048576 bytes: not a bands file' \
    table2 --bands --bands-file /dev/zero
refused table_endless '/dev/zero: larger than 1048576 bytes: not a table2 CSV' \
    figures --table /dev/zero --outdir "$TMP/figs"
head -c 1048577 /dev/zero | tr '\0' '#' >"$TMP/big.ini"
refused machine_one_byte_over 'big.ini: larger than 1048576 bytes' "${run[@]}" --machine "$TMP/big.ini"
refused machine_is_directory 'machine' "${run[@]}" --machine "$TMP"
: >"$TMP/empty.ini"
refused machine_empty 'empty.ini: an empty file: not a machine file' "${run[@]}" --machine "$TMP/empty.ini"
if grep -q ':0:' "$TMP/err"; then fail machine_empty_no_line_0 "$(cat "$TMP/err")"; else pass machine_empty_no_line_0; fi

# line endings: CR-only and CRLF files give what LF files give
simulated() { grep -oE '"(frame_ps|messages|bytes|events|frame_hash|machine)": [^,]*' "$1"; }
"$DS" run $scene --procs 8 --scheme dpfsl --json >"$TMP/lf.json" 2>/dev/null
for kind in cr crlf; do
    if [ $kind = cr ]; then conv=(tr '\n' '\r'); else conv=(sed 's/$/\r/'); fi
    "${conv[@]}" <$scene >"$TMP/$kind.nff"
    "${conv[@]}" <machine/delta.ini >"$TMP/$kind.ini"
    cp machine/calibrate.ini machine/bands.ini "$TMP/" 2>/dev/null
    "$DS" run "$TMP/$kind.nff" --procs 8 --scheme dpfsl --machine "$TMP/$kind.ini" --json \
        >"$TMP/$kind.json" 2>"$TMP/err"
    expect_eq "${kind}_lines_run" "$?" 0
    expect_eq "${kind}_lines_same_result" "$(simulated "$TMP/$kind.json")" "$(simulated "$TMP/lf.json")"
done
# an error in a CR-only file names its own line, not line 1
sed 's/^angle 45/angle forty/' $scene | tr '\n' '\r' >"$TMP/bad-cr.nff"
refused cr_error_line 'bad-cr.nff:6: ' render "$TMP/bad-cr.nff"
sed 's/^\(name *=.*\)/\1\nbogus_section_line/' machine/delta.ini | tr '\n' '\r' >"$TMP/bad-cr.ini"
refused cr_machine_error_line 'bad-cr.ini:14: ' "${run[@]}" --machine "$TMP/bad-cr.ini"

# the light cap, at the light's own line
{ sed -n '1,9p' $scene; for i in $(seq 65); do echo "l $i 0 0"; done; sed -n '10,$p' $scene; } >"$TMP/lights.nff"
refused light_beyond_cap 'lights.nff:73: a light more than the 64 a scene holds' render "$TMP/lights.nff"
{ sed -n '1,9p' $scene; for i in $(seq 63); do echo "l $i 0 0"; done; sed -n '10,$p' $scene; } >"$TMP/lights64.nff"
expect_status lights_at_cap 0 "$DS" render "$TMP/lights64.nff"

# Table 2 CSVs with cells that are not cells
"$DS" table2 --csv "$TMP/t2.csv" >/dev/null 2>&1
bad_table() {   # NAME SED REGEX
    sed "$2" "$TMP/t2.csv" >"$TMP/bad.csv"
    refused "table_$1" "bad.csv$3" figures --table "$TMP/bad.csv" --outdir "$TMP/figs"
}
bad_table fits_maybe '2s/,yes,/,maybe,/' ":2: fits 'maybe': expected yes or no"
bad_table frame_nan '2s/^\(teapot,dpfl,8,[^,]*\),[^,]*/\1,nan/' ":2: frame_s 'nan': expected a finite number above 0"
bad_table frame_inf '2s/^\(teapot,dpfl,8,[^,]*\),[^,]*/\1,inf/' ":2: frame_s 'inf'"
bad_table rate_negative '2s/^\(teapot,dpfl,8\),[^,]*/\1,-5/' ":2: tri_per_s '-5'"
bad_table compose_negative '2s/^\(teapot,dpfl,8,[^,]*,[^,]*,[^,]*\),[^,]*/\1,-0.1/' ":2: compose_s '-0.1': expected a finite number of 0 or more"
bad_table rate_words '2s/^\(teapot,dpfl,8\),[^,]*/\1,12abc/' ":2: tri_per_s '12abc'"
bad_table not_a_cell '2s/^teapot,dpfl,8,/teapot,dpfl,9,/' ":2: 'teapot,dpfl,9': not a cell of Table 2"
bad_table cut_short '2s/^\(teapot,dpfl,8\),.*/\1/' ":2: 3 fields"
bad_table twice '3p' ":4: teapot dpfl P=16: the cell given twice"
bad_table header '1s/^scene/scenes/' ":1: expected the header"
bad_table missing '5d' ": 55 cells, expected 56"
tr '\n' '\r' <"$TMP/t2.csv" >"$TMP/cr.csv"
expect_status table_cr_lines 0 "$DS" figures --table "$TMP/cr.csv" --outdir "$TMP/figs"

# standard output that cannot take the results: every command that prints
printing=("help" "help run" "run --help" "scene teapot --size 2" "scene $scene --json"
          "render $scene" "render $scene --json" "${run[*]}" "${run[*]} --json"
          "sweep $scene --schemes dpfsl --procs 4,8" "sweep $scene --schemes dpfsl --procs 4 --jobs 1"
          "net pingpong --sizes 0,64" "net exchange --procs 8 --json"
          "calibrate --record" "table2" "plot --help")
i=0
for c in "${printing[@]}"; do
    i=$((i + 1))
    # shellcheck disable=SC2086
    "$DS" $c >/dev/full 2>"$TMP/err"
    expect_eq "stdout_full_${i}_exit" "$?" 1
    expect_match "stdout_full_${i}_message" "$TMP/err" '^deltasim: standard output: No space left on device$'
done
"$DS" help >&- 2>"$TMP/err"
expect_eq stdout_closed_exit "$?" 1
expect_status stdout_null_fine 0 "$DS" "${run[@]}" --json

# two outputs naming one file, by any name, refused before the run
ln -s "$TMP/one.png" "$TMP/link.png"
refused same_name 'name the same file' "${run[@]}" --png "$TMP/one.png" --mosaic "$TMP/one.png"
refused same_by_link "--png '$TMP/one.png' and --mosaic '$TMP/link.png' name the same file" \
    "${run[@]}" --png "$TMP/one.png" --mosaic "$TMP/link.png"
refused same_by_dots 'name the same file' "${run[@]}" --png "$TMP/one.png" --links "$TMP/../${TMP##*/}/./one.png"
refused same_stdout 'name the same file' "${run[@]}" --trace - --links-csv /dev/stdout
echo x >"$TMP/exists.png"
refused same_existing 'name the same file' render $scene --png "$TMP/exists.png" -o "$TMP/exists.png"
expect_eq same_existing_untouched "$(cat "$TMP/exists.png")" x
expect_status devnull_twice_fine 0 "$DS" "${run[@]}" --png /dev/null --mosaic /dev/null
refused option_twice '--procs given twice' "${run[@]}" --procs 16
refused option_twice_eq '--scheme given twice' "${run[@]}" --scheme=dpf
