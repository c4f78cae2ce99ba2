//! `rolling_friction edem/implicit` in Debian's LIGGGHTS (with the plugin's
//! `fix eepa/rolling/implicit`) against eepa-dem, bit for bit: a spin-down on a Hertz floor,
//! two spinning spheres colliding with the paper's law and with LIGGGHTS' own Hertz and hooke
//! laws (hooke also with `edem`); the same deck on two MPI ranks against one, with the contact
//! crossing the processor boundary; and the errors a deck meets (the pass missing at a wall,
//! removed with `unfix`).

mod common;

use std::fs;
use std::path::Path;

use common::*;

fn spin_down(dump: &Path, pass_line: &str) -> String {
    format!(
        "{HEAD}region box block -0.01 0.01 -0.01 0.01 -0.001 0.01 units box
create_box 2 box
neighbor 0.0002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 1e7 1e7
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.3 0.3 0.3 0.3
fix m4 all property/global coefficientFriction peratomtypepair 2 0.2 0.2 0.2 0.2
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.5 0.5 0.5 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-6
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all wall/gran model hertz tangential history rolling_friction edem/implicit primitive type 2 zplane 0.0
{pass_line}
create_atoms 1 single 0.0 0.0 0.000999 units box
set atom 1 diameter 0.002 density 2500 vx 0.01
fix integr all nve/sphere
run 5000
set atom 1 omegay 20.0 omegaz 3.0
{dump}run 3000
",
        dump = dump_lines(dump)
    )
}

#[test]
fn a_sphere_spun_on_a_wall_stops_alike_in_both_engines() {
    assert_engines_agree("hertz wall, edem/implicit", |d| spin_down(d, "fix roll all eepa/rolling/implicit"));
}

const HERTZ: &str = "\
fix m1 all property/global youngsModulus peratomtype 5e6
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.3";

#[test]
fn two_spheres_with_the_paper_law_collide_alike_in_both_engines() {
    assert_engines_agree("eepa, history, edem/implicit", |d| {
        two_spheres(d, "model eepa tangential history rolling_friction edem/implicit", EEPA, 0.00099, 0.05, 3000)
    });
}

#[test]
fn two_spheres_with_liggghts_hertz_collide_alike_in_both_engines() {
    assert_engines_agree("hertz, history, edem/implicit", |d| {
        two_spheres(d, "model hertz tangential history rolling_friction edem/implicit", HERTZ, 0.00099, 0.05, 3000)
    });
}

/// LIGGGHTS' `hooke` (kn fitted to Hertz at `characteristicVelocity`) under the plugin's
/// rolling models, which eepa-dem now runs too.
#[test]
fn two_spheres_with_liggghts_hooke_collide_alike_in_both_engines() {
    let materials = format!("{HERTZ}\nfix m6 all property/global characteristicVelocity scalar 0.5");
    for rolling in ["edem", "edem/implicit"] {
        assert_engines_agree(&format!("hooke, history, {rolling}"), |d| {
            two_spheres(d, &format!("model hooke tangential history rolling_friction {rolling}"), &materials, 0.00099, 0.05, 3000)
        });
    }
}

/// The pair drifts across x = 0, where two ranks split the box, while in contact (an
/// adhesive contact at the paper's law holds them together): each rank sums the bound of its
/// own sphere from a ghost partner.
#[test]
fn two_ranks_equal_one_rank_with_the_contact_across_the_processor_boundary() {
    let dir = tempfile::tempdir().unwrap();
    let mut dumps = Vec::new();
    for ranks in [1, 2] {
        let dump = dir.path().join(format!("dump.{ranks}"));
        let deck = two_spheres(&dump, "model eepa tangential history rolling_friction edem/implicit", EEPA, -0.00011, 1.05, 2500)
            .replace("create_atoms 1 single 0 0 0 units box", "create_atoms 1 single -0.0012 0 0 units box");
        let out = liggghts(dir.path(), &deck, ranks);
        assert!(out.status.success(), "-np {ranks} failed:\n{}", log_of(dir.path()));
        dumps.push(fs::read_to_string(&dump).unwrap());
    }
    // The pair crossed x = 0 in contact: sphere 1 (x, fx, omega) goes from x < 0 to x > 0
    // with a contact force on it, and its spin has been changed by the contact.
    let rows: Vec<Vec<f64>> = dumps[0]
        .lines()
        .filter(|l| l.starts_with("1 "))
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect();
    let crossing = rows.iter().find(|r| r[1] > 0.0).expect("sphere 1 never crossed x = 0");
    assert!(rows[0][1] < 0.0 && crossing[7] != 0.0, "sphere 1 crossed out of contact: {crossing:?}");
    assert!(crossing[12] != 10.0, "the contact never changed sphere 1's spin");
    assert!(dumps[0] == dumps[1], "-np 2 differs from -np 1");
}

#[test]
fn implicit_walls_without_the_pass_stop_with_the_line_to_add() {
    let dir = tempfile::tempdir().unwrap();
    let out = liggghts(dir.path(), &spin_down(&dir.path().join("dump"), ""), 1);
    assert!(!out.status.success(), "ran without the pass");
    let log = log_of(dir.path());
    assert!(log.contains("fix floor wall/gran: rolling_friction edem/implicit needs the per-sphere pass"), "{log}");
    assert!(log.contains("fix eepa_rolling all eepa/rolling/implicit"), "{log}");
}

#[test]
fn the_pair_style_adds_the_pass_and_unfix_of_it_stops_the_next_run() {
    let dir = tempfile::tempdir().unwrap();
    let deck = two_spheres(&dir.path().join("dump"), "model eepa tangential history rolling_friction edem/implicit", EEPA, 0.00099, 0.05, 100);
    let out = liggghts(dir.path(), &deck, 1);
    assert!(out.status.success(), "{}", log_of(dir.path()));
    let out = liggghts(dir.path(), &(deck + "unfix eepa_rolling_implicit\nrun 10\n"), 1);
    assert!(!out.status.success(), "ran without the pass");
    let log = log_of(dir.path());
    assert!(log.contains("pair_style gran: rolling_friction edem/implicit needs the per-sphere pass"), "{log}");
}
