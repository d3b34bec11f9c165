#!/usr/bin/env bash
# test_names.sh: any name the file system allows works, and none runs as
# code. A scene file and every output named with each of the shell's and
# gnuplot's special characters (a backquote with a command, $(...), both
# quotes, a backslash, @, ;, a newline, a leading dash and spaces): the
# run succeeds, every file appears under its own name, the trace is JSON
# (viz_check) and carries the name, and no command in a name ran.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../cli/lib.sh"
cd "$here/../.." || exit 1
export DELTASIM_MACHINE=$PWD/machine/delta.ini
CHECK=${VIZ_CHECK:-}
# the programs by absolute names: the runs happen in a scratch directory
abs() { case $1 in /*) echo "$1" ;; */*) echo "$PWD/$1" ;; *) command -v "$1" ;; esac; }
DS=$(abs "$DS")
[ -z "$CHECK" ] || CHECK=$(abs "$CHECK")

names=('a`touch RAN1`b' 'd$(touch RAN2)e' 'q"uote' "s'ingle" 'back\slash' 'at@sign'
       'semi;colon' $'new\nline' ' -dash and spaces' 'per%cent%s' 'un‘icode’'
       'en{han}ced^_&|~#!*?[x]' $'tab\there')
work=$TMP/names
mkdir -p "$work"
cd "$work" || exit 1
i=0
for n in "${names[@]}"; do
    i=$((i + 1))
    cp "$OLDPWD/tests/fixtures/tetra-s4.nff" "./$n.nff"
    "$DS" run "./$n.nff" --procs 8 --scheme dpfsl --json --trace "./$n.json" \
        --timeline "./$n-t.png" --links "./$n-l.png" --links-csv "./$n-l.csv" \
        --mosaic "./$n-m.png" -o "./$n.exr" --png "./$n.png" --report "./$n.html" \
        >"$TMP/out" 2>"$TMP/err"
    rc=$?
    expect_eq "name_${i}_runs" "$rc" 0
    missing=
    for f in "$n.json" "$n-t.png" "$n-l.png" "$n-l.csv" "$n-m.png" "$n.exr" "$n.png" "$n.html"; do
        [ -s "./$f" ] || missing="$missing '$f'"
    done
    expect_eq "name_${i}_every_file" "$missing" ""
    if [ -n "$CHECK" ]; then
        if "$CHECK" trace "./$n.json" 8 >/dev/null 2>"$TMP/check"; then pass "name_${i}_trace_is_json"
        else fail "name_${i}_trace_is_json" "$(cat "$TMP/check")"; fi
    fi
    # the scene's name, JSON-escaped, is the result's "scene"
    esc=${n//\\/\\\\}
    esc=${esc//\"/\\\"}
    esc=${esc//$'\n'/\\u000a}  # io_json writes control characters as \u00XX
    esc=${esc//$'\t'/\\u0009}
    if grep -qF "\"scene\": \"$esc\"," "$TMP/out"; then pass "name_${i}_json_result"
    else fail "name_${i}_json_result" "no \"scene\": \"$esc\" in: $(head -c 200 "$TMP/out")"; fi
    "$DS" sweep "./$n.nff" --schemes dpfsl --procs 4 --csv "./$n.csv" >/dev/null 2>&1
    expect_eq "name_${i}_sweep" "$?" 0
    "$DS" plot "./$n.csv" -o "./$n-plot.png" >/dev/null 2>&1
    expect_eq "name_${i}_plot" "$?" 0
done
# a machine file whose name and name= key are code, in a run with every
# drawing output
mname='m`touch RAN3`$(touch RAN4)"q.ini'
sed 's/^name *=.*/name = x`touch RAN5`"y$(touch RAN6)/' "$DELTASIM_MACHINE" >"./$mname"
"$DS" run "./${names[0]}.nff" --machine "./$mname" --procs 8 --scheme dpfl \
    --timeline ./mt.png --links ./ml.png --mosaic ./mm.png --json >"$TMP/out" 2>"$TMP/err"
expect_eq machine_name_runs "$?" 0
for f in mt.png ml.png mm.png; do [ -s "$f" ] && pass "machine_name_$f" || fail "machine_name_$f" missing; done
for ran in RAN1 RAN2 RAN3 RAN4 RAN5 RAN6; do
    if [ -e "$work/$ran" ] || [ -e "$OLDPWD/$ran" ]; then fail "no_command_ran_$ran" "a name ran as code"
    else pass "no_command_ran_$ran"; fi
done
