//! The consolidation test's fill deck (`inputs/consolidation/in.fill`, CI scale: 400 spheres
//! rained into the mould with the paper's law, `model eepa` with EDEM rolling friction, and
//! Hertz walls) in Debian's LIGGGHTS + eepa and in eepa-dem: every sphere's position and
//! velocity, every 1000 steps through the whole rain (75000 steps), the same bytes. Both
//! engines add each sphere's contacts in the order of LIGGGHTS' pair loop, also once the pair
//! list is several blocks of eepa-dem's force loop long.

mod common;

use std::fs;
use std::path::Path;

use common::*;

/// The fill deck up to its rain, with includes and outputs under `dir` and a dump to `dump`.
fn fill(dir: &Path, dump: &Path) -> String {
    let decks = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../inputs/consolidation");
    let text = fs::read_to_string(decks.join("in.fill")).unwrap();
    let head = text.split("run             ${fillsteps}").next().unwrap();
    let mut deck = String::new();
    for line in head.lines() {
        match line.strip_prefix("include") {
            Some(file) => deck += &format!("include {}/{}\n", decks.display(), file.trim()),
            None => deck += &format!("{line}\n"),
        }
    }
    deck.replace("${out}/fill.txt", &format!("{}/fill.txt", dir.display()))
        + &format!(
            "dump d all custom 1000 {} id x y z vx vy vz\ndump_modify d sort id format \"%d %.17g %.17g %.17g %.17g %.17g %.17g\"\nrun ${{fillsteps}}\n",
            dump.display()
        )
}

#[test]
fn the_consolidation_fill_is_the_same_bytes_in_both_engines() {
    let dir = tempfile::tempdir().unwrap();
    let (lig, dem) = (dir.path().join("dump.liggghts"), dir.path().join("dump.dem"));
    let out = liggghts(dir.path(), &fill(dir.path(), &lig), 1);
    assert!(out.status.success(), "LIGGGHTS + eepa failed:\n{}", log_of(dir.path()));
    assert!(eepa_dem(dir.path(), &fill(dir.path(), &dem)), "eepa-dem failed");
    let (a, b) = (fs::read_to_string(&lig).unwrap(), fs::read_to_string(&dem).unwrap());
    // 76 snapshots (steps 0 to 75000), the last of 400 spheres.
    assert_eq!(a.matches("ITEM: TIMESTEP").count(), 76, "{}", &a[..a.len().min(300)]);
    assert!(a.ends_with(&format!("{}\n", a.lines().last().unwrap())) && a.rsplit("ITEM: ATOMS").next().unwrap().lines().count() == 401);
    if a != b {
        let (k, (x, y)) = a.lines().zip(b.lines()).enumerate().find(|(_, (x, y))| x != y).unwrap();
        panic!("the fills differ first at line {k}:\nLIGGGHTS + eepa: {x}\neepa-dem:        {y}");
    }
}
