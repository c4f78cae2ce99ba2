//! Periodic boundaries (`boundary p`) against LIGGGHTS 3.8 on the same decks: spheres cross
//! the periodic sides (wrapped at neighbour builds, image flags counting the crossings),
//! touch each other across them (contact history carried as the pair moves from one side to
//! the other and back into the box), and are inserted against the images of those already
//! there. Every dumped value must be bit-identical: positions, velocities, forces, spins,
//! torques, unwrapped positions and image flags, `compute contact/atom` counts, and the
//! `compute pair/gran/local` rows (which LIGGGHTS reports once per pair across a side, with
//! its periodic flag). eepa-dem alone: a restart across a run gives the uninterrupted run's
//! bits, and the refused set-ups say why. Fails with the install command when LIGGGHTS is
//! missing.

mod common;

use common::*;

const FULL: &str = "%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g";

/// Thermo and the dumps every `every` steps into `file` (+ `.img`, `.c`, `.pl`).
fn outputs(file: &str, every: u32) -> String {
    let pl: Vec<String> = (1..=12).map(|k| format!("c_pl[{k}]")).collect();
    format!(
        "dump d all custom {every} {file} {DUMP_COLUMNS}\ndump_modify d format \"{FULL}\"\n\
         dump i all custom {every} {file}.img id xu yu zu ix iy iz\ndump_modify i format \"%d %.17g %.17g %.17g %d %d %d\"\n\
         compute c all contact/atom\ndump c all custom {every} {file}.c id c_c\n\
         compute pl all pair/gran/local pos id force\ndump pl all local {every} {file}.pl {}\n\
         dump_modify pl format \"{}\"\ndump pv all local/gran/vtk {every} {file}_pv*.vtk pl\n\
         thermo_style custom step atoms ke\nthermo 1000\nthermo_modify format float %.17g\n",
        pl.join(" "),
        vec!["%.17g"; 12].join(" ")
    )
}

/// 36 spheres on a grid in an 8 mm square, periodic in x and y, on a floor, the two halves
/// sent across the sides in different directions: they cross the sides and collide through
/// them.
fn grid(file: &str) -> String {
    let mut atoms = String::new();
    for a in 0..6 {
        for b in 0..6 {
            let x = -0.004 + 0.0013 * a as f64 + 0.0001 * (b % 3) as f64;
            let y = -0.004 + 0.0013 * b as f64 + 0.00015 * (a % 2) as f64;
            let z = 0.0006 + 0.0011 * ((a + b) % 3) as f64;
            atoms += &format!("create_atoms {} single {x:e} {y:e} {z:e} units box\n", 1 + (6 * a + b) % 2);
        }
    }
    format!(
        "atom_style granular\natom_modify map array\nboundary p p m\nnewton off\ncommunicate single vel yes\nunits si\nhard_particles yes\n\
         region domain block -0.004 0.004 -0.004 0.004 0 0.008 units box\ncreate_box 2 domain\n\
         neighbor 0.0002 bin\nneigh_modify delay 0\ntimestep 1e-6\n{HERTZ}\
         fix wall all wall/gran model hertz tangential history rolling_friction cdt primitive type 2 zplane 0\n\
         {atoms}set group all diameter 0.001 density 2500\n\
         region left block -0.004 0 -0.004 0.004 0 0.008 units box\ngroup left region left\ngroup right subtract all left\n\
         velocity left set 0.5 0.2 0 units box\nvelocity right set -0.4 0.3 -0.1 units box\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n{}run 20000\n",
        outputs(file, 200)
    )
}

const POUR_HEAD: &str = "atom_style granular\natom_modify map array\nboundary p p f\nnewton off\ncommunicate single vel yes\nunits si\n";
const POUR_BOX: &str = "region domain block -0.005 0.005 -0.004 0.004 0 0.016 units box\ncreate_box 2 domain\n";
const POUR_SETTINGS: &str = "neighbor 0.0002 bin\nneigh_modify delay 0\ntimestep 2e-6\n";

/// The pour's fixes: materials, floor, the insertion, gravity, integration.
fn pour_fixes() -> String {
    format!(
        "{HERTZ}fix wall all wall/gran model hertz tangential history rolling_friction cdt primitive type 2 zplane 0\n\
         fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.0005\n\
         fix pts2 all particletemplate/sphere 15485867 atom_type 1 density constant 2500 radius constant 0.0004\n\
         fix pdd all particledistribution/discrete 32452843 2 pts 0.6 pts2 0.4\n\
         region ins block -0.005 0.005 -0.004 0.004 0.001 0.015 units box\n\
         fix ins all insert/pack seed 86028157 distributiontemplate pdd insert_every 4000 overlapcheck yes vel constant 0.3 0.2 -0.3 particles_in_region 160 region ins\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n"
    )
}

/// Three batches of spheres of two sizes poured with a sideways velocity into a box periodic
/// in x and y (insert/pack over the whole cross-section: new spheres are checked against the
/// images of the bed), settling on a floor.
fn pour(file: &str, steps: u32) -> String {
    format!("{POUR_HEAD}{POUR_BOX}{POUR_SETTINGS}{}{}run {steps}\n", pour_fixes(), outputs(file, 500))
}

/// Every dump of the two engines identical, value by value (the local dump byte by byte).
fn assert_identical(dir: &std::path::Path, label: &str) {
    let (worst, at, exact, total) = compare_dumps(&dir.join("dump.liggghts"), &dir.join("dump.dem"));
    println!("{label}: {total} values, {exact} bit-identical {at}");
    assert_eq!(exact, total, "{label}: eepa-dem and LIGGGHTS differ (max relative difference {worst:e} at {at})");
    for (suffix, what) in [(".img", "unwrapped positions and image flags"), (".c", "contact/atom counts")] {
        let a = read_dump(&dir.join(format!("dump.liggghts{suffix}")));
        let b = read_dump(&dir.join(format!("dump.dem{suffix}")));
        assert!(!a.is_empty(), "{label}: no {what}");
        assert_eq!(a, b, "{label}: {what} differ");
    }
    let crossed = read_dump(&dir.join("dump.dem.img")).values().filter(|r| r[3] != 0.0 || r[4] != 0.0).count();
    assert!(crossed > 0, "{label}: no sphere crossed a periodic side");
    let text = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    let (a, b) = (text("dump.liggghts.pl"), text("dump.dem.pl"));
    let across = a.lines().filter(|l| l.split_whitespace().nth(8) == Some("1")).count();
    println!("{label}: {} pair/gran/local rows, {across} across a periodic side", a.lines().filter(|l| !l.starts_with("ITEM") && l.split_whitespace().count() == 12).count());
    assert!(across > 0, "{label}: no contact across a periodic side was reported");
    assert!(a == b, "{label}: the pair/gran/local dumps differ");
    // The same rows as LIGGGHTS' VTK contact files, byte for byte.
    let vtk = same_vtk_files(dir, "dump.liggghts_pv", "dump.dem_pv");
    let with_contacts = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with("dump.liggghts_pv"))
        .filter(|e| std::fs::read_to_string(e.path()).unwrap().contains("CELL_DATA"))
        .count();
    println!("{label}: {vtk} local/gran/vtk files identical, {with_contacts} with contacts");
    assert!(with_contacts > 0, "{label}: no contacts in the local/gran/vtk files");
    // Thermo rows (step, atoms, kinetic energy), wherever insertion messages break the table.
    let rows = |f: &str| {
        text(f).lines().filter(|l| l.split_whitespace().count() == 3 && l.split_whitespace().all(|w| w.parse::<f64>().is_ok())).map(String::from).collect::<Vec<_>>()
    };
    let (ta, tb) = (rows("log.liggghts"), rows("log.dem"));
    println!("{label}: {} thermo rows", ta.len());
    assert!(ta.len() >= 21, "{label}: thermo rows missing: {ta:?}");
    assert_eq!(ta, tb, "{label}: thermo differs");
}

#[test]
fn spheres_crossing_and_colliding_through_periodic_sides_match_liggghts_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    run_liggghts(dir.path(), &grid("dump.liggghts"));
    run_dem(dir.path(), &grid("dump.dem"));
    assert_identical(dir.path(), "periodic grid");
}

#[test]
fn a_bed_poured_into_a_periodic_box_matches_liggghts_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    run_liggghts(dir.path(), &pour("dump.liggghts", 20000));
    run_dem(dir.path(), &pour("dump.dem", 20000));
    assert_identical(dir.path(), "periodic pour");
}

/// A block of 1152 spheres on a lattice 1 % tighter than their diameter (12 × 12 × 8 in a box
/// periodic in x and y, the rows shifted a little so that the lattice is not symmetric),
/// springing apart and falling on a floor: its pair list is several blocks of eepa-dem's
/// force loop long (evaluated in parallel), and each sphere's contacts must still be summed
/// in LIGGGHTS' order, bit for bit.
fn lattice(file: &str) -> String {
    let mut atoms = String::new();
    for a in 0..12 {
        for b in 0..12 {
            for c in 0..8 {
                let x = -0.006 + 0.00099 * a as f64 + 0.00002 * (c % 3) as f64;
                let y = -0.006 + 0.00099 * b as f64 + 0.00003 * (a % 2) as f64;
                let z = 0.0006 + 0.00099 * c as f64;
                atoms += &format!("create_atoms {} single {x:e} {y:e} {z:e} units box\n", 1 + (a + b + c) % 2);
            }
        }
    }
    format!(
        "atom_style granular\natom_modify map array\nboundary p p m\nnewton off\ncommunicate single vel yes\nunits si\nhard_particles yes\n\
         region domain block -0.006 0.006 -0.006 0.006 0 0.012 units box\ncreate_box 2 domain\n\
         neighbor 0.0002 bin\nneigh_modify delay 0\ntimestep 1e-6\n{HERTZ}\
         fix wall all wall/gran model hertz tangential history rolling_friction cdt primitive type 2 zplane 0\n\
         {atoms}set group all diameter 0.001 density 2500\nvelocity all set 0.05 -0.03 0 units box\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n{}run 20000\n",
        outputs(file, 200)
    )
}

#[test]
fn a_lattice_whose_pair_list_spans_several_force_blocks_matches_liggghts_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    run_liggghts(dir.path(), &lattice("dump.liggghts"));
    run_dem(dir.path(), &lattice("dump.dem"));
    // Contacts at the first dump (contact/atom counts each at both spheres).
    let counts = read_dump(&dir.path().join("dump.dem.c"));
    let contacts: f64 = counts.iter().filter(|(k, _)| k.0 == 0).map(|(_, r)| r[0]).sum::<f64>() / 2.0;
    println!("lattice: {contacts} contacts at step 0");
    assert!(contacts > 2.0 * eepa_dem::step::contacts::BLOCK_PAIRS as f64, "only {contacts} contacts: the list is not several blocks long");
    assert_identical(dir.path(), "lattice");
}

#[test]
fn a_periodic_run_resumed_from_a_restart_gives_the_uninterrupted_bits() {
    let dir = tempfile::tempdir().unwrap();
    let deck = |tail: &str| format!("{POUR_HEAD}{POUR_BOX}{POUR_SETTINGS}{}run 5000\n{tail}", pour_fixes());
    run_dem(dir.path(), &deck("run 5000\nwrite_data whole.data\n"));
    run_dem(dir.path(), &deck("write_restart periodic.restart\n"));
    let resumed = format!("{POUR_HEAD}read_restart periodic.restart\n{POUR_SETTINGS}{}run 5000\nwrite_data resumed.data\n", pour_fixes());
    run_dem(dir.path(), &resumed);
    let atoms = |f: &str| std::fs::read_to_string(dir.path().join(f)).unwrap().split("\nAtoms").nth(1).unwrap().to_string();
    let (a, b) = (atoms("whole.data"), atoms("resumed.data"));
    assert!(a.lines().any(|l| l.split_whitespace().count() == 10 && l.split_whitespace().skip(7).any(|k| k != "0")), "no sphere has a non-zero image flag");
    assert_eq!(a, b, "the resumed run's final state differs from the uninterrupted one");
}

#[test]
fn computes_between_runs_after_deleting_atoms_in_a_periodic_box_see_no_stale_images() {
    // delete_atoms drops the periodic images (LIGGGHTS' ghosts) until the next build: a
    // per-atom compute evaluated before it must not index the deleted particles.
    let dir = tempfile::tempdir().unwrap();
    let deck = format!(
        "{POUR_HEAD}{POUR_BOX}{POUR_SETTINGS}{}run 6000\ncompute c all contact/atom\ncompute r all reduce sum c_c\n\
         region top block -0.003 0.003 -0.004 0.004 0.0025 0.016 units box\ndelete_atoms region top\n\
         print \"contacts after delete: $(c_r)\"\nrun 10\n",
        pour_fixes()
    );
    let screen = run_dem(dir.path(), &deck);
    assert!(screen.lines().any(|l| l.starts_with("contacts after delete: ")), "{screen}");
}

#[test]
fn periodic_set_ups_that_cannot_work_are_refused_with_reasons() {
    let dir = tempfile::tempdir().unwrap();
    // A periodic length (1.1 mm) shorter than a diameter plus the skin (1.2 mm).
    let deck = format!(
        "{POUR_HEAD}region domain block -0.005 0.005 -0.00055 0.00055 0 0.016 units box\ncreate_box 2 domain\n{POUR_SETTINGS}{HERTZ}\
         create_atoms 1 single 0 0 0.001 units box\nset group all diameter 0.001 density 2500\nfix integr all nve/sphere\nrun 10\n"
    );
    std::fs::write(dir.path().join("in.small"), deck).unwrap();
    let out = assert_cmd::Command::cargo_bin("eepa-dem").unwrap().args(["-in", "in.small", "-log", "none"]).current_dir(dir.path()).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("periodic box length along y") && err.contains("neighbour cutoff"), "{err}");
    // The energy ledger does not follow contacts across periodic sides.
    std::fs::write(dir.path().join("in.energy"), grid("dump.energy")).unwrap();
    let out = assert_cmd::Command::cargo_bin("eepa-dem")
        .unwrap()
        .args(["-in", "in.energy", "-log", "none", "-energy", "e.csv"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("periodic boundaries") && err.contains("without -energy"), "{err}");
}
