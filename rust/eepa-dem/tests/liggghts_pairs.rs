//! Two-particle decks run by LIGGGHTS 3.8 and by eepa-dem: positions, velocities, forces,
//! spins and torques must agree step by step to 1e-10 relative (they are bit-identical when
//! both engines evaluate the same expressions in the same order). Fails with the install
//! command when LIGGGHTS is missing.

mod common;

use common::*;

/// Two spheres colliding obliquely, the first one spinning: exercises the normal law on
/// loading, unloading and (if adhesive) the adhesive branch, the shear spring and rolling.
fn two_spheres(model: &str, materials: &str, steps: u32, dt: f64, file: &str) -> String {
    format!(
        "{head}{materials}\npair_style gran {model}\npair_coeff * *\ntimestep {dt}\n\
         create_atoms 1 single 0 0 0 units box\ncreate_atoms 1 single 0.00099 0.00012 0.00003 units box\n\
         set atom 1 diameter 0.001 density 4350 vx 0.05 vy 0.004 omegaz 10 omegax -3\n\
         set atom 2 diameter 0.0012 density 3000 vx -0.05\n\
         fix integr all nve/sphere\n{dump}thermo 500\nrun {steps}\n",
        head = deck_head(1, -0.01, 0.01),
        dump = dump_lines(file),
    )
}

fn compare(label: &str, model: &str, materials: &str, steps: u32, dt: f64) {
    let dir = tempfile::tempdir().unwrap();
    run_liggghts(dir.path(), &two_spheres(model, materials, steps, dt, "dump.liggghts"));
    run_dem(dir.path(), &two_spheres(model, materials, steps, dt, "dump.dem"));
    assert_same_history(dir.path(), label);
}

const EDINBURGH: &str = "\
fix m1 all property/global youngsModulus peratomtype 2.6e10
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.7
fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.85
fix m6 all property/global LoadingStiffness peratomtypepair 1 1000
fix m7 all property/global UnloadingStiffness peratomtypepair 1 25
fix m8 all property/global coefficientAdhesionStiffness peratomtypepair 1 0.6
fix m9 all property/global overlapExponent scalar 1
fix m10 all property/global adhesionExponent scalar 1
fix m11 all property/global pullOffForce peratomtypepair 1 0
fix m12 all property/global surfaceEnergy peratomtypepair 1 0";

#[test]
fn edinburgh_stiffness_fixkc_adhesive_matches_liggghts() {
    compare(
        "edinburgh/stiffness fixKc on limitForce off, history, cdt",
        "model edinburgh/stiffness tangential history rolling_friction cdt fixKc on limitForce off",
        EDINBURGH,
        3000,
        1e-6,
    );
}

#[test]
fn edinburgh_stiffness_default_limit_force_matches_liggghts() {
    compare(
        "edinburgh/stiffness fixKc on (limitForce default on), history, cdt",
        "model edinburgh/stiffness tangential history rolling_friction cdt fixKc on",
        EDINBURGH,
        3000,
        1e-6,
    );
}

#[test]
fn hooke_stiffness_matches_liggghts() {
    compare(
        "hooke/stiffness, history, epsd2",
        "model hooke/stiffness tangential history rolling_friction epsd2",
        "fix m1 all property/global kn peratomtypepair 1 2000\n\
         fix m2 all property/global kt peratomtypepair 1 800\n\
         fix m3 all property/global gamman peratomtypepair 1 2000\n\
         fix m4 all property/global gammat peratomtypepair 1 1000\n\
         fix m5 all property/global coefficientFriction peratomtypepair 1 0.4\n\
         fix m6 all property/global coefficientRollingFriction peratomtypepair 1 0.3",
        3000,
        1e-6,
    );
}

#[test]
fn hertz_matches_liggghts() {
    compare(
        "hertz, history, cdt",
        "model hertz tangential history rolling_friction cdt",
        "fix m1 all property/global youngsModulus peratomtype 5e7\n\
         fix m2 all property/global poissonsRatio peratomtype 0.3\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 1 0.6\n\
         fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n\
         fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.2",
        3000,
        2e-7,
    );
}

/// `rolling_friction epsd`: the rolling spring kr = 2.25 kn μr² R*² with its dashpot while the
/// spring holds (the first sphere spins at 10 rad/s: the spring caps within the contact).
#[test]
fn hertz_epsd_matches_liggghts() {
    compare(
        "hertz, history, epsd",
        "model hertz tangential history rolling_friction epsd",
        "fix m1 all property/global youngsModulus peratomtype 5e7\n\
         fix m2 all property/global poissonsRatio peratomtype 0.3\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 1 0.6\n\
         fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n\
         fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.2\n\
         fix m6 all property/global coefficientRollingViscousDamping peratomtypepair 1 0.3",
        3000,
        2e-7,
    );
}

/// `epsd` on hooke/stiffness (a constant kn) with a large μr, so the spring holds longer and
/// the dashpot acts through most of the contact.
#[test]
fn hooke_stiffness_epsd_matches_liggghts() {
    compare(
        "hooke/stiffness, history, epsd",
        "model hooke/stiffness tangential history rolling_friction epsd",
        "fix m1 all property/global kn peratomtypepair 1 2000\n\
         fix m2 all property/global kt peratomtypepair 1 800\n\
         fix m3 all property/global gamman peratomtypepair 1 2000\n\
         fix m4 all property/global gammat peratomtypepair 1 1000\n\
         fix m5 all property/global coefficientFriction peratomtypepair 1 0.4\n\
         fix m6 all property/global coefficientRollingFriction peratomtypepair 1 0.9\n\
         fix m7 all property/global coefficientRollingViscousDamping peratomtypepair 1 0.7",
        3000,
        1e-6,
    );
}

#[test]
fn hertz_no_history_matches_liggghts() {
    compare(
        "hertz, no_history, off",
        "model hertz tangential no_history",
        "fix m1 all property/global youngsModulus peratomtype 5e7\n\
         fix m2 all property/global poissonsRatio peratomtype 0.3\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 1 0.6\n\
         fix m4 all property/global coefficientFriction peratomtypepair 1 0.5",
        2000,
        2e-7,
    );
}
