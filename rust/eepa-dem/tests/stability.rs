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

/// Two spheres of the paper (R 0.5 mm, 4350 kg/m³, law k1 1e3, k2 2.5e4 N/m, kadh `kadh`, no
/// damping, friction 0.5, tangential history) at (x, y) = (−x0, −y0) and (x0, y0), moving
/// at ±(v, 0, 0); dump of id x y z vx vy vz omegaz every step.
fn pair_deck(x0: &str, y0: f64, v: f64, kadh: f64, k2: f64, dt: f64, steps: u32) -> String {
    format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n\
         region domain block -0.005 0.005 -0.005 0.005 -0.005 0.005 units box\ncreate_box 1 domain\n\
         neighbor 0.0002 bin\nneigh_modify delay 0\n\
         fix p1 all property/global eepaLoadingStiffness peratomtypepair 1 1e3\n\
         fix p2 all property/global eepaUnloadingStiffness peratomtypepair 1 {k2:e}\n\
         fix p3 all property/global eepaAdhesionStiffness peratomtypepair 1 {kadh:e}\n\
         fix p4 all property/global eepaOverlapExponent peratomtypepair 1 1\n\
         fix p5 all property/global eepaAdhesionExponent peratomtypepair 1 0\n\
         fix p6 all property/global eepaPullOffForce peratomtypepair 1 0\n\
         fix p7 all property/global eepaTangentialStiffnessRatio peratomtypepair 1 0.2857142857\n\
         fix p8 all property/global coefficientRestitution peratomtypepair 1 1\n\
         fix p9 all property/global coefficientFriction peratomtypepair 1 0.5\n\
         pair_style gran model eepa tangential history\npair_coeff * *\ntimestep {dt:e}\n\
         create_atoms 1 single -{x0} {ny:e} 0 units box\ncreate_atoms 1 single {x0} {y0:e} 0 units box\n\
         set atom 1 diameter 0.001 density 4350 vx {v:e}\nset atom 2 diameter 0.001 density 4350 vx {nv:e}\n\
         fix integr all nve/sphere\n\
         dump d all custom 1 dump.txt id x y z vx vy vz omegaz fx\n\
         dump_modify d format \"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"\nrun {steps}\n",
        ny = -y0,
        nv = -v,
    )
}

/// Rows of a pair dump: per step, [id, x, y, z, vx, vy, vz, omegaz, fx] of atoms 1 and 2.
fn pair_rows(dump: &str) -> Vec<[[f64; 9]; 2]> {
    let lines: Vec<&str> = dump.lines().collect();
    let mut rows = Vec::new();
    for (k, l) in lines.iter().enumerate() {
        if l.starts_with("ITEM: ATOMS") {
            let atom = |r: &str| -> [f64; 9] {
                let v: Vec<f64> = r.split_whitespace().map(|w| w.parse().unwrap()).collect();
                v.try_into().unwrap()
            };
            let (a, b) = (atom(lines[k + 1]), atom(lines[k + 2]));
            rows.push(if a[0] == 1.0 { [a, b] } else { [b, a] });
        }
    }
    rows
}

fn run_pair(deck: &str) -> (i32, String, Vec<[[f64; 9]; 2]>) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.pair"), deck).unwrap();
    let out = Command::cargo_bin("eepa-dem").unwrap().args(["-in", "in.pair", "-log", "none"]).current_dir(dir.path()).output().unwrap();
    let dump = std::fs::read_to_string(dir.path().join("dump.txt")).unwrap_or_default();
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    (out.status.code().unwrap_or(-1), text, pair_rows(&dump))
}

/// A high-speed impact: ±1 m/s at 0.9 × the pair's stable step 2√(m*/k2), so the overlap
/// changes by 2.4e-5 m per step, more than a third of the plastic overlap (about 6.5e-5 m).
/// Expected: no detector stop, no NaN, momentum conserved, and the spheres part with less
/// relative speed than they came with, more than none (a plastic rebound; the continuous
/// law's restitution is √(k1/k2) = 0.2).
#[test]
fn high_speed_impact_with_steps_comparable_to_the_plastic_overlap_rebounds_plastically() {
    let m_eff = mass() / 2.0;
    let dt = 0.9 * 2.0 * (m_eff / 2.5e4).sqrt();
    let (code, text, rows) = run_pair(&pair_deck("0.00052", 0.0, 1.0, 0.0, 2.5e4, dt, 60));
    assert_eq!(code, 0, "{text}");
    let last = rows.last().unwrap();
    assert!(rows.iter().flatten().flatten().all(|v| v.is_finite()));
    assert!((last[0][4] + last[1][4]).abs() < 1e-12, "momentum: {} {}", last[0][4], last[1][4]);
    let peak = rows.iter().map(|r| 1e-3 - (r[1][1] - r[0][1])).fold(0.0, f64::max);
    let per_step = 2.0 * dt;
    assert!(per_step > 0.3 * (1.0 - 1.0 / 25.0) * peak, "the step {per_step:e} is not comparable to the plastic overlap of {peak:e}");
    let e = (last[1][4] - last[0][4]) / 2.0;
    assert!(1e-3 - (last[1][1] - last[0][1]) < 0.0, "the spheres did not part");
    assert!(e > 0.0 && e < 1.0, "restitution {e}");
    println!("impact at 0.9 x: peak overlap {peak:.3e} m, {per_step:.2e} m per step, restitution {e:.3}");
}

/// A grazing contact: the spheres pass with a closest overlap of 1e-7 m (0.02 % of the radius)
/// and friction. Expected: finite, they keep moving past each other, and the kinetic energy
/// (translation and spin) never exceeds the initial.
#[test]
fn grazing_contact_neither_creates_energy_nor_stops_the_spheres() {
    let y0 = 0.5 * (1e-3 - 1e-7);
    let (code, text, rows) = run_pair(&pair_deck("0.0006", y0, 0.5, 600.0, 2.5e4, 1e-6, 3000));
    assert_eq!(code, 0, "{text}");
    let m = mass();
    let inertia = 0.4 * m * R * R;
    let ke = |r: &[[f64; 9]; 2]| r.iter().map(|a| 0.5 * m * (a[4] * a[4] + a[5] * a[5] + a[6] * a[6]) + 0.5 * inertia * a[7] * a[7]).sum::<f64>();
    let k0 = ke(&rows[0]);
    let touched = rows.iter().any(|r| r[0][8] != 0.0);
    assert!(touched, "the spheres never touched");
    for r in &rows {
        assert!(ke(r) <= k0 * (1.0 + 1e-12), "kinetic energy grew to {} from {k0}", ke(r));
    }
    let last = rows.last().unwrap();
    assert!(last[0][1] > 0.0 && last[1][1] < 0.0 && last[0][4] > 0.4, "the spheres did not pass: {last:?}");
}

/// Exactly touching spheres at rest (r = R1 + R2 to the last bit) feel nothing; moved one
/// unit in the last place closer (an overlap of about 1e-19 m) they feel a finite, repulsive
/// force of about k1 δ. Neither run stops, and nothing is NaN.
#[test]
fn zero_and_ulp_overlaps_in_a_deck() {
    let (code, text, rows) = run_pair(&pair_deck("0.0005", 0.0, 0.0, 600.0, 2.5e4, 1e-6, 20));
    assert_eq!(code, 0, "{text}");
    assert!(rows.iter().all(|r| r[0][8] == 0.0 && r[0][1] == -0.0005 && r[1][1] == 0.0005), "touching spheres moved");
    let closer = f64::from_bits(0.0005f64.to_bits() - 1);
    let (code, text, rows) = run_pair(&pair_deck(&format!("{closer:e}"), 0.0, 0.0, 600.0, 2.5e4, 1e-6, 20));
    assert_eq!(code, 0, "{text}");
    let f = rows[0][0][8];
    assert!(f < 0.0 && f > -1e-12, "force on atom 1 at an overlap of one ulp: {f:e}");
    assert!(rows.iter().flatten().flatten().all(|v| v.is_finite()));
}

/// eepa refuses an unloading stiffness below the loading one before the run, naming the
/// parameter, the type pair and the rule (LIGGGHTS' own edinburgh hangs on it: see
/// eepa-liggghts' tests).
#[test]
fn unloading_stiffness_below_loading_is_refused_by_name() {
    let (code, text, _) = run_pair(&pair_deck("0.00052", 0.0, 1.0, 0.0, 500.0, 1e-6, 10));
    assert_eq!(code, 1, "{text}");
    for part in ["in.pair:30: run:", "model eepa: type pair 1 1", "unloading_stiffness = 5e2", "k2 >= k1"] {
        assert!(text.contains(part), "{part}: {text}");
    }
}

/// The detector's exact check runs only when the margin is used up: in 3000 quiet steps of
/// the sphere on the floor (0.5 × the estimate) it runs a few dozen times, not 3000.
#[test]
fn the_exact_check_runs_only_when_its_margin_is_used_up() {
    let dir = tempfile::tempdir().unwrap();
    for f in ["materials-elastic.in", "in.floor"] {
        std::fs::copy(decks().join(f), dir.path().join(f)).unwrap();
    }
    let g = K * 0.01 * R / mass();
    let wrapper = format!("variable dt index {:e}\nvariable steps index 3000\nvariable g index {g:e}\ninclude in.floor\n", 0.5 * wall_estimate());
    std::fs::write(dir.path().join("in.wrapper"), wrapper).unwrap();
    let mut out = eepa_dem::console::Output::default();
    out.screen = None;
    let mut engine = eepa_dem::Engine::new(out);
    let cwd = std::env::current_dir().unwrap();
    std::env::set_current_dir(dir.path()).unwrap();
    let result = eepa_deck::Interpreter::new().run_file("in.wrapper", &mut engine);
    std::env::set_current_dir(cwd).unwrap();
    assert!(result.is_ok(), "{:?}", result.err());
    assert_eq!(engine.step, 3000);
    let checks = engine.state.stability.checks();
    assert!((1..=150).contains(&checks), "{checks} exact checks in 3000 steps");
    println!("{checks} exact checks in 3000 steps");
}
