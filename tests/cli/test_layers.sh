#!/usr/bin/env bash
# test_layers.sh: no #include runs upward, and the program stays thin.
# Each folder of the library and the program may include only the folders
# below it (docs/design.md, "Layers"); a folder's own headers are always
# allowed. cli/ stays under 2,000 lines, 150 a command, 80 a function.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
cd "$here/../.." || exit 1

# folder: the folders it may include
declare -A below=(
    [io]=""
    [sim]=""
    [scenes]="io"
    [render]="io scenes"
    [machine]="io sim"
    [compose]="io sim machine render scenes"
    [observers]="io sim machine render scenes compose"
    [experiments]="io sim machine render scenes compose observers"
    [cli]="io sim machine render scenes compose observers experiments"
)
for dir in "${!below[@]}"; do
    bad=
    for f in "$dir"/*.[ch]; do
        [ -f "$f" ] || continue
        while read -r inc; do
            top=${inc%%/*}
            [ "$top" = "$dir" ] && continue
            case " ${below[$dir]} " in *" $top "*) continue ;; esac
            bad="$bad $f:$inc"
        done < <(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\/[^"]*\)".*/\1/p' "$f")
    done
    if [ -z "$bad" ]; then pass "layers_$dir"; else fail "layers_$dir" "includes upward:$bad"; fi
done

# every folder of the project's code is in the list (a new one must be placed)
for d in */; do
    d=${d%/}
    case $d in build | docs | tests | scenes | machine | sim | render | compose | io | \
        observers | experiments | cli) continue ;; esac
    if ls "$d"/*.c >/dev/null 2>&1; then fail "layers_known_$d" "a folder of C code not in test_layers.sh"; fi
done
pass layers_every_folder_placed

# the program stays thin: under 2,000 lines (a dozen commands of about a
# hundred lines each, and the shared option parser), no command file over
# 150
total=$(cat cli/*.c cli/*.h | wc -l)
if [ "$total" -lt 2000 ]; then pass cli_under_2000_lines; else fail cli_under_2000_lines "$total lines"; fi
long=
for f in cli/cmd_*.c; do
    n=$(wc -l <"$f")
    [ "$n" -le 150 ] || long="$long $f($n)"
done
if [ -z "$long" ]; then pass cli_commands_under_150_lines; else fail cli_commands_under_150_lines "$long"; fi

# and no function of the program over 80 lines (from its opening line, at
# the left margin, to its closing brace there)
longf=$(awk 'FNR == 1 { start = 0 }
             /^[a-zA-Z].*\)[ ]*\{[ ]*$/ { start = FNR; name = $0 }
             /^\}/ && start { if (FNR - start > 80) printf " %s:%d(%d lines)", FILENAME, start, FNR - start; start = 0 }' cli/*.c)
if [ -z "$longf" ]; then pass cli_functions_under_80_lines; else fail cli_functions_under_80_lines "$longf"; fi
