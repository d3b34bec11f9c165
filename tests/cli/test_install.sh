#!/usr/bin/env bash
# test_install.sh: `make install PREFIX=DIR` lays out a deltasim that runs
# from the PATH anywhere, finding its machine file in DIR/share/deltasim/,
# and `make uninstall` takes it away again.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../cli/lib.sh"
cd "$here/../.." || exit 1
prefix=$TMP/prefix
make -s --no-print-directory install PREFIX="$prefix" >"$TMP/out" 2>&1
expect_eq install_runs "$?" 0
for f in bin/deltasim share/deltasim/machine/delta.ini share/deltasim/machine/paragon.ini \
         share/deltasim/machine/calibrate.ini share/deltasim/machine/bands.ini \
         share/deltasim/machine/delta-64x64.ini share/deltasim/machine/delta-128x128.ini; do
    [ -f "$prefix/$f" ] && pass "install_has_$(basename "$f")" || fail "install_has_$f" missing
done
# from another directory, with no machine named: the installed file is found
(cd "$TMP" && env -u DELTASIM_MACHINE PATH="$prefix/bin:$PATH" \
    deltasim run teapot --size 4 --procs 4 --scheme dpfsl --json) >"$TMP/run.json" 2>"$TMP/err"
expect_eq installed_runs "$?" 0
expect_match installed_machine "$TMP/run.json" '"machine": "Intel Touchstone Delta"'
make -s --no-print-directory uninstall PREFIX="$prefix" >/dev/null 2>&1
left=$(find "$prefix" -type f | head -3)
expect_eq uninstall_removes "$left" ""
