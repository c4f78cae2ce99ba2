//! Cross-code checks: LIGGGHTS 3.8 running `model eepa` through the plugin, on two-sphere
//! head-on decks written to a temporary directory.
//!
//! Each deck prints, every step, the overlap δ = 2R − (x2 − x1) and the normal force on the
//! left sphere Fn = −fx[1] (positive repulsive) with 20 significant digits. The checks pin:
//! equality with LIGGGHTS' own `edinburgh/stiffness` (`fixKc on`, `limitForce off`, n = 1),
//! equality with the Rust law fed the same overlap path, `mpirun -np 2` = `-np 1` with the
//! contact crossing the processor boundary, restart continuity, the closed-form restitution
//! of a plastic impact, and the messages of bad decks.
//!
//! These tests need Debian's LIGGGHTS and OpenMPI; without them the crate does not build
//! (build.rs stops with the apt command) and `mpirun`-based tests fail with it.

mod common;

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use assert_cmd::assert::OutputAssertExt;
use common::{launcher, INSTALL};
use eepa_law::{normal_force, with_shape, NormalParams};

/// Sphere radius, m; both spheres have it (the deck's overlap formula assumes it).
const RADIUS: f64 = 1e-3;
/// Sphere density, kg/m^3.
const DENSITY: f64 = 2500.0;

/// The plugin the launcher loads (see its `plugin_path`): cargo leaves it in `deps/` when it
/// builds it for the tests.
fn plugin() -> PathBuf {
    let beside = launcher().with_file_name("libeepa_liggghts.so");
    let in_deps = launcher().with_file_name("deps").join("libeepa_liggghts.so");
    let modified = |p: &PathBuf| fs::metadata(p).and_then(|m| m.modified()).ok();
    match (modified(&beside), modified(&in_deps)) {
        (Some(b), Some(d)) if d > b => in_deps,
        (None, Some(_)) => in_deps,
        _ => beside,
    }
}

fn require_program(program: &str) {
    let found = Command::new("sh")
        .arg("-c")
        .arg(format!("command -v {program}"))
        .output();
    if !found.map(|o| o.status.success()).unwrap_or(false) {
        panic!("`{program}` is not installed; these tests need Debian's LIGGGHTS and OpenMPI:\n    {INSTALL}");
    }
}

/// The normal law of a deck, in the paper's physical units.
#[derive(Clone, Copy, Debug)]
struct Law {
    k1: f64,
    k2: f64,
    kadh: f64,
    restitution: f64,
}

/// How the deck names the model: the plugin's `eepa`, or LIGGGHTS' `edinburgh/stiffness`
/// set up to coincide with it (fixKc on: kadh = ratio k1; limitForce off: keep tension).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Model {
    Eepa,
    EdinburghStiffness,
}

fn model_block(model: Model, law: Law, pair_style_extra: &str) -> String {
    let mut text = String::new();
    let p = |text: &mut String, name: &str, style: &str, value: f64| {
        let values = if style == "scalar" {
            format!("{value:e}")
        } else {
            format!("1 {value:e}")
        };
        writeln!(text, "fix {name} all property/global {name} {style} {values}").unwrap();
    };
    match model {
        Model::Eepa => {
            p(&mut text, "eepaLoadingStiffness", "peratomtypepair", law.k1);
            p(&mut text, "eepaUnloadingStiffness", "peratomtypepair", law.k2);
            p(&mut text, "eepaAdhesionStiffness", "peratomtypepair", law.kadh);
            p(&mut text, "eepaOverlapExponent", "peratomtypepair", 1.0);
            p(&mut text, "eepaAdhesionExponent", "peratomtypepair", 1.0);
            p(&mut text, "eepaPullOffForce", "peratomtypepair", 0.0);
            // edinburgh/stiffness's kt = kn.
            p(&mut text, "eepaTangentialStiffnessRatio", "peratomtypepair", 1.0);
            writeln!(text, "pair_style gran model eepa tangential history {pair_style_extra}").unwrap();
        }
        Model::EdinburghStiffness => {
            p(&mut text, "LoadingStiffness", "peratomtypepair", law.k1);
            p(&mut text, "UnloadingStiffness", "peratomtypepair", law.k2 / law.k1);
            p(
                &mut text,
                "coefficientAdhesionStiffness",
                "peratomtypepair",
                law.kadh / law.k1,
            );
            p(&mut text, "overlapExponent", "scalar", 1.0);
            p(&mut text, "adhesionExponent", "scalar", 1.0);
            p(&mut text, "pullOffForce", "peratomtypepair", 0.0);
            p(&mut text, "surfaceEnergy", "peratomtypepair", 0.0);
            writeln!(
                text,
                "pair_style gran model edinburgh/stiffness tangential history fixKc on limitForce off {pair_style_extra}"
            )
            .unwrap();
        }
    }
    p(&mut text, "coefficientRestitution", "peratomtypepair", law.restitution);
    p(&mut text, "coefficientFriction", "peratomtypepair", 0.5);
    text.push_str("pair_coeff * *\n");
    text
}

const HEADER: &str = "\
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
";

const BOX: &str = "\
region box block -0.01 0.01 -0.005 0.005 -0.005 0.005 units box
create_box 1 box
";

const NEIGHBOUR: &str = "\
neighbor 0.0002 bin
neigh_modify delay 0
";

/// What every step prints: step, δ, Fn on sphere 1, x1, x2, vx1, vx2. The formulas are
/// written inline in `$(...)`, which LIGGGHTS prints with 20 digits; an equal-style variable
/// in between would round its value to 15 first. δ is computed as LIGGGHTS' pair style does,
/// (R1 + R2) − |x1 − x2|, so the Rust law sees the very overlap the plugin saw.
fn trace_fix(file: &str) -> String {
    format!(
        "fix trace all print 1 \"$(step) $({}-(x[2]-x[1])) $(-fx[1]) $(x[1]) $(x[2]) $(vx[1]) $(vx[2])\" file {file} screen no\n",
        2.0 * RADIUS
    )
}

/// Two spheres on the x axis, centres x1 < x2, velocities v1, v2 (m/s).
#[derive(Clone, Copy, Debug)]
struct HeadOn {
    x1: f64,
    x2: f64,
    v1: f64,
    v2: f64,
    dt: f64,
    steps: u32,
}

fn two_sphere_deck(model: Model, law: Law, setup: HeadOn, extra: &str) -> String {
    let mut deck = String::from(HEADER);
    deck.push_str(BOX);
    deck.push_str(NEIGHBOUR);
    deck.push_str(&model_block(model, law, extra));
    writeln!(deck, "timestep {:e}", setup.dt).unwrap();
    deck.push_str("fix integr all nve/sphere\n");
    for (x, v) in [(setup.x1, setup.v1), (setup.x2, setup.v2)] {
        writeln!(deck, "create_atoms 1 single {x:e} 0 0 units box").unwrap();
        let id = if x == setup.x1 { 1 } else { 2 };
        writeln!(
            deck,
            "set atom {id} diameter {:e} density {DENSITY:e} vx {v:e}",
            2.0 * RADIUS
        )
        .unwrap();
    }
    deck.push_str(&trace_fix("trace.txt"));
    deck.push_str("thermo 1000\n");
    writeln!(deck, "run {}", setup.steps).unwrap();
    deck
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Sample {
    step: u64,
    overlap: f64,
    force: f64,
    x1: f64,
    x2: f64,
    v1: f64,
    v2: f64,
}

fn read_trace(path: &Path) -> Vec<Sample> {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("no trace {}: {e}", path.display()));
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|w| w.parse().unwrap()).collect();
            Sample {
                step: v[0] as u64,
                overlap: v[1],
                force: v[2],
                x1: v[3],
                x2: v[4],
                v1: v[5],
                v2: v[6],
            }
        })
        .collect()
}

/// Runs `deck` in `dir` with the launcher, on `ranks` MPI ranks (1: no mpirun).
fn run_in(dir: &Path, deck: &str, ranks: u32) -> Output {
    fs::write(dir.join("deck.in"), deck).unwrap();
    let mut command = if ranks > 1 {
        require_program("mpirun");
        let mut c = Command::new("mpirun");
        c.args(["--allow-run-as-root", "--oversubscribe", "-np", &ranks.to_string()])
            .arg(launcher());
        c
    } else {
        Command::new(launcher())
    };
    command
        .current_dir(dir)
        .args(["-in", "deck.in", "-log", "log.liggghts"]);
    command.output().expect("cannot start the launcher")
}

fn text_of(output: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    )
}

/// Runs a deck that must succeed and returns its trace.
fn trace_of(deck: &str, ranks: u32) -> Vec<Sample> {
    let dir = tempfile::tempdir().unwrap();
    let output = run_in(dir.path(), deck, ranks);
    if !output.status.success() {
        eprintln!("--- deck ---\n{deck}");
    }
    output.assert().success();
    read_trace(&dir.path().join("trace.txt"))
}

/// Runs a deck that must stop with an error and returns what it printed.
fn failure_of(deck: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let output = run_in(dir.path(), deck, 1);
    let text = text_of(&output);
    if output.status.success() {
        eprintln!("--- deck ---\n{deck}");
    }
    output.assert().failure();
    text
}

fn relative_difference(a: f64, b: f64) -> f64 {
    let scale = a.abs().max(b.abs());
    if scale == 0.0 {
        0.0
    } else {
        (a - b).abs() / scale
    }
}

/// Largest relative difference of force and overlap, step by step (same steps required).
fn max_difference(a: &[Sample], b: &[Sample]) -> (f64, u64) {
    assert_eq!(a.len(), b.len(), "traces differ in length");
    let mut worst = (0.0, 0);
    for (p, q) in a.iter().zip(b) {
        assert_eq!(p.step, q.step);
        let d = relative_difference(p.force, q.force).max(relative_difference(p.overlap, q.overlap));
        if d > worst.0 {
            worst = (d, p.step);
        }
    }
    worst
}

/// Which parts of the law a trace went through, told from the force alone (n = 1, no damping
/// assumed): loading on k1, unloading below it, tension (adhesive side), separation after
/// contact.
struct Coverage {
    virgin: bool,
    unloading: bool,
    tension: bool,
    separated_after_contact: bool,
}

fn coverage(trace: &[Sample], k1: f64) -> Coverage {
    let contact: Vec<&Sample> = trace.iter().filter(|s| s.overlap > 0.0).collect();
    let first_contact = trace.iter().position(|s| s.overlap > 0.0);
    let last_contact = trace.iter().rposition(|s| s.overlap > 0.0);
    Coverage {
        virgin: contact
            .iter()
            .any(|s| s.overlap > 1e-6 && relative_difference(s.force, k1 * s.overlap) < 1e-12),
        unloading: contact.iter().any(|s| s.force > 0.0 && s.force < 0.9 * k1 * s.overlap),
        tension: contact.iter().any(|s| s.force < 0.0),
        separated_after_contact: match (first_contact, last_contact) {
            (Some(_), Some(last)) => last + 1 < trace.len() && trace[last + 1..].iter().all(|s| s.force == 0.0),
            _ => false,
        },
    }
}

/// Paper-like stiffnesses (Table 1: k1 1e3, k2 2.5e4 N/m) with a weak adhesion that lets the
/// pair separate after the adhesive branch.
const SEPARATING: Law = Law {
    k1: 1e3,
    k2: 2.5e4,
    kadh: 20.0,
    restitution: 0.5,
};
/// The paper's kadh = 600 N/m: adhesion captures the pair, which then oscillates on the
/// unloading line, reloading from the adhesive branch.
const CAPTURED: Law = Law {
    k1: 1e3,
    k2: 2.5e4,
    kadh: 600.0,
    restitution: 1.0,
};

/// 0.5 m/s each way: peak overlap ~3.6 % of the radius, well into the plastic range.
const IMPACT: HeadOn = HeadOn {
    x1: -1.01e-3,
    x2: 1.01e-3,
    v1: 0.5,
    v2: -0.5,
    dt: 1e-6,
    steps: 1500,
};

#[test]
fn eepa_equals_edinburgh_stiffness_fixkc_through_loading_unloading_adhesion_and_separation() {
    let eepa = trace_of(&two_sphere_deck(Model::Eepa, SEPARATING, IMPACT, ""), 1);
    let native = trace_of(&two_sphere_deck(Model::EdinburghStiffness, SEPARATING, IMPACT, ""), 1);
    let (worst, at) = max_difference(&eepa, &native);
    eprintln!("damped (e = 0.5): eepa vs edinburgh/stiffness, largest relative difference {worst:e}");
    assert!(
        worst <= 1e-9,
        "eepa and edinburgh/stiffness differ by {worst:e} (relative) at step {at}"
    );

    let undamped = Law {
        restitution: 1.0,
        ..SEPARATING
    };
    let path = trace_of(&two_sphere_deck(Model::Eepa, undamped, IMPACT, ""), 1);
    let seen = coverage(&path, undamped.k1);
    assert!(
        seen.virgin && seen.unloading && seen.tension && seen.separated_after_contact,
        "the deck missed a branch"
    );
    let native = trace_of(&two_sphere_deck(Model::EdinburghStiffness, undamped, IMPACT, ""), 1);
    let (worst, at) = max_difference(&path, &native);
    eprintln!("undamped: eepa vs edinburgh/stiffness, largest relative difference {worst:e}");
    assert!(
        worst <= 1e-9,
        "undamped: eepa and edinburgh/stiffness differ by {worst:e} at step {at}"
    );
}

#[test]
fn eepa_equals_edinburgh_stiffness_fixkc_when_reloading_from_the_adhesive_branch() {
    let setup = HeadOn { steps: 3000, ..IMPACT };
    let eepa = trace_of(&two_sphere_deck(Model::Eepa, CAPTURED, setup, ""), 1);
    let seen = coverage(&eepa, CAPTURED.k1);
    assert!(
        seen.tension && !seen.separated_after_contact,
        "adhesion should capture the pair"
    );
    // Reloading: the force rises again after having been tensile.
    let first_tension = eepa.iter().position(|s| s.force < 0.0).unwrap();
    assert!(
        eepa[first_tension..].iter().any(|s| s.force > 0.0),
        "the pair never reloads"
    );

    let native = trace_of(&two_sphere_deck(Model::EdinburghStiffness, CAPTURED, setup, ""), 1);
    let (worst, at) = max_difference(&eepa, &native);
    eprintln!("reload: eepa vs edinburgh/stiffness, largest relative difference {worst:e}");
    assert!(
        worst <= 1e-9,
        "eepa and edinburgh/stiffness differ by {worst:e} at step {at}"
    );
}

/// The Rust law, fed the overlaps LIGGGHTS saw, step by step (no damping, so the force
/// depends on the overlap path alone).
fn rust_law_forces(trace: &[Sample], law: Law) -> Vec<f64> {
    let normal = NormalParams {
        loading_stiffness: law.k1,
        unloading_stiffness: law.k2,
        adhesion_stiffness: law.kadh,
        overlap_exponent: 1.0,
        adhesion_exponent: None,
        pull_off_force: 0.0,
        restitution: 1.0,
    }
    .validate()
    .unwrap();
    let mass = DENSITY * 4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(3);
    let mut max_overlap = 0.0;
    trace
        .iter()
        .map(|s| {
            if s.overlap > 0.0 {
                with_shape!(normal.shape, e => normal_force(e, &normal, s.overlap, 0.0, mass / 2.0, &mut max_overlap).force)
            } else {
                // Out of contact LIGGGHTS resets the history (surfacesClose) and applies nothing.
                max_overlap = 0.0;
                0.0
            }
        })
        .collect()
}

#[test]
fn eepa_in_liggghts_equals_the_rust_law_on_the_same_overlap_path() {
    for (law, steps) in [
        (
            Law {
                restitution: 1.0,
                ..SEPARATING
            },
            1500,
        ),
        (CAPTURED, 3000),
    ] {
        let trace = trace_of(&two_sphere_deck(Model::Eepa, law, HeadOn { steps, ..IMPACT }, ""), 1);
        let expected = rust_law_forces(&trace, law);
        let worst = trace
            .iter()
            .zip(&expected)
            .map(|(s, f)| relative_difference(s.force, *f))
            .fold(0.0, f64::max);
        eprintln!("{law:?}: LIGGGHTS+eepa vs eepa-law, largest relative difference {worst:e}");
        for (s, f) in trace.iter().zip(&expected) {
            let d = relative_difference(s.force, *f);
            assert!(
                d <= 1e-12,
                "{law:?}: step {} overlap {:e}: LIGGGHTS {:e}, Rust {:e} ({d:e})",
                s.step,
                s.overlap,
                s.force,
                f
            );
        }
    }
}

/// The pair drifts at ~11.8 m/s across x = 0, where `mpirun -np 2` splits the box: sphere 2
/// changes rank while loading, sphere 1 while unloading/on the adhesive branch.
const DRIFTING: HeadOn = HeadOn {
    x1: -2.95e-3,
    x2: -0.93e-3,
    v1: 12.3,
    v2: 11.3,
    dt: 1e-6,
    steps: 400,
};

#[test]
fn mpirun_two_ranks_equals_one_rank_with_the_contact_crossing_the_processor_boundary() {
    let law = Law {
        kadh: 20.0,
        restitution: 0.5,
        ..SEPARATING
    };
    let deck = two_sphere_deck(Model::Eepa, law, DRIFTING, "");
    let serial = trace_of(&deck, 1);
    let parallel = trace_of(&deck, 2);

    let in_contact = |s: &&Sample| s.overlap > 0.0;
    let crossing_2 = serial
        .iter()
        .filter(in_contact)
        .find(|s| s.x2 > 0.0)
        .expect("sphere 2 never crosses in contact");
    let crossing_1 = serial
        .iter()
        .filter(in_contact)
        .find(|s| s.x1 > 0.0)
        .expect("sphere 1 never crosses in contact");
    assert!(
        crossing_2.force > 0.0 && crossing_2.v1 > crossing_2.v2,
        "sphere 2 should cross while loading"
    );
    assert!(crossing_1.v1 < crossing_1.v2, "sphere 1 should cross while unloading");

    assert_eq!(serial, parallel, "-np 2 differs from -np 1");
}

/// As DRIFTING, 1.4 mm further left: both spheres load on rank 0 and sphere 2 changes rank
/// while unloading.
const DRIFTING_LATE: HeadOn = HeadOn {
    x1: -4.35e-3,
    x2: -2.33e-3,
    ..DRIFTING
};

#[test]
fn mpirun_two_ranks_equals_one_rank_when_a_sphere_changes_rank_while_unloading() {
    // LIGGGHTS hands a contact's history to the second body with the sign of every value
    // registered with newton flag 1; edinburgh/stiffness registers its deltaMax so, and then
    // forgets the plastic history when the pair is re-stored from the other side. eepa
    // registers its maximum overlap with flag 0: it survives.
    let law = SEPARATING;
    let eepa = two_sphere_deck(Model::Eepa, law, DRIFTING_LATE, "");
    let serial = trace_of(&eepa, 1);
    let crossing = serial
        .iter()
        .find(|s| s.overlap > 0.0 && s.x2 > 0.0)
        .expect("sphere 2 never crosses in contact");
    assert!(
        crossing.v1 < crossing.v2 && crossing.force < 0.0,
        "sphere 2 should cross while unloading, in tension"
    );
    assert_eq!(serial, trace_of(&eepa, 2), "-np 2 differs from -np 1");

    let native = two_sphere_deck(Model::EdinburghStiffness, law, DRIFTING_LATE, "");
    let (worst, at) = max_difference(&trace_of(&native, 1), &trace_of(&native, 2));
    eprintln!("edinburgh/stiffness -np 2 vs -np 1 (LIGGGHTS' own): largest relative difference {worst:e} at step {at}");
}

#[test]
fn restart_in_mid_contact_continues_identically() {
    let law = SEPARATING;
    let setup = HeadOn { steps: 200, ..DRIFTING };
    let dir = tempfile::tempdir().unwrap();

    // Uninterrupted: 200 steps, a restart file in mid-contact, 200 more.
    let mut deck = two_sphere_deck(Model::Eepa, law, setup, "");
    deck.push_str("write_restart mid.restart\nrun 200\n");
    let output = run_in(dir.path(), &deck, 1);
    assert!(output.status.success(), "{}", text_of(&output));
    let whole = read_trace(&dir.path().join("trace.txt"));
    let at_restart = whole.iter().find(|s| s.step == 200).unwrap();
    assert!(at_restart.overlap > 0.0, "the restart must be written in mid-contact");

    // Resumed: what a LIGGGHTS user repeats after read_restart (properties, pair style,
    // fixes, and the settings a restart file does not keep).
    let mut resumed = String::from(HEADER);
    resumed.push_str("read_restart mid.restart\n");
    resumed.push_str(NEIGHBOUR);
    resumed.push_str(&model_block(Model::Eepa, law, ""));
    writeln!(resumed, "timestep {:e}", setup.dt).unwrap();
    resumed.push_str("fix integr all nve/sphere\n");
    resumed.push_str(&trace_fix("resumed.txt"));
    resumed.push_str("run 200\n");
    fs::write(dir.path().join("resumed.in"), &resumed).unwrap();
    let output = Command::new(launcher())
        .current_dir(dir.path())
        .args(["-in", "resumed.in", "-log", "resumed.log"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", text_of(&output));
    let continued = read_trace(&dir.path().join("resumed.txt"));

    let reference: Vec<Sample> = whole.into_iter().filter(|s| s.step > 200).collect();
    let continued: Vec<Sample> = continued.into_iter().filter(|s| s.step > 200).collect();
    assert_eq!(continued.len(), 200);
    assert_eq!(
        reference, continued,
        "the resumed run differs from the uninterrupted one"
    );
}

/// Rebound over impact speed for the linear law without damping: energy conservation on
/// the k1 loading line, the k2 unloading line and the −kadh δ adhesive line gives
/// e² = k1/k2 − (1 − k1/k2)² k2 kadh / (k1 (k2 + kadh)) — independent of the impact speed,
/// so the pair is captured at any speed once kadh passes the root of this expression.
fn closed_form_restitution(law: Law) -> f64 {
    let ratio = law.k1 / law.k2;
    let e2 = ratio - (1.0 - ratio).powi(2) * law.k2 * law.kadh / (law.k1 * (law.k2 + law.kadh));
    e2.max(0.0).sqrt()
}

fn measured_restitution(trace: &[Sample], impact_speed: f64) -> f64 {
    let last = trace.last().unwrap();
    assert!(last.overlap < 0.0, "the pair is still in contact");
    (last.v2 - last.v1) / impact_speed
}

#[test]
fn plastic_impact_rebounds_with_the_closed_form_restitution() {
    // dt 1e-7 s: ~2,300 steps on the loading line, so velocity Verlet's error at the
    // branch kinks stays ~1e-4.
    let setup = HeadOn {
        x1: -1.0005e-3,
        x2: 1.0005e-3,
        v1: 0.5,
        v2: -0.5,
        dt: 1e-7,
        steps: 8000,
    };
    for kadh in [0.0, 20.0] {
        let law = Law {
            k1: 1e3,
            k2: 2.5e4,
            kadh,
            restitution: 1.0,
        };
        let trace = trace_of(&two_sphere_deck(Model::Eepa, law, setup, ""), 1);
        let measured = measured_restitution(&trace, setup.v1 - setup.v2);
        let expected = closed_form_restitution(law);
        eprintln!("kadh {kadh}: restitution {measured:.9} measured, {expected:.9} closed form");
        if kadh == 0.0 {
            assert!((expected - (law.k1 / law.k2).sqrt()).abs() < 1e-15);
        }
        assert!(
            relative_difference(measured, expected) < 2e-3,
            "kadh {kadh}: restitution {measured} against the closed form {expected}"
        );
    }
}

#[test]
fn adhesion_captures_the_pair_at_any_speed_above_the_closed_form_threshold() {
    // e(kadh) = 0 at kadh* = a k2 / (k2 − a), a = k1² / (k2 (1 − k1/k2)²): 43.5 N/m here.
    let (k1, k2): (f64, f64) = (1e3, 2.5e4);
    let a = k1 * k1 / (k2 * (1.0 - k1 / k2).powi(2));
    let threshold = a * k2 / (k2 - a);
    for speed in [0.1, 1.0] {
        let gap = 5e-7;
        let setup = HeadOn {
            x1: -RADIUS - gap,
            x2: RADIUS + gap,
            v1: speed / 2.0,
            v2: -speed / 2.0,
            dt: 1e-7,
            steps: 12000,
        };
        let below = Law {
            k1,
            k2,
            kadh: 0.8 * threshold,
            restitution: 1.0,
        };
        let above = Law {
            kadh: 1.2 * threshold,
            ..below
        };
        let free = trace_of(&two_sphere_deck(Model::Eepa, below, setup, ""), 1);
        assert!(
            free.last().unwrap().overlap < 0.0,
            "speed {speed}: kadh {} should let go",
            below.kadh
        );
        let held = trace_of(&two_sphere_deck(Model::Eepa, above, setup, ""), 1);
        let contact_after_first_hit = held.iter().skip_while(|s| s.overlap <= 0.0).all(|s| s.overlap > 0.0);
        assert!(
            contact_after_first_hit,
            "speed {speed}: kadh {} should capture",
            above.kadh
        );
    }
}

#[test]
fn unloading_stiffness_below_loading_stiffness_stops_naming_the_property() {
    let law = Law {
        k2: 500.0,
        ..SEPARATING
    };
    let text = failure_of(&two_sphere_deck(Model::Eepa, law, IMPACT, ""));
    assert!(text.contains("eepaUnloadingStiffness"), "{text}");
    assert!(text.contains("type pair 1 1"), "{text}");
    assert!(text.contains("k2 >= k1"), "{text}");
}

#[test]
fn restitution_out_of_range_stops_naming_the_property() {
    // The law reports the failing parameter as a code; the shim maps it to the deck's name.
    let law = Law {
        restitution: 1.5,
        ..SEPARATING
    };
    let text = failure_of(&two_sphere_deck(Model::Eepa, law, IMPACT, ""));
    assert!(text.contains("property coefficientRestitution"), "{text}");
    assert!(text.contains("must be in (0, 1]"), "{text}");
}

#[test]
fn missing_property_stops_naming_it() {
    let deck = two_sphere_deck(Model::Eepa, SEPARATING, IMPACT, "")
        .lines()
        .filter(|l| !l.contains("eepaPullOffForce"))
        .collect::<Vec<_>>()
        .join("\n");
    let text = failure_of(&deck);
    assert!(
        text.contains("eepaPullOffForce") && text.contains("model eepa"),
        "{text}"
    );
}

#[test]
fn unregistered_combination_stops_naming_it() {
    let deck = two_sphere_deck(Model::Eepa, SEPARATING, IMPACT, "").replace(
        "model eepa tangential history",
        "model eepa tangential history cohesion sjkr",
    );
    let text = failure_of(&deck);
    assert!(text.contains("model eepa tangential history cohesion sjkr"), "{text}");
    assert!(text.contains("not a registered combination"), "{text}");
}

#[test]
fn every_registered_combination_runs() {
    for (normal, rolling) in [
        ("eepa", "off"),
        ("eepa", "cdt"),
        ("eepa", "epsd"),
        ("eepa", "epsd2"),
        ("eepa", "edem"),
        ("hooke", "edem"),
        ("hooke/stiffness", "edem"),
        ("hertz", "edem"),
        ("edinburgh/stiffness", "edem"),
        ("eepa", "edem/implicit"),
        ("hooke", "edem/implicit"),
        ("hooke/stiffness", "edem/implicit"),
        ("hertz", "edem/implicit"),
        ("edinburgh/stiffness", "edem/implicit"),
    ] {
        for tangential in ["off", "no_history", "history"] {
            let mut deck = two_sphere_deck(Model::Eepa, SEPARATING, HeadOn { steps: 60, ..IMPACT }, "");
            let line = format!("pair_style gran model {normal} tangential {tangential} rolling_friction {rolling}");
            let line = if normal == "edinburgh/stiffness" {
                line + " limitForce off"
            } else {
                line
            };
            deck = deck.replace("pair_style gran model eepa tangential history", &line);
            // Properties LIGGGHTS' own models and rolling models ask for.
            let extra = "fix rf all property/global coefficientRollingFriction peratomtypepair 1 0.3\n\
                         fix rv all property/global coefficientRollingViscousDamping peratomtypepair 1 0.3\n\
                         fix ym all property/global youngsModulus peratomtype 5e6\n\
                         fix pr all property/global poissonsRatio peratomtype 0.3\n\
                         fix kn all property/global kn peratomtypepair 1 1000\n\
                         fix kt all property/global kt peratomtypepair 1 1000\n\
                         fix gn all property/global gamman peratomtypepair 1 0\n\
                         fix gt all property/global gammat peratomtypepair 1 0\n\
                         fix ls all property/global LoadingStiffness peratomtypepair 1 1000\n\
                         fix us all property/global UnloadingStiffness peratomtypepair 1 25\n\
                         fix ca all property/global coefficientAdhesionStiffness peratomtypepair 1 0.02\n\
                         fix ox all property/global overlapExponent scalar 1\n\
                         fix ax all property/global adhesionExponent scalar 1\n\
                         fix po all property/global pullOffForce peratomtypepair 1 0\n\
                         fix se all property/global surfaceEnergy peratomtypepair 1 0\n\
                         fix cv all property/global characteristicVelocity scalar 1\n";
            deck = deck.replace("pair_coeff * *", &format!("{extra}pair_coeff * *"));
            let trace = trace_of(&deck, 1);
            assert!(trace.iter().any(|s| s.force > 0.0), "{line}: no contact force");
        }
    }
}

#[test]
fn debian_liggghts_runs_the_plugin_through_ld_preload() {
    require_program("liggghts");
    let deck = two_sphere_deck(Model::Eepa, SEPARATING, IMPACT, "");
    let reference = trace_of(&deck, 1);
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("deck.in"), &deck).unwrap();
    let output = Command::new("liggghts")
        .current_dir(dir.path())
        .env("LD_PRELOAD", plugin())
        .args(["-in", "deck.in", "-log", "log.liggghts"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", text_of(&output));
    assert_eq!(read_trace(&dir.path().join("trace.txt")), reference);
}

/// One sphere at 0.5 m/s against the plane x = −2 mm (`fix wall/gran ... primitive`), the
/// wall of type 1 like the sphere; prints step, δ and the wall's force on the sphere.
fn wall_deck(model: Model, law: Law) -> String {
    let block = model_block(model, law, "");
    let pair_style = block.lines().find(|l| l.starts_with("pair_style")).unwrap();
    let (models, settings) = match model {
        Model::Eepa => (pair_style.trim_start_matches("pair_style gran ").trim(), ""),
        Model::EdinburghStiffness => (
            "model edinburgh/stiffness tangential history",
            "fixKc on limitForce off",
        ),
    };
    let mut deck = String::from(HEADER);
    deck.push_str(BOX);
    deck.push_str(NEIGHBOUR);
    deck.push_str(&block);
    writeln!(
        deck,
        "fix wall all wall/gran {models} primitive type 1 xplane -2e-3 {settings}"
    )
    .unwrap();
    deck.push_str("timestep 1e-6\nfix integr all nve/sphere\n");
    deck.push_str("create_atoms 1 single -0.99e-3 0 0 units box\n");
    deck.push_str("set atom 1 diameter 2e-3 density 2.5e3 vx -5e-1\n");
    deck.push_str(
        "fix trace all print 1 \"$(step) $(1e-3-(x[1]+2e-3)) $(fx[1]) $(x[1]) $(x[1]) $(vx[1]) $(vx[1])\" file trace.txt screen no\n",
    );
    deck.push_str("run 1500\n");
    deck
}

#[test]
fn wall_contact_equals_edinburgh_stiffness_fixkc() {
    // Undamped the sphere leaves the wall after the adhesive branch; damped (e = 0.5) the
    // wall captures it and it rings on the unloading line.
    let undamped = Law {
        restitution: 1.0,
        ..SEPARATING
    };
    for (law, separates) in [(undamped, true), (SEPARATING, false)] {
        let eepa = trace_of(&wall_deck(Model::Eepa, law), 1);
        let seen = coverage(&eepa, law.k1);
        assert!(
            seen.tension && seen.separated_after_contact == separates,
            "{law:?}: the wall contact missed a branch"
        );
        let native = trace_of(&wall_deck(Model::EdinburghStiffness, law), 1);
        let (worst, at) = max_difference(&eepa, &native);
        eprintln!("wall {law:?}: eepa vs edinburgh/stiffness, largest relative difference {worst:e}");
        assert!(
            worst <= 1e-9,
            "wall: eepa and edinburgh/stiffness differ by {worst:e} at step {at}"
        );
    }
}

/// The plane x = −2 mm as a two-triangle STL mesh, 10 mm square, normal +x.
const PLANE_STL: &str = "solid plane
facet normal 1 0 0
 outer loop
  vertex -0.002 -0.005 -0.005
  vertex -0.002 0.005 -0.005
  vertex -0.002 0.005 0.005
 endloop
endfacet
facet normal 1 0 0
 outer loop
  vertex -0.002 -0.005 -0.005
  vertex -0.002 0.005 0.005
  vertex -0.002 -0.005 0.005
 endloop
endfacet
endsolid plane
";

#[test]
fn mesh_wall_contact_equals_edinburgh_stiffness_fixkc() {
    let law = Law {
        restitution: 1.0,
        ..SEPARATING
    };
    let mut traces = Vec::new();
    for model in [Model::Eepa, Model::EdinburghStiffness] {
        let deck = wall_deck(model, law);
        let wall = deck.lines().find(|l| l.starts_with("fix wall")).unwrap().to_string();
        let mesh_wall = wall.replace("primitive type 1 xplane -2e-3", "mesh n_meshes 1 meshes plane");
        // Off the triangles' shared edge, so one triangle carries the contact.
        let deck = deck
            .replace(
                &wall,
                &format!("fix plane all mesh/surface file plane.stl type 1\n{mesh_wall}"),
            )
            .replace(
                "create_atoms 1 single -0.99e-3 0 0",
                "create_atoms 1 single -0.99e-3 1.5e-3 -2.5e-3",
            );
        let dir = tempfile::tempdir().unwrap();
        fs::write(dir.path().join("plane.stl"), PLANE_STL).unwrap();
        let output = run_in(dir.path(), &deck, 1);
        assert!(output.status.success(), "{}\n--- deck ---\n{deck}", text_of(&output));
        traces.push(read_trace(&dir.path().join("trace.txt")));
    }
    let seen = coverage(&traces[0], law.k1);
    assert!(
        seen.tension && seen.separated_after_contact,
        "the mesh contact missed a branch"
    );
    let (worst, at) = max_difference(&traces[0], &traces[1]);
    eprintln!("mesh wall: eepa vs edinburgh/stiffness, largest relative difference {worst:e}");
    assert!(
        worst <= 1e-9,
        "mesh wall: eepa and edinburgh/stiffness differ by {worst:e} at step {at}"
    );
}
