#!/usr/bin/env bash
# Command-line checks of the option parser and of the machine settings:
# `--set KEY=VALUE` is the machine file with that line changed (the same
# simulated numbers, the setting named in the machine's name), and is
# refused as the file's line would be, with --set where the file gives
# FILE:LINE; `sweep --set-sweep` is a row of `run --set` per value; both
# spellings of an option are the same, a single-valued option given twice,
# an unknown option and a flag given a value are refused with one wording;
# every command's help is one text by both routes and describes every
# option; --no-run-ahead changes no simulated number, only the events.
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"

INI=$here/../../machine/delta.ini
CLIH=$here/../../cli/cli.h
# the runs that give no --machine read this one, wherever the test runs from
export DELTASIM_MACHINE=$INI

# json_num FILE KEY / json_str FILE KEY: a member of a one-line JSON object.
json_num() { grep -o "\"$2\": [0-9.e+-]*" "$1" | head -1 | sed 's/.*: //'; }
json_str() { grep -o "\"$2\": \"[^\"]*\"" "$1" | head -1 | sed 's/.*: "//; s/"$//'; }
# lt A B: A < B as decimals.
lt() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a < b) }'; }

# members FILE [DROP]: the members of a one-line JSON object, one a line,
# less those whose name matches the regex DROP (anchored).
members() {
    sed -e 's/^{//' -e 's/}$//' -e 's/, "/\n"/g' "$1" | grep -Ev "^\"(${2:-@none@})\":"
}
HOST='wall_s|host_peak_rss_mb'                 # the host's own numbers
NOSIM="$HOST|events|machine"                   # ... and what a setting may change besides

# expect_same NAME A B: A and B are the same non-empty text.
expect_same() {
    if [ -z "$2" ]; then fail "$1" "nothing to compare (empty output)"
    elif [ "$2" = "$3" ]; then pass "$1"
    else fail "$1" "differ: $(diff <(printf '%s\n' "$2") <(printf '%s\n' "$3") | head -c 300)"; fi
}
# expect_differ NAME A B: A and B are non-empty and not the same.
expect_differ() {
    if [ -z "$2" ] || [ -z "$3" ]; then fail "$1" "nothing to compare (empty output)"
    elif [ "$2" != "$3" ]; then pass "$1"
    else fail "$1" "the same with and without the setting: it took no effect"; fi
}

# edit_ini OUT SECTION KEY VALUE: machine/delta.ini with KEY's line in
# [SECTION] made "KEY = VALUE"; a check that exactly one line changed.
edit_ini() {
    sed "/^\[$2\]/,/^\[/ s/^$3 = .*/$3 = $4/" "$INI" >"$1"
    expect_eq "edit_${2}_${3}_$(basename "$1" .ini)" "$(diff "$INI" "$1" | grep -c '^>')" 1
}

R_ARGS=(teapot --size 3 --procs 16 --width 64 --json)

# ------------------------------------------------------------------ 1
# --set KEY=VALUE is the machine file with KEY's line changed.
expect_status set_base 0 "$DS" run "${R_ARGS[@]}" --scheme dpfsl --machine "$INI"
cp "$TMP/out" "$TMP/base.json"
BASE_NAME=$(json_str "$TMP/base.json" machine)
expect_eq set_base_name "$BASE_NAME" "$(sed -n 's/^name = //p' "$INI")"
for c in "nx send_overhead_cycles 3200 dpfsl" "network channel_bandwidth 12500000 dpfsl" \
         "network router_delay_ps 3000000 dpfl" "costs pixel_merge_cycles 20 dpfsl" \
         "memory program_bytes 12000000 dpfl"; do
    set -- $c
    name=set_$1_$2
    edit_ini "$TMP/$name.ini" "$1" "$2" "$3"
    expect_status "${name}_file" 0 "$DS" run "${R_ARGS[@]}" --scheme "$4" --machine "$TMP/$name.ini"
    cp "$TMP/out" "$TMP/$name-file.json"
    expect_status "${name}_set" 0 "$DS" run "${R_ARGS[@]}" --scheme "$4" --machine "$INI" \
        --set "$1.$2=$3"
    cp "$TMP/out" "$TMP/$name-set.json"
    expect_same "${name}_same" "$(members "$TMP/$name-set.json" "$NOSIM")" \
        "$(members "$TMP/$name-file.json" "$NOSIM")"
    expect_status "${name}_plain" 0 "$DS" run "${R_ARGS[@]}" --scheme "$4" --machine "$INI"
    expect_differ "${name}_took_effect" "$(members "$TMP/$name-set.json" "$NOSIM")" \
        "$(members "$TMP/out" "$NOSIM")"
    expect_eq "${name}_named" "$(json_str "$TMP/$name-set.json" machine)" "$BASE_NAME [$1.$2=$3]"
    expect_eq "${name}_file_named" "$(json_str "$TMP/$name-file.json" machine)" "$BASE_NAME"
done

# Two settings: both apply, both named, in the order given.
sed "/^\[costs\]/,/^\[/ s/^pixel_merge_cycles = .*/pixel_merge_cycles = 20/" \
    "$TMP/set_nx_send_overhead_cycles.ini" >"$TMP/two.ini"
expect_eq set_two_edit "$(diff "$INI" "$TMP/two.ini" | grep -c '^>')" 2
expect_status set_two_file 0 "$DS" run "${R_ARGS[@]}" --scheme dpfsl --machine "$TMP/two.ini"
cp "$TMP/out" "$TMP/two-file.json"
expect_status set_two 0 "$DS" run "${R_ARGS[@]}" --scheme dpfsl --machine "$INI" \
    --set nx.send_overhead_cycles=3200 --set costs.pixel_merge_cycles=20
cp "$TMP/out" "$TMP/two-set.json"
expect_same set_two_same "$(members "$TMP/two-set.json" "$NOSIM")" "$(members "$TMP/two-file.json" "$NOSIM")"
for one in set_nx_send_overhead_cycles set_costs_pixel_merge_cycles; do
    expect_differ "set_two_not_just_${one#set_}" "$(members "$TMP/two-set.json" "$NOSIM")" \
        "$(members "$TMP/$one-set.json" "$NOSIM")"
done
expect_eq set_two_named "$(json_str "$TMP/two-set.json" machine)" \
    "$BASE_NAME [nx.send_overhead_cycles=3200, costs.pixel_merge_cycles=20]"
expect_status set_two_reversed 0 "$DS" run "${R_ARGS[@]}" --scheme dpfsl --machine "$INI" \
    --set costs.pixel_merge_cycles=20 --set nx.send_overhead_cycles=3200
expect_eq set_two_reversed_named "$(json_str "$TMP/out" machine)" \
    "$BASE_NAME [costs.pixel_merge_cycles=20, nx.send_overhead_cycles=3200]"
expect_same set_two_reversed_same "$(members "$TMP/out" "$NOSIM")" "$(members "$TMP/two-file.json" "$NOSIM")"
# the text summary names the setting too
expect_status set_text 0 "$DS" run teapot --size 3 --procs 8 --scheme dpfl --width 64 \
    --machine "$INI" --set nx.send_overhead_cycles=3200
expect_match set_text_named "$TMP/out" '\[nx\.send_overhead_cycles=3200\]'

# The net command takes the same settings.
edit_ini "$TMP/net.ini" network router_delay_ps 300000
NET=(net pingpong --hops 5 --sizes "0,1024" --json)
expect_status set_net_file 0 "$DS" "${NET[@]}" --machine "$TMP/net.ini"
cp "$TMP/out" "$TMP/net-file.json"
expect_status set_net_set 0 "$DS" "${NET[@]}" --machine "$INI" --set network.router_delay_ps=300000
cp "$TMP/out" "$TMP/net-set.json"
expect_same set_net_same "$(members "$TMP/net-set.json" machine)" "$(members "$TMP/net-file.json" machine)"
expect_status set_net_plain 0 "$DS" "${NET[@]}" --machine "$INI"
expect_differ set_net_took_effect "$(members "$TMP/net-set.json" machine)" "$(members "$TMP/out" machine)"
expect_eq set_net_named "$(json_str "$TMP/net-set.json" machine)" "$BASE_NAME [network.router_delay_ps=300000]"

# Blanks around a value are the file's too: its reader strips them.
expect_status set_blanks 0 "$DS" run "${R_ARGS[@]}" --scheme dpfsl \
    --set "nx.send_overhead_cycles=  3200 "
expect_same set_blanks_same "$(members "$TMP/out" "$HOST|events")" \
    "$(members "$TMP/set_nx_send_overhead_cycles-set.json" "$HOST|events")"

# ------------------------------------------------------------------ 2
# A bad setting: exit 2 before any run, a message naming --set and the
# key; the same bad line in a machine file names FILE:LINE instead, with
# the same words after it.
# bad_set NAME SETTING WORD: --set SETTING is refused naming --set and WORD.
bad_set() {
    expect_status "$1" 2 "$DS" run teapot --size 3 --procs 8 --scheme dpfl --machine "$INI" --set "$2"
    expect_match "$1_names_set" "$TMP/err" "^deltasim: --set[: ]"
    expect_match "$1_names_key" "$TMP/err" "$3"
    expect_eq "$1_no_output" "$(wc -c <"$TMP/out" | tr -d ' ')" 0
    cp "$TMP/err" "$TMP/$1.err"
}
# bad_file NAME FILE LINE: the run with machine FILE is refused at LINE
# with the words of the setting NAME's message.
bad_file() {
    expect_status "$1_file" 2 "$DS" run teapot --size 3 --procs 8 --scheme dpfl --machine "$2"
    local m s rest_f rest_s
    m=$(head -1 "$TMP/err"); s=$(head -1 "$TMP/$1.err")
    rest_f=${m#"deltasim: $2:$3: "}; rest_s=${s#"deltasim: --set: "}
    if [ "$rest_f" = "$m" ]; then fail "$1_file_origin" "not 'deltasim: $2:$3: ...': $m"
    else pass "$1_file_origin"; fi
    if [ "$rest_s" = "$s" ]; then fail "$1_set_origin" "not 'deltasim: --set: ...': $s"
    else pass "$1_set_origin"; fi
    expect_same "$1_same_words" "$rest_s" "$rest_f"
}
# line_of FILE REGEX: the number of the first line matching REGEX.
line_of() { grep -nE -- "$2" "$1" | head -1 | cut -d: -f1; }

bad_set set_negative nx.send_overhead_cycles=-3 "send_overhead_cycles: '-3'"
edit_ini "$TMP/neg.ini" nx send_overhead_cycles -3
bad_file set_negative "$TMP/neg.ini" "$(line_of "$TMP/neg.ini" '^send_overhead_cycles = -3$')"

bad_set set_not_number nx.send_overhead_cycles=lots "send_overhead_cycles: 'lots'"
edit_ini "$TMP/lots.ini" nx send_overhead_cycles lots
bad_file set_not_number "$TMP/lots.ini" "$(line_of "$TMP/lots.ini" '^send_overhead_cycles = lots$')"

bad_set set_empty_value nx.send_overhead_cycles= "send_overhead_cycles: ''"
edit_ini "$TMP/empty.ini" nx send_overhead_cycles ""
bad_file set_empty_value "$TMP/empty.ini" "$(line_of "$TMP/empty.ini" '^send_overhead_cycles = $')"

bad_set set_net_not_number network.channel_bandwidth=2.5 "channel_bandwidth: '2.5'"
edit_ini "$TMP/bw.ini" network channel_bandwidth 2.5
bad_file set_net_not_number "$TMP/bw.ini" "$(line_of "$TMP/bw.ini" '^channel_bandwidth = 2.5$')"

bad_set set_net_zero network.channel_bandwidth=0 "channel_bandwidth"
edit_ini "$TMP/bw0.ini" network channel_bandwidth 0
bad_file set_net_zero "$TMP/bw0.ini" "$(line_of "$TMP/bw0.ini" '^channel_bandwidth = 0$')"

bad_set set_unknown_key nx.bogus_cycles=3 "\[nx\] bogus_cycles: unknown key"
sed '/^\[nx\]/a bogus_cycles = 3' "$INI" >"$TMP/key.ini"
bad_file set_unknown_key "$TMP/key.ini" "$(line_of "$TMP/key.ini" '^bogus_cycles = 3$')"

bad_set set_unknown_section bogus.x=1 "unknown section \[bogus\]"
{ cat "$INI"; printf '[bogus]\nx = 1\n'; } >"$TMP/sec.ini"
bad_file set_unknown_section "$TMP/sec.ini" "$(line_of "$TMP/sec.ini" '^\[bogus\]$')"

bad_set set_unused_cost costs.spam_cycles=3 "\[costs\] spam_cycles: unknown key"
sed '/^\[costs\]/a spam_cycles = 3' "$INI" >"$TMP/spam.ini"
bad_file set_unused_cost "$TMP/spam.ini" "$(line_of "$TMP/spam.ini" '^spam_cycles = 3$')"

bad_set set_zero_cost costs.span_cycles=0 "\[costs\] span_cycles: must be positive"
edit_ini "$TMP/span0.ini" costs span_cycles 0
bad_file set_zero_cost "$TMP/span0.ini" "$(line_of "$TMP/span0.ini" '^span_cycles = 0$')"

bad_set set_not_a_cost costs.span=3 "\[costs\] span: unknown key"
sed '/^\[costs\]/a span = 3' "$INI" >"$TMP/span.ini"
bad_file set_not_a_cost "$TMP/span.ini" "$(line_of "$TMP/span.ini" '^span = 3$')"

# no '=', no key, no section: refused, naming --set and what was given
bad_set set_no_equals nx.send_overhead_cycles "'nx\.send_overhead_cycles'"
bad_set set_no_key "=3200" "'=3200'"
bad_set set_no_dot nx=3 "'nx'"
bad_set set_partition partitions.8=2x4 "\[partitions\] 8"

# ------------------------------------------------------------------ 3
# sweep --set-sweep KEY=V1,V2: the rows of each value are those of a sweep
# with --set KEY=Vi and of run --set KEY=Vi, and name the value.
SW=(sweep teapot --size 3 --width 64 --schemes "dpfl,dpfsl" --procs "8,16" --jobs 2 --machine "$INI")
KEY=nx.send_overhead_cycles
expect_status sweep_set_sweep 0 "$DS" "${SW[@]}" --set-sweep "$KEY=1600,3200" --csv "$TMP/ss.csv"
for v in 1600 3200; do
    expect_status "sweep_set_$v" 0 "$DS" "${SW[@]}" --set "$KEY=$v" --csv "$TMP/s$v.csv"
done
# Table 2's columns, the machine (9), the swept value (10), then the
# sweep's own: the value's column is the only one --set-sweep adds
expect_eq sweep_set_sweep_header "$(head -1 "$TMP/ss.csv")" \
    "$(head -1 "$TMP/s1600.csv" | sed "s/,machine,/,machine,$KEY,/")"
expect_eq sweep_set_sweep_rows "$(tail -n +2 "$TMP/ss.csv" | wc -l | tr -d ' ')" 8
for v in 1600 3200; do
    expect_same "sweep_set_sweep_${v}_as_set" \
        "$(tail -n +2 "$TMP/ss.csv" | awk -F, -v v=$v '$10 == v' | cut -d, -f1-9,11-)" \
        "$(tail -n +2 "$TMP/s$v.csv")"
    expect_eq "sweep_set_sweep_${v}_machine" \
        "$(tail -n +2 "$TMP/ss.csv" | awk -F, -v v=$v '$10 == v { print $9 }' | sort -u)" \
        "$BASE_NAME [$KEY=$v]"
done
expect_differ sweep_set_sweep_values_differ \
    "$(awk -F, '$10 == 1600' "$TMP/ss.csv" | cut -d, -f4-7,12-)" \
    "$(awk -F, '$10 == 3200' "$TMP/ss.csv" | cut -d, -f4-7,12-)"
# each row against run --set: the simulated columns, as numbers (the CSV
# writes the shortest form that reads back, JSON 17 digits)
same_numbers() {   # NAME "a,b,..." "a,b,..."
    if awk -v x="$2" -v y="$3" 'BEGIN { n = split(x, a, ","); m = split(y, b, ",")
            if (n != m) exit 1; for (i = 1; i <= n; i++) if (a[i] + 0 != b[i] + 0) exit 1 }'
    then pass "$1"; else fail "$1" "'$2' against '$3'"; fi
}
tail -n +2 "$TMP/ss.csv" >"$TMP/ss.rows"
while IFS=, read -r _ scheme procs tri frame render compose fits _ v mesh idle messages bytes; do
    name=sweep_row_${v}_${scheme}_$procs
    "$DS" run teapot --size 3 --width 64 --procs "$procs" --scheme "$scheme" --machine "$INI" \
        --set "$KEY=$v" --json >"$TMP/row.json" 2>"$TMP/err" || fail "${name}_run" "$(head -c 300 "$TMP/err")"
    want=""
    for k in tri_per_s frame_s render_s compose_s idle_s messages bytes; do
        want="$want,$(json_num "$TMP/row.json" "$k")"
    done
    same_numbers "${name}_as_run" "$tri,$frame,$render,$compose,$idle,$messages,$bytes" "${want#,}"
    expect_eq "${name}_mesh" "$mesh" "$(json_str "$TMP/row.json" mesh)"
    expect_eq "${name}_fits" "$fits" yes
done <"$TMP/ss.rows"
# bad values in the list: refused naming --set-sweep, in the words of --set
for c in "lots,not_number" "-3,negative"; do
    v=${c%,*}; name=sweep_bad_${c#*,}
    expect_status "$name" 2 "$DS" "${SW[@]}" --set-sweep "$KEY=1600,$v" --csv "$TMP/bad.csv"
    expect_match "${name}_names_option" "$TMP/err" "^deltasim: sweep: --set-sweep: \[nx\] send_overhead_cycles: '$v'"
    m=$(head -1 "$TMP/err")
    "$DS" run teapot --size 3 --procs 8 --scheme dpfl --machine "$INI" --set "$KEY=$v" 2>"$TMP/err2" >/dev/null
    s=$(head -1 "$TMP/err2")
    expect_same "${name}_words_of_set" "${m#"deltasim: sweep: --set-sweep: "}" "${s#"deltasim: --set: "}"
    if [ -e "$TMP/bad.csv" ]; then fail "${name}_no_csv" "a CSV was written"; else pass "${name}_no_csv"; fi
done
expect_status sweep_bad_zero_cost 2 "$DS" "${SW[@]}" --set-sweep costs.span_cycles=50,0
expect_match sweep_bad_zero_cost_msg "$TMP/err" "--set-sweep: \[costs\] span_cycles: must be positive"
expect_status sweep_bad_unused_cost 2 "$DS" "${SW[@]}" --set-sweep costs.spam_cycles=1,2
expect_match sweep_bad_unused_cost_msg "$TMP/err" "--set-sweep: \[costs\] spam_cycles: unknown key"
expect_status sweep_bad_no_values 2 "$DS" "${SW[@]}" --set-sweep "$KEY"
expect_match sweep_bad_no_values_msg "$TMP/err" "--set-sweep '$KEY': expected SECTION.KEY=V1,V2"
expect_status sweep_bad_empty_value 2 "$DS" "${SW[@]}" --set-sweep "$KEY=1600,,3200"
expect_match sweep_bad_empty_value_msg "$TMP/err" "--set-sweep '1600,,3200': an empty item"

# ------------------------------------------------------------------ 4
# "--opt value" and "--opt=value" are one option.
expect_status spell_space 0 "$DS" run teapot --size 3 --procs 16 --scheme dpfsl --width 64 \
    --machine "$INI" --set nx.send_overhead_cycles=3200 --buffer-pixels 64 --json
cp "$TMP/out" "$TMP/space.json"
expect_status spell_equals 0 "$DS" run teapot --size=3 --procs=16 --scheme=dpfsl --width=64 \
    --machine="$INI" --set=nx.send_overhead_cycles=3200 --buffer-pixels=64 --json
expect_same spell_run_same "$(members "$TMP/space.json" "$HOST")" "$(members "$TMP/out" "$HOST")"
expect_status spell_default 0 "$DS" run teapot --size 3 --procs 16 --scheme dpfsl --width 64 --json
expect_differ spell_options_took_effect "$(members "$TMP/space.json" "$HOST")" "$(members "$TMP/out" "$HOST")"
expect_status spell_sweep_space 0 "$DS" sweep teapot --size 3 --width 64 --schemes dpfl,dpfsl \
    --procs 8,16 --set-sweep "$KEY=1600,3200" --csv "$TMP/sp1.csv"
expect_status spell_sweep_equals 0 "$DS" sweep teapot --size=3 --width=64 --schemes=dpfl,dpfsl \
    --procs=8,16 --set-sweep="$KEY=1600,3200" --csv="$TMP/sp2.csv"
expect_same spell_sweep_same "$(cat "$TMP/sp1.csv")" "$(cat "$TMP/sp2.csv")"
expect_status spell_scene_space 0 "$DS" scene tree --size 2 --ground on --deal 4 --json
cp "$TMP/out" "$TMP/sc1.json"
expect_status spell_scene_equals 0 "$DS" scene tree --size=2 --ground=on --deal=4 --json
expect_same spell_scene_same "$(cat "$TMP/sc1.json")" "$(cat "$TMP/out")"
expect_status spell_scene_plain 0 "$DS" scene tree --size 2 --json
expect_differ spell_scene_took_effect "$(cat "$TMP/sc1.json")" "$(cat "$TMP/out")"

# A single-valued option given twice is refused, naming it.
twice() {   # NAME OPTION ARGS...
    local name=$1 opt=$2; shift 2
    expect_status "twice_$name" 2 "$DS" "$@"
    expect_match "twice_${name}_named" "$TMP/err" "^deltasim ${1}: $opt given twice$"
    expect_eq "twice_${name}_no_output" "$(wc -c <"$TMP/out" | tr -d ' ')" 0
}
twice run_procs --procs run teapot --size 3 --scheme dpfl --procs 8 --procs 16
twice run_procs_same --procs run teapot --size 3 --scheme dpfl --procs 8 --procs 8
twice run_procs_mixed --procs run teapot --size 3 --scheme dpfl --procs=8 --procs 16
twice run_scheme --scheme run teapot --size 3 --procs 8 --scheme dpfl --scheme=dpfsl
twice run_machine --machine run teapot --size 3 --procs 8 --scheme dpfl --machine "$INI" --machine "$INI"
twice run_size --size run teapot --size 3 --procs 8 --scheme dpfl --size 4
twice run_json --json run teapot --size 3 --procs 8 --scheme dpfl --json --json
twice sweep_procs --procs sweep teapot --size 3 --schemes dpfl --procs 8 --procs 16
twice sweep_set_sweep --set-sweep sweep teapot --size 3 --schemes dpfl --procs 8 \
    --set-sweep "$KEY=1,2" --set-sweep "$KEY=3,4"
twice net_hops --hops net pingpong --hops 1 --hops 2
twice scene_ground --ground scene tree --size 2 --ground on --ground off
# --set may repeat (checked above with two keys); three times, one key each time
expect_status set_thrice 0 "$DS" run teapot --size 3 --procs 8 --scheme dpfl --width 64 --json \
    --set nx.send_overhead_cycles=3200 --set nx.recv_overhead_cycles=3200 --set costs.span_cycles=60
expect_eq set_thrice_named "$(json_str "$TMP/out" machine)" \
    "$(sed -n 's/^name = //p' "$INI") [nx.send_overhead_cycles=3200, nx.recv_overhead_cycles=3200, costs.span_cycles=60]"
expect_status set_sweep_with_sets 0 "$DS" sweep teapot --size 3 --width 64 --schemes dpfl --procs 8 \
    --set nx.recv_overhead_cycles=3200 --set costs.span_cycles=60 --set-sweep "$KEY=1600,3200" --csv "$TMP/ws.csv"
expect_eq set_sweep_with_sets_named "$(tail -n +2 "$TMP/ws.csv" | cut -d'"' -f2 | tr '\n' ';')" \
    "$BASE_NAME [nx.recv_overhead_cycles=3200, costs.span_cycles=60, $KEY=1600];$BASE_NAME [nx.recv_overhead_cycles=3200, costs.span_cycles=60, $KEY=3200];"

# ------------------------------------------------------------------ 5
# help: every command listed, each command's help the same by both routes,
# every option described.
expect_status help_list 0 "$DS" help
cp "$TMP/out" "$TMP/help.txt"
cmds=$(awk '/^commands:$/ { on = 1; next } on && /^  [a-z0-9]+  *[^ ]/ { print $1 }' "$TMP/help.txt")
if [ "$(wc -w <<<"$cmds")" -ge 1 ]; then pass help_list_parsed; else fail help_list_parsed "no command in: $(head -c 300 "$TMP/help.txt")"; fi
# every line under "commands:" is a command and its summary
expect_eq help_list_all_lines "$(awk '/^commands:$/ { on = 1; next } on' "$TMP/help.txt" | grep -cvE '^  [a-z0-9]+ +[^ ].*[^ ]$')" 0
# every command the program implements (cli.h's cmd_ functions) is listed
if [ -f "$CLIH" ]; then
    impl=$(sed -n 's/^int cmd_\([a-z0-9_]*\)(.*/\1/p' "$CLIH" | sort | tr '\n' ' ')
    expect_eq help_lists_every_command "$(sort <<<"$cmds" | tr '\n' ' ')" "$impl"
fi
expect_status help_dash 0 "$DS" --help
expect_same help_dash_same "$(cat "$TMP/out")" "$(cat "$TMP/help.txt")"
expect_status help_h 0 "$DS" -h
expect_same help_h_same "$(cat "$TMP/out")" "$(cat "$TMP/help.txt")"
expect_status help_none 2 "$DS"
expect_same help_none_on_stderr "$(cat "$TMP/err")" "$(cat "$TMP/help.txt")"
expect_status help_unknown 2 "$DS" help nosuchcmd
expect_match help_unknown_msg "$TMP/err" "^deltasim: help: unknown command 'nosuchcmd'"
expect_status command_unknown 2 "$DS" nosuchcmd
expect_match command_unknown_msg "$TMP/err" "^deltasim: unknown command 'nosuchcmd'"

# check_help FILE: every option line ("  -...") is printf's "  %-24s %s":
# the form (NAME or NAME VALUE) padded to 24 columns, one space, then a
# description; a form wider than 24 is followed by one space. Prints the
# bad lines; `forms` lines (NAME VALUE-or-empty) go to FILE.forms.
check_help() {
    awk -v forms="$1.forms" '
    /^  -/ {
        rest = substr($0, 3); n = split(rest, t, " ")
        form = ""; desc = ""
        if (length(t[1]) <= 24 && length(rest) >= 26 && substr(rest, 25, 1) == " " &&
            substr(rest, 26, 1) != " ") {
            form = substr(rest, 1, 24); sub(/ +$/, "", form); desc = substr(rest, 26)
        } else if (length(t[1]) > 24) {
            form = t[1]
        } else if (n >= 2 && length(t[1] " " t[2]) > 24) {
            form = t[1] " " t[2]
        }
        if (form != "" && desc == "") {
            if (substr(rest, 1, length(form) + 1) == form " ") desc = substr(rest, length(form) + 2)
            else form = ""
        }
        if (form !~ /^--?[a-z][a-z0-9-]*( [^ ]+)?$/ || desc !~ /^[^ ].*[a-zA-Z]/ ||
            desc ~ /[ \t]$/ || desc ~ /\(null\)/) { print "bad: " $0; next }
        split(form, f, " "); print f[1], f[2] > forms
    }' "$1"
}
for c in $cmds; do
    expect_status "help_$c" 0 "$DS" help "$c"
    cp "$TMP/out" "$TMP/help-$c.txt"
    expect_eq "help_${c}_no_stderr" "$(wc -c <"$TMP/err" | tr -d ' ')" 0
    expect_status "help_${c}_dash" 0 "$DS" "$c" --help
    expect_same "help_${c}_same" "$(cat "$TMP/help-$c.txt")" "$(cat "$TMP/out")"
    expect_status "help_${c}_h" 0 "$DS" "$c" -h
    expect_same "help_${c}_h_same" "$(cat "$TMP/help-$c.txt")" "$(cat "$TMP/out")"
    expect_match "help_${c}_usage" "$TMP/help-$c.txt" "^usage: deltasim $c( [A-Z|a-z]+)? \[options\]$"
    : >"$TMP/help-$c.txt.forms"
    bad=$(check_help "$TMP/help-$c.txt")
    if [ -n "$bad" ]; then fail "help_${c}_described" "$(head -c 300 <<<"$bad")"
    elif [ ! -s "$TMP/help-$c.txt.forms" ]; then fail "help_${c}_described" "no option lines"
    else pass "help_${c}_described"; fi
    dup=$(cut -d' ' -f1 "$TMP/help-$c.txt.forms" | sort | uniq -d | tr '\n' ' ')
    expect_eq "help_${c}_no_option_twice" "$dup" ""

    # What the help says each option takes is what the parser takes: a
    # flag refuses a value, an option with a value wants one; an unknown
    # option is refused with the one wording.
    expect_status "unknown_${c}" 2 "$DS" "$c" --bogus
    expect_eq "unknown_${c}_wording" "$(cat "$TMP/err")" \
        "deltasim $c: unknown option '--bogus'
(deltasim help $c lists its options)"
    expect_status "unknown_${c}_with_value" 2 "$DS" "$c" --bogus=3
    expect_eq "unknown_${c}_with_value_wording" "$(head -1 "$TMP/err")" "deltasim $c: unknown option '--bogus'"
    bad_flags=""; bad_values=""
    while read -r opt val; do
        if [ -z "$val" ]; then
            "$DS" "$c" "$opt=1" >"$TMP/out" 2>"$TMP/err"; rc=$?
            [ "$rc" -eq 2 ] && [ "$(head -1 "$TMP/err")" = "deltasim $c: $opt takes no value" ] ||
                bad_flags="$bad_flags $opt(exit $rc: $(head -1 "$TMP/err"))"
        else
            "$DS" "$c" "$opt" >"$TMP/out" 2>"$TMP/err"; rc=$?
            [ "$rc" -eq 2 ] && [ "$(head -1 "$TMP/err")" = "deltasim $c: $opt needs a value" ] ||
                bad_values="$bad_values $opt(exit $rc: $(head -1 "$TMP/err"))"
        fi
    done <"$TMP/help-$c.txt.forms"
    expect_eq "flags_${c}_take_no_value" "$bad_flags" ""
    expect_eq "values_${c}_needed" "$bad_values" ""
done
expect_status flag_json_value 2 "$DS" run teapot --size 3 --procs 8 --scheme dpfl --json=1
expect_match flag_json_value_msg "$TMP/err" "^deltasim run: --json takes no value$"
expect_eq flag_json_value_no_output "$(wc -c <"$TMP/out" | tr -d ' ')" 0
expect_status flag_help_value 2 "$DS" run teapot --help=1
expect_eq flag_help_value_no_help "$(wc -c <"$TMP/out" | tr -d ' ')" 0
expect_match flag_help_value_msg "$TMP/err" "^deltasim run: --help takes no value$"

# ------------------------------------------------------------------ 6
# --no-run-ahead: the same simulated numbers, more events.
for c in "teapot 8 dpfs" "teapot 8 dpfsl" "tree 2 dpfs" "tree 2 dpfsl"; do
    set -- $c
    name=ahead_$1_$3
    expect_status "${name}_on" 0 "$DS" run "$1" --size "$2" --procs 16 --scheme "$3" --json
    cp "$TMP/out" "$TMP/$name-on.json"
    expect_status "${name}_off" 0 "$DS" run "$1" --size "$2" --procs 16 --scheme "$3" --json --no-run-ahead
    cp "$TMP/out" "$TMP/$name-off.json"
    expect_same "${name}_same" "$(members "$TMP/$name-on.json" "$HOST|events")" \
        "$(members "$TMP/$name-off.json" "$HOST|events")"
    on=$(json_num "$TMP/$name-on.json" events); off=$(json_num "$TMP/$name-off.json" events)
    if [ -n "$on" ] && [ -n "$off" ] && lt "$on" "$off"; then pass "${name}_more_events"
    else fail "${name}_more_events" "events $on with run-ahead, $off without"; fi
done
expect_status ahead_sweep_on 0 "$DS" sweep teapot --size 8 --schemes dpfs,dpfsl --procs 8,16 --csv "$TMP/a1.csv"
expect_status ahead_sweep_off 0 "$DS" sweep teapot --size 8 --schemes dpfs,dpfsl --procs 8,16 --csv "$TMP/a2.csv" \
    --no-run-ahead
expect_same ahead_sweep_same "$(cat "$TMP/a1.csv")" "$(cat "$TMP/a2.csv")"
