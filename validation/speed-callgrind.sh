#!/usr/bin/env bash
# Instructions per particle-step of eepa-dem on bench_dense's decks (callgrind: exact and
# independent of the machine's load): the inclusive cost of step::advance over 300 steps from
# the settled packing, one thread, divided by steps x particles; and the share of each phase
# (the functions step::advance calls).
#   validation/speed-callgrind.sh [eepa|edinburgh ...]   (needs valgrind; about 1 minute a deck)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir=${TMPDIR:-/tmp}/eepa-bench-dense
for b in eepa-dem examples/bench_dense; do
    [ -x "$root/target/release/$b" ] || { echo "build first: cargo build --release -p eepa-dem --bin eepa-dem --example bench_dense" >&2; exit 2; }
done
command -v valgrind >/dev/null || { echo "valgrind not found: apt-get install -y --no-install-recommends valgrind" >&2; exit 2; }
steps=300
models=${*:-eepa edinburgh}
for model in $models; do
    "$root/target/release/examples/bench_dense" --repeat 0 --model "$model" > /dev/null
    sed "s/^run 1000\$/run $steps/; /^run 10000\$/d" "$dir/in.bench" > "$dir/in.cg-$model"
    ( cd "$dir" && valgrind --tool=callgrind --callgrind-out-file="$dir/cg.$model" --collect-atstart=no \
        '--toggle-collect=*step::advance*' "$root/target/release/eepa-dem" -threads 1 -in "in.cg-$model" -screen none \
        -log "$dir/log.cg-$model" >/dev/null 2>&1 < /dev/null ) || { echo "$model failed, see $dir/log.cg-$model" >&2; exit 1; }
    total=$(grep -m1 '^summary:' "$dir/cg.$model" | awk '{print $2}')
    atoms=$(grep -m1 -o 'with [0-9]* atoms' "$dir/log.cg-$model" | awk '{print $2}')
    echo "$model: $((total / steps / atoms)) instructions per particle-step ($total over $steps steps of $atoms particles)"
    # Self cost by function, largest first (the phases; inlined code counts in its caller).
    callgrind_annotate --auto=no --inclusive=no "$dir/cg.$model" 2>/dev/null | python3 -c '
import re, sys
total = int(sys.argv[1]); by = {}
for line in sys.stdin:
    m = re.match(r"\s*([\d,]+) \([^)]*\)\s+\S*?:(\S.*?)(?: \[.*\])?$", line)
    if m and "PROGRAM TOTALS" not in line:
        by[m.group(2)] = by.get(m.group(2), 0) + int(m.group(1).replace(",", ""))
for f, n in sorted(by.items(), key=lambda kv: -kv[1])[:12]:
    print(f"  {100 * n / total:5.1f} %  {n / total * (total / int(sys.argv[2])):7.1f} per particle-step  {f}")
' "$total" "$((steps * atoms))"
done
