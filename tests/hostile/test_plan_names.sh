#!/usr/bin/env bash
# test_plan_names.sh: the plan's quoting holds any name. A scene file, a
# machine file and an outdir whose paths have spaces, both quotes, $,
# a backquote with a command, $(...), a backslash and a ';': the plan run
# by GNU parallel and the Slurm script's task read them as the names they
# are (merge gives the bytes `sweep --csv` gives on the same files), and
# no command in a name ran. A newline, which no plan line can hold, is
# refused with the name.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../cli/lib.sh"
cd "$here/../.." || exit 1
DS=$(cd "$(dirname "$DS")" && pwd)/$(basename "$DS")
if ! command -v parallel >/dev/null; then
    fail plan_names_parallel_installed "GNU parallel is missing (make deps installs it)"
    exit 0
fi
work=$TMP/plan
odd='sp ace "dq" '"'sq'"' $HOME `touch RAN1` $(touch RAN2) back\slash;semi'
mkdir -p "$work/$odd"
cp tests/fixtures/tetra-s4.nff "$work/$odd/scene $odd.nff"
cp machine/delta.ini "$work/$odd/machine $odd.ini"
cd "$work" || exit 1
args=("./$odd/scene $odd.nff" --schemes dpfsl --procs 4,8 --width 32 --machine "./$odd/machine $odd.ini")
"$DS" sweep "${args[@]}" --csv ref.csv 2>/dev/null
expect_eq plan_names_reference "$?" 0
"$DS" sweep "${args[@]}" --plan "plan $odd" --slurm "job $odd.sbatch" --outdir "./$odd/out $odd" 2>"$TMP/err"
expect_eq plan_names_plan_writes "$?" 0
parallel --will-cite -j2 <"plan $odd" >/dev/null 2>"$TMP/err"
expect_eq plan_names_parallel_runs "$?" 0
"$DS" merge "./$odd/out $odd" --csv merged.csv 2>"$TMP/err"
expect_eq plan_names_merge "$?" 0
cmp -s merged.csv ref.csv && pass plan_names_same_bytes || fail plan_names_same_bytes "$(head -c 300 "$TMP/err")"
rm "./$odd/out $odd/cell-000002.csv"
SLURM_ARRAY_TASK_ID=2 bash "job $odd.sbatch" >/dev/null 2>"$TMP/err"
expect_eq plan_names_slurm_task "$?" 0
"$DS" merge "./$odd/out $odd" --csv merged2.csv 2>/dev/null
cmp -s merged2.csv ref.csv && pass plan_names_slurm_same_bytes || fail plan_names_slurm_same_bytes "after task 2"
ran=$(find "$work" "$HOME" -maxdepth 1 -name 'RAN*' | head -3)
expect_eq plan_names_nothing_ran "$ran" ""
nl=$'new\nline'
expect_status plan_names_newline_refused 2 "$DS" sweep "${args[@]}" --plan p --outdir "./$nl"
expect_match plan_names_newline_says "$TMP/err" 'has a newline'
