#!/usr/bin/env bash
# The one-factor-at-a-time variants of the CI-scale decks: each a copy of inputs/consolidation
# with one edit, run in eepa-dem alone (fill included) by the harness.
#   validation/results/sensitivity/variants.sh WORK [VARIANT...]    (default: all of them)
# writes WORK/decks-V (the decks) and WORK/out/V (the harness's report), then the table:
#   python3 validation/results/sensitivity/table.py WORK/out VARIANT...
# Needs target/release/{eepa-dem,eepa-validate} (cargo build --release -p eepa-dem -p eepa-validate)
# or EEPA_DEM and EEPA_VALIDATE pointing at them. LIGGGHTS is hidden so that the fill runs in eepa-dem.
set -euo pipefail
root=$(cd "$(dirname "$0")/../../.." && pwd)
work=$(mkdir -p "$1" && cd "$1" && pwd); shift
dem=${EEPA_DEM:-$root/target/release/eepa-dem}
validate=${EEPA_VALIDATE:-$root/target/release/eepa-validate}
M=materials-eepa.in
all="base e01 e09 rfcdt rfoff rfwalls platen0 ewall fillnoadh rate2k rate32k z015 z05 seedA seedB onesim"
edit() { # edit VARIANT: the variant's one change
    local d=$work/decks-$1
    case $1 in
    base) ;;
    e01) sed -i 's/coefficientRestitution peratomtypepair 3 .*/coefficientRestitution peratomtypepair 3 0.1 0.1 0.1 0.1 0.1 0.1 0.1 0.1 0.1/' $d/$M ;;
    e09) sed -i 's/coefficientRestitution peratomtypepair 3 .*/coefficientRestitution peratomtypepair 3 0.9 0.9 0.9 0.9 0.9 0.9 0.9 0.9 0.9/' $d/$M ;;
    # LIGGGHTS' cdt with twice the coefficient: the torque of edem while loading
    rfcdt) sed -i 's/^variable rolling index edem/variable rolling index cdt/; s/^variable murpp   index 0.85/variable murpp   index 1.7/' $d/$M ;;
    rfoff) sed -i 's/^variable rolling index edem/variable rolling index off/' $d/$M ;;
    # edem rolling friction 0.85 at the mould, base and platen too
    rfwalls) sed -i 's/coefficientRollingFriction peratomtypepair 3 .*/coefficientRollingFriction peratomtypepair 3 ${murpp} ${murpp} ${murpp} ${murpp} 0.0 0.0 ${murpp} 0.0 0.0/' $d/$M
             sed -i 's/model hertz tangential history/model hertz tangential history rolling_friction edem/' $d/walls.in $d/in.consolidate $d/in.unconfined ;;
    # frictionless platen (the mould's material) in consolidation and compression
    platen0) sed -i 's/platen.stl type 3/platen.stl type 2/' $d/in.consolidate $d/in.unconfined ;;
    # particle-wall Hertz stiffness 100 times lower (E only enters the walls)
    ewall) sed -i 's/^variable ewall   index 2.6e10/variable ewall   index 2.6e8/' $d/$M ;;
    # no adhesion while filling (kadh = 0 in in.fill only)
    fillnoadh) sed 's/eepaAdhesionStiffness peratomtypepair 3 .*/eepaAdhesionStiffness peratomtypepair 3 0 0 0 0 0 0 0 0 0/' $d/$M > $d/materials-fill.in
               sed -i 's/include         materials-${model}.in/include         materials-fill.in/' $d/in.fill ;;
    rate2k) sed -i 's/fillrate    index 8000 /fillrate    index 2000 /' $d/scale-ci.in ;;
    rate32k) sed -i 's/fillrate    index 8000 /fillrate    index 32000/' $d/scale-ci.in ;;
    z015) sed -i 's/zinsert     index 0.03 /zinsert     index 0.015/' $d/scale-ci.in ;;
    z05) sed -i 's/zinsert     index 0.03 /zinsert     index 0.05 /' $d/scale-ci.in ;;
    # another fill: the insertion's seed (the fill-to-fill scatter)
    seedA) sed -i 's/seed 86028157/seed 15485867/' $d/in.fill ;;
    seedB) sed -i 's/seed 86028157/seed 32452867/' $d/in.fill ;;
    # fill and consolidation in one simulation, as in the paper (no write_data/read_data, so
    # the contacts keep their history); in.fill still writes the packing the table describes
    onesim) { echo "# Variant: fill and consolidation in one simulation (contact history kept)."
              sed -n '/^variable scale/,/^label           write/p' $d/in.fill
              echo "unfix           rec"; echo "unfix           ins"
              sed -n '/^variable        resettle/,$p' $d/in.consolidate; } > $d/in.consolidate.new
            mv $d/in.consolidate.new $d/in.consolidate ;;
    *) echo "unknown variant $1 (known: $all)" >&2; exit 2 ;;
    esac
}
for v in ${@:-$all}; do
    rm -rf "$work/decks-$v"; cp -a "$root/inputs/consolidation" "$work/decks-$v"; edit $v
    if [ $v != base ] && diff -rq "$root/inputs/consolidation" "$work/decks-$v" > /dev/null; then
        echo "variant $v changed nothing in the decks (its edit no longer matches them)" >&2; exit 2
    fi
    twins=0; [ $v = base ] && twins=2
    start=$(date +%s)
    EEPA_LIGGGHTS_EEPA=/nonexistent EEPA_DEM=$dem nice -n 10 "$validate" consolidation --repo "$root" \
        --decks "$work/decks-$v" --scale ci --engines dem --noise-engine dem --twins $twins --cores 1 \
        --out "$work/out/$v" > "$work/log-$v.txt" 2>&1 || true
    echo "$v: $(( $(date +%s) - start )) s" | tee -a "$work/wall-times.txt"
done
