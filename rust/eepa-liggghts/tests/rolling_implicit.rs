//! `rolling_friction edem/implicit` in Debian's LIGGGHTS (with the plugin's
//! `fix eepa/rolling/implicit`) against eepa-dem, bit for bit: a spin-down on a Hertz floor,
//! two spinning spheres colliding with the paper's law and with LIGGGHTS' own Hertz law; the
//! same deck on two MPI ranks against one, with the contact crossing the processor boundary;
//! and the errors a deck meets (the pass missing at a wall, removed with `unfix`).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const INSTALL: &str = "apt-get install -y --no-install-recommends liggghts libliggghts-dev libopenmpi-dev openmpi-bin";

fn launcher() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_liggghts-eepa"))
}

/// Runs `deck` (written to `dir/deck.in`) with LIGGGHTS + eepa on `ranks` ranks.
fn liggghts(dir: &Path, deck: &str, ranks: u32) -> Output {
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

fn log_of(dir: &Path) -> String {
    fs::read_to_string(dir.join("log.liggghts")).unwrap_or_default()
}

/// Runs `deck` in eepa-dem (in this process: the code of the `eepa-dem` binary), in `dir`
/// (the deck writes its files under absolute paths).
fn eepa_dem(dir: &Path, deck: &str) -> bool {
    let path = dir.join("deck.dem");
    fs::write(&path, deck).unwrap();
    let args = ["-in", path.to_str().unwrap(), "-log", "none", "-screen", "none"];
    eepa_dem::cli::main(args.iter().map(|s| s.to_string()).collect()) == std::process::ExitCode::SUCCESS
}

const HEAD: &str = "atom_style granular
atom_modify map array sort 0 0
boundary f f f
newton off
communicate single vel yes
units si
";

fn dump_lines(file: &Path) -> String {
    let columns = "id x y z vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz";
    let formats = ["%d"].into_iter().chain(std::iter::repeat("%.17g").take(15)).collect::<Vec<_>>().join(" ");
    format!("dump d all custom 1 {} {columns}\ndump_modify d sort id format \"{formats}\"\n", file.display())
}

/// The same deck in both engines; their dumps must be the same bytes.
fn assert_engines_agree(label: &str, deck: impl Fn(&Path) -> String) {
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
    }
}

fn spin_down(dump: &Path, pass_line: &str) -> String {
    format!(
        "{HEAD}region box block -0.01 0.01 -0.01 0.01 -0.001 0.01 units box
create_box 2 box
neighbor 0.0002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 1e7 1e7
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.3 0.3 0.3 0.3
fix m4 all property/global coefficientFriction peratomtypepair 2 0.2 0.2 0.2 0.2
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.5 0.5 0.5 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-6
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all wall/gran model hertz tangential history rolling_friction edem/implicit primitive type 2 zplane 0.0
{pass_line}
create_atoms 1 single 0.0 0.0 0.000999 units box
set atom 1 diameter 0.002 density 2500 vx 0.01
fix integr all nve/sphere
run 5000
set atom 1 omegay 20.0 omegaz 3.0
{dump}run 3000
",
        dump = dump_lines(dump)
    )
}

#[test]
fn a_sphere_spun_on_a_wall_stops_alike_in_both_engines() {
    assert_engines_agree("hertz wall, edem/implicit", |d| spin_down(d, "fix roll all eepa/rolling/implicit"));
}

/// Two spheres, the first spinning, colliding obliquely: `pair` is the pair style's model
/// part, `materials` its properties.
fn two_spheres(dump: &Path, pair: &str, materials: &str, x2: f64, v: f64, steps: u32) -> String {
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

const EEPA: &str = "\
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

const HERTZ: &str = "\
fix m1 all property/global youngsModulus peratomtype 5e6
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.3";

#[test]
fn two_spheres_with_the_paper_law_collide_alike_in_both_engines() {
    assert_engines_agree("eepa, history, edem/implicit", |d| {
        two_spheres(d, "model eepa tangential history rolling_friction edem/implicit", EEPA, 0.00099, 0.05, 3000)
    });
}

#[test]
fn two_spheres_with_liggghts_hertz_collide_alike_in_both_engines() {
    assert_engines_agree("hertz, history, edem/implicit", |d| {
        two_spheres(d, "model hertz tangential history rolling_friction edem/implicit", HERTZ, 0.00099, 0.05, 3000)
    });
}

/// The pair drifts across x = 0, where two ranks split the box, while in contact (an
/// adhesive contact at the paper's law holds them together): each rank sums the bound of its
/// own sphere from a ghost partner.
#[test]
fn two_ranks_equal_one_rank_with_the_contact_across_the_processor_boundary() {
    let dir = tempfile::tempdir().unwrap();
    let mut dumps = Vec::new();
    for ranks in [1, 2] {
        let dump = dir.path().join(format!("dump.{ranks}"));
        let deck = two_spheres(&dump, "model eepa tangential history rolling_friction edem/implicit", EEPA, -0.00011, 1.05, 2500)
            .replace("create_atoms 1 single 0 0 0 units box", "create_atoms 1 single -0.0012 0 0 units box");
        let out = liggghts(dir.path(), &deck, ranks);
        assert!(out.status.success(), "-np {ranks} failed:\n{}", log_of(dir.path()));
        dumps.push(fs::read_to_string(&dump).unwrap());
    }
    // The pair crossed x = 0 in contact: sphere 1 (x, fx, omega) goes from x < 0 to x > 0
    // with a contact force on it, and its spin has been changed by the contact.
    let rows: Vec<Vec<f64>> = dumps[0]
        .lines()
        .filter(|l| l.starts_with("1 "))
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect();
    let crossing = rows.iter().find(|r| r[1] > 0.0).expect("sphere 1 never crossed x = 0");
    assert!(rows[0][1] < 0.0 && crossing[7] != 0.0, "sphere 1 crossed out of contact: {crossing:?}");
    assert!(crossing[12] != 10.0, "the contact never changed sphere 1's spin");
    assert!(dumps[0] == dumps[1], "-np 2 differs from -np 1");
}

#[test]
fn implicit_walls_without_the_pass_stop_with_the_line_to_add() {
    let dir = tempfile::tempdir().unwrap();
    let out = liggghts(dir.path(), &spin_down(&dir.path().join("dump"), ""), 1);
    assert!(!out.status.success(), "ran without the pass");
    let log = log_of(dir.path());
    assert!(log.contains("fix floor wall/gran: rolling_friction edem/implicit needs the per-sphere pass"), "{log}");
    assert!(log.contains("fix eepa_rolling all eepa/rolling/implicit"), "{log}");
}

#[test]
fn the_pair_style_adds_the_pass_and_unfix_of_it_stops_the_next_run() {
    let dir = tempfile::tempdir().unwrap();
    let deck = two_spheres(&dir.path().join("dump"), "model eepa tangential history rolling_friction edem/implicit", EEPA, 0.00099, 0.05, 100);
    let out = liggghts(dir.path(), &deck, 1);
    assert!(out.status.success(), "{}", log_of(dir.path()));
    let out = liggghts(dir.path(), &(deck + "unfix eepa_rolling_implicit\nrun 10\n"), 1);
    assert!(!out.status.success(), "ran without the pass");
    let log = log_of(dir.path());
    assert!(log.contains("pair_style gran: rolling_friction edem/implicit needs the per-sphere pass"), "{log}");
}
