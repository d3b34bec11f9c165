# compare.awk: the numbers that moved between a case's expected output and
# a new one, one readable line each.
#
#   awk -v name=CASE -f compare.awk EXPECTED.tesh ACTUAL.out
#
# EXPECTED is a case file (its "> key value" lines are read); ACTUAL holds
# "key value" lines. Prints, per difference,
#   CASE: key old -> new (+0.24%)     a number moved
#   CASE: key 'old' -> 'new'          a string changed
#   CASE: key gone (was V)            / CASE: key new (V)
# and exits 1 when there was any, 0 when all agree. Values are compared as
# text, so 64-bit picosecond counts are exact; only the percentage is
# computed in floating point.

function isnum(v) { return v ~ /^-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?$/ }

function change(a, b,   d) {
    if (a + 0 == 0) return ""
    d = (b - a) / (a < 0 ? -a : a) * 100
    return sprintf(" (%s%.3g%%)", d >= 0 ? "+" : "", d)
}

FNR == NR {
    if (substr($0, 1, 2) != "> ") next
    line = substr($0, 3)
    k = line; sub(/ .*/, "", k)
    v = substr(line, length(k) + 2)
    if (!(k in want)) order[++nw] = k
    want[k] = v
    next
}
{
    k = $1
    v = substr($0, length(k) + 2)
    if (!(k in got)) gorder[++ng] = k
    got[k] = v
}
END {
    moved = 0
    for (i = 1; i <= nw; i++) {
        k = order[i]
        if (!(k in got)) { printf "%s: %s gone (was %s)\n", name, k, want[k]; moved++; continue }
        if (got[k] == want[k]) continue
        moved++
        if (isnum(want[k]) && isnum(got[k]))
            printf "%s: %s %s -> %s%s\n", name, k, want[k], got[k], change(want[k], got[k])
        else
            printf "%s: %s '%s' -> '%s'\n", name, k, want[k], got[k]
    }
    for (i = 1; i <= ng; i++)
        if (!(gorder[i] in want)) { printf "%s: %s new (%s)\n", name, gorder[i], got[gorder[i]]; moved++ }
    exit moved ? 1 : 0
}
