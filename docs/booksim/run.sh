#!/usr/bin/env bash
# run.sh BOOKSIM CASE: BookSim2 on one case of docs/machine.md's table, one
# line per load (mode, load, packet latency, accepted flits per node per
# cycle, stable yes/no). The latency runs give the knee (the highest load
# below which every load is stable); the throughput runs at 0.3 and 0.5
# give the peak accepted throughput. BOOKSIM is the built `booksim`
# program (github.com/booksim/booksim2, src/; make needs flex and bison).
set -u
bs=${1:?usage: run.sh BOOKSIM CASE}
case_name=${2:?usage: run.sh BOOKSIM CASE}
here=$(cd "$(dirname "$0")" && pwd)
case $case_name in
uniform) set -- ; loads="0.02 0.04 0.06 0.08 0.09 0.10 0.11 0.12 0.13" ;;
transpose) set -- traffic=transpose; loads="0.02 0.03 0.04 0.05 0.055 0.06 0.065 0.07" ;;
uniform64) set -- packet_size=64; loads="0.04 0.06 0.08 0.09 0.10 0.11" ;;
uniform4) set -- packet_size=4; loads="0.04 0.08 0.10 0.12 0.14" ;;
uniform32) set -- packet_size=32; loads="0.06 0.08 0.09 0.10 0.11 0.12" ;;
vc2) set -- num_vcs=2; loads="0.06 0.10 0.14 0.15 0.16 0.18" ;;
vc4) set -- num_vcs=4; loads="0.08 0.12 0.16 0.18 0.20 0.22" ;;
buffer4) set -- vc_buf_size=4; loads="0.06 0.08 0.09 0.10 0.11 0.12" ;;
mesh8) set -- k=8; loads="0.05 0.10 0.15 0.18 0.20 0.22 0.25" ;;
transpose8) set -- k=8 traffic=transpose; loads="0.06 0.08 0.10 0.12 0.14 0.16" ;;
transpose-vc2) set -- traffic=transpose num_vcs=2; loads="0.04 0.06 0.07 0.08 0.09 0.10" ;;
bitcomp) set -- traffic=bitcomp; loads="0.02 0.04 0.05 0.06 0.07 0.08 0.10" ;;
bitrev) set -- traffic=bitrev; loads="0.02 0.04 0.05 0.06 0.07 0.08" ;;
shuffle) set -- traffic=shuffle; loads="0.04 0.06 0.08 0.10" ;;
neighbor) set -- traffic=neighbor; loads="0.5 0.6 0.7 0.8 0.9" ;;
*) echo "run.sh: unknown case '$case_name'" >&2; exit 2 ;;
esac
one() {   # mode load
    local out
    out=$("$bs" "$here/mesh16.cfg" "$@" 2>&1)
    local st=yes
    grep -q "unstable\|Aborting" <<<"$out" && st=no
    local lat acc
    lat=$(sed -n '/Overall Traffic/,$p' <<<"$out" | awk '/Packet latency average/ {print $5}')
    acc=$(sed -n '/Overall Traffic/,$p' <<<"$out" | awk '/Accepted flit rate average/ {print $6}')
    echo "$mode $load ${lat:--} ${acc:--} $st"
}
for load in $loads; do mode=latency; one "$@" sim_type=latency injection_rate="$load"; done
for load in 0.3 0.5; do mode=throughput; one "$@" sim_type=throughput injection_rate="$load"; done
