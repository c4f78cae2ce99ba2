//! `rolling_friction edem` in LIGGGHTS against its closed form: a sphere resting on a
//! frictionless floor (Hertz wall), spun about a horizontal axis, decelerates at
//! dω/dt = −μr |Fn| R / I = −μr g / (0.4 R) (|Fn| = m g at rest, I = 0.4 m R², EDEM's lever
//! arm R). LIGGGHTS' own `cdt` on the same wall (μr kn δ R*, R* = R at a wall, kn δ = m g at
//! rest) must give the same deceleration: both are checked.

mod common;

use std::fs;
use std::process::Command;

use common::{launcher, read_log, INSTALL};

const RADIUS: f64 = 1e-3;
const ROLLING_FRICTION: f64 = 0.5;
const GRAVITY: f64 = 9.81;
const DT: f64 = 1e-6;

fn deck(rolling: &str) -> String {
    format!(
        "atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region box block -0.01 0.01 -0.01 0.01 -0.001 0.01 units box
create_box 2 box
neighbor 0.0002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 1e7 1e7
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.3 0.3 0.3 0.3
fix m4 all property/global coefficientFriction peratomtypepair 2 0.0 0.0 0.0 0.0
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 {mu} {mu} {mu} {mu}
pair_style gran model hertz tangential history
pair_coeff * *
timestep {DT}
fix gravi all gravity {GRAVITY} vector 0.0 0.0 -1.0
fix floor all wall/gran model hertz tangential history rolling_friction {rolling} primitive type 2 zplane 0.0
create_atoms 1 single 0.0 0.0 {z} units box
set atom 1 diameter {d} density 2500
fix integr all nve/sphere
run 30000
set atom 1 omegay 20.0
dump spin all custom 50 spin.txt id omegay
dump_modify spin format \"%d %.17g\"
run 1000
",
        mu = ROLLING_FRICTION,
        z = RADIUS * 0.999,
        d = 2.0 * RADIUS,
    )
}

/// ωy at each dumped step (every 50 steps) of the spin-down.
fn spin_down(rolling: &str) -> Vec<f64> {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("deck.in"), deck(rolling)).unwrap();
    let output = Command::new(launcher())
        .current_dir(dir.path())
        .args(["-in", "deck.in", "-log", "log.liggghts", "-screen", "/dev/null"])
        .output()
        .unwrap_or_else(|e| panic!("cannot start {} ({e}); LIGGGHTS needs: {INSTALL}", launcher().display()));
    let log = read_log(&dir.path().join("log.liggghts"));
    assert!(output.status.success(), "LIGGGHTS failed:\n{log}\n{}", String::from_utf8_lossy(&output.stderr));
    let text = fs::read_to_string(dir.path().join("spin.txt")).unwrap();
    let mut omegas = Vec::new();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        if line.starts_with("ITEM: ATOMS") {
            let value = lines.next().unwrap().split_whitespace().nth(1).unwrap();
            omegas.push(value.parse::<f64>().unwrap());
        }
    }
    omegas
}

fn check_deceleration(rolling: &str) {
    let omegas = spin_down(rolling);
    assert!(omegas.len() >= 15, "{omegas:?}");
    assert_eq!(omegas[0], 20.0);
    // A straight line while it spins (it stops after about 1.6 ms), measured from the first
    // dump after the start: the run's first 50 steps carry a start-up transient of LIGGGHTS'
    // (the same for both models), about 6 steps' worth of extra torque.
    let expected = -ROLLING_FRICTION * GRAVITY / (0.4 * RADIUS);
    let measured = (omegas[14] - omegas[1]) / (13.0 * 50.0 * DT);
    let rel = (measured - expected).abs() / expected.abs();
    assert!(rel < 1e-3, "{rolling}: dω/dt = {measured} rad/s², closed form {expected} ({rel:e})");
}

#[test]
fn edem_rolling_friction_decelerates_a_spinning_sphere_at_the_closed_form_rate() {
    check_deceleration("edem");
}

#[test]
fn cdt_gives_the_same_rate_on_a_wall_at_rest() {
    check_deceleration("cdt");
}
