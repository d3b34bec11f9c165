#!/usr/bin/env bash
# test_report.sh: `run --report F.html` opened in headless Chromium at 4,
# 64 and 512 nodes with every scheme: the page draws without an error or
# a blocked fetch, every panel has ink in a screenshot, nothing in it
# names a network address, and its numbers are run --json's.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
cd "$here/../.." || exit 1
export DELTASIM_MACHINE=$PWD/machine/delta.ini
CHECK=${VIZ_CHECK:-}
BROWSER=$(command -v chromium || command -v chromium-browser)
if [ -z "$BROWSER" ] || [ -z "$CHECK" ]; then
    fail report_browser "no chromium or no checker (make deps installs chromium; make builds the checker)"
    exit 0
fi
# headless, alone: no network, no first run, a profile of its own; the
# page's timers run (virtual time) before the DOM is read
FLAGS=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
       --disable-background-networking --disable-component-update --disable-sync
       --user-data-dir="$TMP/profile" --window-size=1200,4400 --virtual-time-budget=2000)
ds=$(cd "$(dirname "$DS")" && pwd)/$(basename "$DS")

# check_page NAME F.html: drawn, each panel inked in the screenshot
check_page() {
    local name=$1 page=$2 body status
    "$BROWSER" "${FLAGS[@]}" --dump-dom "file://$page" >"$TMP/dom.html" 2>/dev/null
    body=$(grep -o '<body[^>]*>' "$TMP/dom.html" | head -1)
    status=$(sed -n 's/.*data-status="\([^"]*\)".*/\1/p' <<<"$body")
    expect_eq "${name}_drawn" "$status" drawn
    "$BROWSER" "${FLAGS[@]}" --screenshot="$TMP/shot.png" "file://$page" >/dev/null 2>&1
    for panel in numbers breakdown timeline links mosaic; do
        local rect ink
        rect=$(sed -n "s/.*data-$panel=\"\([0-9,]*\)\".*/\1/p" <<<"$body")
        # shellcheck disable=SC2086
        ink=$([ -n "$rect" ] && "$CHECK" ink "$TMP/shot.png" ${rect//,/ })
        if [ -n "$ink" ] && [ "$ink" -gt 200 ]; then pass "${name}_${panel}_drawn"
        else fail "${name}_${panel}_drawn" "panel at '$rect': ${ink:-no} inked pixels"; fi
    done
    if grep -Eq '(https?|wss?|ftp)://|src="//' "$page"; then fail "${name}_offline" "a network address"
    else pass "${name}_offline"; fi
}

# the numbers the page embeds, less the host's, against run --json
numbers() { sed 's/, "wall_s": [^,]*, "host_peak_rss_mb": [^,]*//'; }

for procs in 4 64 512; do
    size=8; [ "$procs" = 512 ] && size=20
    for scheme in dpf dpfl dpfs dpfsl direct bswap; do
        name=report_${procs}_$scheme
        page=$TMP/$name.html
        "$ds" run teapot --size $size --procs $procs --scheme $scheme --report "$page" --json \
            >"$TMP/run.json" 2>"$TMP/err"
        expect_eq "${name}_runs" "$?" 0
        check_page "$name" "$page"
        sed -n 's/.*<script type="application\/json" id="run">\(.*\)<\/script>.*/\1/p' "$page" |
            numbers >"$TMP/page.json"
        expect_eq "${name}_numbers" "$(cat "$TMP/page.json")" "$(numbers <"$TMP/run.json")"
    done
done

# names that are code and markup, in the page's title and data: a scene
# file's, and a machine's that would end the data block
odd=$TMP/'a<b>"x`touch RAN`&.nff'
cp tests/fixtures/tetra-s4.nff "$odd"
sed 's|^name *=.*|name = </script><script>document.body.dataset.status="pwned"</script>|' \
    machine/delta.ini >"$TMP/odd.ini"
"$ds" run "$odd" --machine "$TMP/odd.ini" --procs 4 --scheme dpfsl --report "$TMP/odd.html" \
    >/dev/null 2>&1
expect_eq report_odd_name_runs "$?" 0
check_page report_odd_name "$TMP/odd.html"
[ -e RAN ] || [ -e "$TMP/RAN" ] && fail report_odd_ran "a name ran" || pass report_odd_ran
