//! `rolling_friction edem/implicit` against its closed form, next to the explicit `edem`: a
//! sphere resting on a frictionless Hertz floor, spun up to ω0 about a horizontal axis and
//! released, decelerates at r = μr |Fn| R / I = μr g / (0.4 R) and stops at t = ω0 / r.
//!
//! The implicit form must stop it within one step of that time at every step from 0.1 to
//! 10 µs and then hold |ω| = 0 exactly; the explicit form reverses the spin whenever
//! |ω| < r dt and chatters, and the test reports its residual rotational energy beside it.
//! Also: the deck errors of the implicit form (the thread test of a dense implicit deck is in
//! determinism.rs).

use std::path::Path;

const RADIUS: f64 = 1e-3;
const DENSITY: f64 = 2500.0;
const ROLLING_FRICTION: f64 = 0.5;
const GRAVITY: f64 = 9.81;
// Not a multiple of r dt at any tested step (20 rad/s is, nearly, at 0.1 and 1 µs alike).
const OMEGA0: f64 = 17.0;

fn spin_down_deck(rolling: &str, dt: f64, pass_line: &str) -> String {
    let settle = (0.02 / dt).round() as u64;
    // The spin-down plus as long again at rest.
    let spin = (2.0 * OMEGA0 / (ROLLING_FRICTION * GRAVITY / (0.4 * RADIUS)) / dt).round() as u64;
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
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 {ROLLING_FRICTION} {ROLLING_FRICTION} {ROLLING_FRICTION} {ROLLING_FRICTION}
pair_style gran model hertz tangential history
pair_coeff * *
timestep {dt:e}
fix gravi all gravity {GRAVITY} vector 0.0 0.0 -1.0
fix floor all wall/gran model hertz tangential off rolling_friction {rolling} primitive type 2 zplane 0.0
{pass_line}
create_atoms 1 single 0.0 0.0 {z} units box
set atom 1 diameter {d} density {DENSITY}
fix integr all nve/sphere
run {settle}
set atom 1 omegay {OMEGA0}
dump spin all custom 1 spin.txt id omegax omegay omegaz
dump_modify spin format \"%d %.17g %.17g %.17g\"
run {spin}
",
        z = RADIUS * 0.999,
        d = 2.0 * RADIUS,
    )
}

fn run(dir: &Path, deck: &str) -> std::process::Output {
    std::fs::write(dir.join("in.deck"), deck).unwrap();
    assert_cmd::Command::cargo_bin("eepa-dem")
        .unwrap()
        .args(["-in", "in.deck", "-log", "log.dem", "-screen", "none"])
        .current_dir(dir)
        .output()
        .expect("run eepa-dem")
}

/// The spin vector at every step of the spin-down (step 0 = the release).
fn spins(rolling: &str, dt: f64) -> Vec<[f64; 3]> {
    let dir = tempfile::tempdir().unwrap();
    let out = run(dir.path(), &spin_down_deck(rolling, dt, "fix roll all eepa/rolling/implicit"));
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(dir.path().join("spin.txt")).unwrap();
    let mut lines = text.lines();
    let mut out = Vec::new();
    while let Some(line) = lines.next() {
        if line.starts_with("ITEM: ATOMS") {
            let v: Vec<f64> = lines.next().unwrap().split_whitespace().skip(1).map(|w| w.parse().unwrap()).collect();
            out.push([v[0], v[1], v[2]]);
        }
    }
    out
}

#[test]
fn a_released_spin_stops_in_the_closed_form_time_and_stays_at_rest_at_any_step() {
    let rate = ROLLING_FRICTION * GRAVITY / (0.4 * RADIUS);
    let t_stop = OMEGA0 / rate;
    let inertia = 0.4 * DENSITY * 4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(5);
    eprintln!("dt (µs) | implicit: stop time / closed form | implicit: |ω| after | explicit: mean ½Iω² after (J) | explicit: max |ω| after (rad/s)");
    for dt in [1e-7, 3e-7, 1e-6, 3e-6, 1e-5] {
        let implicit = spins("edem/implicit", dt);
        assert_eq!(implicit[0], [0.0, OMEGA0, 0.0]);
        let first_zero = implicit.iter().position(|w| *w == [0.0; 3]).expect("the implicit form never stopped the spin");
        let stopped = first_zero as f64 * dt;
        assert!((stopped - t_stop).abs() <= 1.0001 * dt, "dt {dt:e}: stopped at {stopped:e} s, closed form {t_stop:e} s");
        assert!(implicit[first_zero..].iter().all(|w| *w == [0.0; 3]), "dt {dt:e}: the spin came back after stopping");
        // Spinning, it decelerates at the closed-form rate, step by step.
        for k in 1..first_zero.saturating_sub(1) {
            let step_rate = (implicit[k - 1][1] - implicit[k][1]) / dt;
            assert!((step_rate / rate - 1.0).abs() < 1e-4, "dt {dt:e}, step {k}: {step_rate} against {rate}");
        }
        let explicit = spins("edem", dt);
        let after = &explicit[(1.05 * t_stop / dt) as usize..];
        let energy = after.iter().map(|w| 0.5 * inertia * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2])).sum::<f64>() / after.len() as f64;
        let worst = after.iter().map(|w| w[1].abs()).fold(0.0, f64::max);
        assert!(energy > 0.0, "dt {dt:e}: the explicit form came to rest");
        eprintln!("{:7.1} | {:.6} | 0 | {energy:.3e} | {worst:.3e}", dt * 1e6, stopped / t_stop);
    }
}

#[test]
fn implicit_contacts_at_walls_alone_need_the_pass_named() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(dir.path(), &spin_down_deck("edem/implicit", 1e-6, ""));
    assert!(!out.status.success());
    let text = String::from_utf8_lossy(&out.stderr).to_string() + &String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("fix floor wall/gran: rolling_friction edem/implicit needs the per-sphere pass"), "{text}");
    assert!(text.contains("fix eepa_rolling all eepa/rolling/implicit"), "{text}");
}

#[test]
fn the_pass_takes_no_arguments_and_group_all() {
    for line in ["fix roll all eepa/rolling/implicit 1", "fix roll all eepa/rolling/implicit every 2"] {
        let dir = tempfile::tempdir().unwrap();
        let deck = spin_down_deck("edem/implicit", 1e-6, "").replace("fix integr all nve/sphere", &format!("fix integr all nve/sphere\n{line}"));
        let out = run(dir.path(), &deck);
        let text = String::from_utf8_lossy(&out.stderr).to_string() + &String::from_utf8_lossy(&out.stdout);
        assert!(!out.status.success(), "{line}: accepted");
        assert!(text.contains("eepa/rolling/implicit takes no arguments and group 'all'"), "{line}: {text}");
    }
}
