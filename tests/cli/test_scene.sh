#!/usr/bin/env bash
# Command-line checks of `deltasim scene`: the paper's counts, bad input
# (exit 2, no output file), and NFF export matching SPD's own output.
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"

# json_num FILE KEY: the number after "KEY": in a one-line JSON object.
json_num() { grep -o "\"$2\": [0-9.e+-]*" "$1" | head -1 | sed 's/.*: //'; }

# pp_lines FILE: the vertex lines of every pp record, in order.
pp_lines() { awk '/^pp /{n=$2; for (i = 0; i < n; i++) { getline; print }}' "$1"; }

# same_pp NAME A B: A's and B's pp records agree one for one within 1e-4.
same_pp() {
    local res
    res=$(paste <(pp_lines "$2") <(pp_lines "$3") | awk '
        { if (NF != 12) bad++
          for (i = 1; i <= 6; i++) { d = $i - $(i + 6); if (d < 0) d = -d; if (d > 1e-4) bad++ } }
        END { print NR, bad + 0 }')
    local na nb
    na=$(pp_lines "$2" | wc -l); nb=$(pp_lines "$3" | wc -l)
    if [ "$na" -eq "$nb" ] && [ "${res#* }" = "0" ] && [ "$na" -gt 0 ]; then pass "$1"
    else fail "$1" "vertex lines $na vs $nb, mismatches: ${res#* }"; fi
}

# The paper's scenes.
expect_status scene_teapot_json 0 "$DS" scene teapot --json
cp "$TMP/out" "$TMP/teapot.json"
expect_eq scene_teapot_triangles "$(json_num "$TMP/teapot.json" triangles)" 159600
expect_eq scene_teapot_object "$(json_num "$TMP/teapot.json" object_triangles)" 159600
expect_eq scene_teapot_bytes "$(json_num "$TMP/teapot.json" bytes)" 7660800
expect_eq scene_teapot_lights "$(json_num "$TMP/teapot.json" lights)" 2
expect_eq scene_teapot_width "$(json_num "$TMP/teapot.json" width)" 512
expect_eq scene_teapot_two_sided "$(json_num "$TMP/teapot.json" two_sided_triangles)" 159600
expect_eq scene_teapot_one_line "$(wc -l <"$TMP/teapot.json" | tr -d ' ')" 1
expect_match scene_teapot_bbox "$TMP/teapot.json" '"bbox": \{"min": \[-3, -2, 0\], "max": \[3\.4[0-9]*, 2, 3\.15'

expect_status scene_tree_json 0 "$DS" scene tree --json
cp "$TMP/out" "$TMP/tree.json"
expect_eq scene_tree_triangles "$(json_num "$TMP/tree.json" triangles)" 425776
expect_eq scene_tree_bytes "$(json_num "$TMP/tree.json" bytes)" 20437248
expect_eq scene_tree_lights "$(json_num "$TMP/tree.json" lights)" 7
expect_eq scene_tree_one_sided "$(json_num "$TMP/tree.json" two_sided_triangles)" 0

expect_status scene_tree_ground 0 "$DS" scene tree --ground on --json
expect_eq scene_tree_ground_total "$(json_num "$TMP/out" triangles)" 425778
expect_eq scene_tree_ground_object "$(json_num "$TMP/out" object_triangles)" 425776
expect_status scene_tree_two_sided 0 "$DS" scene tree --size 2 --two-sided --json
expect_eq scene_tree_two_sided_count "$(json_num "$TMP/out" two_sided_triangles)" 1456
expect_status scene_teapot_board 0 "$DS" scene teapot --size 6 --board --json
expect_eq scene_teapot_board_total "$(json_num "$TMP/out" triangles)" 2328
expect_eq scene_teapot_board_materials "$(json_num "$TMP/out" materials)" 3
expect_status scene_deal_option 0 "$DS" scene teapot --size 2 --deal 2000 --json
expect_eq scene_deal_value "$(json_num "$TMP/out" deal)" 2000
expect_status scene_text 0 "$DS" scene teapot
expect_match scene_text_summary "$TMP/out" '^scene teapot: 159600 triangles'

# Bad arguments: exit 2, a message naming the option and the value.
expect_status scene_size_zero 2 "$DS" scene teapot --size 0
expect_match scene_size_zero_msg "$TMP/err" "scene: --size '0': expected a whole number from 1 to"
expect_status scene_size_word 2 "$DS" scene tree --size ten
expect_match scene_size_word_msg "$TMP/err" "scene: --size 'ten': expected a whole number"
expect_status scene_size_huge 2 "$DS" scene teapot --size 100000
expect_match scene_size_huge_msg "$TMP/err" 'teapot size 100000 is out of range'
expect_status scene_tree_30 2 "$DS" scene tree --size 30
expect_match scene_tree_30_msg "$TMP/err" 'tree size 30 is out of range: expected 1..14'
expect_status scene_ground_bad 2 "$DS" scene tree --ground maybe
expect_match scene_ground_bad_msg "$TMP/err" "scene: --ground 'maybe': expected on or off"
expect_status scene_deal_zero 2 "$DS" scene tree --deal 0
expect_match scene_deal_zero_msg "$TMP/err" "scene: --deal '0': expected a whole number from 1 to"
expect_status scene_no_value 2 "$DS" scene tree --size
expect_status scene_unknown_option 2 "$DS" scene teapot --bogus
expect_status scene_missing 2 "$DS" scene
expect_status scene_two_scenes 2 "$DS" scene teapot tree
expect_status scene_board_on_tree 2 "$DS" scene tree --board
expect_status scene_no_file 2 "$DS" scene "$TMP/none.nff"
expect_match scene_no_file_msg "$TMP/err" 'none.nff: cannot open'

# Malformed NFF: exit 2, FILE:LINE in the message, no output file.
printf 'v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 64 64\nf 1 1 1 1 0 1 0 1\np 3\n0 0 0\n1 nan 0\n0 1 0\n' >"$TMP/bad.nff"
expect_status scene_bad_nff 2 "$DS" scene "$TMP/bad.nff" --nff-out "$TMP/bad-out.nff"
expect_match scene_bad_nff_msg "$TMP/err" 'bad\.nff:11: expected a finite number'
expect_eq scene_bad_nff_no_output "$(ls "$TMP" | grep -c bad-out)" 0
printf 'v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 64 64\nf 1 1 1 1 0 1 0 1\npp 3\n0 0 0 0 0 1\n' >"$TMP/short.nff"
expect_status scene_truncated_nff 2 "$DS" scene "$TMP/short.nff" --json
expect_match scene_truncated_msg "$TMP/err" 'short\.nff:9: expected 3 vertex lines'
head -c 4096 /dev/urandom >"$TMP/noise.nff"
expect_status scene_binary_nff 2 "$DS" scene "$TMP/noise.nff" --nff-out "$TMP/noise-out.nff"
expect_match scene_binary_msg "$TMP/err" 'noise\.nff:[0-9]+: expected'
expect_eq scene_binary_no_output "$(ls "$TMP" | grep -c noise-out)" 0

# NFF export: the generators' records are SPD's, one for one.
fixtures="$here/../fixtures"
expect_status scene_export_teapot 0 "$DS" scene teapot --size 6 --nff-out "$TMP/teapot6.nff"
same_pp scene_export_teapot_matches_spd "$TMP/teapot6.nff" "$fixtures/teapot-s6.nff"
expect_status scene_export_tree 0 "$DS" scene tree --size 3 --nff-out "$TMP/tree3.nff"
same_pp scene_export_tree_matches_spd "$TMP/tree3.nff" "$fixtures/tree-s3.nff"
# SPD's other scenes: the generator's triangles against SPD's file as the
# reader triangulates it (p polygons, concave gear faces), one for one
for case in mount:4:mount-s4-t mount:5:mount-s5-t balls:1:balls-s1-t gears:2:gears-s2 tetra:4:tetra-s4; do
    IFS=: read -r name size fixture <<<"$case"
    expect_status "scene_export_$fixture" 0 "$DS" scene "$name" --size "$size" --nff-out "$TMP/gen.nff"
    expect_status "scene_reread_$fixture" 0 "$DS" scene "$fixtures/$fixture.nff" --nff-out "$TMP/spd.nff"
    same_pp "scene_export_${fixture}_matches_spd" "$TMP/gen.nff" "$TMP/spd.nff"
done
expect_status scene_gears_default 0 "$DS" scene gears --json
expect_eq scene_gears_default_triangles "$(json_num "$TMP/out" triangles)" 292866
expect_status scene_mount_default 0 "$DS" scene mount --json
expect_eq scene_mount_default_triangles "$(json_num "$TMP/out" triangles)" 131504
expect_status scene_balls_default 0 "$DS" scene balls --json
expect_eq scene_balls_default_triangles "$(json_num "$TMP/out" triangles)" 88562
expect_status scene_gears_beyond_max 2 "$DS" scene gears --size 31
expect_match scene_gears_beyond_max_message "$TMP/err" 'gears size 31 is out of range: expected 1..30'
expect_eq scene_export_no_temporaries "$(ls "$TMP" | grep -c '\.tmp\.')" 0
# Reading the export back gives the same scene.
expect_status scene_export_reread 0 "$DS" scene "$TMP/teapot6.nff" --json
expect_eq scene_export_reread_count "$(json_num "$TMP/out" triangles)" 2256
expect_status scene_fixture_read 0 "$DS" scene "$fixtures/tree-s3.nff" --json
expect_eq scene_fixture_read_count "$(json_num "$TMP/out" triangles)" 3122
expect_status scene_export_unwritable 1 "$DS" scene tree --size 1 --nff-out "$TMP/no/such/dir/x.nff"
