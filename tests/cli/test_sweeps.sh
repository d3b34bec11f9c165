#!/usr/bin/env bash
# test_sweeps.sh: a sweep spread out (docs/sweeps.md). `sweep --plan`
# run by GNU parallel, then `merge`, gives the bytes `sweep --csv` gives;
# a rerun runs only the cells whose result file is missing or failed; merge
# names missing and failed cells and exits 1, and refuses a directory that
# mixes two sweeps; the Slurm script is valid bash with one array task per
# cell, task N running plan line N; cells without --outdir land in the
# directory they run in.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
cd "$here/../.." || exit 1
DS=$(cd "$(dirname "$DS")" && pwd)/$(basename "$DS")
top=$PWD
if ! command -v parallel >/dev/null; then
    fail sweeps_parallel_installed "GNU parallel is missing (make deps installs it)"
    exit 0
fi
par() { parallel --will-cite -j2 "$@"; }
grid=(teapot --size 2 --schemes dpfl,dpfsl --procs 4,8,16 --width 48 --machine machine/delta.ini)
work=$TMP/sw
mkdir -p "$work"

"$DS" sweep "${grid[@]}" --csv "$work/ref.csv" 2>/dev/null
expect_eq sweeps_reference_runs "$?" 0
expect_status sweeps_plan_writes 0 "$DS" sweep "${grid[@]}" --plan "$work/plan" \
    --slurm "$work/job.sbatch" --outdir "$work/out"
expect_eq sweeps_plan_lines "$(wc -l <"$work/plan")" 6
# every line names the program, the machine file and the outdir by absolute path
expect_eq sweeps_plan_absolute "$(grep -c "^$DS sweep teapot .* --machine $top/machine/delta.ini --outdir $work/out --cell [1-6]\$" "$work/plan")" 6

# plan -> parallel -> merge: the bytes of sweep --csv
(cd "$work" && par <plan) >/dev/null 2>"$work/run1.err"
expect_eq sweeps_parallel_runs "$?" 0
expect_eq sweeps_one_file_a_cell "$(ls "$work/out" | tr '\n' ' ')" \
    "cell-000001.csv cell-000002.csv cell-000003.csv cell-000004.csv cell-000005.csv cell-000006.csv "
expect_status sweeps_merge_complete 0 "$DS" merge "$work/out" --csv "$work/merged.csv"
if cmp -s "$work/merged.csv" "$work/ref.csv"; then pass sweeps_merge_same_bytes
else fail sweeps_merge_same_bytes "$(diff "$work/ref.csv" "$work/merged.csv" | head -c 400)"; fi
"$DS" merge "$work/out" >"$work/stdout.csv" 2>/dev/null
if cmp -s "$work/stdout.csv" "$work/ref.csv"; then pass sweeps_merge_to_stdout
else fail sweeps_merge_to_stdout "differs from sweep --csv"; fi
expect_match sweeps_cell_file_first_line "$work/out/cell-000004.csv" \
    '^# deltasim sweep cell 4 of 6, sweep [0-9a-f]{16}: ok$'

# a swept machine key (a column of its own), a scene from a file, --set
keyed=(tests/fixtures/tetra-s4.nff --schemes dpfsl --procs 4,8 --width 32 --machine machine/delta.ini
       --set-sweep nx.probe_cycles=100,300 --set nx.msgwait_cycles=130)
"$DS" sweep "${keyed[@]}" --csv "$work/keyed-ref.csv" 2>/dev/null
"$DS" sweep "${keyed[@]}" --plan "$work/keyed.plan" --outdir "$work/keyed" 2>/dev/null
(cd "$work" && par <keyed.plan) >/dev/null 2>&1
"$DS" merge "$work/keyed" --csv "$work/keyed.csv" 2>/dev/null
expect_eq sweeps_keyed_cells "$(ls "$work/keyed" | wc -l)" 4
if [ -s "$work/keyed-ref.csv" ] && cmp -s "$work/keyed.csv" "$work/keyed-ref.csv"; then
    pass sweeps_keyed_same_bytes
else fail sweeps_keyed_same_bytes "$(diff "$work/keyed-ref.csv" "$work/keyed.csv" | head -c 400)"; fi
expect_match sweeps_keyed_scene_absolute "$work/keyed.plan" " $top/tests/fixtures/tetra-s4\.nff "

# resumable: delete one result, rerun the whole plan, only that cell runs
inodes() { for i in 1 2 4 5 6; do stat -c %i "$work/out/cell-00000$i.csv"; done | tr '\n' ' '; }
before=$(inodes)
rm "$work/out/cell-000003.csv"
expect_status sweeps_merge_missing_exit 1 "$DS" merge "$work/out" --csv "$work/partial.csv"
expect_match sweeps_merge_missing_named "$TMP/err" 'cell 3 missing \(no .*/cell-000003\.csv\); of 6 cells, 1 missing and 0 failed'
[ -e "$work/partial.csv" ] && fail sweeps_merge_missing_writes_nothing "partial.csv written" \
    || pass sweeps_merge_missing_writes_nothing
(cd "$work" && par <plan) >/dev/null 2>"$work/run2.err"
expect_eq sweeps_rerun_runs "$?" 0
expect_eq sweeps_rerun_skips_done "$(grep -c 'done already' "$work/run2.err")" 5
expect_eq sweeps_rerun_runs_only_missing "$(grep -v 'done already' "$work/run2.err" | grep -o 'cell [0-9] of 6' | tr '\n' ' ')" "cell 3 of 6 "
expect_eq sweeps_rerun_leaves_others "$(inodes)" "$before"
"$DS" merge "$work/out" --csv "$work/merged2.csv" 2>/dev/null
cmp -s "$work/merged2.csv" "$work/ref.csv" && pass sweeps_rerun_same_bytes \
    || fail sweeps_rerun_same_bytes "after the rerun"

# a failed cell: merge writes it as sweep would, names it, exits 1; a
# rerun runs it again
f=$work/out/cell-000002.csv
sed -i '1s/: ok$/: failed: dpfl P=8: its worker was killed by signal 9/' "$f"
sed -i '3s/^\(teapot,dpfl,8\),.*,\(Intel Touchstone Delta\),.*$/\1,,,,,failed,\2,,,,/' "$f"
expect_status sweeps_merge_failed_exit 1 "$DS" merge "$work/out" --csv "$work/failed.csv"
expect_match sweeps_merge_failed_named "$TMP/err" 'cell 2 failed: dpfl P=8: its worker was killed by signal 9; of 6 cells, 0 missing and 1 failed'
expect_match sweeps_merge_failed_row "$work/failed.csv" '^teapot,dpfl,8,,,,,failed,Intel Touchstone Delta,,,,$'
expect_eq sweeps_merge_failed_rows "$(wc -l <"$work/failed.csv")" 7
(cd "$work" && par <plan) >/dev/null 2>"$work/run3.err"
expect_eq sweeps_rerun_failed_again "$(grep -v 'done already' "$work/run3.err" | grep -o 'cell [0-9] of 6' | tr '\n' ' ')" "cell 2 of 6 "
expect_match sweeps_rerun_failed_now_ok "$f" ': ok$'

# two sweeps in one directory: the cell refuses to run, merge to mix
other=(teapot --size 2 --schemes dpfl,dpfsl --procs 4,8,16 --width 40 --machine machine/delta.ini)
expect_status sweeps_cell_other_sweep 2 "$DS" sweep "${other[@]}" --outdir "$work/out" --cell 1
expect_match sweeps_cell_other_sweep_says "$TMP/err" 'cell-000001\.csv holds a cell of another sweep'
mkdir -p "$work/mix" && cp "$work"/out/cell-00000[2-6].csv "$work/mix/"
"$DS" sweep "${other[@]}" --outdir "$work/mix" --cell 1 2>/dev/null
expect_status sweeps_merge_mixed 2 "$DS" merge "$work/mix"
expect_match sweeps_merge_mixed_says "$TMP/err" 'a cell of another sweep'
mkdir -p "$work/empty"
expect_status sweeps_merge_empty 2 "$DS" merge "$work/empty"
expect_match sweeps_merge_empty_says "$TMP/err" 'no cell result files'
echo junk >"$work/empty/cell-000001.csv"
expect_status sweeps_merge_not_a_cell 2 "$DS" merge "$work/empty"
expect_match sweeps_merge_not_a_cell_says "$TMP/err" 'cell-000001\.csv: not a result file'

# the Slurm script: bash, one array task per cell, task N runs line N
expect_status sweeps_slurm_bash_n 0 bash -n "$work/job.sbatch"
expect_match sweeps_slurm_array "$work/job.sbatch" '^#SBATCH --array=1-6$'
bad=
for n in 1 2 3 4 5 6; do
    arm=$(sed -n "s/^$n) exec \(.*\) ;;\$/\1/p" "$work/job.sbatch")
    [ "$arm" = "$(sed -n "${n}p" "$work/plan")" ] || bad="$bad $n"
done
expect_eq sweeps_slurm_task_runs_its_line "$bad" ""
mkdir -p "$work/slurm"
"$DS" sweep "${grid[@]}" --slurm "$work/slurm/job.sbatch" --outdir "$work/slurm/out" 2>/dev/null
(cd "$work/slurm" && SLURM_ARRAY_TASK_ID=5 bash job.sbatch) >/dev/null 2>&1
expect_eq sweeps_slurm_task_5 "$(ls "$work/slurm/out")" "cell-000005.csv"
cmp -s "$work/slurm/out/cell-000005.csv" "$work/out/cell-000005.csv" && pass sweeps_slurm_same_cell \
    || fail sweeps_slurm_same_cell "task 5's file differs from the plan's cell 5"
expect_status sweeps_slurm_bad_task 2 env SLURM_ARRAY_TASK_ID=7 bash "$work/slurm/job.sbatch"

# without --outdir: each cell writes into the directory it runs in
"$DS" sweep "${grid[@]}" --plan "$work/plan-here" 2>/dev/null
mkdir -p "$work/here"
(cd "$work/here" && sed -n 6p ../plan-here | bash) 2>/dev/null
expect_eq sweeps_cwd_result "$(ls "$work/here")" "cell-000006.csv"
grep -q -- '--outdir' "$work/plan-here" && fail sweeps_cwd_no_outdir "a plan without --outdir names one" \
    || pass sweeps_cwd_no_outdir

# options that do not go together, a cell that is not there
expect_status sweeps_outdir_alone 2 "$DS" sweep "${grid[@]}" --outdir "$work/x"
expect_status sweeps_plan_with_csv 2 "$DS" sweep "${grid[@]}" --plan "$work/p" --csv "$work/c"
expect_status sweeps_cell_beyond 2 "$DS" sweep "${grid[@]}" --outdir "$work/out" --cell 7
expect_match sweeps_cell_beyond_says "$TMP/err" '--cell 7: the sweep has 6 cells'
expect_status sweeps_merge_no_dir 2 "$DS" merge "$work/nowhere"
