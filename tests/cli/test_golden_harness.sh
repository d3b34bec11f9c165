#!/usr/bin/env bash
# The golden harness itself (tests/golden/): that it notices what it must.
# A copy of the golden files is tampered with in a temporary directory, and
# check.sh must report the moved number, the missing and the stale case;
# update must refuse without a new CHANGES line and work with one; the
# host-dependent keys must be filtered; and every _cycles key of the
# machine file, raised by 1, must move a case (check.sh --sensitivity, about
# 25 s on 2 cores: run here only with GOLDEN_SENSITIVITY=1; CI runs it as
# make golden-sensitivity).
cd "$(dirname "$0")/../.." || exit 1
source tests/cli/lib.sh
DS=$(cd "$(dirname "$DS")" && pwd)/$(basename "$DS")
export DS
G=tests/golden

# a private copy of the golden files
mkdir -p "$TMP/g"
cp -r $G/cases $G/CHANGES $G/STAMP "$TMP/g/"
gcheck() { RESULTS= GOLDEN_DIR="$TMP/g" bash $G/check.sh "$@"; }

# unchanged: passes
gcheck --only '^net-pingpong$' >"$TMP/out" 2>&1
expect_eq golden-harness-clean "$? $(cat "$TMP/out")" "0 ok golden net-pingpong"

# a moved number: the readable line, the FAIL line, a non-zero exit
sed -i 's/^> points\[2\]\.time_ps \([0-9]*\)$/> points[2].time_ps 100000000/' "$TMP/g/cases/net-pingpong.tesh"
gcheck --only '^net-pingpong$' >"$TMP/out" 2>&1
expect_eq golden-harness-moved-status "$?" 1
expect_match golden-harness-moved-line "$TMP/out" \
    '^net-pingpong: points\[2\]\.time_ps 100000000 -> [0-9]+ \(\+[0-9.]+%\)$'
expect_match golden-harness-moved-fail "$TMP/out" '^FAIL net-pingpong: 1 number\(s\) moved'

# a key that appeared, and one that went
sed -i 's/^> hops 1$/> hop_count 1/' "$TMP/g/cases/net-pingpong.tesh"
gcheck --only '^net-pingpong$' >"$TMP/out" 2>&1
expect_match golden-harness-key-gone "$TMP/out" '^net-pingpong: hop_count gone \(was 1\)$'
expect_match golden-harness-key-new "$TMP/out" '^net-pingpong: hops new \(1\)$'

# a case of the matrix without a golden file (a new scheme, say)
rm "$TMP/g/cases/net-pingpong-h12.tesh"
gcheck --only '^net-pingpong-h12$' >"$TMP/out" 2>&1
expect_match golden-harness-missing "$TMP/out" '^FAIL net-pingpong-h12: no golden file'

# a case file the matrix no longer has
cp "$TMP/g/cases/net-exchange-p16.tesh" "$TMP/g/cases/net-gone.tesh"
gcheck --only '^net-pingpong$' >"$TMP/out" 2>&1
expect_match golden-harness-stale "$TMP/out" '^FAIL net-gone: stale case file'

# update refuses without a new CHANGES line, and writes nothing
cp "$TMP/g/cases/net-pingpong.tesh" "$TMP/before"
gcheck --update --only '^net-pingpong' >"$TMP/out" 2>&1
expect_eq golden-harness-update-refused "$?" 1
expect_match golden-harness-update-why "$TMP/out" 'refused: .*CHANGES has [0-9]+ entries'
expect_eq golden-harness-update-untouched "$(cmp -s "$TMP/before" "$TMP/g/cases/net-pingpong.tesh" && echo same)" same
# a line without a date is not a reason
echo "moved things" >>"$TMP/g/CHANGES"
gcheck --update --only '^net-pingpong' >"$TMP/out" 2>&1
expect_match golden-harness-update-dated "$TMP/out" "refused: each new line"
# with a reason it rewrites the files and records the count
sed -i '$d' "$TMP/g/CHANGES"
echo "$(date +%F) harness test: net-pingpong rewritten" >>"$TMP/g/CHANGES"
gcheck --update --only '^net-pingpong' >"$TMP/out" 2>&1
expect_eq golden-harness-update-ok "$?" 0
expect_eq golden-harness-update-restored \
    "$(diff <(grep -v '^#' $G/cases/net-pingpong.tesh) <(grep -v '^#' "$TMP/g/cases/net-pingpong.tesh") && echo same)" same
expect_eq golden-harness-update-created "$(test -f "$TMP/g/cases/net-pingpong-h12.tesh" && echo yes)" yes
expect_eq golden-harness-stamp "$(cat "$TMP/g/STAMP")" \
    "changes_lines $(grep -cv '^[[:space:]]*\(#.*\)\?$' "$TMP/g/CHANGES")"
gcheck --update --only '^net-pingpong' >/dev/null 2>&1
expect_eq golden-harness-update-once "$?" 1

# host-dependent keys are dropped, deterministic ones kept
cat >"$TMP/fake" <<'EOF'
#!/bin/sh
echo '{"frame_ps": 41234000000, "frame_s": 0.041234, "wall_s": 0.5, "host_peak_rss_mb": 12,
 "nodes": [{"render_ps": 7, "wall_s": 1}], "seconds": 0.01, "name": "x y"}'
EOF
chmod +x "$TMP/fake"
mkdir -p "$TMP/w"
DS="$TMP/fake" bash $G/run_case.sh "$TMP/w" fake quick deltasim run --json
expect_eq golden-harness-filter "$(tr '\n' '|' <"$TMP/w/fake.out")" \
    'frame_ps 41234000000|frame_s 0.041234|nodes[0].render_ps 7|name "x y"|'
# output that is not JSON is a failure, not an empty result
printf '#!/bin/sh\necho "frame 12 ps"\n' >"$TMP/fake"
DS="$TMP/fake" bash $G/run_case.sh "$TMP/w" fake quick deltasim run --json
expect_eq golden-harness-not-json "$(cat "$TMP/w/fake.rc")" 3
# without --json only the files count: a CSV becomes csv.NAME[ROW].COLUMN
printf '#!/bin/sh\nprintf "scheme,procs,frame_s,wall_s\\ndpf,8,0.5,3.2\\n" >"$2"\necho table\n' >"$TMP/fake"
DS="$TMP/fake" bash $G/run_case.sh "$TMP/w" fake quick deltasim --csv @TMP@/cells.csv
expect_eq golden-harness-csv "$(tr '\n' '|' <"$TMP/w/fake.out")" \
    'csv.cells[0].scheme dpf|csv.cells[0].procs 8|csv.cells[0].frame_s 0.5|'

# every _cycles key moves some case
if [ "${GOLDEN_SENSITIVITY:-0}" = 1 ]; then
    bash $G/check.sh --sensitivity
fi
