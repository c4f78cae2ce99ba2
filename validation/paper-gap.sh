#!/bin/bash
# The runs of validation/paper-gap.md (issue 15): the paper-scale test in eepa-dem, fill
# included, each candidate one change to the reference set-up (implicit rolling friction at
# 2 us, the converged set-up of validation/speed-vs-error.md), through the harness.
#
#   validation/paper-gap.sh run WORK [NAME ...]     run candidates (all when none is named),
#                                                   two at a time, into WORK/NAME (logs WORK/NAME.log)
#   validation/paper-gap.sh collect WORK [NAME ...] copy each report's summary, curves and plots
#                                                   into validation/results/paper-gap/NAME
#   validation/paper-gap.sh list                    the candidates and their deck variables
#
# Binaries: target/release/eepa-dem and eepa-validate (cargo build --release -p eepa-dem -p
# eepa-validate), or $EEPA_DEM and $EEPA_VALIDATE. `untrunc` needs the experimental build of
# validation/results/paper-gap/untruncated-spring.patch (see paper-gap.md) as $EEPA_DEM_UNTRUNC.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)

# NAME|deck variables (-var of every stage, fill included)|twins
candidates() {
    cat <<'EOF'
base||1
filltwin|fillseed=15485867|0
frep|frep=on|0
flimit|flimit=on|0
untrunc||0
kadh300|kadh=300|0
k2low|k2=2.5e3|0
vins03|vinsert=0.3|0
vins2|vinsert=2|0
platen0|platentype=2|0
untrunc-frep|frep=on|1
untrunc-frep-platen0|frep=on platentype=2|0
untrunc-frep-explicit-1us|rolling=edem dt=1e-6 chunk=1000 recevery=1000 frep=on|0
EOF
}

run_one() {
    local work=$1 name=$2 line vars twins dem root=$repo
    line=$(candidates | grep "^$name|") || { echo "unknown candidate '$name' (validation/paper-gap.sh list)" >&2; return 2; }
    vars=$(echo "$line" | cut -d'|' -f2)
    twins=$(echo "$line" | cut -d'|' -f3)
    dem=${EEPA_DEM:-$repo/target/release/eepa-dem}
    case $name in
    untrunc*)
        dem=${EEPA_DEM_UNTRUNC:?$name needs EEPA_DEM_UNTRUNC: an eepa-dem built with validation/results/paper-gap/untruncated-spring.patch}
        # untrunc starts from the reference's fill (LIGGGHTS + eepa); the combinations fill in
        # eepa-dem with the untruncated spring: a project root without the launcher in reach.
        if [ "$name" != untrunc ]; then
            root=$(mktemp -d)
            for f in "$repo"/*; do [ "$(basename "$f")" = target ] || ln -s "$f" "$root/"; done
        fi
        ;;
    esac
    # The reference set-up: implicit rolling at 2 us (records and checks at the same simulated
    # times as the decks' 1 us defaults); a candidate's variables come after and win.
    declare -A var=([rolling]=edem/implicit [dt]=2e-6 [chunk]=500 [recevery]=500)
    for v in $vars; do var[${v%%=*}]=${v#*=}; done
    local sets=() k
    for k in "${!var[@]}"; do sets+=(--set "$k=${var[$k]}"); done
    EEPA_DEM=$dem "${EEPA_VALIDATE:-$repo/target/release/eepa-validate}" consolidation --scale paper --engines dem \
        --twins "$twins" --cores 1 --resume --repo "$root" --decks "$repo/inputs/consolidation" --out "$work/$name" "${sets[@]}" > "$work/$name.log" 2>&1
}

collect_one() {
    local work=$1 name=$2 src dst
    src=$work/$name
    dst=$repo/validation/results/paper-gap/$name
    [ -f "$src/summary.md" ] || { echo "$src: no report (run it first)" >&2; return 1; }
    # fill-state.csv (coordination, filled density, mass) and curves/dem/unloaded.csv (the platen
    # height where each compression starts) are written by paper-gap-table.py from the run.
    python3 "$repo/validation/paper-gap-table.py" /dev/null "$name=$src" > /dev/null
    mkdir -p "$dst/curves/dem" "$dst/plots"
    cp "$src"/{summary.md,runs.csv,quantities.csv,fill-state.csv} "$dst/"
    cp "$src"/curves/{flow_function.csv,bulk_density_levels.csv} "$dst/curves/"
    cp "$src"/curves/dem/*_smoothed.csv "$src"/curves/dem/unloaded.csv "$dst/curves/dem/"
    [ -d "$src/curves/dem-twin1" ] && mkdir -p "$dst/curves/dem-twin1" && cp "$src"/curves/dem-twin1/*_smoothed.csv "$dst/curves/dem-twin1/" && { [ -f "$src/curves/dem-twin1/unloaded.csv" ] && cp "$src/curves/dem-twin1/unloaded.csv" "$dst/curves/dem-twin1/" || true; }
    cp "$src"/plots/unconfined_stress_strain.png "$dst/plots/"
    echo "collected $name"
}

cmd=${1:-}
case "$cmd" in
list) candidates | column -t -s'|' ;;
run | collect)
    work=${2:?WORK folder}
    mkdir -p "$work"
    shift 2
    names=("$@")
    [ ${#names[@]} -eq 0 ] && mapfile -t names < <(candidates | cut -d'|' -f1)
    if [ "$cmd" = run ]; then
        export -f run_one candidates
        export repo
        printf '%s\n' "${names[@]}" | xargs -P 2 -I{} bash -c 'run_one "$0" "$1" && echo "done {}" || { echo "FAILED {} (see $0/{}.log)"; exit 1; }' "$work" {}
    else
        for n in "${names[@]}"; do collect_one "$work" "$n"; done
    fi
    ;;
*) sed -n 2,15p "$0"; exit 2 ;;
esac
