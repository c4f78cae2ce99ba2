#!/usr/bin/env bash
# Which part of the set-up carries the consolidation's step dependence? The CI-scale confined
# consolidation alone (no unconfined compressions), in eepa-dem, from the study's CI packing, at
# dt 0.5, 1 and 2 us, once for the paper set-up and once per variant that switches one thing off.
# Bulk density at 3, 20, 40, 60, 80 kPa per point, and the mean rotational kinetic energy (a
# `compute erotate/sphere` column added to the thermo output; it changes no trajectory), go to
# OUT/table.md and OUT/table.csv. Each point keeps consolidation.txt, thermo.txt (step, ke, erot,
# platen force and height) and the deck's `consolidation:` lines (levels.txt).
#   validation/step-drift.sh [OUT] [VARIANT ...]     (about 2 CPU-minutes per variant)
# Variants (deck edits in a copy of inputs/consolidation, or the decks' own -var hooks):
#   paper       the paper set-up (the study's reference)
#   mu0         particle-particle friction 0 (walls keep theirs)
#   nohist      tangential no_history (viscous tangential force, no shear spring)
#   tdoff       tangential_damping off
#   elastic     k2 = k1 = 1e3 N/m (no plastic branch, so no adhesion either)
#   epsd2       rolling friction epsd2 (a rolling spring) instead of the paper's edem
#   rolloff     no rolling friction
#   ewall2.6e8  Hertz walls 100x softer (E = 2.6e8 Pa)
#   ewall2.6e7  Hertz walls 1000x softer
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/validation/results/step-drift}
shift || true
variants=("$@")
[ ${#variants[@]} -gt 0 ] || variants=(paper mu0 nohist tdoff elastic epsd2 rolloff ewall2.6e8 ewall2.6e7)
bin=$root/target/release/eepa-dem
pack=$root/validation/results/study-ci/runs/fill/packing.data
[ -x "$bin" ] || { echo "build first: cargo build --release -p eepa-dem" >&2; exit 2; }
[ -f "$pack" ] || { echo "missing $pack (the committed CI-scale study's packing)" >&2; exit 2; }
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

decks() { # variant -> a deck folder in $d; the -var arguments it needs in $extra
    local v=$1
    d=$work/decks-$1
    extra=()
    rm -rf "$d"; cp -r "$root/inputs/consolidation" "$d"; rm -f "$d"/restart_forced_*
    local m=$d/materials-eepa.in
    sed -i 's/^thermo_style    custom step atoms ke f_platen\[3\] f_platen\[9\]$/compute erot all erotate\/sphere\nthermo_style    custom step atoms ke c_erot f_platen[3] f_platen[9]/' "$d/in.consolidate"
    grep -q c_erot "$d/in.consolidate" || { echo "in.consolidate's thermo_style line changed: update $0" >&2; exit 2; }
    case $v in
        paper) ;;
        mu0) sed -i 's/coefficientFriction peratomtypepair 3 0.7 /coefficientFriction peratomtypepair 3 0.0 /' "$m" ;;
        nohist) sed -i 's/tangential history rolling_friction/tangential no_history rolling_friction/' "$m" ;;
        tdoff) sed -i 's/^pair_style gran model eepa tangential history rolling_friction ${rolling}$/& tangential_damping off/' "$m" ;;
        elastic) sed -i 's/eepaUnloadingStiffness peratomtypepair 3 .*/eepaUnloadingStiffness peratomtypepair 3 1e3 1e3 1e3 1e3 1e3 1e3 1e3 1e3 1e3/' "$m" ;;
        epsd2) extra=(-var rolling epsd2) ;;
        rolloff) extra=(-var rolling off) ;;
        ewall*) extra=(-var ewall "${v#ewall}") ;;
        *) echo "unknown variant '$v' (see the head of $0)" >&2; exit 2 ;;
    esac
    # A variant that edits nothing would silently measure the paper set-up again.
    if [ "$v" != paper ] && [ ${#extra[@]} -eq 0 ] && cmp -s "$m" "$root/inputs/consolidation/materials-eepa.in"; then
        echo "variant '$v': its edit of materials-eepa.in matched nothing (the deck changed?)" >&2; exit 2
    fi
}

for v in "${variants[@]}"; do
    decks "$v"
    for dt in 0.5 1 2; do
        p=$out/$v/dt$dt
        mkdir -p "$p"; cp "$pack" "$p/packing.data"
        # The scale's 2 us step's chunk (500) and record interval (250), scaled to this step as the study does.
        chunk=$(python3 -c "print(int(round(500 * 2 / $dt / 10) * 10))")
        rec=$(python3 -c "print(int(round(250 * 2 / $dt)))")
        ( cd "$d" && RAYON_NUM_THREADS=1 /usr/bin/time -f "%U" -o "$p/cpu.txt" "$bin" -in in.consolidate \
            -var scale ci -var model eepa -var out "$p" -var dt "${dt}e-6" -var chunk "$chunk" -var recevery "$rec" \
            "${extra[@]}" -log "$p/log.consolidate" > "$p/stdout.txt" 2>&1 ) \
            || { echo "$v dt $dt failed: see $p/log.consolidate" >&2; exit 1; }
        awk '$1 ~ /^[0-9]+$/ && NF == 6 {print $1, $3, $4, $5, $6}' "$p/log.consolidate" > "$p/thermo.txt"
        grep '^consolidation:' "$p/log.consolidate" > "$p/levels.txt" || true
        rm -f "$p/packing.data" "$p"/level_*.restart "$p/log.consolidate" "$p/stdout.txt"
        echo "$v dt $dt: $(cat "$p/cpu.txt") s CPU"
    done
done
python3 "$root/validation/step-drift-table.py" "$out"
