# jflat.awk: flattens JSON into one "key value" line per scalar.
#
#   {"a": 1, "b": {"c": [2, "x"]}}   ->   a 1
#                                         b.c[0] 2
#                                         b.c[1] "x"
#
# Numbers are copied as written (never reformatted by awk), strings keep
# their quotes and escapes, true/false/null stay as words. Input may span
# lines. Anything that is not JSON ends the program with status 3 and a
# message on stderr, so that a command printing garbage is a failure and
# not an empty result.

function fail(why) {
    printf "jflat: %s near '%s'\n", why, substr(text, pos, 40) > "/dev/stderr"
    bad = 1
    exit 3
}

function skip_space() {
    while (pos <= n && index(" \t\r\n", substr(text, pos, 1))) pos++
}

# Reads one token at pos; sets tok (the text) and kind (s, n, w, or the
# punctuation character itself).
function next_token(   c, rest) {
    skip_space()
    if (pos > n) { kind = "eof"; tok = ""; return }
    c = substr(text, pos, 1)
    if (index("{}[]:,", c)) { kind = c; tok = c; pos++; return }
    # a bounded window keeps long outputs linear; only a string longer
    # than the window needs the rest of the text
    rest = substr(text, pos, 4096)
    if (c == "\"") {
        if (!match(rest, /^"([^"\\]|\\.)*"/)) {
            rest = substr(text, pos)
            if (!match(rest, /^"([^"\\]|\\.)*"/)) fail("unterminated string")
        }
        kind = "s"
    } else if (match(rest, /^-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][-+]?[0-9]+)?/)) {
        kind = "n"
    } else if (match(rest, /^(true|false|null)/)) {
        kind = "w"
    } else fail("unexpected character")
    tok = substr(rest, 1, RLENGTH)
    pos += RLENGTH
}

# Parses one value whose flattened name is path (tok holds its first token).
function value(path,   i, key) {
    if (kind == "{") {
        next_token()
        if (kind == "}") return
        for (;;) {
            if (kind != "s") fail("expected a key")
            key = substr(tok, 2, length(tok) - 2)
            next_token(); if (kind != ":") fail("expected ':'")
            next_token(); value(path == "" ? key : path "." key)
            next_token()
            if (kind == "}") return
            if (kind != ",") fail("expected ',' or '}'")
            next_token()
        }
    } else if (kind == "[") {
        next_token()
        if (kind == "]") return
        for (i = 0; ; i++) {
            value(path "[" i "]")
            next_token()
            if (kind == "]") return
            if (kind != ",") fail("expected ',' or ']'")
            next_token()
        }
    } else if (kind == "s" || kind == "n" || kind == "w") {
        print (path == "" ? "value" : path), tok
    } else fail("expected a value")
}

{ text = text $0 "\n" }

END {
    if (bad) exit 3
    n = length(text); pos = 1
    next_token()
    if (kind == "eof") fail("no JSON at all")
    value("")
    next_token()
    if (kind != "eof") fail("text after the JSON value")
}
