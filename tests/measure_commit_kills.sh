#!/bin/bash
# Issue 21, part 5, end to end: `equibal <command>` killed with SIGKILL at random moments of its commit, and
# after each kill a reader that is not equibal (this script: ls and cmp) classifies every file of the folder
# as the earlier run's or the new one's. A folder holding files of both is a mix.
#
#   tests/measure_commit_kills.sh [equibal binary] [kills at the commit] [command] [pause per commit step, us]
#   EQUIBAL_TEST_COMMIT_FALLBACK=1 tests/measure_commit_kills.sh ...   # the file-by-file commit, for comparison
#
# Two inputs alternate (the paper's case at 500 and at 900 rpm) into one folder; each file is told by its
# bytes against a clean run of each input (results.json, which holds the optimiser's time, by its speed).
# EQUIBAL_TEST_COMMIT_PAUSE_US stretches each step of the commit, so that the kills fall inside it: the
# script waits for the commit's journal to appear, then kills after a random delay up to the commit's length.
set -u
shopt -s nullglob
equibal=$(realpath "${1:-build/equibal}")
kills=${2:-30}
command=${3:-plot}
pause=${4:-20000}
source_dir=$(cd "$(dirname "$0")/.." && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cp "$source_dir/examples/paper.toml" "$dir/a.toml"
sed 's/^speed_rpm = 500.0/speed_rpm = 900.0/' "$dir/a.toml" > "$dir/b.toml"
cmp -s "$dir/a.toml" "$dir/b.toml" && { echo "cannot make the second input"; exit 1; }
for input in a b; do
    (cd "$dir" && env -u EQUIBAL_TEST_COMMIT_PAUSE_US "$equibal" "$command" "$input.toml" --out "ref_$input" > /dev/null) ||
        { echo "the reference run of $input failed"; exit 1; }
done
# The files that tell the runs apart (some figures, e.g. the mechanism's, do not depend on the speed).
files=$(cd "$dir/ref_a" && for f in $(find . -type f | sort); do
    [ "$(basename "$f")" = results.json ] || ! cmp -s "$f" "../ref_b/$f" && echo "$f"
done)

# Which run a file is from: a, b, or ? (neither, or missing).
origin() {
    local file=$1
    if [ ! -e "$dir/out/$file" ]; then echo "?"; return; fi
    if [ "$(basename "$file")" = results.json ]; then
        grep -q '"speed_rpm": 900' "$dir/out/$file" && echo b || echo a
        return
    fi
    if cmp -s "$dir/out/$file" "$dir/ref_a/$file"; then echo a
    elif cmp -s "$dir/out/$file" "$dir/ref_b/$file"; then echo b
    else echo "?"; fi
}

(cd "$dir" && "$equibal" "$command" a.toml --out out > /dev/null)
mixed=0 in_commit=0 unknown=0 new_kept=0
for ((k = 1; in_commit < kills && k <= 3 * kills; ++k)); do
    input=$([ $((k % 2)) = 1 ] && echo b || echo a)
    (cd "$dir" && EQUIBAL_TEST_COMMIT_PAUSE_US=$pause exec "$equibal" "$command" "$input.toml" --out out > /dev/null 2>&1) &
    pid=$!
    # Waits for this run's commit to begin, its journal in a staging folder that the last kill did not
    # leave (pure bash: no process per poll), then a random part of the commit.
    left_before=" $(compgen -G "$dir/out/.equibal-staging-*" | tr '\n' ' ') "
    started() {
        local journal
        for journal in "$dir"/out/.equibal-staging-*/journal; do
            [[ $left_before == *" ${journal%/journal} "* ]] || return 0
        done
        return 1
    }
    until started || ! kill -0 $pid 2> /dev/null; do :; done
    # The pauses after the journal: one per file renamed file by file; five for the exchange.
    steps=$(find "$dir/ref_a" -type f | wc -l)
    [ "${EQUIBAL_TEST_COMMIT_FALLBACK:-0}" = 1 ] || steps=5
    delay=$(((RANDOM * 32768 + RANDOM) % (steps * pause)))
    sleep "$((delay / 1000000)).$(printf %06d $((delay % 1000000)))"
    kill -9 $pid 2> /dev/null
    wait $pid 2> /dev/null
    if compgen -G "$dir/out/.equibal-staging-*/journal" > /dev/null || compgen -G "$dir/.equibal-next-*" > /dev/null; then
        in_commit=$((in_commit + 1))
    fi
    seen=$(for f in $files; do origin "$f"; done | sort -u | tr -d '\n')
    case $seen in
        a | b) [ "$seen" = "$input" ] && new_kept=$((new_kept + 1)) ;;
        ab) mixed=$((mixed + 1))
            echo "kill $k: a mix:" $(for f in $files; do echo "$f=$(origin "$f")"; done) ;;
        *) unknown=$((unknown + 1)); echo "kill $k: files of $seen" ;;
    esac
done
(cd "$dir" && "$equibal" "$command" a.toml --out out > /dev/null)
left=$(find "$dir" -maxdepth 2 -name '.equibal-*' | wc -l)
echo "$((k - 1)) kills of '$command', $in_commit with the commit under way ($new_kept left the new run's files)," \
    "$mixed folders mixed, $unknown with missing or unknown files; after the next run, $left staging folders or" \
    "generations left; $(echo "$files" | wc -l) files compared"
[ "$mixed" = 0 ] && [ "$unknown" = 0 ] && [ "$left" = 0 ]
