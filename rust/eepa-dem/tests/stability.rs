//! Stability on hard cases, in eepa-dem: each test states the expected behaviour and asserts
//! it. The time-step decks are `inputs/stability/in.floor` and `in.trapped` (an elastic eepa
//! contact, k1 = k2 = 2.5e4 N/m, no damping: a closed system whose energy is
//! ½ m v² + m g z + ½ k δ²), run at 0.5, 0.9 and 1.1 × the engine's stable estimate of the
//! sphere–wall contact, 2 √(m/k).
//!
//! Velocity Verlet on a linear spring of angular frequency ω with step h conserves exactly
//! the shadow energy ½ m v² + ½ k (1 − ω²h²/4) (z − z_eq)², so below the limit the true energy
//! oscillates within [I, I / (1 − ω²h²/4)] and never drifts; both are asserted.

use std::path::{Path, PathBuf};

use assert_cmd::Command;

/// The paper's sphere: radius, m; density, kg/m³; the elastic contact's stiffness, N/m.
const R: f64 = 5e-4;
const RHO: f64 = 4350.0;
const K: f64 = 2.5e4;

fn mass() -> f64 {
    RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3)
}

/// eepa-dem's estimate for the sphere–wall contact: 2 √(m*/k2), m* = m at a wall.
fn wall_estimate() -> f64 {
    2.0 * (mass() / K).sqrt()
}

fn decks() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../inputs/stability")
}

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
    /// (z, vz) of atom 1, one row per dumped step.
    rows: Vec<(f64, f64)>,
    dump: String,
}

/// Run deck `name` of inputs/stability in a temporary folder with `vars`.
fn run(name: &str, vars: &[(&str, String)]) -> Run {
    let dir = tempfile::tempdir().unwrap();
    for f in ["materials-elastic.in", name] {
        std::fs::copy(decks().join(f), dir.path().join(f)).unwrap();
    }
    let mut args = vec!["-in".to_string(), name.to_string(), "-log".into(), "none".into()];
    for (k, v) in vars {
        args.extend(["-var".to_string(), k.to_string(), v.clone()]);
    }
    let out = Command::cargo_bin("eepa-dem").unwrap().args(&args).current_dir(dir.path()).output().unwrap();
    let dump = std::fs::read_to_string(dir.path().join("dump.txt")).unwrap_or_default();
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into(),
        stderr: String::from_utf8_lossy(&out.stderr).into(),
        rows: dump_rows(&dump),
        dump,
    }
}

/// (z, vz) of every `ITEM: ATOMS` block of a dump with columns id z vz.
pub fn dump_rows(dump: &str) -> Vec<(f64, f64)> {
    let lines: Vec<&str> = dump.lines().collect();
    let mut rows = Vec::new();
    for (k, l) in lines.iter().enumerate() {
        if l.starts_with("ITEM: ATOMS") {
            if let Some(row) = lines.get(k + 1) {
                let v: Vec<f64> = row.split_whitespace().skip(1).map(|w| w.parse().unwrap()).collect();
                rows.push((v[0], v[1]));
            }
        }
    }
    rows
}

/// Shadow energy I, J, of a linear oscillator (stiffness k_sys, equilibrium z_eq) at step h.
fn shadow(rows: &[(f64, f64)], k_sys: f64, z_eq: f64, h: f64) -> Vec<f64> {
    let m = mass();
    let c = 1.0 - k_sys / m * h * h / 4.0;
    rows.iter().map(|&(z, v)| 0.5 * m * v * v + 0.5 * k_sys * c * (z - z_eq).powi(2)).collect()
}

/// The oscillation's true energy above its rest state, J: ½ m v² + ½ k_sys (z − z_eq)² (the
/// total ½ m v² + m g z + ½ k δ² minus its value at rest, for a contact that stays closed).
fn energy(rows: &[(f64, f64)], k_sys: f64, z_eq: f64) -> Vec<f64> {
    rows.iter().map(|&(z, v)| 0.5 * mass() * v * v + 0.5 * k_sys * (z - z_eq).powi(2)).collect()
}

fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// Below the stable step (0.5 and 0.9 × 2√(m/k)) the sphere on the floor conserves its shadow
/// energy to 1e-9, its energy stays within the Verlet bound I/(1 − ω²h²/4), the last third of
/// the run reaches no higher than the first, and it never leaves the floor.
#[test]
fn sphere_on_a_floor_below_the_stable_step_keeps_its_energy() {
    let g = K * 0.01 * R / mass();
    let z_eq = R - 0.01 * R;
    for f in [0.5, 0.9] {
        let h = f * wall_estimate();
        let r = run("in.floor", &[("dt", format!("{h:e}")), ("steps", "3000".into()), ("g", format!("{g:e}"))]);
        assert_eq!(r.code, 0, "{f}: {}{}", r.stdout, r.stderr);
        assert!(!r.stdout.contains("WARNING"), "{f} x the estimate must not be warned about: {}", r.stdout);
        assert_eq!(r.rows.len(), 3001);
        assert!(r.rows.iter().all(|&(z, _)| z < R), "{f}: the sphere left the floor");
        let i = shadow(&r.rows, K, z_eq, h);
        let drift = i.iter().map(|x| (x - i[0]).abs()).fold(0.0, f64::max) / i[0];
        assert!(drift < 1e-9, "{f}: shadow energy drifts by {drift:e}");
        let e = energy(&r.rows, K, z_eq);
        let bound = i[0] / (1.0 - (h / wall_estimate()).powi(2));
        assert!(max(&e) <= bound * (1.0 + 1e-9), "{f}: energy {} above the Verlet bound {bound}", max(&e));
        let third = e.len() / 3;
        assert!(max(&e[2 * third..]) <= max(&e[..third]) * 1.001, "{f}: energy grows");
        println!("floor {f} x: shadow drift {drift:.1e}, energy max/initial {:.3}", max(&e) / e[0]);
    }
}

/// Above it (1.1 × 2√(m/k)) the oscillation grows, the sphere bounces higher each time, and
/// the detector stops the run before the sphere leaves the box or any value turns NaN: one
/// error line naming the step, atom 1, what was exceeded and dt against the wall's estimate.
#[test]
fn sphere_on_a_floor_above_the_stable_step_is_stopped_and_reported() {
    let g = K * 0.01 * R / mass();
    let r = run("in.floor", &[("dt", format!("{:e}", 1.1 * wall_estimate())), ("steps", "3000".into()), ("g", format!("{g:e}"))]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    let lines: Vec<&str> = r.stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{}", r.stderr);
    let e = lines[0];
    for part in ["in.floor:", "run:", "unstable run at step", "atom 1 ", "the limit is", "1.1 x the stable estimate", "fix floor", "reduce the time step"] {
        assert!(e.contains(part), "'{e}' lacks '{part}'");
    }
    assert!(r.rows.len() < 3001 && r.rows.len() > 5, "stopped after {} steps", r.rows.len());
    let lower = r.dump.to_lowercase();
    assert!(!lower.contains("nan") && !lower.contains("inf"), "the dump holds non-finite values");
    println!("floor 1.1 x: {e}");
}

/// A sphere trapped between two walls has two springs in parallel: its true limit is
/// 2√(m/2k) = 0.707 × the one-contact estimate. At 0.5 × it conserves its shadow energy (with
/// 2k); at 0.9 × — below the estimate, above the true limit — its energy grows more than
/// tenfold without any warning (a documented limit of per-contact estimates: the particle
/// loses one wall and rattles, bounded, so no contact ever exceeds the detector's limits);
/// at 1.1 × the detector stops the run.
#[test]
fn trapped_sphere_is_unstable_below_the_one_contact_estimate() {
    let z_eq = 0.00099 / 2.0;
    let h = 0.5 * wall_estimate();
    let r = run("in.trapped", &[("dt", format!("{h:e}")), ("steps", "3000".into())]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let i = shadow(&r.rows, 2.0 * K, z_eq, h);
    let drift = i.iter().map(|x| (x - i[0]).abs()).fold(0.0, f64::max) / i[0];
    assert!(drift < 1e-9, "0.5 x: shadow energy drifts by {drift:e}");

    let r = run("in.trapped", &[("dt", format!("{:e}", 0.9 * wall_estimate())), ("steps", "3000".into())]);
    assert_eq!(r.code, 0, "0.9 x is not detected (bounded rattle): {}{}", r.stdout, r.stderr);
    let walls = |&(z, v): &(f64, f64)| {
        let (d1, d2) = ((R - z).max(0.0), (z + R - 0.00099).max(0.0));
        0.5 * mass() * v * v + 0.5 * K * (d1 * d1 + d2 * d2)
    };
    let e: Vec<f64> = r.rows.iter().map(walls).collect();
    let growth = max(&e) / e[0];
    assert!(growth > 10.0 && growth < 1e3, "0.9 x: energy grew {growth}-fold");
    println!("trapped 0.9 x: energy grows {growth:.1}-fold, bounded, not detected");

    let r = run("in.trapped", &[("dt", format!("{:e}", 1.1 * wall_estimate())), ("steps", "3000".into())]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    assert!(r.stderr.contains("unstable run at step") && r.stderr.contains("atom 1 "), "{}", r.stderr);
    assert!(!r.dump.to_lowercase().contains("nan"));
    println!("trapped 1.1 x: {}", r.stderr.trim());
}
