//! LIGGGHTS' `hooke` and `hooke/hysteresis` normal models and its `cohesion sjkr` / `sjkr2`,
//! run by LIGGGHTS 3.8 and by eepa-dem on two colliding spheres and on a sphere dropped on a
//! plane: every dumped value (positions, velocities, forces, spins, torques) must be the same
//! bits step by step. The hysteresis decks stop and restart the run mid-contact, where
//! LIGGGHTS' set-up evaluation leaves the adhesive branch's history alone. Fails with the
//! install command when LIGGGHTS is missing.

mod common;

use common::*;

/// Types 1 (spheres) and 2 (the wall): hooke's materials, with the hysteresis and cohesion
/// properties every model here may read.
const MATERIALS: &str = "\
fix m1 all property/global youngsModulus peratomtype 5e6 8e6
fix m2 all property/global poissonsRatio peratomtype 0.45 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.6 0.5 0.5 0.4
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.4 0.4 0.3
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.2 0.1 0.1 0.05
fix m6 all property/global characteristicVelocity scalar 2.
fix m7 all property/global coefficientMaxElasticStiffness peratomtypepair 2 2.0 3.0 3.0 2.5
fix m8 all property/global coefficientAdhesionStiffness peratomtypepair 2 0.2 0.3 0.3 0.25
fix m9 all property/global coefficientPlasticityDepth peratomtypepair 2 0.05 0.04 0.04 0.03
fix m10 all property/global cohesionEnergyDensity peratomtypepair 2 300000 200000 200000 100000
";

/// Two spheres of different sizes colliding obliquely, the first spinning, in `runs` runs.
fn two_spheres(model: &str, runs: &[u32], file: &str) -> String {
    let runs: String = runs.iter().map(|n| format!("run {n}\n")).collect();
    format!(
        "{head}{MATERIALS}pair_style gran {model}\npair_coeff * *\n\
         create_atoms 1 single 0 0 0 units box\ncreate_atoms 1 single 0.00099 0.00012 0.00003 units box\n\
         set atom 1 diameter 0.001 density 4350 vx 0.05 vy 0.004 omegaz 10 omegax -3\n\
         set atom 2 diameter 0.0012 density 3000 vx -0.05\n\
         fix integr all nve/sphere\n{dump}thermo 500\n{runs}",
        head = deck_head(2, -0.01, 0.01),
        dump = dump_lines(file),
    )
}

/// A sphere dropped on a `zplane` wall of type 2 with the wall model `model`, in `runs` runs.
fn on_a_plane(model: &str, runs: &[u32], file: &str) -> String {
    let runs: String = runs.iter().map(|n| format!("run {n}\n")).collect();
    format!(
        "{head}{MATERIALS}pair_style gran model hooke tangential history\npair_coeff * *\n\
         fix wall all wall/gran {model} primitive type 2 zplane 0.0\n\
         create_atoms 1 single 0 0 0.00052 units box\nset atom 1 diameter 0.001 density 2500 vz -1.5 vx 0.05 omegay 30\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n{dump}thermo 500\n{runs}",
        head = deck_head(2, -0.01, 0.01),
        dump = dump_lines(file),
    )
}

fn assert_same_bits(deck: impl Fn(&str) -> String, label: &str) {
    let dir = tempfile::tempdir().unwrap();
    run_liggghts(dir.path(), &deck("dump.liggghts"));
    run_dem(dir.path(), &deck("dump.dem"));
    let (worst, at, exact, total) = compare_dumps(&dir.path().join("dump.liggghts"), &dir.path().join("dump.dem"));
    println!("{label}: {total} values, {exact} bit-identical, max relative difference {worst:e} {at}");
    assert!(exact == total, "{label}: {} of {total} values differ, the largest by {worst:e} at {at}", total - exact);
}

#[test]
fn hooke_pair_is_liggghts_bit_for_bit() {
    assert_same_bits(|f| two_spheres("model hooke tangential history rolling_friction cdt", &[3000], f), "hooke, history, cdt");
}

#[test]
fn hooke_with_kt_to_kn_and_no_tangential_damping_is_liggghts_bit_for_bit() {
    assert_same_bits(
        |f| two_spheres("model hooke tangential history ktToKnUser on tangential_damping off limitForce on", &[3000], f),
        "hooke ktToKnUser on, tangential_damping off, limitForce on",
    );
}

#[test]
fn hooke_hysteresis_pair_across_a_restart_of_the_run_is_liggghts_bit_for_bit() {
    // Sixty runs of 50 steps: every set-up evaluation of the contact, on each branch.
    assert_same_bits(|f| two_spheres("model hooke/hysteresis tangential history", &[50; 60], f), "hooke/hysteresis, history");
}

#[test]
fn hertz_with_sjkr_and_hooke_with_sjkr2_pairs_are_liggghts_bit_for_bit() {
    assert_same_bits(|f| two_spheres("model hertz tangential history cohesion sjkr rolling_friction cdt", &[3000], f), "hertz + sjkr");
    // sjkr2's area 2π R* δ exceeds sjkr's lens: a tenth of the energy density keeps the pair
    // apart (at 300 kJ/m³ the spheres pull into each other until eepa-dem stops the run).
    let weaker = |f: &str| two_spheres("model hooke tangential history cohesion sjkr2", &[3000], f).replace("2 300000 200000 200000 100000", "2 30000 20000 20000 10000");
    assert_same_bits(weaker, "hooke + sjkr2");
}

#[test]
fn walls_with_hooke_hysteresis_and_cohesion_are_liggghts_bit_for_bit() {
    // Weak cohesion (2 kJ/m³ at the wall), so that the sphere bounces off through the
    // adhesive branch; sixty runs of 50 steps as for the pair.
    let weak = |f: &str| on_a_plane("model hooke/hysteresis tangential history cohesion sjkr", &[50; 60], f).replace("2 300000 200000 200000 100000", "2 300000 2000 2000 100000");
    assert_same_bits(weak, "wall hooke/hysteresis + sjkr");
    assert_same_bits(|f| on_a_plane("model hooke tangential history cohesion sjkr2 rolling_friction cdt", &[3000], f), "wall hooke + sjkr2");
}
