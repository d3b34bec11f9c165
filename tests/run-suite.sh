#!/usr/bin/env bash
# Runs every suite and closes with one line "N passed, N failed".
#   tests/run-suite.sh UNIT_BIN [ASAN_UNIT_BIN]   all suites
#   tests/run-suite.sh --cli-only                  command-line tests only
# Unit tests are Criterion binaries; their synthesis line is parsed. The
# command-line, hostile-input and golden suites record one line per check
# in $RESULTS ($DS_SAN, when set, is the ASan+UBSan program for the
# hostile sizes).
set -u
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
cd "$top" || exit 1
export RESULTS
RESULTS=$(mktemp)
trap 'rm -f "$RESULTS"' EXIT
passed=0; failed=0

run_unit() {   # label binary
    local label=$1 bin=$2 out rc line
    if [ ! -x "$bin" ]; then echo "$label: $bin missing"; failed=$((failed + 1)); return; fi
    announce "$label ($bin)"
    out=$(LSAN_OPTIONS="suppressions=$top/tests/lsan.supp:print_suppressions=0" \
          "$bin" --jobs 2 2>&1); rc=$?
    line=$(printf '%s\n' "$out" | grep 'Synthesis:' | tail -1)
    printf '%s\n' "$out" | grep -E 'FAIL|CRASH|Assertion|ERROR|runtime error' | head -40
    echo "$line"
    local t p
    t=$(printf '%s' "$line" | sed -n 's/.*Tested: \([0-9]*\).*/\1/p')
    p=$(printf '%s' "$line" | sed -n 's/.*Passing: \([0-9]*\).*/\1/p')
    if [ -z "$t" ] || [ -z "$p" ]; then
        echo "$label: no synthesis line (exit $rc)"; failed=$((failed + 1)); return
    fi
    passed=$((passed + p)); failed=$((failed + t - p))
    if [ "$rc" -ne 0 ] && [ "$t" -eq "$p" ]; then failed=$((failed + 1)); fi
}

# Progress: every stage says its place among all of them and the time so
# far, so a long run is never silent.
stages=0; stage=0; started=$SECONDS
for f in tests/cli/test_*.sh tests/hostile/test_*.sh tests/golden/check.sh; do
    [ -f "$f" ] && stages=$((stages + 1))
done
[ "${1:-}" != "--cli-only" ] && stages=$((stages + 1 + ${2:+1}))
announce() {   # what
    stage=$((stage + 1))
    echo "== [$stage/$stages, $((SECONDS - started)) s] $1"
}

# The scripts run two at a time (most of them start one deltasim after
# another, so a second core would idle), the longest first; each one's
# output is held until it ends, then printed whole, so nothing interleaves.
run_scripts() {   # script...
    local f logs=() names=() pids=() i running=0
    wait_one() {   # the next script to end: its status, then its output
        local done_pid j rc
        wait -n -p done_pid; rc=$?
        for j in "${!pids[@]}"; do
            [ "${pids[$j]}" = "$done_pid" ] || continue
            [ "$rc" -eq 0 ] || echo "FAIL ${names[$j]} exited non-zero" >>"$RESULTS"
            cat "${logs[$j]}"
            echo "-- ${names[$j]}: done at $((SECONDS - started)) s"
            rm -f "${logs[$j]}"
            unset "pids[$j]" "logs[$j]" "names[$j]"
        done
    }
    for f in "$@"; do
        [ -f "$f" ] || continue
        announce "$f"
        i=${#names[@]}
        while [ -n "${names[$i]:-}" ]; do i=$((i + 1)); done
        names[$i]=$f
        logs[$i]=$(mktemp)
        # a background job starts with SIGINT ignored: the signal tests
        # need it back
        DOCS_SKIP=docs/reproduction.md env --default-signal=INT bash "$f" >"${logs[$i]}" 2>&1 &
        pids[$i]=$!
        running=$((running + 1))
        if [ "$running" -ge 2 ]; then wait_one; running=$((running - 1)); fi
    done
    while [ "$running" -gt 0 ]; do wait_one; running=$((running - 1)); done
}

if [ "${1:-}" != "--cli-only" ]; then
    run_unit "unit" "${1:?unit test binary}"
    [ -n "${2:-}" ] && run_unit "unit (asan+ubsan, ucontext)" "$2"
fi
scripts=(tests/cli/test_docs_paper.sh tests/cli/test_docs.sh)
for f in tests/cli/test_*.sh tests/hostile/test_*.sh tests/golden/check.sh; do
    case $f in tests/cli/test_docs.sh | tests/cli/test_docs_paper.sh) ;; *) scripts+=("$f") ;; esac
done
run_scripts "${scripts[@]}"

echo "== done in $((SECONDS - started)) s"
p=$(grep -c '^ok ' "$RESULTS"); f=$(grep -c '^FAIL ' "$RESULTS")
grep '^FAIL ' "$RESULTS"
passed=$((passed + p)); failed=$((failed + f))
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
