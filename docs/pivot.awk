# pivot.awk: a sweep CSV (docs/outputs.md) as a Markdown table, one row per
# scheme and a column per P: M triangles/s, the best of each column in bold,
# n/f where the frame does not fit; with -v what=bytes, MB sent instead
# (and no best row).
BEGIN { FS = "," }
$1 == "scene" { next }
{
    s = $2; p = $3 + 0; v = what == "bytes" ? $13 + 0 : $4 + 0
    if (!(s in seen)) { seen[s] = 1; order[++ns] = s }
    if (!(p in pseen)) { pseen[p] = 1; ps[++np] = p }
    fits[s, p] = $8 == "yes"
    rate[s, p] = v
    if (what != "bytes" && fits[s, p] && v > best[p]) { best[p] = v; who[p] = s }
}
END {
    printf "| scheme |"; for (j = 1; j <= np; j++) printf " %d |", ps[j]; printf "\n"
    printf "|---|"; for (j = 1; j <= np; j++) printf "---:|"; printf "\n"
    for (i = 1; i <= ns; i++) {
        s = order[i]; printf "| `%s` |", s
        for (j = 1; j <= np; j++) {
            if (what == "bytes") v = sprintf("%.2f", rate[s, ps[j]] / 1e6)
            else v = fits[s, ps[j]] ? sprintf("%.3f", rate[s, ps[j]] / 1e6) : "n/f"
            printf (who[ps[j]] == s ? " **%s** |" : " %s |"), v
        }
        printf "\n"
    }
    if (what == "bytes") exit
    printf "| best |"; for (j = 1; j <= np; j++) printf " `%s` |", who[ps[j]]; printf "\n"
}
