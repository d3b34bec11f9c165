#!/usr/bin/env bash
# test_traffic.sh: `deltasim net traffic`: synthetic traffic on the
# BookSim2 reference network (machine/booksim-mesh16.ini). Zero-load
# latency equals net.h's formula, runs repeat exactly, the CSV has its
# columns and a row per load, the knee and peak of uniform traffic stay
# within 10% of BookSim2's (docs/machine.md), NX adds its software, and
# bad options are refused.
cd "$(dirname "$0")/../.." || exit 1
source tests/cli/lib.sh

bs=machine/booksim-mesh16.ini
T=("$DS" net traffic --machine "$bs")

# zero load: neighbour traffic on 1x2 is one hop; the median packet meets
# nobody: P + 6 + 5h = 16 + 6 + 5 cycles
expect_status zero_load_runs 0 "${T[@]}" --mesh 1x2 --pattern neighbor --load 0.001 \
    --window 200000 --csv "$TMP/zero.csv"
p50=$(awk -F, 'NR == 2 {print $11}' "$TMP/zero.csv")
expect_eq zero_load_median_is_the_formula "$p50" 27
mean=$(awk -F, 'NR == 2 {print ($10 >= 27 && $10 < 27.5) ? "yes" : $10}' "$TMP/zero.csv")
expect_eq zero_load_mean_barely_above "$mean" yes

# the CSV: the columns the docs name, one row per load, yes/no stability
"${T[@]}" --mesh 8x8 --load 0.05,0.2,0.4 --csv "$TMP/a.csv" >"$TMP/a.txt" 2>&1
head -1 "$TMP/a.csv" | tr ',' '\n' >"$TMP/cols"
for c in offered accepted latency_mean latency_p50 latency_p99 latency_mean_s latency_p50_s \
    latency_p99_s stable; do
    grep -qx "$c" "$TMP/cols" && pass "csv_has_$c" || fail "csv_has_$c" "$(head -1 "$TMP/a.csv")"
done
expect_eq csv_one_row_per_load "$(($(wc -l <"$TMP/a.csv") - 1))" 3
expect_eq csv_stability "$(awk -F, 'NR > 1 {printf "%s ", $16}' "$TMP/a.csv")" "yes yes no "
expect_match table_names_the_knee "$TMP/a.txt" '^knee: 0\.2000 offered'
acc=$(awk -F, 'NR == 4 {print ($9 < $8 && $9 > 0.15) ? "saturated" : $9}' "$TMP/a.csv")
expect_eq overload_accepts_less "$acc" saturated

# the same inputs give the same bytes; another seed other packets
"${T[@]}" --mesh 8x8 --load 0.05,0.2,0.4 --csv "$TMP/b.csv" >/dev/null 2>&1
cmp -s "$TMP/a.csv" "$TMP/b.csv" && pass runs_repeat || fail runs_repeat "CSVs differ"
"${T[@]}" --mesh 8x8 --load 0.05,0.2,0.4 --seed 7 --csv "$TMP/c.csv" >/dev/null 2>&1
cmp -s "$TMP/a.csv" "$TMP/c.csv" && fail seed_matters "same CSV" || pass seed_matters

# BookSim2 on this network (docs/machine.md): uniform knee 0.12 and peak
# 0.118 flits/node/cycle; the model within 10% of both
"${T[@]}" --load 0.10,0.11,0.12,0.13,0.30 --csv "$TMP/u.csv" >/dev/null 2>&1
knee=$(awk -F, 'NR > 1 && $20 == "yes" {print $7}' "$TMP/u.csv")
peak=$(awk -F, 'NR > 1 && $9 > m {m = $9} END {print m}' "$TMP/u.csv")
expect_eq uniform_knee_near_booksim "$(awk -v k="$knee" 'BEGIN {print (k >= 0.108 && k <= 0.132) ? "yes" : k}')" yes
expect_eq uniform_peak_near_booksim "$(awk -v p="$peak" 'BEGIN {print (p >= 0.106 && p <= 0.130) ? "yes" : p}')" yes

# the bound of uniform traffic on a k x k mesh is 4 / k
expect_match bound_uniform "$TMP/a.txt" 'channel-load bound 0\.5000'

# through NX: a packet costs at least the send and receive software
expect_status nx_runs 0 "${T[@]}" --mesh 2x2 --nx --load 0.0005 --csv "$TMP/nx.csv"
nxlat=$(awk -F, 'NR == 2 {print ($10 > 2000) ? "yes" : $10}' "$TMP/nx.csv")
expect_eq nx_adds_software "$nxlat" yes

# the plot
expect_status png_written 0 "${T[@]}" --mesh 4x4 --load 0.1,0.3 --png "$TMP/t.png"
[ -s "$TMP/t.png" ] && pass png_not_empty || fail png_not_empty "no picture"

# refusals: exit 2 with the option and value named
bad() {   # name regex args...
    local name=$1 re=$2; shift 2
    expect_status "refuses_$name" 2 "${T[@]}" "$@"
    expect_match "refuses_${name}_says" "$TMP/err" "$re"
}
bad no_load '--load' --mesh 2x2
bad zero_load "--load '0'" --mesh 2x2 --load 0
bad big_load "--load '2'" --mesh 2x2 --load 0.1,2
bad pattern "--pattern 'spiral'" --mesh 2x2 --load 0.1 --pattern spiral
bad transpose_shape 'square' --mesh 2x4 --load 0.1 --pattern transpose
bad bitcomp_shape 'power of two' --mesh 3x3 --load 0.1 --pattern bitcomp
bad hotspot_alone 'hotspot' --mesh 2x2 --load 0.1 --hotspot 1
bad hotspot_rank "--hotspot '9'" --mesh 2x2 --load 0.1 --pattern hotspot --hotspot 1,9
bad mesh "--mesh '32x32'" --mesh 32x32 --load 0.1
bad same_output 'same file' --mesh 2x2 --load 0.1 --csv "$TMP/x" --png "$TMP/x"
