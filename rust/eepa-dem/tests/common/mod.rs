//! Shared helpers: run a deck with eepa-dem and with LIGGGHTS 3.8, read `dump custom` files,
//! and compare them value by value.

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

pub const INSTALL: &str = "install with: apt-get install -y --no-install-recommends liggghts libliggghts-dev libopenmpi-dev";

/// Two atom types (spheres 1, walls 2) under LIGGGHTS' Hertz law with `cdt` rolling friction:
/// the materials of the comparison decks.
pub const HERTZ: &str = "\
fix m1 all property/global youngsModulus peratomtype 5e7 6e7
fix m2 all property/global poissonsRatio peratomtype 0.3 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.6 0.5 0.5 0.4
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.4 0.4 0.3
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.2 0.1 0.1 0.05
pair_style gran model hertz tangential history rolling_friction cdt
pair_coeff * *
";

/// The columns every comparison dump writes, at full precision.
pub const DUMP_COLUMNS: &str = "id x y z vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz";

/// `dump` + `dump_modify` lines for a full-precision dump every step.
pub fn dump_lines(file: &str) -> String {
    let formats = ["%d"].into_iter().chain(std::iter::repeat("%.17g").take(15)).collect::<Vec<_>>().join(" ");
    format!("dump d all custom 1 {file} {DUMP_COLUMNS}\ndump_modify d format \"{formats}\"\n")
}

/// Panics (the test fails, it is not skipped) when LIGGGHTS is not installed.
pub fn require_liggghts() {
    let found = Command::new("sh").arg("-c").arg("command -v liggghts").output().map(|o| o.status.success()).unwrap_or(false);
    assert!(found, "LIGGGHTS 3.8 is needed for this comparison test but `liggghts` is not on PATH; {INSTALL}");
}

/// Run LIGGGHTS on `deck` in `dir`.
pub fn run_liggghts(dir: &Path, deck: &str) {
    require_liggghts();
    std::fs::write(dir.join("in.liggghts"), deck).unwrap();
    let out = Command::new("liggghts")
        .args(["-in", "in.liggghts", "-screen", "/dev/null", "-log", "log.liggghts"])
        .current_dir(dir)
        .output()
        .expect("run liggghts");
    // Lossy: Debian's LIGGGHTS 3.8 follows one error in ten with a "Tip of the day" printed
    // from freed memory (bytes that are not UTF-8), and the error line must still show.
    let log = String::from_utf8_lossy(&std::fs::read(dir.join("log.liggghts")).unwrap_or_default()).into_owned();
    assert!(out.status.success() && !log.contains("ERROR"), "LIGGGHTS failed:\n{log}\n{}", String::from_utf8_lossy(&out.stderr));
}

/// Run eepa-dem on `deck` in `dir`; returns its screen output.
pub fn run_dem(dir: &Path, deck: &str) -> String {
    std::fs::write(dir.join("in.dem"), deck).unwrap();
    let out = assert_cmd::Command::cargo_bin("eepa-dem")
        .unwrap()
        .args(["-in", "in.dem", "-log", "log.dem"])
        .current_dir(dir)
        .output()
        .expect("run eepa-dem");
    let screen = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(out.status.success(), "eepa-dem failed:\n{screen}\n{}", String::from_utf8_lossy(&out.stderr));
    screen
}

/// Rows of a dump by (step, atom ID): the values after the ID.
pub fn read_dump(path: &Path) -> BTreeMap<(u64, u32), Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()));
    let mut out = BTreeMap::new();
    let lines: Vec<&str> = text.lines().collect();
    let mut i = 0;
    let mut step = 0;
    while i < lines.len() {
        if lines[i].starts_with("ITEM: TIMESTEP") {
            step = lines[i + 1].trim().parse().unwrap();
            i += 2;
        } else if lines[i].starts_with("ITEM: ATOMS") {
            i += 1;
            while i < lines.len() && !lines[i].starts_with("ITEM") {
                let v: Vec<&str> = lines[i].split_whitespace().collect();
                if !v.is_empty() {
                    out.insert((step, v[0].parse().unwrap()), v[1..].iter().map(|x| x.parse().unwrap()).collect());
                }
                i += 1;
            }
        } else {
            i += 1;
        }
    }
    out
}

/// The largest relative difference over all steps and values, with a floor of 1e-12 of each
/// column's largest magnitude (so a component that is zero up to rounding in one engine does
/// not count as a relative difference of 1). Also returns how many values were bit-identical.
pub fn compare_dumps(a: &Path, b: &Path) -> (f64, String, usize, usize) {
    let a = read_dump(a);
    let b = read_dump(b);
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "the dumps have different steps or atoms");
    let ncol = a.values().next().map_or(0, |r| r.len());
    let mut scale = vec![0.0f64; ncol];
    for row in a.values().chain(b.values()) {
        for (c, v) in row.iter().enumerate() {
            scale[c] = scale[c].max(v.abs());
        }
    }
    let names: Vec<&str> = DUMP_COLUMNS.split(' ').skip(1).collect();
    let (mut worst, mut at, mut exact, mut total) = (0.0f64, String::new(), 0, 0);
    for (k, ra) in &a {
        let rb = &b[k];
        for c in 0..ncol {
            let (x, y) = (ra[c], rb[c]);
            total += 1;
            if x == y {
                exact += 1;
                continue;
            }
            let d = (x - y).abs() / x.abs().max(y.abs()).max(1e-12 * scale[c]);
            if d > worst {
                worst = d;
                at = format!("step {} atom {} {}: {x:e} vs {y:e}", k.0, k.1, names.get(c).unwrap_or(&"?"));
            }
        }
    }
    (worst, at, exact, total)
}

/// Compare and assert the 1e-10 bound, printing the result for the report.
pub fn assert_same_history(dir: &Path, label: &str) {
    let (worst, at, exact, total) = compare_dumps(&dir.join("dump.liggghts"), &dir.join("dump.dem"));
    println!("{label}: {total} values, {exact} bit-identical, max relative difference {worst:e} {at}");
    assert!(worst <= 1e-10, "{label}: eepa-dem and LIGGGHTS differ by {worst:e} at {at}");
}

/// The common head of every deck: a box of 1 or 2 atom types.
pub fn deck_head(ntypes: usize, lo: f64, hi: f64) -> String {
    format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\n\
         units si\nhard_particles yes\nregion domain block {lo} {hi} {lo} {hi} {lo} {hi} units box\n\
         create_box {ntypes} domain\nneighbor 0.0002 bin\nneigh_modify delay 0\ntimestep 1e-6\n"
    )
}

/// The thermo table of a log file: the rows after the last header that starts with `Step`.
pub fn read_thermo(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()));
    let mut rows = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.first() == Some(&"Step") {
            inside = true;
            continue;
        }
        if inside {
            match words.iter().map(|w| w.parse::<f64>()).collect::<Result<Vec<_>, _>>() {
                Ok(v) if !v.is_empty() => rows.push(v),
                _ => inside = false,
            }
        }
    }
    rows
}

/// Compare two thermo tables column by column (relative, floor 1e-12 of the column's scale).
pub fn assert_same_thermo(dir: &Path, label: &str) {
    let a = read_thermo(&dir.join("log.liggghts"));
    let b = read_thermo(&dir.join("log.dem"));
    assert_eq!(a.len(), b.len(), "{label}: thermo tables differ in length");
    assert!(!a.is_empty(), "{label}: no thermo output");
    let ncol = a[0].len();
    let mut scale = vec![0.0f64; ncol];
    for r in a.iter().chain(b.iter()) {
        for c in 0..ncol {
            scale[c] = scale[c].max(r[c].abs());
        }
    }
    let mut worst = 0.0f64;
    let mut at = String::new();
    for (ra, rb) in a.iter().zip(&b) {
        for c in 0..ncol {
            let (x, y) = (ra[c], rb[c]);
            if x != y {
                let d = (x - y).abs() / x.abs().max(y.abs()).max(1e-12 * scale[c]);
                if d > worst {
                    worst = d;
                    at = format!("step {} column {}: {x:e} vs {y:e}", ra[0], c + 1);
                }
            }
        }
    }
    println!("{label} thermo: {} rows x {ncol} columns, max relative difference {worst:e} {at}", a.len());
    assert!(worst <= 1e-10, "{label}: thermo differs by {worst:e} at {at}");
}

/// Compare the files `dir/{a}*` with `dir/{b}*` (same suffixes) byte for byte; returns how
/// many pairs there were. Panics on the first difference, naming the file and the line.
pub fn same_vtk_files(dir: &Path, a: &str, b: &str) -> usize {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|n| n.strip_prefix(a).map(String::from))
        .collect();
    names.sort();
    for suffix in &names {
        let (x, y) = (dir.join(format!("{a}{suffix}")), dir.join(format!("{b}{suffix}")));
        let (x, y) = (std::fs::read_to_string(&x).unwrap(), std::fs::read_to_string(&y).unwrap_or_else(|e| panic!("{}: {e}", y.display())));
        if x != y {
            let (k, (l, m)) = x.lines().zip(y.lines()).enumerate().find(|(_, (l, m))| l != m).unwrap_or((0, ("(length)", "(length)")));
            panic!("{a}{suffix} and {b}{suffix} differ first at line {}:\n{l}\n{m}", k + 1);
        }
    }
    names.len()
}
