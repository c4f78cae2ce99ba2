//! Stability on hard cases in LIGGGHTS 3.8: `model eepa` through the plugin on the time-step
//! decks of `inputs/stability` (the same decks eepa-dem's `tests/stability.rs` runs), and
//! LIGGGHTS' own `edinburgh` model (fixKc off) where it is reported to hang.
//!
//! Findings pinned here (see validation/stability.md):
//! - below the stable step (0.5, 0.9 × 2√(m/k)) a sphere on an elastic eepa floor conserves
//!   Verlet's shadow energy to 1e-9 in LIGGGHTS as in eepa-dem;
//! - above it (1.1 ×) the shim's detector stops the run with error->one, naming the step, the
//!   atom, what was exceeded and the contact's stable estimate, in the screen output and in
//!   the log, before any NaN;
//! - `edinburgh` with UnloadingStiffness < 1 never finishes its first contact step (killed
//!   after 8 s; the same deck with ratio 2 takes a fraction of a second), while eepa refuses
//!   k2 < k1 with a message naming the property, and both stay finite for ratios ≥ 1.
//!
//! These tests need Debian's LIGGGHTS; without it they fail with the install command.

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{launcher, read_log, INSTALL};


const R: f64 = 5e-4;
const RHO: f64 = 4350.0;
const K: f64 = 2.5e4;

fn mass() -> f64 {
    RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3)
}

fn wall_estimate() -> f64 {
    2.0 * (mass() / K).sqrt()
}

fn decks() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../inputs/stability")
}

fn require_liggghts() {
    let found = Command::new("sh").arg("-c").arg("command -v liggghts").output();
    assert!(found.map(|o| o.status.success()).unwrap_or(false), "`liggghts` is not installed; install it with {INSTALL}");
}

/// A temporary folder holding every deck of inputs/stability.
fn deck_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for entry in fs::read_dir(decks()).unwrap() {
        let path = entry.unwrap().path();
        fs::copy(&path, dir.path().join(path.file_name().unwrap())).unwrap();
    }
    dir
}

fn args(deck: &str, vars: &[(&str, String)]) -> Vec<String> {
    let mut a = vec!["-in".to_string(), deck.to_string(), "-log".into(), "log.liggghts".into()];
    for (k, v) in vars {
        a.extend(["-var".to_string(), k.to_string(), v.clone()]);
    }
    a
}

/// The plugin's LIGGGHTS on `deck` in `dir`.
fn run_eepa(dir: &Path, deck: &str, vars: &[(&str, String)]) -> Output {
    require_liggghts();
    Command::new(launcher()).args(args(deck, vars)).current_dir(dir).output().expect("start the launcher")
}

/// (x or z, velocity) of atom 1 in each dumped step (columns id, position, velocity, ...).
fn atom1_rows(dump: &str) -> Vec<(f64, f64)> {
    let lines: Vec<&str> = dump.lines().collect();
    let mut rows = Vec::new();
    for (k, l) in lines.iter().enumerate() {
        if l.starts_with("ITEM: ATOMS") {
            for row in lines[k + 1..].iter().take_while(|r| !r.starts_with("ITEM")) {
                let v: Vec<f64> = row.split_whitespace().map(|w| w.parse().unwrap()).collect();
                if v[0] == 1.0 {
                    rows.push((v[1], v[2]));
                }
            }
        }
    }
    rows
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// Below the stable step the sphere on the floor conserves the shadow energy
/// ½ m v² + ½ k (1 − ω²h²/4)(z − z_eq)² to 1e-9 in LIGGGHTS + eepa, as in eepa-dem.
#[test]
fn eepa_in_liggghts_below_the_stable_step_keeps_its_energy() {
    let g = K * 0.01 * R / mass();
    let z_eq = R - 0.01 * R;
    for f in [0.5, 0.9] {
        let dir = deck_dir();
        let h = f * wall_estimate();
        let out = run_eepa(dir.path(), "in.floor", &[("dt", format!("{h:e}")), ("steps", "3000".into()), ("g", format!("{g:e}"))]);
        assert!(out.status.success(), "{f}: {}", text(&out));
        let rows = atom1_rows(&fs::read_to_string(dir.path().join("dump.txt")).unwrap());
        assert_eq!(rows.len(), 3001);
        let c = 1.0 - K / mass() * h * h / 4.0;
        let shadow: Vec<f64> = rows.iter().map(|&(z, v)| 0.5 * mass() * v * v + 0.5 * K * c * (z - z_eq).powi(2)).collect();
        let drift = shadow.iter().map(|x| (x - shadow[0]).abs()).fold(0.0, f64::max) / shadow[0];
        assert!(drift < 1e-9, "{f}: shadow energy drifts by {drift:e}");
        println!("LIGGGHTS + eepa floor {f} x: shadow drift {drift:.1e}");
    }
}

/// Above it (1.1 ×) the shim stops the run on the sphere's floor contact (bouncing higher
/// each time) and on the trapped sphere's walls, with the message in the screen output and
/// the log, and no NaN in the dump.
#[test]
fn eepa_in_liggghts_above_the_stable_step_is_stopped_and_reported() {
    let g = K * 0.01 * R / mass();
    let dt = format!("{:e}", 1.1 * wall_estimate());
    for (deck, vars) in [
        ("in.floor", vec![("dt", dt.clone()), ("steps", "3000".to_string()), ("g", format!("{g:e}"))]),
        ("in.trapped", vec![("dt", dt.clone()), ("steps", "3000".to_string())]),
    ] {
        let dir = deck_dir();
        let out = run_eepa(dir.path(), deck, &vars);
        assert!(!out.status.success(), "{deck}: the unstable run finished");
        let screen = text(&out);
        let line = screen.lines().find(|l| l.contains("ERROR")).unwrap_or_else(|| panic!("{deck}: no error line in\n{screen}"));
        for part in ["eepa (model eepa): unstable run at step", "atom 1 with a wall", "the limit is", "1.1 x this contact's stable estimate", "reduce the time step"] {
            assert!(line.contains(part), "{deck}: '{line}' lacks '{part}'");
        }
        let log = read_log(&dir.path().join("log.liggghts"));
        assert!(log.contains("unstable run at step"), "{deck}: the log lacks the message");
        let dump = fs::read_to_string(dir.path().join("dump.txt")).unwrap_or_default().to_lowercase();
        assert!(!dump.contains("nan") && !dump.contains("inf"), "{deck}: non-finite values in the dump");
        println!("LIGGGHTS + eepa {deck} 1.1 x: {line}");
    }
}

/// Runs Debian's `liggghts` on `deck` with `vars`, killed (SIGKILL: LIGGGHTS catches SIGTERM
/// and then waits for a step that never ends) if it has not finished within `limit`.
/// Returns the exit status, or `None` when it had to be killed.
fn liggghts_within(dir: &Path, deck: &str, vars: &[(&str, String)], limit: Duration) -> Option<std::process::ExitStatus> {
    require_liggghts();
    let mut child = Command::new("liggghts")
        .args(args(deck, vars))
        .args(["-screen", "/dev/null"])
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start liggghts");
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return Some(status);
        }
        if start.elapsed() > limit {
            child.kill().unwrap();
            child.wait().unwrap();
            return None;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// The last step of the thermo table (the deck flushes the log at each thermo line).
fn last_thermo_step(log: &str) -> Option<u64> {
    let mut inside = false;
    let mut last = None;
    for line in log.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.first() == Some(&"Step") {
            inside = true;
        } else if inside {
            match words.first().and_then(|w| w.parse().ok()) {
                Some(step) if words.len() == 3 => last = Some(step),
                _ => inside = false,
            }
        }
    }
    last
}

/// LIGGGHTS' `edinburgh` with UnloadingStiffness 0.5 hangs in the first contact step: the
/// spheres touch at step ~200 of 2000, the log (flushed every 20 steps) stops there and the
/// process is still spinning after 8 s, while the same deck with ratio 2 finishes. eepa
/// refuses k2 = 0.5 k1 before the run with a message naming the property and the rule.
#[test]
fn edinburgh_hangs_for_unloading_ratio_below_one_where_eepa_refuses_it() {
    let limit = Duration::from_secs(8);
    let dir = deck_dir();
    let status = liggghts_within(dir.path(), "in.edinburgh-impact", &[("ratio", "2".into())], limit);
    assert!(status.is_some_and(|s| s.success()), "edinburgh ratio 2 should finish: {status:?}");

    let dir = deck_dir();
    let status = liggghts_within(dir.path(), "in.edinburgh-impact", &[("ratio", "0.5".into())], limit);
    assert!(status.is_none(), "edinburgh ratio 0.5 was expected to hang (finding), but it ended: {status:?}");
    let log = read_log(&dir.path().join("log.liggghts"));
    let last = last_thermo_step(&log).expect("thermo lines before the hang");
    assert!((100..400).contains(&last), "edinburgh stopped advancing at step {last}, expected at the first contact (~200)");
    println!("edinburgh ratio 0.5: hung at the first contact, last thermo step {last}, killed after {limit:?}");

    let dir = deck_dir();
    let out = run_eepa(dir.path(), "in.edinburgh-impact", &[("model", "eepa".into()), ("ratio", "0.5".into())]);
    assert!(!out.status.success());
    let screen = text(&out);
    assert!(
        screen.contains("property eepaUnloadingStiffness") && screen.contains("k2 >= k1"),
        "eepa should refuse k2 < k1 by name:\n{screen}"
    );
}

/// For unloading ratios 1, 2 and 25 the same head-on impact stays finite in both models,
/// and neither gives the spheres back more speed than they came with.
#[test]
fn edinburgh_and_eepa_stay_finite_and_bounded_for_unloading_ratios_from_one() {
    for ratio in ["1", "2", "25"] {
        for model in ["edinburgh", "eepa"] {
            let dir = deck_dir();
            let vars = [("model", model.to_string()), ("ratio", ratio.to_string())];
            let ok = if model == "eepa" {
                run_eepa(dir.path(), "in.edinburgh-impact", &vars).status.success()
            } else {
                liggghts_within(dir.path(), "in.edinburgh-impact", &vars, Duration::from_secs(30)).is_some_and(|s| s.success())
            };
            assert!(ok, "{model} ratio {ratio} failed");
            let rows = atom1_rows(&fs::read_to_string(dir.path().join("dump.txt")).unwrap());
            assert!(rows.iter().all(|(x, v)| x.is_finite() && v.is_finite()), "{model} {ratio}: non-finite");
            let fastest = rows.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
            assert!(fastest <= 0.5 * (1.0 + 1e-9), "{model} {ratio}: atom 1 reached {fastest} m/s > 0.5");
            println!("{model} ratio {ratio}: rebound speed {:.4} m/s", rows.last().unwrap().1.abs());
        }
    }
}
