//! Particle insertion: `fix particletemplate/sphere`, `fix particledistribution/discrete`,
//! `region cylinder`, `fix insert/rate/region`, `fix insert/pack`, `thermo_modify lost
//! ignore norm no`. The rainfall deck of the consolidation test is compared with LIGGGHTS 3.8:
//! the same spheres (IDs, positions, velocities) appear at the same steps, bit for bit (the
//! same Park–Miller streams, drawn in the same order).

mod common;

use common::*;

const HOOKE: &str = "fix m1 all property/global kn peratomtypepair 1 2000\n\
fix m2 all property/global kt peratomtypepair 1 800\n\
fix m3 all property/global gamman peratomtypepair 1 100\n\
fix m4 all property/global gammat peratomtypepair 1 50\n\
fix m5 all property/global coefficientFriction peratomtypepair 1 0.4\n\
pair_style gran model hooke/stiffness tangential history\npair_coeff * *\n";

/// The head of the fill deck: box, materials, a base, the rain templates and region.
fn rain_head() -> String {
    format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n\
         region domain block -0.01 0.01 -0.01 0.01 -0.001 0.07 units box\ncreate_box 1 domain\n\
         neighbor 0.0002 bin\nneigh_modify delay 0\ntimestep 2e-6\n{HOOKE}\
         fix base all wall/gran model hooke/stiffness tangential history primitive type 1 zplane 0.0\n\
         fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n\
         fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 4350 radius constant 0.0005\n\
         fix pdd all particledistribution/discrete 32452843 1 pts 1.0\n\
         region rain cylinder z 0.0 0.0 0.0024 0.03 0.045 units box\n"
    )
}

/// Every row of numbers with `ncols` columns in a log (thermo lines between INFO lines).
fn thermo_rows(path: &std::path::Path, ncols: usize) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter_map(|l| l.split_whitespace().map(|w| w.parse::<f64>()).collect::<Result<Vec<_>, _>>().ok())
        .filter(|r| r.len() == ncols)
        .collect()
}

fn rain_deck(file: &str) -> String {
    rain_deck_with(file, "vel constant 0.0 0.0 -0.5")
}

fn rain_deck_with(file: &str, vel: &str) -> String {
    let fmt = "\"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"";
    format!(
        "{}fix ins all insert/rate/region seed 86028157 distributiontemplate pdd nparticles 80 particlerate 8000 \
         insert_every 2500 overlapcheck yes {vel} region rain ntry_mc 10000\n\
         fix integr all nve/sphere\nthermo_modify lost ignore norm no\n\
         dump d all custom 1 {file}.1 id x y z vx vy vz radius\ndump_modify d format {fmt}\nrun 1\nundump d\n\
         run 2499\ndump d2 all custom 1 {file}.2 id x y z vx vy vz radius\ndump_modify d2 format {fmt}\nrun 2\n",
        rain_head()
    )
}

#[test]
fn rainfall_inserts_the_same_spheres_as_liggghts_at_the_same_steps() {
    let dir = tempfile::tempdir().unwrap();
    run_liggghts(dir.path(), &rain_deck("dump.liggghts"));
    run_dem(dir.path(), &rain_deck("dump.dem"));
    for part in ["1", "2"] {
        let a = read_dump(&dir.path().join(format!("dump.liggghts.{part}")));
        let b = read_dump(&dir.path().join(format!("dump.dem.{part}")));
        assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "different steps or atom IDs in part {part}");
        assert!(!a.is_empty());
        for (k, va) in &a {
            assert_eq!(va, &b[k], "step {} atom {}", k.0, k.1);
        }
    }
    // Step 1: the first 40 spheres, at rest but for the rain velocity; step 2501: 80.
    let b = read_dump(&dir.path().join("dump.dem.2"));
    assert_eq!(b.keys().filter(|k| k.0 == 2501).count(), 80);
}

/// Random inserted velocities (`vel uniform`, `vel gaussian`) draw from the fix's stream in
/// LIGGGHTS' order: the same velocities as LIGGGHTS at the first insertion.
#[test]
fn random_insertion_velocities_match_liggghts() {
    for vel in ["vel uniform 0.0 0.0 -0.5 0.1 0.2 0.05", "vel gaussian 0.0 0.0 -0.5 0.1 0.2 0.05"] {
        let dir = tempfile::tempdir().unwrap();
        run_liggghts(dir.path(), &rain_deck_with("dump.liggghts", vel));
        run_dem(dir.path(), &rain_deck_with("dump.dem", vel));
        let a = read_dump(&dir.path().join("dump.liggghts.1"));
        let b = read_dump(&dir.path().join("dump.dem.1"));
        assert_eq!(a.len(), 40, "{vel}");
        assert_eq!(a, b, "{vel}");
        let vx: Vec<f64> = b.values().map(|v| v[3]).collect();
        assert!(vx.iter().any(|&v| v != 0.0), "{vel}");
    }
}

/// Atom counts at thermo steps: `nparticles` caps the last insertion, `insert_every` times them.
#[test]
fn insert_rate_region_inserts_rate_times_interval_spheres_every_interval() {
    let dir = tempfile::tempdir().unwrap();
    let deck = format!(
        "{}fix ins all insert/rate/region seed 86028157 distributiontemplate pdd nparticles 100 particlerate 15000 \
         insert_every 1000 overlapcheck yes vel constant 0.0 0.0 -0.5 region rain ntry_mc 10000\n\
         fix integr all nve/sphere\nthermo_style custom step atoms f_ins[1] f_ins[2]\nthermo 1000\nthermo_modify lost ignore norm no\nrun 5000\n",
        rain_head()
    );
    let screen = run_dem(dir.path(), &deck);
    let rows = thermo_rows(&dir.path().join("log.dem"), 4);
    let atoms: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[1])).collect();
    // 15000/s × 1000 × 2e-6 s = 30 per insertion at steps 1, 1001, 2001, 3001 (10 left).
    assert_eq!(atoms, vec![(0.0, 0.0), (1000.0, 30.0), (2000.0, 60.0), (3000.0, 90.0), (4000.0, 100.0), (5000.0, 100.0)]);
    assert_eq!(rows.last().unwrap()[2], 100.0);
    let mass = 100.0 * 4350.0 * (0.0005f64.powi(3) * 4.0 * std::f64::consts::PI / 3.0);
    assert!((rows.last().unwrap()[3] - mass).abs() < 1e-7 * mass, "{rows:?}");
    assert!(screen.contains("INFO: Particle insertion ins: 30.000000 particles every 1000 steps"), "{screen}");
    assert!(screen.contains("inserted 10 particle templates"), "{screen}");
}

/// Spheres of a dump: (x, y, z, radius).
fn spheres(path: &std::path::Path, step: u64) -> Vec<[f64; 4]> {
    read_dump(path).iter().filter(|(k, _)| k.0 == step).map(|(_, v)| [v[0], v[1], v[2], v[3]]).collect()
}

#[test]
fn insert_pack_fills_the_region_once_without_overlaps_all_in() {
    let dir = tempfile::tempdir().unwrap();
    let deck = format!(
        "{}fix ins all insert/pack seed 86028157 distributiontemplate pdd insert_every once overlapcheck yes all_in yes \
         particles_in_region 60 region rain\nfix integr all nve/sphere\n\
         dump d all custom 1 dump.pack id x y z radius\ndump_modify d format \"%d %.17g %.17g %.17g %.17g\"\nrun 1\nundump d\nrun 500\n\
         print \"count $(count(all))\"\n",
        rain_head()
    );
    let screen = run_dem(dir.path(), &deck);
    assert!(screen.contains("count 60"), "{screen}");
    let s = spheres(&dir.path().join("dump.pack"), 1);
    assert_eq!(s.len(), 60);
    for (i, a) in s.iter().enumerate() {
        // all_in: the whole sphere inside the cylinder r 2.4 mm, z 30–45 mm.
        assert!((a[0] * a[0] + a[1] * a[1]).sqrt() + a[3] <= 0.0024 + 1e-15, "{a:?}");
        assert!(a[2] - a[3] >= 0.03 && a[2] + a[3] <= 0.045, "{a:?}");
        for b in &s[i + 1..] {
            let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
            assert!(d > a[3] + b[3], "overlap: {a:?} {b:?}");
        }
    }
}

#[test]
fn insert_pack_volume_fraction_tops_the_region_up() {
    let dir = tempfile::tempdir().unwrap();
    let deck = format!(
        "{}fix ins all insert/pack seed 86028157 distributiontemplate pdd insert_every 200 overlapcheck yes \
         volumefraction_region 0.2 region rain\nfix integr all nve/sphere\nthermo_style custom step atoms\nthermo 100\nrun 300\n",
        rain_head()
    );
    run_dem(dir.path(), &deck);
    let rows = thermo_rows(&dir.path().join("log.dem"), 2);
    // 20 % of π·2.4²·15 mm³ = 54.3 mm³ of 0.5236 mm³ spheres: 103 or 104 at step 1.
    let first = rows[1][1];
    assert!((103.0..=104.0).contains(&first), "{rows:?}");
    // At step 201 the region is topped up again for the spheres that fell out of it.
    assert!(rows[3][1] > first, "{rows:?}");
}

#[test]
fn lost_atoms_are_dropped_with_lost_ignore_and_an_error_without() {
    let deck = |lost: &str| {
        format!(
            "{}create_atoms 1 single 0 0 0.069 units box\nset atom 1 diameter 0.001 density 4350 vz 5\nfix integr all nve/sphere\n\
             {lost}thermo_style custom step atoms\nthermo 100\nrun 1000\n",
            rain_head()
        )
    };
    let dir = tempfile::tempdir().unwrap();
    run_dem(dir.path(), &deck("thermo_modify lost ignore norm no\n"));
    let rows = read_thermo(&dir.path().join("log.dem"));
    assert_eq!(rows.last().unwrap()[1], 0.0, "{rows:?}");
    std::fs::write(dir.path().join("in.lost"), deck("")).unwrap();
    let out = assert_cmd::Command::cargo_bin("eepa-dem").unwrap().args(["-in", "in.lost", "-log", "none"]).current_dir(dir.path()).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(err.contains("in.lost:29: run: Lost atoms: original 1 current 0"), "{err}");
}

/// `norm yes` divides extensive thermo values by the atom count, `norm no` does not.
#[test]
fn thermo_modify_norm_divides_ke_by_the_atom_count() {
    let deck = |norm: &str| {
        format!(
            "{}create_atoms 1 single 0 0 0.01 units box\ncreate_atoms 1 single 0.005 0 0.01 units box\n\
             set type 1 diameter 0.001 density 4350\nvelocity all set 0 0 -1 units box\n\
             thermo_style custom step ke\nthermo_modify norm {norm} format float %.17g\nrun 0\n",
            rain_head()
        )
    };
    let dir = tempfile::tempdir().unwrap();
    run_dem(dir.path(), &deck("no"));
    let ke_total = read_thermo(&dir.path().join("log.dem"))[0][1];
    run_dem(dir.path(), &deck("yes"));
    let ke_norm = read_thermo(&dir.path().join("log.dem"))[0][1];
    let m = 4.0 * std::f64::consts::PI / 3.0 * 0.0005f64.powi(3) * 4350.0;
    assert!((ke_total - m).abs() < 1e-15 * m, "{ke_total} vs {m}");
    assert_eq!(ke_norm, ke_total / 2.0);
}

fn fails(deck: &str, expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.bad"), deck).unwrap();
    let out = assert_cmd::Command::cargo_bin("eepa-dem").unwrap().args(["-in", "in.bad", "-log", "none"]).current_dir(dir.path()).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    for e in expect {
        assert!(err.contains(e), "'{err}' lacks '{e}'");
    }
}

#[test]
fn insertion_errors_name_file_line_and_reason() {
    let head = rain_head();
    fails(&format!("{head}fix t2 all particletemplate/sphere 12345 atom_type 1 density constant 1 radius constant 1\n"), &["in.bad:24: fix:", "prime"]);
    fails(&format!("{head}fix t2 all particletemplate/sphere 15485867 atom_type 1 radius constant 1\n"), &["in.bad:24:", "have to define 'density'"]);
    fails(&format!("{head}fix t2 all particletemplate/sphere 15485867 atom_type 1 density gaussian 1 2\n"), &["in.bad:24:", "density 'gaussian' is not supported"]);
    fails(&format!("{head}fix d2 all particledistribution/discrete 49979687 1 nope 1.0\n"), &["in.bad:24:", "'nope'"]);
    fails(&format!("{head}fix d2 all particledistribution/discrete 49979687 2 pts 1.0\n"), &["in.bad:24:", "does not match"]);
    fails(
        &format!("{head}fix ins all insert/rate/region seed 86028157 distributiontemplate pdd region rain nparticles 10 particlerate 10 insert_every 10\n"),
        &["in.bad:24:", "unknown keyword or wrong keyword order: 'nparticles'"],
    );
    fails(&format!("{head}fix ins all insert/rate/region seed 86028157 nparticles 10 region rain\n"), &["in.bad:24:", "distributiontemplate"]);
    fails(&format!("{head}fix ins all insert/rate/region seed 32452843 distributiontemplate pdd nparticles 10 particlerate 10 insert_every 10 region rain\n"), &["in.bad:24:", "must all be different"]);
    fails(&format!("{head}fix ins all insert/pack seed 86028157 distributiontemplate pdd insert_every once region rain\n"), &["in.bad:24:", "exactly one keyword"]);
    fails(
        &format!("{head}fix ins all insert/rate/region seed 86028157 distributiontemplate pdd nparticles 10 particlerate 10 region rain\nrun 1\n"),
        &["in.bad:25: run:", "must define 'insert_every'"],
    );
    fails(&format!("{head}region r2 cylinder q 0 0 1 0 1 units box\n"), &["in.bad:24: region:", "axis must be x, y or z"]);
    // The rain region sticking out of a box with fixed boundaries.
    fails(
        &format!(
            "{head}region wide cylinder z 0.0 0.0 0.02 0.03 0.045 units box\nfix ins all insert/rate/region seed 86028157 distributiontemplate pdd \
             nparticles 10 particlerate 1000 insert_every 10 region wide\nrun 5\n"
        ),
        &["in.bad:26: run:", "Insertion region extends outside simulation box"],
    );
}

/// The consolidation test's fill deck up to its rain (`run ${fillsteps}`), its includes copied
/// into `dir`.
fn fill_head(dir: &std::path::Path) -> String {
    let decks = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../inputs/consolidation");
    for f in ["in.fill", "scale-ci.in", "setup.in", "materials-edinburgh.in", "walls.in"] {
        std::fs::copy(decks.join(f), dir.join(f)).unwrap();
    }
    let fill = std::fs::read_to_string(decks.join("in.fill")).unwrap();
    fill.split("run             ${fillsteps}").next().unwrap().to_string()
}

/// The consolidation test's own fill deck (edinburgh/stiffness, adhesion, rolling friction,
/// Hertz mould and base) through its first 3300 steps: two rain showers, collisions, the atom
/// sorts of steps 0, 1000, 2000 and 3000, and the pair whose i/j orientation the sort of step
/// 3000 reverses, so that at the rebuild of step 3045 LIGGGHTS negates its history — plastic
/// overlap included, which makes its force jump. Positions and velocities of every sphere
/// agree with LIGGGHTS bit for bit.
#[test]
fn fill_deck_matches_liggghts_through_atom_sorts_and_history_sign_flips() {
    let dir = tempfile::tempdir().unwrap();
    let head = fill_head(dir.path());
    let fmt = "\"%d %.17g %.17g %.17g %.17g %.17g %.17g\"";
    for engine in ["liggghts", "dem"] {
        let deck = format!(
            "{head}run 3000\ndump d all custom 5 dump.{engine} id x y z vx vy vz\ndump_modify d format {fmt}\nrun 300\n"
        )
        .replace("variable model index eepa", "variable model index edinburgh")
        .replace("${out}/fill.txt", "fill.txt");
        if engine == "liggghts" {
            run_liggghts(dir.path(), &deck);
        } else {
            run_dem(dir.path(), &deck);
        }
    }
    let a = read_dump(&dir.path().join("dump.liggghts"));
    let b = read_dump(&dir.path().join("dump.dem"));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    assert_eq!(a.keys().filter(|k| k.0 == 3300).count(), 80);
    for (k, va) in &a {
        assert_eq!(va, &b[k], "step {} atom {}", k.0, k.1);
    }
    // The flip of step 3045: atom 8's force jumps when its contact with 61 loses its history.
    let v8 = |step| b[&(step, 8)][3];
    assert!((v8(3045) - v8(3040)).abs() > 10.0 * (v8(3040) - v8(3035)).abs(), "{} {} {}", v8(3035), v8(3040), v8(3045));
}

/// The same fill deck through its whole rain (75000 steps, 400 spheres settling into the
/// mould, a pair list of several blocks of eepa-dem's force loop): every sphere's position and
/// velocity, every 1000 steps, the same text as LIGGGHTS' at %.17g. (Summed block by block,
/// as eepa-dem once did, the fill departed from LIGGGHTS at step 41000.)
#[test]
fn fill_deck_matches_liggghts_to_the_end_of_its_rain() {
    let dir = tempfile::tempdir().unwrap();
    let head = fill_head(dir.path());
    for engine in ["liggghts", "dem"] {
        let deck = format!(
            "{head}dump d all custom 1000 dump.{engine} id x y z vx vy vz\n\
             dump_modify d sort id format \"%d %.17g %.17g %.17g %.17g %.17g %.17g\"\nrun ${{fillsteps}}\n"
        )
        .replace("variable model index eepa", "variable model index edinburgh")
        .replace("${out}/fill.txt", "fill.txt");
        if engine == "liggghts" {
            run_liggghts(dir.path(), &deck);
        } else {
            run_dem(dir.path(), &deck);
        }
    }
    let a = read_dump(&dir.path().join("dump.liggghts"));
    let b = read_dump(&dir.path().join("dump.dem"));
    let last = a.keys().map(|k| k.0).max().unwrap();
    assert!(last >= 75000 && a.keys().filter(|k| k.0 == last).count() == 400, "the fill should end at step 75000 with 400 spheres");
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (k, va) in &a {
        assert_eq!(va, &b[k], "step {} atom {}", k.0, k.1);
    }
}

/// With shrink-wrapped sides (`boundary m m m`, as LIGGGHTS' tutorials have) LIGGGHTS counts
/// the box as changing and measures the insertion region's volume again before each
/// `insert/pack`, from the region's random stream: the same spheres as LIGGGHTS at each of
/// three insertions.
#[test]
fn insert_pack_in_a_shrink_wrapped_box_inserts_the_same_spheres_as_liggghts() {
    let deck = |file: &str| {
        let fmt = "\"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"";
        format!(
            "{}fix ins all insert/pack seed 86028121 distributiontemplate pdd maxattempt 100 insert_every 2500 \
             overlapcheck yes all_in yes vel constant 0.0 0.0 -3.0 region rain particles_in_region 60 ntry_mc 10000\n\
             fix integr all nve/sphere\nthermo_modify lost ignore norm no\n\
             dump d all custom 2500 {file} id x y z vx vy vz radius\ndump_modify d format {fmt}\nrun 5001\n",
            rain_head().replace("boundary f f f", "boundary m m m")
        )
    };
    let dir = tempfile::tempdir().unwrap();
    run_liggghts(dir.path(), &deck("dump.liggghts"));
    run_dem(dir.path(), &deck("dump.dem"));
    let a = read_dump(&dir.path().join("dump.liggghts"));
    let b = read_dump(&dir.path().join("dump.dem"));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "different steps or atom IDs");
    for (k, va) in &a {
        assert_eq!(va, &b[k], "step {} atom {}", k.0, k.1);
    }
    let at = |step: u64| a.keys().filter(|k| k.0 == step).count();
    assert!(at(2500) == 60 && at(5000) > 60, "a top-up at step 2501 expected: {} and {} spheres", at(2500), at(5000));
}

/// A square insertion face (two triangles) at z = 0.06.
const FACE: &str = "solid F\nfacet normal 0 0 1\n outer loop\n  vertex -0.02 -0.02 0.06\n  vertex 0.02 -0.02 0.06\n  vertex 0.02 0.02 0.06\n endloop\nendfacet\n\
facet normal 0 0 1\n outer loop\n  vertex -0.02 -0.02 0.06\n  vertex 0.02 0.02 0.06\n  vertex -0.02 0.02 0.06\n endloop\nendfacet\nendsolid F\n";

/// A Hertz deck in a shrink-wrapped box pouring through `face.stl` with `ins`.
fn stream_deck(ins: &str, tail: &str) -> String {
    format!(
        "atom_style granular\natom_modify map array\nboundary m m m\nnewton off\ncommunicate single vel yes\nunits si\n\
         region reg block -0.05 0.05 -0.05 0.05 -0.001 0.08 units box\ncreate_box 1 reg\nneighbor 0.002 bin\nneigh_modify delay 0\n\
         fix m1 all property/global youngsModulus peratomtype 5.e6\nfix m2 all property/global poissonsRatio peratomtype 0.45\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5\nfix m4 all property/global coefficientFriction peratomtypepair 1 0.3\n\
         pair_style gran model hertz tangential history\npair_coeff * *\ntimestep 0.00001\nfix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n\
         fix zwall all wall/gran model hertz tangential history primitive type 1 zplane 0.0\n\
         fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.0015\n\
         fix pts2 all particletemplate/sphere 15485867 atom_type 1 density constant 2500 radius constant 0.0025\n\
         fix pdd1 all particledistribution/discrete 32452843 2 pts1 0.3 pts2 0.7\nfix inface all mesh/surface file face.stl type 1\n\
         group nve_group region reg\n{ins}\nfix integr nve_group nve/sphere\nthermo_modify lost ignore norm no\n{tail}"
    )
}

/// insert/stream as LIGGGHTS 3.8 does it, bit for bit: the random points on the face (the
/// mesh's stream) and along the extrusion (the fix's), the overlap check against the spheres
/// near the extruded face, the frozen spheres moving with the velocity's part along the face
/// normal, their release with the deck's velocity, and the second batch 1200 steps later.
/// The velocity is tilted, so the frozen and the released velocity differ.
#[test]
fn insert_stream_inserts_freezes_and_releases_the_same_spheres_as_liggghts() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("face.stl"), FACE).unwrap();
    let ins = "fix ins nve_group insert/stream seed 32452867 distributiontemplate pdd1 nparticles 300 \
               vel constant 0.1 -0.3 -1.0 particlerate 20000 overlapcheck yes insertion_face inface extrude_length 0.012";
    let deck = |file: &str| {
        let fmt = "\"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"";
        stream_deck(ins, &format!("dump d all custom 50 {file} id x y z vx vy vz fx fy fz omegax omegay omegaz\ndump_modify d format {fmt}\nrun 3000\n"))
    };
    run_liggghts(dir.path(), &deck("dump.liggghts"));
    run_dem(dir.path(), &deck("dump.dem"));
    let a = read_dump(&dir.path().join("dump.liggghts"));
    let b = read_dump(&dir.path().join("dump.dem"));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "different steps or atom IDs");
    for (k, va) in &a {
        assert_eq!(va, &b[k], "step {} atom {}", k.0, k.1);
    }
    // 240 spheres at step 1, 60 more at step 1201; frozen ones move with (0, 0, -1) only.
    assert_eq!(b.keys().filter(|k| k.0 == 1150).count(), 240);
    assert_eq!(b.keys().filter(|k| k.0 == 3000).count(), 300);
    assert!(b.iter().any(|(k, v)| k.0 == 50 && v[3] == 0.0 && v[4] == 0.0 && v[5] == -1.0));
    assert!(b.iter().any(|(k, v)| k.0 == 1000 && v[3] != 0.0));
}

#[test]
fn insert_stream_errors_name_file_line_and_reason() {
    let bad = |ins: &str, tail: &str, expect: &[&str]| {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("face.stl"), FACE).unwrap();
        std::fs::write(dir.path().join("in.bad"), stream_deck(ins, tail)).unwrap();
        let out = assert_cmd::Command::cargo_bin("eepa-dem").unwrap().args(["-in", "in.bad", "-log", "none"]).current_dir(dir.path()).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        for e in expect {
            assert!(err.contains(e), "'{err}' lacks '{e}'");
        }
    };
    let base = "fix ins nve_group insert/stream seed 32452867 distributiontemplate pdd1 nparticles 30 vel constant 0 0 -1 particlerate 2000";
    bad(&format!("{base} insertion_face nope extrude_length 0.012"), "", &["in.bad:25: fix:", "could not find fix mesh/surface id", "'nope'"]);
    bad(&format!("{base} insertion_face inface region reg"), "", &["in.bad:25:", "unknown keyword or wrong keyword order: 'region'"]);
    bad(&format!("{base} insertion_face inface extrude_length 0.012 nparticles 3"), "", &["in.bad:25:", "wrong keyword order: 'nparticles'"]);
    bad(&format!("{base} insertion_face inface extrude_length -1"), "", &["in.bad:25:", "invalid extrude_length"]);
    bad(&format!("{base} overlapcheck yes"), "", &["in.bad:25: fix:", "must define an insertion face"]);
    bad(&format!("{base} insertion_face inface"), "run 1\n", &["in.bad:28: run:", "must define either 'insert_every' or 'extrude_length'"]);
    bad(&format!("{base} insert_every 100 insertion_face inface extrude_length 0.012"), "run 1\n", &["in.bad:28: run:", "must not provide both"]);
    bad(&format!("{base} insertion_face inface extrude_length 0.005"), "run 1\n", &["in.bad:28: run:", "'extrude_length' is too small"]);
    bad(&format!("{base} all_in yes insertion_face inface extrude_length 0.012"), "run 1\n", &["in.bad:28: run:", "mesh/surface/planar"]);
    let sideways = base.replace("vel constant 0 0 -1", "vel constant 1 0 0");
    bad(&format!("{sideways} insertion_face inface extrude_length 0.012"), "run 1\n", &["in.bad:28: run:", "projected on face normal is < 1e-3"]);
}
