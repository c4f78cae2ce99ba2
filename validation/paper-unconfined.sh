#!/usr/bin/env bash
# Runs the four paper-scale unconfined compressions of one pipeline folder (two at a time),
# in the harness's layout, once its consolidation has finished:
#   validation/paper-unconfined.sh validation/results/paper/runs/liggghts
# then `eepa-validate consolidation --scale paper --engines liggghts --analyse-only ...`.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=$(cd "$1" && pwd)
engine=${ENGINE:-$root/target/release/liggghts-eepa}
decks=$root/inputs/consolidation
while [ ! -f "$runs/consolidate/level_80.restart" ] || pgrep -f "in.consolidate.*$runs/consolidate" >/dev/null; do sleep 30; done
run_level() {
    local level=$1 dir=$runs/unconfined_$1
    mkdir -p "$dir"
    cp "$runs/consolidate/level_$level.restart" "$runs/consolidate/level_$level.platen" "$dir/"
    local start=$(date +%s.%N)
    (cd "$decks" && "$engine" -in in.unconfined -var scale paper -var model eepa -var out "$dir" \
        -var level "$level" -log "$dir/log.unconfined" -screen /dev/null > "$dir/screen.txt" 2> "$dir/stderr.txt")
    echo "unconfined $level kPa: $(echo "$(date +%s.%N) - $start" | bc) s" >> "$runs/wall-times.txt"
}
run_level 20 & run_level 40 & wait
run_level 60 & run_level 80 & wait
