//! What the cross-engine tests share: Debian's LIGGGHTS + eepa on 1 or more ranks, eepa-dem
//! in this process, a per-step dump of every sphere, and two spinning spheres colliding.

#![allow(dead_code)]

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub const INSTALL: &str = "scripts/install-deps (or: apt-get install -y --no-install-recommends liggghts libliggghts-dev libopenmpi-dev openmpi-bin)";

pub fn launcher() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_liggghts-eepa"))
}

/// Runs `deck` (written to `dir/deck.in`) with LIGGGHTS + eepa on `ranks` ranks.
pub fn liggghts(dir: &Path, deck: &str, ranks: u32) -> Output {
    fs::write(dir.join("deck.in"), deck).unwrap();
    let mut command = if ranks > 1 {
        let mut c = Command::new("mpirun");
        c.args(["--allow-run-as-root", "--oversubscribe", "-np", &ranks.to_string()]).arg(launcher());
        c
    } else {
        Command::new(launcher())
    };
    let out = command
        .current_dir(dir)
        .args(["-in", "deck.in", "-log", "log.liggghts", "-screen", "/dev/null"])
        .output()
        .unwrap_or_else(|e| panic!("cannot start {} ({e}); LIGGGHTS + MPI need: {INSTALL}", launcher().display()));
    out
}

/// `dir/log.liggghts`, with bytes that are not UTF-8 replaced: Debian's LIGGGHTS 3.8 follows
/// one `ERROR:` line in ten (seeded by the clock) with a "Tip of the day" printed from freed
/// memory, and a strict read would lose the error line a test looks for.
pub fn log_of(dir: &Path) -> String {
    read_log(&dir.join("log.liggghts"))
}

/// A log's text (nothing if absent), with bytes that are not UTF-8 replaced (see [`log_of`]).
pub fn read_log(path: &Path) -> String {
    String::from_utf8_lossy(&fs::read(path).unwrap_or_default()).into_owned()
}

/// Runs `deck` in eepa-dem (in this process: the code of the `eepa-dem` binary), in `dir`
/// (the deck writes its files under absolute paths).
pub fn eepa_dem(dir: &Path, deck: &str) -> bool {
    let path = dir.join("deck.dem");
    fs::write(&path, deck).unwrap();
    let args = ["-in", path.to_str().unwrap(), "-log", "none", "-screen", "none"];
    eepa_dem::cli::main(args.iter().map(|s| s.to_string()).collect()) == std::process::ExitCode::SUCCESS
}

pub const HEAD: &str = "atom_style granular
atom_modify map array sort 0 0
boundary f f f
newton off
communicate single vel yes
units si
";

pub fn dump_lines(file: &Path) -> String {
    let columns = "id x y z vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz";
    let formats = ["%d"].into_iter().chain(std::iter::repeat("%.17g").take(15)).collect::<Vec<_>>().join(" ");
    format!("dump d all custom 1 {} {columns}\ndump_modify d sort id format \"{formats}\"\n", file.display())
}

/// The same deck in both engines; their dumps must be the same bytes (returned).
pub fn assert_engines_agree(label: &str, deck: impl Fn(&Path) -> String) -> String {
    let dir = tempfile::tempdir().unwrap();
    let (lig, dem) = (dir.path().join("dump.liggghts"), dir.path().join("dump.dem"));
    let out = liggghts(dir.path(), &deck(&lig), 1);
    assert!(out.status.success(), "{label}: LIGGGHTS failed:\n{}", log_of(dir.path()));
    assert!(eepa_dem(dir.path(), &deck(&dem)), "{label}: eepa-dem failed");
    let (a, b) = (fs::read_to_string(&lig).unwrap(), fs::read_to_string(&dem).unwrap());
    assert!(a.lines().count() > 100, "{label}: short dump");
    if a != b {
        let (k, (x, y)) = a.lines().zip(b.lines()).enumerate().find(|(_, (x, y))| x != y).unwrap();
        panic!("{label}: the dumps differ first at line {k}:\nLIGGGHTS + eepa: {x}\neepa-dem:        {y}");
    }    a
}

/// Two spheres, the first spinning, colliding obliquely: `pair` is the pair style's model
/// part, `materials` its properties.
pub fn two_spheres(dump: &Path, pair: &str, materials: &str, x2: f64, v: f64, steps: u32) -> String {
    format!(
        "{HEAD}region box block -0.01 0.01 -0.004 0.004 -0.004 0.004 units box
create_box 1 box
neighbor 0.0002 bin
neigh_modify delay 0
{materials}
pair_style gran {pair}
pair_coeff * *
timestep 1e-6
create_atoms 1 single 0 0 0 units box
create_atoms 1 single {x2:e} 0.00012 0.00003 units box
set atom 1 diameter 0.001 density 4350 vx {v:e} vy 0.004 omegaz 10 omegax -3
set atom 2 diameter 0.0012 density 3000 vx {v2:e} omegay 4
fix integr all nve/sphere
{dump}thermo 500
run {steps}
",
        v2 = v - 0.1,
        dump = dump_lines(dump)
    )
}

pub const EEPA: &str = "\
fix m1 all property/global youngsModulus peratomtype 2.6e10
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.7
fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.85
fix m6 all property/global eepaLoadingStiffness peratomtypepair 1 1000
fix m7 all property/global eepaUnloadingStiffness peratomtypepair 1 25000
fix m8 all property/global eepaAdhesionStiffness peratomtypepair 1 600
fix m9 all property/global eepaOverlapExponent peratomtypepair 1 1
fix m10 all property/global eepaAdhesionExponent peratomtypepair 1 1
fix m11 all property/global eepaPullOffForce peratomtypepair 1 0
fix m12 all property/global eepaTangentialStiffnessRatio peratomtypepair 1 0.2857142857142857";

