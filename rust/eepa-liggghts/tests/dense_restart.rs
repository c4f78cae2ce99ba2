//! `write_restart` / `read_restart` in a dense adhesive packing: the contact history of every
//! contact (the plastic overlaps that hold the packing together) must survive, so the resumed
//! run stays within the run's own noise of the uninterrupted one. LIGGGHTS' own restarts of
//! dense runs are not bit-exact (it re-sorts atoms), so this is a tolerance test; a lost history
//! would show as a burst of kinetic energy (every contact back on the virgin branch) and a
//! packing that rearranges.

mod common;

use std::fs;
use std::path::Path;
use std::process::Command;

use common::{launcher, read_log, INSTALL};


const SETUP: &str = "atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
";

const MODEL: &str = "communicate single vel yes
hard_particles yes
neighbor 0.0002 bin
neigh_modify delay 0
timestep 2e-6
fix m1 all property/global youngsModulus peratomtype 2.6e10 2.6e10
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.7 0.4 0.4 0.4
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.85 0 0 0
fix m6 all property/global eepaLoadingStiffness peratomtypepair 2 1e3 1e3 1e3 1e3
fix m7 all property/global eepaUnloadingStiffness peratomtypepair 2 2.5e4 2.5e4 2.5e4 2.5e4
fix m8 all property/global eepaAdhesionStiffness peratomtypepair 2 600 600 600 600
fix m9 all property/global eepaOverlapExponent peratomtypepair 2 1 1 1 1
fix m10 all property/global eepaAdhesionExponent peratomtypepair 2 1 1 1 1
fix m11 all property/global eepaPullOffForce peratomtypepair 2 0 0 0 0
fix m12 all property/global eepaTangentialStiffnessRatio peratomtypepair 2 0.2857142857142857 0.2857142857142857 0.2857142857142857 0.2857142857142857
pair_style gran model eepa tangential history rolling_friction edem
pair_coeff * *
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all wall/gran model hertz tangential history primitive type 2 zplane 0.0
fix side all wall/gran model hertz tangential history primitive type 2 zcylinder 0.003 0.0 0.0
fix integr all nve/sphere
";

const RECORD: &str = "fix rec all print 100 \"$(step) $(ke) $(xcm(all,z))\" file FILE screen no title none\n";

fn run(dir: &Path, name: &str, deck: &str) {
    fs::write(dir.join(name), deck).unwrap();
    let output = Command::new(launcher())
        .current_dir(dir)
        .args(["-in", name, "-log", &format!("{name}.log"), "-screen", "/dev/null"])
        .output()
        .unwrap_or_else(|e| panic!("cannot start the launcher ({e}); LIGGGHTS needs: {INSTALL}"));
    let log = read_log(&dir.join(format!("{name}.log")));
    assert!(output.status.success(), "{name} failed:\n{}", &log[log.len().saturating_sub(3000)..]);
}

/// (step, kinetic energy J, centre-of-mass height m) rows.
fn records(path: &Path) -> Vec<(u64, f64, f64)> {
    fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w[0].parse().unwrap(), w[1].parse().unwrap(), w[2].parse().unwrap())
        })
        .collect()
}

#[test]
fn dense_restart_keeps_every_contact_history_within_the_runs_noise() {
    let dir = tempfile::tempdir().unwrap();
    let fill = format!(
        "{SETUP}region box block -0.004 0.004 -0.004 0.004 -0.001 0.03 units box
create_box 2 box
{MODEL}fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 4350 radius constant 0.0005
fix pdd all particledistribution/discrete 32452843 1 pts 1.0
region ins cylinder z 0.0 0.0 0.0024 0.001 0.028 units box
fix ins all insert/pack seed 86028157 distributiontemplate pdd insert_every once overlapcheck yes all_in yes particles_in_region 250 region ins
run 60000
unfix ins
run 1
{rec}run 3000
write_restart mid.restart
run 3000
",
        rec = RECORD.replace("FILE", "whole.txt")
    );
    run(dir.path(), "whole.in", &fill);
    let resumed = format!("{SETUP}read_restart mid.restart\nnewton off\n{MODEL}{}run 3000\n", RECORD.replace("FILE", "resumed.txt"));
    run(dir.path(), "resumed.in", &resumed);

    let whole = records(&dir.path().join("whole.txt"));
    let resumed = records(&dir.path().join("resumed.txt"));
    let restart_step = whole[whole.len() / 2].0;
    let before: Vec<_> = whole.iter().filter(|r| r.0 <= restart_step).collect();
    let after: Vec<_> = whole.iter().filter(|r| r.0 > restart_step).collect();
    let resumed: Vec<_> = resumed.iter().filter(|r| r.0 > restart_step).collect();
    assert_eq!(after.len(), resumed.len(), "{after:?} {resumed:?}");
    assert!(resumed.len() >= 25);

    // The packing holds still: the centre of mass of the resumed run follows the uninterrupted
    // one to well within a sphere radius (its own drift over the 3,000 steps bounds the noise).
    let drift = (before.last().unwrap().2 - before.first().unwrap().2).abs().max(1e-7);
    for (a, b) in after.iter().zip(&resumed) {
        assert!((a.2 - b.2).abs() < 2.0 * drift + 1e-6, "step {}: zcm {} vs {} (drift {drift})", a.0, a.2, b.2);
    }
    // No burst of kinetic energy: a history lost at the restart would put every contact back
    // on the virgin branch, far off equilibrium.
    let ke_max = |rows: &[&(u64, f64, f64)]| rows.iter().map(|r| r.1).fold(0.0, f64::max);
    let reference = ke_max(&before).max(ke_max(&after));
    let zdiff = after.iter().zip(&resumed).map(|(a, b)| (a.2 - b.2).abs()).fold(0.0, f64::max);
    eprintln!(
        "dense restart: max KE uninterrupted {reference:e} J, resumed {:e} J; max |zcm difference| {zdiff:e} m (drift {drift:e} m)",
        ke_max(&resumed)
    );
    assert!(ke_max(&resumed) < 3.0 * reference + 1e-12, "kinetic energy after the restart {} vs {reference}", ke_max(&resumed));
}
