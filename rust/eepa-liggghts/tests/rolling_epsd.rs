//! `rolling_friction epsd` with `model eepa`, in Debian's LIGGGHTS + eepa (LIGGGHTS' own epsd
//! on eepa's kn and Fn) against eepa-dem (eepa-law's `epsd`), bit for bit: two spinning
//! spheres collide obliquely with the paper's law, and a spinning sphere lands on a floor.
//! The dashpot (`coefficientRollingViscousDamping`) changes the outcome in both.

mod common;

use std::path::Path;

use common::*;

fn materials(damping: f64) -> String {
    format!("{EEPA}\nfix m13 all property/global coefficientRollingViscousDamping peratomtypepair 1 {damping}")
}

fn collision(damping: f64) -> impl Fn(&Path) -> String {
    move |d| two_spheres(d, "model eepa tangential history rolling_friction epsd", &materials(damping), 0.00099, 0.05, 3000)
}

/// A sphere dropped spinning on a `zplane` wall with the same law and rolling model.
fn landing(damping: f64) -> impl Fn(&Path) -> String {
    move |d| {
        format!(
            "{HEAD}region box block -0.004 0.004 -0.004 0.004 0 0.004 units box
create_box 1 box
neighbor 0.0002 bin
neigh_modify delay 0
{materials}
pair_style gran model eepa tangential history rolling_friction epsd
pair_coeff * *
fix floor all wall/gran model eepa tangential history rolling_friction epsd primitive type 1 zplane 0.0
timestep 1e-6
create_atoms 1 single 0 0 0.00052 units box
set atom 1 diameter 0.001 density 2500 vx 0.02 vz -0.05 omegay 60 omegaz 4
fix grav all gravity 9.81 vector 0 0 -1
fix integr all nve/sphere
{dump}thermo 1000
run 4000
",
            materials = materials(damping),
            dump = dump_lines(d)
        )
    }
}

#[test]
fn epsd_on_the_eepa_law_acts_alike_in_both_engines() {
    let damped = assert_engines_agree("eepa, epsd, damping 0.6", collision(0.6));
    let undamped = assert_engines_agree("eepa, epsd, damping 0", collision(0.0));
    assert_ne!(damped, undamped, "the rolling dashpot changed nothing");
}

#[test]
fn epsd_at_a_wall_acts_alike_in_both_engines() {
    let damped = assert_engines_agree("eepa wall, epsd, damping 0.6", landing(0.6));
    let undamped = assert_engines_agree("eepa wall, epsd, damping 0", landing(0.0));
    assert_ne!(damped, undamped, "the rolling dashpot changed nothing at the wall");
}
