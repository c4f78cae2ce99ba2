//! Side-by-side throughput of eepa-dem and LIGGGHTS 3.8 on a dense 2,500-sphere packing
//! (the paper's consolidation-stage material: edinburgh/stiffness fixKc on, tangential
//! history, rolling_friction cdt, Hertz walls, dt 1e-6 s).
//!
//! ```text
//! cargo run --release -p eepa-dem --example bench_dense -- [--settle N] [--steps M] [--repeat K] [--model edinburgh|eepa]
//! cargo run --release -p eepa-dem --example bench_dense -- --features [--repeat K] [--steps M]
//! ```
//!
//! 1. A loose random fill in a 6.5 mm cylinder settles under gravity for N steps (eepa-dem).
//! 2. The settled positions become a deck both engines run: `run 1000` to set up and warm up,
//!    then `run M`, whose LIGGGHTS-style "Loop time" is read.
//! 3. K rounds, each running every engine once in turn (LIGGGHTS, eepa-dem on 1 and on 2
//!    threads), so that load from other jobs on a shared machine falls on all of them alike.
//!
//! Prints, per engine, the median and the fastest of the K loop times as particle-steps/s, and
//! the ratios of the medians. `--model eepa` runs the project's law instead (`model eepa
//! tangential history rolling_friction edem`, the paper's decks' choice; LIGGGHTS through
//! target/release/liggghts-eepa, built by `cargo build --release -p eepa-liggghts`).
//!
//! `--features` answers "does a feature the deck does not enable cost anything?": the eepa
//! deck with a mesh platen resting on the packing (`full`: adhesion, tangential history, edem
//! rolling friction, Hertz mesh wall), then the same deck with one feature switched off at a
//! time, then all of them off, each run in eepa-dem (1 thread) and LIGGGHTS + eepa (1 core) in
//! interleaved rounds. Prints a markdown table of medians and of each variant's time relative
//! to `full`. A feature whose code still ran when it is off would show as a variant no faster
//! than `full`.

use std::path::{Path, PathBuf};
use std::process::Command;

const MATERIALS_EEPA: &str = "\
fix m1 all property/global youngsModulus peratomtype 2.6e10 2.6e10
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.7 0.4 0.4 0.4
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.85 0.0 0.0 0.0
fix m6 all property/global eepaLoadingStiffness peratomtypepair 2 1000 1000 1000 1000
fix m7 all property/global eepaUnloadingStiffness peratomtypepair 2 25000 25000 25000 25000
fix m8 all property/global eepaAdhesionStiffness peratomtypepair 2 600 600 600 600
fix m9 all property/global eepaOverlapExponent peratomtypepair 2 1 1 1 1
fix m10 all property/global eepaAdhesionExponent peratomtypepair 2 1 1 1 1
fix m11 all property/global eepaPullOffForce peratomtypepair 2 0 0 0 0
fix m12 all property/global eepaTangentialStiffnessRatio peratomtypepair 2 0.2857142857142857 0.2857142857142857 0.2857142857142857 0.2857142857142857
pair_style gran model eepa tangential history rolling_friction edem
pair_coeff * *
fix base all wall/gran model hertz tangential history primitive type 2 zplane 0.0
fix tube all wall/gran model hertz tangential history primitive type 2 zcylinder 0.0065 0 0
";

const MATERIALS: &str = "\
fix m1 all property/global youngsModulus peratomtype 2.6e10 2.6e10
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.7 0.4 0.4 0.4
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.85 0.0 0.0 0.0
fix m6 all property/global LoadingStiffness peratomtypepair 2 1000 1000 1000 1000
fix m7 all property/global UnloadingStiffness peratomtypepair 2 25 25 25 25
fix m8 all property/global coefficientAdhesionStiffness peratomtypepair 2 0.6 0.6 0.6 0.6
fix m9 all property/global overlapExponent scalar 1
fix m10 all property/global adhesionExponent scalar 1
fix m11 all property/global pullOffForce peratomtypepair 2 0 0 0 0
fix m12 all property/global surfaceEnergy peratomtypepair 2 0 0 0 0
pair_style gran model edinburgh/stiffness tangential history rolling_friction cdt fixKc on limitForce off
pair_coeff * *
fix base all wall/gran model hertz tangential history primitive type 2 zplane 0.0
fix tube all wall/gran model hertz tangential history primitive type 2 zcylinder 0.0065 0 0
";

/// One `--features` variant: what the deck switches off.
struct Variant {
    name: &'static str,
    rolling: bool,
    tangential: bool,
    adhesion: bool,
    mesh: bool,
}

const VARIANTS: [Variant; 6] = [
    Variant { name: "full (adhesion, tangential history, edem rolling, mesh platen)", rolling: true, tangential: true, adhesion: true, mesh: true },
    Variant { name: "rolling friction off", rolling: false, tangential: true, adhesion: true, mesh: true },
    Variant { name: "tangential off", rolling: true, tangential: false, adhesion: true, mesh: true },
    Variant { name: "no adhesion (kadh = 0)", rolling: true, tangential: true, adhesion: false, mesh: true },
    Variant { name: "no mesh walls", rolling: true, tangential: true, adhesion: true, mesh: false },
    Variant { name: "all four off", rolling: false, tangential: false, adhesion: false, mesh: false },
];

/// The eepa materials and models with `v`'s features switched off; a mesh platen resting on
/// the packing's top at `top` (m) when `v.mesh`.
fn variant_materials(v: &Variant, top: f64) -> String {
    let mut m = MATERIALS_EEPA.to_string();
    if !v.rolling {
        m = m.replace("rolling_friction edem", "rolling_friction off");
    }
    if !v.tangential {
        m = m.replace("model eepa tangential history", "model eepa tangential off");
    }
    if !v.adhesion {
        m = m.replace("eepaAdhesionStiffness peratomtypepair 2 600 600 600 600", "eepaAdhesionStiffness peratomtypepair 2 0 0 0 0");
    }
    if v.mesh {
        m.push_str(&format!(
            "fix platen all mesh/surface/stress file platen.stl type 2 move 0.0 0.0 {top:.9e}
             fix platenwall all wall/gran model hertz tangential history mesh n_meshes 1 meshes platen
"
        ));
    }
    m
}

const PLATEN_STL: &str = "solid platen
  facet normal 0 0 1
    outer loop
      vertex -0.01 -0.01 0
      vertex  0.01 -0.01 0
      vertex  0.01  0.01 0
    endloop
  endfacet
  facet normal 0 0 1
    outer loop
      vertex -0.01 -0.01 0
      vertex  0.01  0.01 0
      vertex -0.01  0.01 0
    endloop
  endfacet
endsolid platen
";

fn head(top: f64, materials: &str) -> String {
    format!(
        "atom_style granular\natom_modify map array\nboundary m m m\nnewton off\ncommunicate single vel yes\n\
         units si\nhard_particles yes\nregion domain block -0.0068 0.0068 -0.0068 0.0068 -0.0005 {top:.6} units box\n\
         create_box 2 domain\nneighbor 0.0002 bin\nneigh_modify delay 0\ntimestep 1e-6\n{materials}"
    )
}

fn tail() -> &'static str {
    "set type 1 diameter 0.001 density 4350\nfix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n\
     thermo_style custom step atoms ke\nthermo 1000\nthermo_modify lost ignore norm no\n"
}

/// A loose random fill: non-overlapping spheres with 5 % gaps in the cylinder, falling.
fn fill_deck(settle: u32, dump: &str) -> String {
    let mut seed = 2024u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut pos: Vec<[f64; 3]> = Vec::new();
    let r_max = 6.5e-3 - 0.55e-3;
    let mut z = 0.6e-3;
    while pos.len() < 2500 {
        for _ in 0..4000 {
            if pos.len() >= 2500 {
                break;
            }
            let (x, y) = ((rnd() - 0.5) * 2.0 * r_max, (rnd() - 0.5) * 2.0 * r_max);
            let zz = z + rnd() * 1.5e-3;
            if x * x + y * y > r_max * r_max {
                continue;
            }
            if pos.iter().all(|p| (p[0] - x).powi(2) + (p[1] - y).powi(2) + (p[2] - zz).powi(2) > (1.05e-3f64).powi(2)) {
                pos.push([x, y, zz]);
            }
        }
        z += 1.5e-3;
    }
    let mut s = head(z + 2e-3, MATERIALS);
    for p in &pos {
        s.push_str(&format!("create_atoms 1 single {:.9e} {:.9e} {:.9e} units box\n", p[0], p[1], p[2]));
    }
    s.push_str(tail());
    s.push_str(&format!("velocity all set 0 0 -0.3 units box\ndump d all custom {settle} {dump} id x y z\nrun {settle}\n"));
    s
}

/// The bench deck: the settled positions, then a warm-up run and the measured run.
fn bench_deck(positions: &[[f64; 3]], steps: u32, materials: &str) -> String {
    let top = box_top(positions);
    let mut s = head(top, materials);
    for p in positions {
        s.push_str(&format!("create_atoms 1 single {:.12e} {:.12e} {:.12e} units box\n", p[0], p[1], p[2]));
    }
    s.push_str(tail());
    s.push_str(&format!("run 1000\nrun {steps}\n"));
    s
}

fn box_top(positions: &[[f64; 3]]) -> f64 {
    positions.iter().map(|p| p[2]).fold(0.0, f64::max) + 2e-3
}

fn median(t: &mut [f64]) -> f64 {
    t.sort_by(f64::total_cmp);
    if t.len() % 2 == 1 {
        t[t.len() / 2]
    } else {
        0.5 * (t[t.len() / 2 - 1] + t[t.len() / 2])
    }
}

/// Runs `cmd` in `dir` and returns the loop time its log `log` reports.
fn timed(cmd: &mut Command, dir: &Path, log: &str, name: &str) -> f64 {
    let ok = cmd.current_dir(dir).output().unwrap().status.success();
    assert!(ok, "{name} failed, see {}", dir.join(log).display());
    loop_time(&dir.join(log)).expect("a Loop time line")
}

/// `--features`: every variant in both engines, interleaved, and the table.
fn features(dir: &Path, dem: &Path, launcher: &Path, positions: &[[f64; 3]], steps: u32, repeat: u32) {
    assert!(launcher.exists(), "{} not found: build it with cargo build --release -p eepa-liggghts", launcher.display());
    std::fs::write(dir.join("platen.stl"), PLATEN_STL).unwrap();
    // The platen rests on the highest sphere, so that a few spheres touch it all along.
    let platen_z = positions.iter().map(|p| p[2]).fold(0.0, f64::max) + 0.5e-3 - 1e-6;
    for (i, v) in VARIANTS.iter().enumerate() {
        std::fs::write(dir.join(format!("in.feature{i}")), bench_deck(positions, steps, &variant_materials(v, platen_z))).unwrap();
    }
    if repeat == 0 {
        println!("decks written: {}/in.feature0 … in.feature{} (--repeat 0 runs nothing)", dir.display(), VARIANTS.len() - 1);
        return;
    }
    let mut dem_t = vec![Vec::new(); VARIANTS.len()];
    let mut lig_t = vec![Vec::new(); VARIANTS.len()];
    for round in 0..repeat {
        eprintln!("round {} of {repeat}", round + 1);
        for i in 0..VARIANTS.len() {
            let deck = format!("in.feature{i}");
            let mut c = Command::new(dem);
            c.args(["-threads", "1", "-in", &deck, "-screen", "none", "-log", "log.fdem"]);
            dem_t[i].push(timed(&mut c, dir, "log.fdem", "eepa-dem"));
            let mut c = Command::new(launcher);
            c.args(["-in", &deck, "-screen", "/dev/null", "-log", "log.flig"]);
            lig_t[i].push(timed(&mut c, dir, "log.flig", "LIGGGHTS + eepa"));
        }
    }
    let dem_m: Vec<f64> = dem_t.iter_mut().map(|t| median(t)).collect();
    let lig_m: Vec<f64> = lig_t.iter_mut().map(|t| median(t)).collect();
    let per = |s: f64| 1e9 * s / (positions.len() as f64 * steps as f64);
    println!("\n| deck | eepa-dem (ns/particle-step) | vs full | LIGGGHTS + eepa (ns/particle-step) | vs full | LIGGGHTS / eepa-dem |");
    println!("|---|---|---|---|---|---|");
    for (i, v) in VARIANTS.iter().enumerate() {
        println!(
            "| {} | {:.1} | {:.3} | {:.1} | {:.3} | {:.2} |",
            v.name,
            per(dem_m[i]),
            dem_m[i] / dem_m[0],
            per(lig_m[i]),
            lig_m[i] / lig_m[0],
            lig_m[i] / dem_m[i]
        );
    }
}

fn last_positions(dump: &Path) -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string(dump).expect("read the settle dump");
    let start = text.rfind("ITEM: ATOMS").expect("a snapshot");
    text[start..]
        .lines()
        .skip(1)
        .filter_map(|l| {
            let v: Vec<f64> = l.split_whitespace().filter_map(|w| w.parse().ok()).collect();
            (v.len() == 4).then(|| [v[1], v[2], v[3]])
        })
        .collect()
}

/// The "Loop time of X" of the last run in a log.
fn loop_time(log: &Path) -> Option<f64> {
    let text = std::fs::read_to_string(log).ok()?;
    text.lines().rfind(|l| l.starts_with("Loop time of"))?.split_whitespace().nth(3)?.parse().ok()
}

fn contacts(log: &Path) -> Option<String> {
    let text = std::fs::read_to_string(log).ok()?;
    text.lines().rfind(|l| l.starts_with("Particle-particle contacts")).map(String::from)
}

fn main() {
    let mut settle = 120_000u32;
    let mut steps = 10_000u32;
    let mut repeat = 3u32;
    let mut eepa = false;
    let mut feature_table = false;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    while i < args.len() {
        let value = || args.get(i + 1).and_then(|v| v.parse().ok()).expect("a number after the flag");
        match args[i].as_str() {
            "--settle" => settle = value(),
            "--steps" => steps = value(),
            "--repeat" => repeat = value(),
            "--features" => {
                feature_table = true;
                i += 1;
                continue;
            }
            "--model" => {
                eepa = match args.get(i + 1).map(String::as_str) {
                    Some("eepa") => true,
                    Some("edinburgh") => false,
                    other => panic!("--model eepa|edinburgh, not {other:?}"),
                }
            }
            other => panic!("unknown argument {other} (--settle N --steps M --repeat K --model edinburgh|eepa --features)"),
        }
        i += 2;
    }
    let exe = std::env::current_exe().unwrap();
    let dem: PathBuf = exe.parent().unwrap().parent().unwrap().join("eepa-dem");
    assert!(dem.exists(), "build the binary first: cargo build --release -p eepa-dem ({})", dem.display());
    let dir = std::env::temp_dir().join("eepa-bench-dense");
    std::fs::create_dir_all(&dir).unwrap();

    let packing = dir.join(format!("packing-{settle}.dump"));
    if !packing.exists() {
        eprintln!("settling a random fill for {settle} steps (once; cached in {})", packing.display());
        std::fs::write(dir.join("in.fill"), fill_deck(settle, "settle.dump")).unwrap();
        let ok = Command::new(&dem).args(["-in", "in.fill", "-log", "log.fill", "-screen", "none"]).current_dir(&dir).status().unwrap();
        assert!(ok.success(), "the fill run failed, see {}", dir.join("log.fill").display());
        std::fs::rename(dir.join("settle.dump"), &packing).unwrap();
    }
    let positions = last_positions(&packing);
    let launcher = exe.parent().unwrap().parent().unwrap().join("liggghts-eepa");
    if feature_table {
        let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
        println!("feature variants: {} spheres, {steps} measured steps, {repeat} interleaved rounds; load average {}", positions.len(), load.trim());
        features(&dir, &dem, &launcher, &positions, steps, repeat);
        return;
    }
    std::fs::write(dir.join("in.bench"), bench_deck(&positions, steps, if eepa { MATERIALS_EEPA } else { MATERIALS })).unwrap();
    if repeat == 0 {
        println!("deck written: {} (--repeat 0 times nothing)", dir.join("in.bench").display());
        return;
    }
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "dense deck ({}): {} spheres, {steps} measured steps, {repeat} interleaved rounds; load average {}",
        if eepa { "eepa + history + edem" } else { "edinburgh/stiffness + history + cdt" },
        positions.len(),
        load.trim()
    );

    let mut results: Vec<(String, f64)> = Vec::new();
    let have_liggghts = Command::new("sh").args(["-c", "command -v liggghts"]).output().map(|o| o.status.success()).unwrap_or(false);
    let mut engines: Vec<(String, Command)> = Vec::new();
    if eepa && !launcher.exists() {
        println!("{} not found: build it with cargo build --release -p eepa-liggghts", launcher.display());
    } else if have_liggghts {
        let mut c = Command::new(if eepa { launcher.as_os_str() } else { "liggghts".as_ref() });
        c.args(["-in", "in.bench", "-screen", "/dev/null", "-log", "log.liggghts"]);
        engines.push(("LIGGGHTS 3.8 (1 core)".into(), c));
    } else {
        println!("liggghts not found: install with: apt-get install -y --no-install-recommends liggghts libliggghts-dev libopenmpi-dev");
    }
    for threads in ["1", "2"] {
        let mut c = Command::new(&dem);
        c.args(["-threads", threads, "-in", "in.bench", "-screen", "none", "-log", &format!("log.dem{threads}")]);
        engines.push((format!("eepa-dem ({threads} thread{})", if threads == "1" { "" } else { "s" }), c));
    }
    let log_of = |name: &str| if name.starts_with("LIGGGHTS") { "log.liggghts".to_string() } else { format!("log.dem{}", &name[10..11]) };
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); engines.len()];
    for _ in 0..repeat {
        for ((name, cmd), t) in engines.iter_mut().zip(times.iter_mut()) {
            let log = log_of(name);
            let ok = cmd.current_dir(&dir).output().unwrap().status.success();
            assert!(ok, "{name} failed, see {}", dir.join(&log).display());
            t.push(loop_time(&dir.join(&log)).expect("a Loop time line"));
        }
    }
    for ((name, _), t) in engines.iter().zip(times.iter_mut()) {
        t.sort_by(f64::total_cmp);
        let median = if t.len() % 2 == 1 { t[t.len() / 2] } else { 0.5 * (t[t.len() / 2 - 1] + t[t.len() / 2]) };
        let rate = |s: f64| positions.len() as f64 * steps as f64 / s;
        println!("{name:24} median {median:7.3} s  {:.3e} particle-steps/s   (fastest {:.3} s, {:.3e})", rate(median), t[0], rate(t[0]));
        if let Some(c) = contacts(&dir.join(log_of(name))) {
            println!("{:24} {c}", "");
        }
        results.push((name.clone(), rate(median)));
    }
    if let (Some(one), Some(two)) = (results.iter().find(|(n, _)| n.ends_with("(1 thread)")), results.iter().find(|(n, _)| n.ends_with("threads)"))) {
        println!("eepa-dem 2 threads / 1 thread = {:.2} (medians)", two.1 / one.1);
    }
    if let Some((_, base)) = results.iter().find(|(n, _)| n.starts_with("LIGGGHTS")).cloned() {
        for (name, rate) in results.iter().filter(|(n, _)| !n.starts_with("LIGGGHTS")) {
            println!("{name} / LIGGGHTS = {:.2} (medians)", rate / base);
        }
    }
}
