//! State on disk: `write_data` / `read_data` in LIGGGHTS' granular layout (both engines read
//! each other's files), `write_restart` / `read_restart` in eepa-dem's own format (a resumed
//! run is bit-identical to one that did not stop), and `clear`.

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use common::*;

const EDINBURGH: &str = "\
fix m1 all property/global youngsModulus peratomtype 2.6e10 2.6e10
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.7 0.4 0.4 0.4
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 1.7 0.0 0.0 0.0
fix m6 all property/global LoadingStiffness peratomtypepair 2 1e3 1e3 1e3 1e3
fix m7 all property/global UnloadingStiffness peratomtypepair 2 25 25 25 25
fix m8 all property/global coefficientAdhesionStiffness peratomtypepair 2 0.6 0.6 0.6 0.6
fix m9 all property/global overlapExponent scalar 1.0
fix m10 all property/global adhesionExponent scalar 1.0
fix m11 all property/global pullOffForce peratomtypepair 2 0 0 0 0
fix m12 all property/global surfaceEnergy peratomtypepair 2 0 0 0 0
pair_style gran model edinburgh/stiffness tangential history rolling_friction cdt fixKc on limitForce off
pair_coeff * *
";

fn settings() -> &'static str {
    "communicate single vel yes\nhard_particles yes\nneighbor 0.0002 bin\nneigh_modify delay 0\ntimestep 2e-6\n"
}

/// Atoms section of a data file by ID: the numbers after the ID.
fn data_atoms(path: &Path) -> BTreeMap<u32, Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut out = BTreeMap::new();
    let mut section = "";
    for line in text.lines() {
        match line.trim() {
            "Atoms" => section = "Atoms",
            "Velocities" => section = "Velocities",
            "" => {}
            l if !section.is_empty() => {
                let w: Vec<&str> = l.split_whitespace().collect();
                let entry = out.entry(w[0].parse().unwrap()).or_insert_with(Vec::new);
                entry.extend(w[1..].iter().map(|s| s.to_string()));
            }
            _ => {}
        }
    }
    out
}

fn three_spheres() -> String {
    format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\nunits si\n\
         region domain block -0.01 0.01 -0.01 0.01 -0.001 0.02 units box\ncreate_box 2 domain\n{}{EDINBURGH}\
         create_atoms 1 single 0 0 0.001 units box\ncreate_atoms 2 single 0.00099 0.0001 0.0012 units box\ncreate_atoms 1 single -0.003 0.002 0.004 units box\n\
         set atom 1 diameter 0.001 density 4350 vx 0.01 omegaz 3\nset atom 2 diameter 0.0012 density 2500 vx -0.02 vz 0.001\n\
         set atom 3 diameter 0.0008 density 3000 vz -0.3 omegax -7\nfix gravi all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n",
        settings()
    )
}

#[test]
fn write_data_writes_liggghts_granular_layout_and_reads_back_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let full = "dump_modify d format \"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"\n";
    run_dem(dir.path(), &format!("{}run 300\nwrite_data out.data\ndump d all custom 1 dump.a id x y z vx vy vz omegax omegay omegaz\n{full}run 0\n", three_spheres()));
    let text = std::fs::read_to_string(dir.path().join("out.data")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("LAMMPS data file via write_data, version eepa-dem"), "{}", lines[0]);
    assert!(lines[0].ends_with("timestep = 300"));
    assert_eq!(&lines[1..5], &["", "3 atoms", "2 atom types", ""]);
    assert_eq!(lines[5], "-1.0000000000000000e-02 1.0000000000000000e-02 xlo xhi");
    assert_eq!(lines[7], "-1.0000000000000000e-03 2.0000000000000000e-02 zlo zhi");
    assert_eq!(&lines[8..11], &["", "Atoms", ""]);
    let number = |w: &str| {
        let (m, e) = w.split_once('e').unwrap();
        m.trim_start_matches('-').len() == 18 && e.len() == 3 && (e.starts_with('+') || e.starts_with('-'))
    };
    let atom: Vec<&str> = lines[11].split_whitespace().collect();
    assert_eq!(atom.len(), 10);
    assert_eq!((atom[0], atom[1], atom[2]), ("1", "1", "1.0000000000000000e-03"));
    assert!(atom[3..7].iter().all(|w| number(w)) && atom[7..] == ["0", "0", "0"], "{}", lines[11]);
    assert_eq!(&lines[14..17], &["", "Velocities", ""]);
    assert_eq!(lines[17].split_whitespace().count(), 7);
    // Read back: the same state, every bit.
    run_dem(
        dir.path(),
        &format!(
            "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\nunits si\nread_data out.data\n\
             dump d all custom 1 dump.b id x y z vx vy vz omegax omegay omegaz\n{full}run 0\n"
        ),
    );
    let a = read_dump(&dir.path().join("dump.a"));
    let b = read_dump(&dir.path().join("dump.b"));
    assert_eq!(a.values().collect::<Vec<_>>(), b.values().collect::<Vec<_>>());
}

#[test]
fn both_engines_read_each_others_data_files() {
    let dir = tempfile::tempdir().unwrap();
    run_dem(dir.path(), &format!("{}run 300\nwrite_data dem.data\n", three_spheres()));
    // LIGGGHTS reads eepa-dem's file and writes it again; eepa-dem does the same with
    // LIGGGHTS' file: the same numbers come out.
    let reread = |src: &str, dst: &str| {
        format!(
            "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\nunits si\nread_data {src}\n{}write_data {dst}\n",
            settings()
        )
    };
    run_liggghts(dir.path(), &reread("dem.data", "liggghts.data"));
    run_dem(dir.path(), &reread("liggghts.data", "dem2.data"));
    let dem = data_atoms(&dir.path().join("dem.data"));
    let lig = data_atoms(&dir.path().join("liggghts.data"));
    let dem2 = data_atoms(&dir.path().join("dem2.data"));
    assert_eq!(dem.len(), 3);
    // Positions and velocities survive both ways exactly (densities are recomputed from
    // the mass by both engines and may move by one ulp).
    for (id, v) in &dem {
        for (k, (a, b)) in v.iter().zip(&lig[id]).enumerate() {
            if k != 2 {
                assert_eq!(a, b, "atom {id} column {k}");
            }
        }
        assert_eq!(&lig[id], &dem2[id], "atom {id}: eepa-dem rewrites LIGGGHTS' file as LIGGGHTS does");
    }
    // And the consolidation test's packing, written by LIGGGHTS.
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../validation/fixtures/ci-edinburgh-harness/runs/fill/packing.data");
    std::fs::copy(&fixture, dir.path().join("packing.data")).unwrap();
    run_dem(dir.path(), &reread("packing.data", "packing2.data"));
    run_liggghts(dir.path(), &reread("packing.data", "packing3.data"));
    let ours = data_atoms(&dir.path().join("packing2.data"));
    let theirs = data_atoms(&dir.path().join("packing3.data"));
    assert_eq!(ours.len(), 400);
    assert_eq!(ours, theirs);
}

#[test]
fn data_file_errors_name_the_data_file_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.data"), "x\n\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n1 1 0.1 1000 0.5 0.5\n").unwrap();
    let deck = "atom_style granular\nboundary f f f\nunits si\nread_data bad.data\n";
    std::fs::write(dir.path().join("in.bad"), deck).unwrap();
    let out = assert_cmd::Command::cargo_bin("eepa-dem").unwrap().args(["-in", "in.bad", "-log", "none"]).current_dir(dir.path()).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(err.contains("in.bad:4: read_data: bad.data:11: Incorrect atom format"), "{err}");
    std::fs::write(dir.path().join("in.bad"), format!("{}read_data bad.data\n", three_spheres())).unwrap();
    let out = assert_cmd::Command::cargo_bin("eepa-dem").unwrap().args(["-in", "in.bad", "-log", "none"]).current_dir(dir.path()).output().unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("Cannot read_data after simulation box is defined"));
}

const PLATEN: &str = "solid platen\n\
 facet normal 0 0 -1\n  outer loop\n   vertex -0.004 -0.004 0\n   vertex 0.004 0.004 0\n   vertex 0.004 -0.004 0\n  endloop\n endfacet\n\
 facet normal 0 0 -1\n  outer loop\n   vertex -0.004 -0.004 0\n   vertex -0.004 0.004 0\n   vertex 0.004 0.004 0\n  endloop\n endfacet\n\
endsolid platen\n";

/// Fixes of the restart decks, defined anew after read_restart as in.unconfined does.
fn fixes() -> String {
    format!(
        "{}{EDINBURGH}fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n\
         fix mould all wall/gran model hertz tangential history primitive type 2 zcylinder 0.0025 0.0 0.0\n\
         fix base all wall/gran model hertz tangential history primitive type 2 zplane 0.0\n\
         fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 4350 radius constant 0.0005\n\
         fix pdd all particledistribution/discrete 32452843 1 pts 1.0\n\
         fix ins all insert/rate/region seed 86028157 distributiontemplate pdd nparticles 24 particlerate 40000 \
         insert_every 100 overlapcheck yes vel constant 0.0 0.0 -0.3 region rain ntry_mc 10000\n\
         fix integr all nve/sphere\n\
         fix platen all mesh/surface/stress file platen.stl type 2 move 0.0 0.0 0.0045 reference_point 0.0 0.0 0.0045\n\
         fix platenwall all wall/gran model hertz tangential history mesh n_meshes 1 meshes platen\n\
         fix press all move/mesh mesh platen linear 0.0 0.0 -0.7\n\
         thermo_style custom step atoms ke f_platen[3] f_platen[9] f_ins[1]\nthermo 100\nthermo_modify lost ignore norm no format float %.17g\n",
        settings()
    )
}

fn restart_head() -> String {
    "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\nunits si\n\
     region domain block -0.005 0.005 -0.005 0.005 -0.001 0.012 units box\ncreate_box 2 domain\n\
     region rain cylinder z 0.0 0.0 0.002 0.001 0.003 units box\n"
        .to_string()
}

const TAIL_DUMP: &str = "dump d all custom 100 DUMP id x y z vx vy vz omegax omegay omegaz fx fy fz\n\
dump_modify d format \"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"\nrun 1300\n";

#[test]
fn a_run_resumed_from_a_restart_is_bit_identical_to_one_that_did_not_stop() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("platen.stl"), PLATEN).unwrap();
    // Uninterrupted: rain, settle, the platen coming down; a restart written on the way.
    let a = format!("{}{}run 300\nwrite_restart mid.restart\n{}", restart_head(), fixes(), TAIL_DUMP.replace("DUMP", "dump.a"));
    let screen = run_dem(dir.path(), &a);
    // Resumed: the state from the file, every fix defined again.
    let b = format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\nunits si\nread_restart mid.restart\n\
         region rain cylinder z 0.0 0.0 0.002 0.001 0.003 units box\n{}{}",
        fixes(),
        TAIL_DUMP.replace("DUMP", "dump.b")
    );
    std::fs::rename(dir.path().join("log.dem"), dir.path().join("log.a")).unwrap();
    let resumed = run_dem(dir.path(), &b);
    for f in ["mould", "base", "ins", "platen", "platenwall"] {
        assert!(resumed.contains(&format!("Resetting global state of Fix {f} Style")), "{f}: {resumed}");
    }
    let da = read_dump(&dir.path().join("dump.a"));
    let db = read_dump(&dir.path().join("dump.b"));
    assert_eq!(da.keys().collect::<Vec<_>>(), db.keys().collect::<Vec<_>>());
    assert!(da.keys().any(|k| k.0 == 1600), "the runs end at step 1600");
    assert!(da.len() > 300, "{screen}");
    for (k, v) in &da {
        assert_eq!(v, &db[k], "step {} atom {}", k.0, k.1);
    }
    // Thermo of the second half, the platen's force and height included, every digit.
    let last_run = |path: &Path| -> Vec<Vec<f64>> {
        let text = std::fs::read_to_string(path).unwrap();
        let tail = &text[text.rfind("Step").unwrap()..];
        tail.lines()
            .filter_map(|l| l.split_whitespace().map(|w| w.parse::<f64>()).collect::<Result<Vec<_>, _>>().ok())
            .filter(|r| r.len() == 6)
            .collect()
    };
    let ta = last_run(&dir.path().join("log.a"));
    let tb = last_run(&dir.path().join("log.dem"));
    assert_eq!(ta.len(), 14);
    assert_eq!(ta, tb);
    assert!(ta.iter().any(|r| r[3] != 0.0), "the platen touched the spheres: {ta:?}");
    assert!(screen.contains("inserted"));
}

#[test]
fn restart_errors_and_clear() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("junk.restart"), "not a restart").unwrap();
    let run = |deck: &str| {
        std::fs::write(dir.path().join("in.x"), deck).unwrap();
        let out = assert_cmd::Command::cargo_bin("eepa-dem").unwrap().args(["-in", "in.x", "-log", "none"]).current_dir(dir.path()).output().unwrap();
        (out.status.code(), String::from_utf8_lossy(&out.stdout).to_string(), String::from_utf8_lossy(&out.stderr).to_string())
    };
    let (code, _, err) = run("atom_style granular\nread_restart junk.restart\n");
    assert_eq!(code, Some(1));
    assert!(err.contains("in.x:2: read_restart: junk.restart is not an eepa-dem restart file"), "{err}");
    let (_, _, err) = run(&format!("{}read_restart junk.restart\n", restart_head()));
    assert!(err.contains("in.x:9: read_restart: Cannot read_restart after simulation box is defined"), "{err}");
    // clear: everything but the variables goes; a new box can be made.
    let (code, out, err) = run(&format!(
        "variable keep equal 42\n{}create_atoms 1 single 0 0 0.001 units box\nclear\n{}print \"after clear: $(atoms) atoms, keep ${{keep}}\"\n",
        restart_head(),
        restart_head()
    ));
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("after clear: 0 atoms, keep 42"), "{out}");
    let (_, _, err) = run("clear extra\n");
    assert!(err.contains("in.x:1: clear: clear takes no arguments"), "{err}");
}

/// A restart file of the three spheres, a deck that resumes from FILE, and a runner of that
/// deck: (exit code, stderr).
fn resumable_restart(dir: &Path) -> (Vec<u8>, impl Fn(&str) -> (Option<i32>, String) + '_) {
    run_dem(dir, &format!("{}run 50\nwrite_restart good.restart\n", three_spheres()));
    let bytes = std::fs::read(dir.join("good.restart")).unwrap();
    let resume = move |file: &str| {
        let deck = format!(
            "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\nunits si\nread_restart {file}\n\
             {}{EDINBURGH}fix gravi all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\nrun 50\n",
            settings()
        );
        std::fs::write(dir.join("in.resume"), deck).unwrap();
        let out = assert_cmd::Command::cargo_bin("eepa-dem").unwrap().args(["-in", "in.resume", "-log", "none"]).current_dir(dir).output().unwrap();
        (out.status.code(), String::from_utf8_lossy(&out.stderr).to_string())
    };
    (bytes, resume)
}

#[test]
fn a_restart_file_with_a_byte_flipped_in_the_middle_is_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let (bytes, resume) = resumable_restart(dir.path());
    // The deck resumes from the intact file, so only the flipped byte can stop it.
    let (code, err) = resume("good.restart");
    assert_eq!(code, Some(0), "{err}");
    let mut flipped = bytes.clone();
    let middle = flipped.len() / 2;
    flipped[middle] ^= 0x10;
    std::fs::write(dir.path().join("flipped.restart"), &flipped).unwrap();
    let (code, err) = resume("flipped.restart");
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("in.resume:6: read_restart: restart file flipped.restart is corrupt: its checksum fails"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn a_truncated_restart_file_is_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let (bytes, resume) = resumable_restart(dir.path());
    let n = bytes.len();
    for (name, len) in [("cut.restart", 2 * n / 3), ("last-byte.restart", n - 1)] {
        std::fs::write(dir.path().join(name), &bytes[..len]).unwrap();
        let (code, err) = resume(name);
        assert_eq!(code, Some(1), "{err}");
        assert!(
            err.contains(&format!("in.resume:6: read_restart: restart file {name} is truncated: its header says {n} bytes, the file has {len}")),
            "{err}"
        );
    }
    // Cut inside the header: refused by the header's own reads, the file still named.
    std::fs::write(dir.path().join("header.restart"), &bytes[..20]).unwrap();
    let (code, err) = resume("header.restart");
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("read_restart: restart file header.restart is truncated or corrupt"), "{err}");
}
