#!/usr/bin/env bash
# test_net.sh: `deltasim net pingpong` and `deltasim net exchange`
# (`net traffic`: test_traffic.sh).
# The pingpong times must follow the closed form of the machine file
# exactly (integer picoseconds, computed here from the file's own values).
cd "$(dirname "$0")/../.." || exit 1
source tests/cli/lib.sh

ini=machine/delta.ini
# value of a key in a machine file (one sed, for the few single look-ups)
key() { sed -n "s/^$1 = //p" "${2:-$ini}"; }
# read every "key = value" of a machine file into K[key], in pure bash
declare -A K
loaded=""
load() {
    [ "$loaded" = "$1" ] && return
    K=(); loaded=$1
    local k eq v
    while read -r k eq v; do [ "$eq" = "=" ] && K[$k]=$v; done <"$1"
}
# thousandths of a cycle from a decimal number of cycles ("1.2" -> 1200)
mcyc() {
    local v=$1 w f
    w=${v%%.*}; f=""
    [ "$w" != "$v" ] && f=${v#*.}
    f="${f}000"
    R=$((10#$w * 1000 + 10#${f:0:3}))
}

# closed form of a one-way csend/crecv over $2 hops for $1 bytes, machine
# $3, into W
closed_form() {
    local n=$1 h=$2
    load "${3:-$ini}"
    local clock=${K[clock_hz]} delay=${K[router_delay_ps]} bw=${K[channel_bandwidth]}
    local ibw=${K[injection_bandwidth]} ebw=${K[ejection_bandwidth]}
    local hdr=${K[header_bytes]} pk=${K[packet_bytes]} so sb ro rb
    [ "$ibw" -lt "$bw" ] && bw=$ibw
    [ "$ebw" -lt "$bw" ] && bw=$ebw
    mcyc "${K[send_overhead_cycles]}"; so=$R
    mcyc "${K[send_byte_cycles]}"; sb=$R
    mcyc "${K[recv_overhead_cycles]}"; ro=$R
    mcyc "${K[recv_byte_cycles]}"; rb=$R
    local pspm=$((1000000000000 / (clock * 1000)))     # ps per thousandth of a cycle
    local send=$(((so + sb * n) * pspm)) recv=$(((ro + rb * n) * pspm))
    local hd=$((h * delay)) np=1 start=0 s=0 i pay
    local iface=${K[interface_delay_ps]} reuse=${K[lane_reuse_ps]}
    if [ "$pk" -gt 0 ] && [ "$n" -gt "$pk" ]; then np=$(((n + pk - 1) / pk)); fi
    for ((i = 0; i < np; i++)); do
        if [ "$np" -eq 1 ]; then pay=$n
        elif [ "$i" -lt $((np - 1)) ]; then pay=$pk
        else pay=$((n - pk * (np - 1))); fi
        s=$((((pay + hdr) * 1000000000000 + bw - 1) / bw))
        # one lane: a worm follows the one before it by its stream time
        # and the lane's reuse (machine/net.h)
        if [ "$i" -lt $((np - 1)) ]; then start=$((start + s + reuse)); fi
    done
    W=$((send + start + 2 * iface + hd + s + recv))
}

# the (bytes time_ps) pairs of a pingpong --json output file
points() { grep -o '"bytes": [0-9]*, "hops": [0-9]*, "time_s": [^,]*, "time_ps": [0-9]*' "$1" |
           sed 's/"bytes": \([0-9]*\), .*"time_ps": \([0-9]*\)/\1 \2/'; }

# the machine's clock must give a whole number of ps per thousandth of a cycle
clock=$(key clock_hz)
expect_eq "net: delta clock divides exactly" $((1000000000000 % (clock * 1000))) 0

# ---- pingpong follows the closed form exactly
expect_status "net: pingpong --json runs" 0 "$DS" net pingpong --json
cp "$TMP/out" "$TMP/pp1"
expect_match "net: pingpong json has points" "$TMP/pp1" '^\{.*"points": \[\{"bytes": 0, "hops": 1, "time_s": [0-9.e+-]+, "time_ps": [0-9]+'
sizes=$(points "$TMP/pp1" | awk '{print $1}' | tr '\n' ,)
expect_eq "net: default sizes" "$sizes" "0,64,1024,16384,131072,1048576,"
# check_closed_form NAME FILE HOPS [INI]: every point of FILE is the closed
# form (for the machine file INI, default the Delta's).
check_closed_form() {
    local bad="" n t
    while read -r n t; do
        closed_form "$n" "$3" "${4:-$ini}"
        [ "$t" = "$W" ] || bad="$bad $n:$t!=$W"
    done < <(points "$2")
    expect_eq "$1" "$bad" ""
}
check_closed_form "net: pingpong 1 hop = closed form" "$TMP/pp1" 1

expect_status "net: pingpong --hops 12" 0 "$DS" net pingpong --hops 12 --json
cp "$TMP/out" "$TMP/pp12"
check_closed_form "net: pingpong 12 hops = closed form" "$TMP/pp12" 12
diffs=$(paste <(points "$TMP/pp1") <(points "$TMP/pp12") | awk '{print $4 - $2}' | sort -u)
expect_eq "net: 12 vs 1 hops differ by a size-independent constant" "$diffs" \
    "$((11 * $(key router_delay_ps)))"

# time_s is time_ps / 10^12
ts=$(grep -o '"time_s": [^,]*, "time_ps": [0-9]*' "$TMP/pp1" | tail -1 |
     awk -F'[:,]' '{ d = $2 * 1e12 - $4; print (d < 1 && d > -1) ? "ok" : d }')
expect_eq "net: time_s agrees with time_ps" "$ts" "ok"

# ---- a machine file given with --machine, with packets
sed 's/^packet_bytes = .*/packet_bytes = 4096/' "$ini" >"$TMP/pk.ini"
expect_status "net: pingpong --machine with packets" 0 "$DS" net pingpong --machine "$TMP/pk.ini" \
    --sizes 100,4096,4097,20000,1048576 --hops 5 --json
cp "$TMP/out" "$TMP/pk"
check_closed_form "net: packets follow the pipelined closed form" "$TMP/pk" 5 "$TMP/pk.ini"

DELTASIM_MACHINE=machine/paragon.ini "$DS" net pingpong --sizes 0 --json >"$TMP/para" 2>&1
expect_match "net: DELTASIM_MACHINE picks the file" "$TMP/para" '"machine": "Intel Paragon XP/S"'
expect_status "net: text output" 0 "$DS" net pingpong --sizes 0,1024
expect_match "net: text has a table" "$TMP/out" '^ +1024 +[0-9.]+ +[0-9.]+$'

# ---- bad arguments: exit 2 with a message
expect_status "net: --hops 0" 2 "$DS" net pingpong --hops 0
expect_status "net: --hops too far for a row" 2 "$DS" net pingpong --hops 32
expect_match "net: --hops message" "$TMP/err" "--hops '32'"
expect_status "net: --sizes empty item" 2 "$DS" net pingpong --sizes 1,,2
expect_status "net: --sizes negative" 2 "$DS" net pingpong --sizes -5
expect_status "net: unknown option" 2 "$DS" net pingpong --bogus
expect_status "net: unknown test" 2 "$DS" net ping
expect_status "net: no test" 2 "$DS" net
expect_status "net: missing machine file" 2 "$DS" net pingpong --machine "$TMP/none.ini"
sed 's/^span_cycles = .*/span_cycles = lots/' "$ini" >"$TMP/bad.ini"
expect_status "net: bad machine file" 2 "$DS" net pingpong --machine "$TMP/bad.ini"
expect_match "net: bad machine file names file:line and key" "$TMP/err" "bad.ini:[0-9]+: \[costs\] span_cycles"

# ---- exchange
expect_status "net: exchange --procs 8" 0 "$DS" net exchange --procs 8 --json
cp "$TMP/out" "$TMP/x8"
expect_match "net: exchange json" "$TMP/x8" '"rows": 2, "cols": 4, .*"phase": "rows", "partners": 3, "time_s": [0-9.e+-]+, "time_ps": [1-9][0-9]*, .*"phase": "columns", "partners": 1'
expect_status "net: exchange 2x32" 0 "$DS" net exchange --procs 64 --mesh 2x32 --json
cp "$TMP/out" "$TMP/x64"
bw() { grep -o '"phase": "rows"[^}]*"node_bandwidth_Bps": [0-9.e+]*' "$1" | sed 's/.*: //'; }
grow=$(awk -v a="$(bw "$TMP/x8")" -v b="$(bw "$TMP/x64")" 'BEGIN { print (b < a / 2) ? "yes" : "no " a " " b }')
expect_eq "net: contention grows with the nodes in a row" "$grow" "yes"
expect_status "net: exchange text" 0 "$DS" net exchange --procs 16
expect_match "net: exchange text table" "$TMP/out" '^rows +3 +[0-9.]+'
expect_status "net: exchange needs --procs" 2 "$DS" net exchange
expect_status "net: exchange no default shape" 2 "$DS" net exchange --procs 6
expect_status "net: exchange --mesh" 0 "$DS" net exchange --procs 6 --mesh 2x3
expect_status "net: exchange --mesh wrong count" 2 "$DS" net exchange --procs 6 --mesh 3x3
expect_status "net: exchange --mesh too wide" 2 "$DS" net exchange --procs 64 --mesh 1x64
expect_status "net: exchange --procs 0" 2 "$DS" net exchange --procs 0
