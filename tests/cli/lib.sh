# Shared helpers for the command-line tests. Each check appends one line to
# $RESULTS ("ok NAME" or "FAIL NAME: why"); tests/run-suite.sh counts them.
# Run standalone, a script prints its own lines to stdout.
# Standalone, results go to the script's own standard output, kept on fd 3
# so that a check made while stdout is redirected (into a file being
# rewritten) still reaches the terminal.
if [ -z "${RESULTS:-}" ]; then
    exec 3>&1
    RESULTS=/dev/fd/3
fi
DS=${DS:-./deltasim}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

pass() { echo "ok $1" >>"$RESULTS"; }
fail() { echo "FAIL $1: $2" >>"$RESULTS"; echo "FAIL $1: $2" >&2; }

# expect_status NAME STATUS CMD...: CMD exits with STATUS.
expect_status() {
    local name=$1 want=$2; shift 2
    "$@" >"$TMP/out" 2>"$TMP/err"; local rc=$?
    if [ "$rc" -eq "$want" ]; then pass "$name"; else
        fail "$name" "exit $rc, wanted $want; stderr: $(head -c 300 "$TMP/err")"; fi
}

# expect_eq NAME GOT WANT
expect_eq() {
    if [ "$2" = "$3" ]; then pass "$1"; else fail "$1" "got '$2', wanted '$3'"; fi
}

# expect_match NAME FILE REGEX: FILE has a line matching REGEX (grep -E).
expect_match() {
    if grep -Eq -- "$3" "$2"; then pass "$1"; else
        fail "$1" "no line matching '$3' in: $(head -c 300 "$2")"; fi
}
