#!/usr/bin/env bash
# "Features a deck does not enable cost nothing", counted: eepa-dem's instructions per step
# (callgrind, inclusive cost of step::advance, 300 steps from the same settled packing so that the
# variants still share nearly the same contacts) on the decks of
#   cargo run --release -p eepa-dem --example bench_dense -- --features --repeat 0
# and the instructions attributed to the rolling and tangential laws' source files. Instruction counts do not depend on the machine's load.
#   validation/features-callgrind.sh [OUT.csv]     (needs valgrind; about 2 minutes)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/validation/results/features/callgrind.csv}
dir=${TMPDIR:-/tmp}/eepa-bench-dense
for b in eepa-dem examples/bench_dense; do
    [ -x "$root/target/release/$b" ] || { echo "build first: cargo build --release -p eepa-dem --bin eepa-dem --example bench_dense" >&2; exit 2; }
done
"$root/target/release/examples/bench_dense" --features --repeat 0 >/dev/null
steps=300
echo "variant,instructions_per_step,instructions_per_particle_step,rolling_rs,tangential_rs,contacts_at_end" > "$out"
for i in 0 1 2 3 4 5; do
    sed "s/^run 1000\$/run $steps/; /^run 2000\$/d; /^run 10000\$/d" "$dir/in.feature$i" > "$dir/in.short$i"
    ( cd "$dir" && valgrind --tool=callgrind --callgrind-out-file="$dir/cg.$i" --collect-atstart=no \
        '--toggle-collect=*step::advance*' "$root/target/release/eepa-dem" -threads 1 -in "in.short$i" -screen none \
        -log "$dir/log.short$i" >/dev/null 2>&1 < /dev/null ) || { echo "variant $i failed, see $dir/log.short$i" >&2; exit 1; }
    ( cd "$dir" && callgrind_annotate --auto=no --threshold=100 "cg.$i" > "cg.$i.txt" 2>/dev/null )
    total=$(grep -m1 '^summary:' "$dir/cg.$i" | awk '{print $2}')
    sum() { grep -E "$1" "$dir/cg.$i.txt" | awk '{gsub(",", "", $1); s += $1} END {print s + 0}'; }
    contacts=$(grep 'Particle-particle contacts' "$dir/log.short$i" | tail -1 | awk '{print $4}')
    atoms=$(grep -m1 -o 'with [0-9]* atoms' "$dir/log.short$i" | awk '{print $2}')
    echo "$i,$((total / steps)),$((total / steps / atoms)),$(sum 'rolling\.rs'),$(sum 'tangential\.rs'),$contacts" >> "$out"
done
cat "$out"
