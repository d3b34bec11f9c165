#!/usr/bin/env bash
# Command-line checks of `deltasim model` (the performance model, its
# choice and its validation on a tiny grid) and of --scheme auto on run,
# sweep and table2, with a mesh shape and a machine outside the grid.
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"

# json_num FILE KEY: the number after "KEY": in a one-line JSON object.
json_num() { grep -o "\"$2\": [0-9.e+-]*" "$1" | head -1 | sed 's/.*: //'; }
# json_str FILE KEY: the string after "KEY":.
json_str() { grep -o "\"$2\": \"[^\"]*\"" "$1" | head -1 | sed 's/.*: "//; s/"$//'; }
# within NAME A B REL: |A / B - 1| <= REL.
within() {
    if awk -v a="$2" -v b="$3" -v r="$4" 'BEGIN { d = a / b - 1; if (d < 0) d = -d; exit !(b > 0 && d <= r) }'
    then pass "$1"; else fail "$1" "$2 against $3: more than $4 apart"; fi
}

# One model: its terms add up to its frame, and the simulator agrees.
expect_status model_json 0 "$DS" model teapot --size 20 --procs 64 --scheme dpfl --json
cp "$TMP/out" "$TMP/m.json"
f=$(json_num "$TMP/m.json" frame_s); r=$(json_num "$TMP/m.json" render_s)
c=$(json_num "$TMP/m.json" compose_s)
within model_frame_is_render_plus_compose "$f" "$(awk -v r="$r" -v c="$c" 'BEGIN { printf "%.17g", r + c }')" 1e-9
sum=$(grep -o '"seconds": [0-9.e+-]*' "$TMP/m.json" | awk '{ s += $2 } END { printf "%.17g", s }')
within model_terms_add_up "$sum" "$f" 1e-9
expect_status model_run 0 "$DS" run teapot --size 20 --procs 64 --scheme dpfl --json
within model_near_the_simulator "$f" "$(json_num "$TMP/out" frame_s)" 0.10
expect_status model_text 0 "$DS" model teapot --size 20 --procs 64 --scheme dpfsl
expect_match model_text_terms "$TMP/out" '^  compose +[0-9.]+ s  gsync'

# auto on a shape (3x5: no binary swap) and a machine (a slower router)
# outside the grid: run reports the chosen scheme and the model's frame
expect_status run_auto_mesh 0 "$DS" run teapot --size 20 --procs 15 --mesh 3x5 --scheme auto \
    --set network.router_delay_ps=400000 --json
cp "$TMP/out" "$TMP/a.json"
chosen=$(json_str "$TMP/a.json" scheme)
case $chosen in dpf | dpfl | dpfs | dpfsl | direct) pass run_auto_chose_a_scheme ;;
    *) fail run_auto_chose_a_scheme "scheme '$chosen'" ;; esac
expect_match run_auto_flag "$TMP/a.json" '"auto": true'
within run_auto_model_near "$(json_num "$TMP/a.json" model_frame_s)" "$(json_num "$TMP/a.json" frame_s)" 0.10
# the model's own answer for that cell names the same scheme
expect_status model_auto_mesh 0 "$DS" model teapot --size 20 --procs 15 --mesh 3x5 --scheme auto \
    --set network.router_delay_ps=400000 --json
expect_eq model_auto_same_choice "$(json_str "$TMP/out" scheme)" "$chosen"
expect_status run_auto_text 0 "$DS" run teapot --size 20 --procs 8 --scheme auto
expect_match run_auto_text_line "$TMP/out" '^  auto: the model chose (dpf|dpfl|dpfs|dpfsl|direct|bswap|radixk|swap23|hybrid), its frame'

# sweep: an auto row per P with the chosen scheme and the model's frame
expect_status sweep_auto 0 "$DS" sweep teapot --size 20 --schemes auto,dpfl --procs 8,32 --csv -
expect_match sweep_auto_header "$TMP/out" '^scene,scheme,procs,.*,bytes,chosen,model_frame_s$'
n=$(grep -Ec '^teapot,auto,(8|32),.*,(dpf|dpfl|dpfs|dpfsl|direct|bswap),[0-9.e+-]+$' "$TMP/out")
expect_eq sweep_auto_rows "$n" 2
n=$(grep -Ec '^teapot,dpfl,.*,,$' "$TMP/out")
expect_eq sweep_other_rows_have_no_choice "$n" 2
# the schemes after binary swap on a mesh that is not a power of two, with
# --rle: the model near the simulator, the same number of messages
for s in radixk swap23 hybrid; do
    expect_status "model_$s" 0 "$DS" model teapot --size 20 --procs 12 --mesh 3x4 --scheme "$s" \
        --rle --json
    mf=$(json_num "$TMP/out" frame_s)
    mm=$(json_num "$TMP/out" messages)
    expect_status "run_$s" 0 "$DS" run teapot --size 20 --procs 12 --mesh 3x4 --scheme "$s" --rle \
        --json
    within "model_${s}_near_the_simulator" "$mf" "$(json_num "$TMP/out" frame_s)" 0.10
    expect_eq "model_${s}_messages" "$mm" "$(json_num "$TMP/out" messages)"
done

# without auto the layout is the shared one
expect_status sweep_plain 0 "$DS" sweep teapot --size 20 --schemes dpfl --procs 8 --csv -
expect_match sweep_plain_header "$TMP/out" '^scene,scheme,procs,.*,mesh,idle_s,messages,bytes$'

# the validation on the tiny grid (its scenes are small, so composition
# weighs more than on the full grid, docs/model.md): at least 85% of its
# frames within 10%, and auto right in all its cells but at most one
expect_status model_validate_quick 0 "$DS" model --validate --quick --jobs 2 --csv "$TMP/v.csv" \
    --outdir "$TMP"
cp "$TMP/out" "$TMP/v.txt"
line=$(grep '^frames within 10%' "$TMP/v.txt")
pct=$(echo "$line" | sed 's/.*(\([0-9.]*\)%); auto.*/\1/')
auto=$(echo "$line" | sed 's/.*cells (\([0-9.]*\)%).*/\1/')
if awk -v p="$pct" 'BEGIN { exit !(p >= 85) }'; then pass validate_quick_frames; else
    fail validate_quick_frames "$line"; fi
if awk -v p="$auto" 'BEGIN { exit !(p >= 91) }'; then pass validate_quick_auto; else
    fail validate_quick_auto "$line"; fi
rows=$(($(wc -l <"$TMP/v.csv") - 1))
cells=$(grep -Ec '^(teapot|tree) ' "$TMP/v.txt")
expect_eq validate_quick_cells "$cells" 12
if [ "$rows" -ge 60 ]; then pass validate_quick_csv; else fail validate_quick_csv "$rows rows"; fi
if [ -s "$TMP/model_winners.png" ] && [ -s "$TMP/model_winners.gp" ]; then pass validate_figure
else fail validate_figure "no model_winners.png"; fi

# bad input: exit 2 and a message naming the option or value
expect_status model_no_procs 2 "$DS" model teapot --scheme dpf
expect_status model_bad_scheme 2 "$DS" model teapot --procs 8 --scheme nope
expect_match model_bad_scheme_says "$TMP/err" "unknown scheme 'nope'"
expect_status model_no_shape 2 "$DS" model teapot --procs 12 --scheme dpf
expect_match model_no_shape_says "$TMP/err" 'give --mesh RxC'
expect_status model_bswap_15 2 "$DS" model teapot --procs 15 --mesh 3x5 --scheme bswap
expect_status model_validate_scene 2 "$DS" model teapot --validate
expect_status model_bad_machine 2 "$DS" model teapot --procs 8 --scheme dpf --set nx.nope_cycles=3
expect_status run_auto_bad_mesh 2 "$DS" run teapot --procs 8 --mesh 3x3 --scheme auto
expect_status table2_bad_scheme 2 "$DS" table2 --scheme dpf
expect_match table2_bad_scheme_says "$TMP/err" "--scheme 'dpf': only auto"
