#!/usr/bin/env bash
# Simulated numbers in the docs come from commands this test reruns, so the
# docs cannot go stale. A block of a Markdown file under docs/ (or the
# README) written as
#
#   <!-- begin: deltasim table2 --md @OUT@ -->
#   ...
#   <!-- end -->
#
# must hold exactly what the command prints, or, when the command names
# @OUT@, what it writes into that file; a code fence (a line starting
# with ```) right after the begin line and right before the end line is
# kept and not compared. A number quoted in a sentence is written
#
#   <!-- quote: deltasim CMD | FILTER -->VALUE<!-- /quote -->
#
# and VALUE must be what FILTER (a shell pipeline: awk, grep, sed, wc...)
# makes of the command's output (or of @OUT@), on one line. `make docs`
# (this script with --update) rewrites every block and quote from a fresh
# run.
#   tests/cli/test_docs.sh            check (one result line a block)
#   tests/cli/test_docs.sh --update   rewrite the blocks
set -u
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
update=false
[ "${1:-}" = "--update" ] && update=true

# The docs to check: all of them, or $DOCS_ONLY (names separated by
# spaces), less $DOCS_SKIP (the test suite checks reproduction.md in
# test_docs_paper.sh, beside the rest, on the other core).
docs=()
for doc in ${DOCS_ONLY:-README.md docs/*.md}; do
    case " ${DOCS_SKIP:-} " in *" $doc "*) continue ;; esac
    docs+=("$doc")
done

# The output of one block's command into $2 (cached by command text):
# "deltasim ARGS", or "deltasim ARGS | FILTER" with FILTER a shell
# pipeline run on what the command printed (or wrote into @OUT@).
declare -A cache
run_block() {   # command-text out-file -> status
    local cmd=$1 out=$2 filter="" key
    if [[ "$cmd" == *" | "* ]]; then filter=${cmd#*" | "}; cmd=${cmd%%" | "*}; fi
    key=$(printf '%s' "$cmd" | md5sum | cut -c1-16)
    local words="${cmd#deltasim }" file="$TMP/block-$key.out"
    [ "$words" = "$cmd" ] && return 2   # not a deltasim command
    if [ -z "${cache[$key]:-}" ]; then
        words=${words//@OUT@/$file}
        # shellcheck disable=SC2086   # the command's words, as the doc writes them
        if [[ "$cmd" == *@OUT@* ]]; then
            "$DS" $words >/dev/null 2>"$TMP/block.err" || return 1
        else
            "$DS" $words >"$file" 2>"$TMP/block.err" || return 1
        fi
        cache[$key]=$file
    fi
    if [ -n "$filter" ]; then
        bash -c "$filter" <"${cache[$key]}" >"$out" 2>"$TMP/block.err" || return 1
    else
        cp "${cache[$key]}" "$out"
    fi
}

# Commands that run in one process (net traffic, net exchange, run) are
# run ahead, two at a time on the host's two cores, into the cache that
# run_block reads; the rest (sweeps, table2, calibrate) have workers of
# their own and run in turn as the docs are read.
prerun() {
    local -a specs=()
    local doc line spec cmd key words file
    for doc in "${docs[@]}"; do
        [ -f "$doc" ] || continue
        while IFS= read -r spec; do specs+=("$spec"); done < <(
            grep -o '<!-- \(begin\|quote\): deltasim [^>]*-->' "$doc" |
                sed 's/^<!-- [a-z]*: //; s/ -->$//')
    done
    declare -A seen=()
    local running=0
    for spec in "${specs[@]}"; do
        cmd=${spec%%" | "*}
        words=${cmd#deltasim }
        case $words in "net traffic "* | "net exchange "* | "run "*) ;; *) continue ;; esac
        key=$(printf '%s' "$cmd" | md5sum | cut -c1-16)
        [ -n "${seen[$key]:-}" ] && continue
        seen[$key]=1
        file="$TMP/block-$key.out"
        words=${words//@OUT@/$file}
        (
            # shellcheck disable=SC2086   # the command's words, as the doc writes them
            if [[ "$cmd" == *@OUT@* ]]; then "$DS" $words >/dev/null 2>"$file.err"
            else "$DS" $words >"$file" 2>"$file.err"; fi && touch "$file.ok"
        ) &
        running=$((running + 1))
        if [ "$running" -ge 2 ]; then wait -n; running=$((running - 1)); fi
    done
    wait
    for key in "${!seen[@]}"; do
        [ -f "$TMP/block-$key.out.ok" ] && cache[$key]="$TMP/block-$key.out"
    done
}
prerun

# The line with every quote in it checked (and, updating, rewritten);
# one result line a quote. Args: the line, the doc, the quote counter's
# name.
quotes() {
    local rest=$1 doc=$2 out="" pre spec val want name
    while [[ "$rest" == *"<!-- quote: "*" -->"*"<!-- /quote -->"* ]]; do
        pre=${rest%%"<!-- quote: "*}; rest=${rest#*"<!-- quote: "}
        spec=${rest%%" -->"*}; rest=${rest#*" -->"}
        val=${rest%%"<!-- /quote -->"*}; rest=${rest#*"<!-- /quote -->"}
        nquote=$((nquote + 1))
        name="docs_${doc//[^A-Za-z0-9]/_}_quote_$nquote"
        if ! run_block "$spec" "$TMP/qwant"; then
            fail "$name" "'$spec' failed: $(head -c 300 "$TMP/block.err")"
            want=$val
        else
            want=$(tr '\n' ' ' <"$TMP/qwant" | sed 's/ *$//')
            if [ "$want" = "$val" ] || $update; then pass "$name"
            else fail "$name" "$doc: '$val' is stale, '$spec' gives '$want' (make docs)"; want=$val; fi
        fi
        out+="$pre<!-- quote: $spec -->$want<!-- /quote -->"
    done
    printf '%s\n' "$out$rest"
}

for doc in "${docs[@]}"; do
    [ -f "$doc" ] || continue
    grep -q '^<!-- begin: \|<!-- quote: ' "$doc" || continue
    nquote=0
    n=0
    new="$TMP/new.md"
    : >"$new"
    in_block=false
    while IFS= read -r line || [ -n "$line" ]; do
        if ! $in_block && [[ "$line" == "<!-- begin: "*" -->" ]]; then
            n=$((n + 1))
            cmd=${line#<!-- begin: }
            cmd=${cmd% -->}
            printf '%s\n' "$line" >>"$new"
            : >"$TMP/have"
            in_block=true
            continue
        fi
        if $in_block && [ "$line" = "<!-- end -->" ]; then
            in_block=false
            name="docs_${doc//[^A-Za-z0-9]/_}_$n"
            fence_open="" fence_close=""
            if [[ "$(head -n 1 "$TMP/have")" == '```'* ]]; then
                fence_open=$(head -n 1 "$TMP/have")
                if [[ "$(tail -n 1 "$TMP/have")" == '```'* ]]; then fence_close=$(tail -n 1 "$TMP/have"); fi
                sed '1d' "$TMP/have" >"$TMP/have.in"
                [ -n "$fence_close" ] && sed -i '$d' "$TMP/have.in"
                mv "$TMP/have.in" "$TMP/have"
            fi
            [ -n "$fence_open" ] && printf '%s\n' "$fence_open" >>"$new"
            if ! run_block "$cmd" "$TMP/want"; then
                fail "$name" "'$cmd' failed: $(head -c 300 "$TMP/block.err")"
                cat "$TMP/have" >>"$new"
            elif $update; then
                cat "$TMP/want" >>"$new"
                [ -n "$(tail -c 1 "$TMP/want")" ] && echo >>"$new"
                pass "$name"
            elif cmp -s "$TMP/have" <(cat "$TMP/want"; [ -n "$(tail -c 1 "$TMP/want")" ] && echo); then
                pass "$name"
            else
                fail "$name" "$doc: the block of '$cmd' is stale (make docs): $(diff "$TMP/have" "$TMP/want" | head -5 | tr '\n' ' ')"
                cat "$TMP/have" >>"$new"
            fi
            [ -n "$fence_close" ] && printf '%s\n' "$fence_close" >>"$new"
            printf '%s\n' "$line" >>"$new"
            continue
        fi
        if $in_block; then printf '%s\n' "$line" >>"$TMP/have"
        elif [[ "$line" == *"<!-- quote: "* ]]; then quotes "$line" "$doc" >>"$new"
        else printf '%s\n' "$line" >>"$new"; fi
    done <"$doc"
    if $in_block; then fail "docs_${doc//[^A-Za-z0-9]/_}_open" "$doc: a block is never ended"; continue; fi
    if $update && ! cmp -s "$doc" "$new"; then
        cp "$new" "$doc.tmp" && mv "$doc.tmp" "$doc" && echo "docs: rewrote $doc" >&2
    fi
done
