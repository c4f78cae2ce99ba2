//! Measurement and control: `fix print`, `fix ave/time`, `unfix` (of a wall: the mould
//! removal), group functions, `compute contact/atom`, `compute property/atom`, `compute
//! reduce`, thermo keywords, `dump custom` (all columns, ITEM headers), `dump custom/vtk`,
//! `undump`; a run stopped by SIGINT/SIGTERM leaves every output file complete.

mod common;

use std::path::Path;

use common::*;

const HOOKE: &str = "fix m1 all property/global kn peratomtypepair 1 2000\n\
fix m2 all property/global kt peratomtypepair 1 800\n\
fix m3 all property/global gamman peratomtypepair 1 100\n\
fix m4 all property/global gammat peratomtypepair 1 50\n\
fix m5 all property/global coefficientFriction peratomtypepair 1 0.4\n\
pair_style gran model hooke/stiffness tangential history\npair_coeff * *\n";

/// Box, hooke/stiffness material, and three spheres: 1 and 2 touching, 3 apart.
fn three() -> String {
    format!(
        "{}{HOOKE}create_atoms 1 single 0 0 0 units box\ncreate_atoms 1 single 0.00099 0 0 units box\ncreate_atoms 1 single 0.004 0.001 -0.002 units box\n\
         set type 1 diameter 0.001 density 2500\nset atom 3 diameter 0.0008 vx 0.1 vy -0.2 vz 0.3\nthermo_modify lost ignore\n",
        deck_head(1, -0.01, 0.01)
    )
}

fn lines(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path).unwrap().lines().map(String::from).collect()
}

#[test]
fn fix_print_substitutes_its_text_at_multiples_of_n_and_writes_the_title() {
    let dir = tempfile::tempdir().unwrap();
    run_dem(
        dir.path(),
        &format!(
            "{}fix integr all nve/sphere\nvariable t equal step*dt\n\
             fix p1 all print 40 \"${{t}} $(step) $(atoms)\" file p1.txt screen no title \"# time step atoms ${{t}}\"\n\
             fix p2 all print 50 \"step $(step)\" file p2.txt screen no\nfix p3 all print 60 \"x\" file p3.txt screen no title none\n\
             run 100\nrun 30\nfix p4 all print 25 \"on screen $(step)\" screen yes\nrun 25\n",
            three()
        ),
    );
    // Titles verbatim, not substituted; the default title; none.
    assert_eq!(lines(&dir.path().join("p1.txt")), ["# time step atoms ${t}", "4e-05 40 3", "8e-05 80 3", "0.00012 120 3"]);
    assert_eq!(lines(&dir.path().join("p2.txt")), ["# Fix print output for fix p2", "step 50", "step 100", "step 150"]);
    assert_eq!(lines(&dir.path().join("p3.txt")), ["x", "x"]);
    let log = std::fs::read_to_string(dir.path().join("log.dem")).unwrap();
    assert!(log.contains("\non screen 150\n"), "{log}");
    assert!(!log.contains("on screen 130"));
}

#[test]
fn fix_ave_time_averages_windows_and_reads_zero_before_the_first() {
    let dir = tempfile::tempdir().unwrap();
    let screen = run_dem(
        dir.path(),
        &format!(
            "{}fix integr all nve/sphere\nvariable s equal step\nvariable twice equal 2*step\n\
             fix a all ave/time 2 3 10 v_s file ave.txt\nfix b all ave/time 5 2 10 v_s v_twice ave running\n\
             fix w all ave/time 10 1 10 v_s ave window 2\n\
             run 9\nprint \"before $(f_a) $(f_b[2])\"\nrun 1\nprint \"at10 $(f_a) $(f_b[1]) $(f_b[2]) $(f_w)\"\n\
             run 10\nprint \"at20 $(f_a) $(f_b[1]) $(f_w)\"\nrun 10\nprint \"at30 $(f_w)\"\n",
            three()
        ),
    );
    assert!(screen.contains("before 0 0\n"), "{screen}");
    // f_a: mean of steps 6, 8, 10 = 8; f_b: mean of 5 and 10 = 7.5 (15 for 2·step); f_w
    // (Nrepeat 1) samples at the set-up step 0 too (FixAveTime::nextvalid): (0 + 10)/2.
    assert!(screen.contains("at10 8 7.5 15 5\n"), "{screen}");
    // f_b running: (7.5 + 17.5)/2; f_w: window of 2: (10 + 20)/2.
    assert!(screen.contains("at20 18 12.5 15\n"), "{screen}");
    assert!(screen.contains("at30 25\n"), "{screen}");
    assert_eq!(lines(&dir.path().join("ave.txt")), ["# Time-averaged data for fix a", "# TimeStep v_s", "10 8", "20 18", "30 28"]);
}

#[test]
fn unfix_of_a_wall_removes_the_wall() {
    let dir = tempfile::tempdir().unwrap();
    let screen = run_dem(
        dir.path(),
        &format!(
            "{}{HOOKE}create_atoms 1 single 0 0 -0.002 units box\nset type 1 diameter 0.001 density 2500\n\
             fix base all wall/gran model hooke/stiffness tangential history primitive type 1 zplane -0.0025\n\
             fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\nfix integr all nve/sphere\n\
             run 20000\nprint \"resting $(bound(all,zmin))\"\nunfix base\nrun 20000\nprint \"fallen $(bound(all,zmin))\"\n",
            deck_head(1, -0.01, 0.01)
        ),
    );
    let value = |key: &str| -> f64 {
        screen.lines().find_map(|l| l.strip_prefix(key)).unwrap_or_else(|| panic!("{key}: {screen}")).trim().parse().unwrap()
    };
    let resting = value("resting ");
    assert!(resting > -0.00201 && resting < -0.0019, "{resting}");
    // 0.02 s of free fall from rest: 2 mm below the plane it rested on.
    let fallen = value("fallen ");
    assert!((fallen - (resting - 0.5 * 9.81 * 0.02f64.powi(2))).abs() < 1e-4, "{resting} {fallen}");
    let (code, _, err) = run_with_code(dir.path(), &format!("{}unfix nope\n", three()));
    assert_eq!(code, 1);
    assert!(err.contains("unfix: fix 'nope' does not exist"), "{err}");
}

fn run_with_code(dir: &Path, deck: &str) -> (i32, String, String) {
    std::fs::write(dir.join("in.x"), deck).unwrap();
    let out = assert_cmd::Command::cargo_bin("eepa-dem").unwrap().args(["-in", "in.x", "-log", "none"]).current_dir(dir).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn group_functions_and_thermo_keywords() {
    let dir = tempfile::tempdir().unwrap();
    let screen = run_dem(
        dir.path(),
        &format!(
            "{}timestep 2e-6\nfix integr all nve/sphere\nrun 10\n\
             print \"count $(count(all)) mass $(mass(all))\"\n\
             print \"bound $(bound(all,xmin)) $(bound(all,xmax)) $(bound(all,ymin)) $(bound(all,ymax)) $(bound(all,zmin)) $(bound(all,zmax))\"\n\
             print \"xcm $(xcm(all,x)) vcm $(vcm(all,z))\"\n\
             print \"thermo $(step) $(dt) $(time) $(atoms) $(ke) $(cpu>=0)\"\n",
            three()
        ),
    );
    let find = |key: &str| screen.lines().find(|l| l.starts_with(key)).unwrap_or_else(|| panic!("{key}: {screen}")).to_string();
    let m_big = 4.0 * std::f64::consts::PI / 3.0 * 0.0005f64.powi(3) * 2500.0;
    let m_small = 4.0 * std::f64::consts::PI / 3.0 * 0.0004f64.powi(3) * 2500.0;
    let count = find("count");
    assert!(count.starts_with("count 3 mass "), "{count}");
    let mass: f64 = count.rsplit(' ').next().unwrap().parse().unwrap();
    assert!((mass - (2.0 * m_big + m_small)).abs() < 1e-9 * mass, "{count}");
    let b: Vec<f64> = find("bound").split_whitespace().skip(1).map(|w| w.parse().unwrap()).collect();
    // Atom 3 moves 2e-5 s × (0.1, -0.2, 0.3) m/s; 1 and 2 are pushed apart along x.
    assert!(b[0] < 0.0 && (b[1] - 0.004002).abs() < 1e-12 && b[2] == 0.0 && (b[3] - 0.000996).abs() < 1e-12, "{b:?}");
    assert!((b[4] - (-0.001994)).abs() < 1e-12 && b[5] == 0.0, "{b:?}");
    let xcm_line = find("xcm");
    let xcm: Vec<&str> = xcm_line.split_whitespace().collect();
    let vz: f64 = xcm[3].parse().unwrap();
    assert!((vz - 0.3 * m_small / mass).abs() < 1e-12, "{xcm:?}");
    let thermo_line = find("thermo");
    let t: Vec<&str> = thermo_line.split_whitespace().collect();
    let num: Vec<f64> = t[1..5].iter().map(|w| w.parse().unwrap()).collect();
    assert_eq!(num, [10.0, 2e-6, 10.0 * 2e-6, 3.0]);
    assert_eq!(t[6], "1");
}

#[test]
fn contact_atom_property_atom_and_reduce() {
    let dir = tempfile::tempdir().unwrap();
    let screen = run_dem(
        dir.path(),
        &format!(
            "{}compute c all contact/atom\ncompute cs all contact/atom skin 0.003\ncompute p all property/atom radius mass\ncompute r all property/atom radius\n\
             compute n all reduce sum c_c\ncompute nmax all reduce max c_cs\ncompute rmin all reduce min c_r\ncompute pave all reduce ave c_p[1] c_p[2]\n\
             compute xs all reduce sum x vx fz\n\
             thermo_style custom step c_n c_nmax c_rmin c_pave[1] c_xs[2]\nthermo_modify format float %.17g\nrun 0\n\
             print \"reduce $(c_n) $(c_nmax) $(c_rmin) $(c_pave[1]) $(c_xs[2])\"\n",
            three()
        ),
    );
    // One contact (atoms 1, 2): the sum over atoms counts it twice. With a 3 mm skin atom 2
    // also reaches atom 3.
    let r: Vec<f64> = screen.lines().find_map(|l| l.strip_prefix("reduce ")).unwrap().split_whitespace().map(|w| w.parse().unwrap()).collect();
    assert_eq!(r[..3], [2.0, 2.0, 0.0004]);
    assert!((r[3] - 0.0014 / 3.0).abs() < 1e-18 && (r[4] - 0.1).abs() < 1e-15, "{r:?}");
    let rows = read_thermo(&dir.path().join("log.dem"));
    assert_eq!(rows[0][1..], [2.0, 2.0, 0.0004, 0.0014 / 3.0, 0.1]);
    let (_, _, err) = run_with_code(dir.path(), &format!("{}compute bad all reduce sum radius\n", three()));
    assert!(err.contains("compute: compute reduce input 'radius' is not supported by LIGGGHTS 3.8: use 'compute P all property/atom radius'"), "{err}");
    let (_, _, err) = run_with_code(dir.path(), &format!("{}compute bad all reduce sum c_none\n", three()));
    assert!(err.contains("Compute ID 'none' for compute reduce does not exist"), "{err}");
}

#[test]
fn dump_custom_writes_every_column_with_item_headers_and_undump_stops_it() {
    let dir = tempfile::tempdir().unwrap();
    run_dem(
        dir.path(),
        &format!(
            "{}compute c all contact/atom\nfix integr all nve/sphere\n\
             dump d all custom 5 dump.all id type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz radius diameter mass density c_c\n\
             dump_modify d sort id\nrun 10\nundump d\nrun 10\n",
            three()
        ),
    );
    let l = lines(&dir.path().join("dump.all"));
    assert_eq!(&l[0..4], &["ITEM: TIMESTEP", "0", "ITEM: NUMBER OF ATOMS", "3"]);
    assert_eq!(l[4], "ITEM: BOX BOUNDS ff ff ff");
    assert_eq!(l[5], "-0.01 0.01");
    assert_eq!(
        l[8],
        "ITEM: ATOMS id type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz radius diameter mass density c_c "
    );
    let atom1: Vec<&str> = l[9].split_whitespace().collect();
    assert_eq!(atom1.len(), 25);
    assert_eq!((atom1[0], atom1[1], atom1[5], atom1[20], atom1[21], atom1[23], atom1[24]), ("1", "1", "0", "0.0005", "0.001", "2500", "1"));
    assert!(l[9].ends_with(' '));
    // Steps 0, 5, 10 only: undump stops it.
    let steps: Vec<&String> = l.iter().enumerate().filter(|(k, _)| *k > 0 && l[k - 1] == "ITEM: TIMESTEP").map(|(_, s)| s).collect();
    assert_eq!(steps, ["0", "5", "10"]);
    let (_, _, err) = run_with_code(dir.path(), &format!("{}undump nope\n", three()));
    assert!(err.contains("undump: dump 'nope' does not exist"), "{err}");
    let (_, _, err) = run_with_code(dir.path(), &format!("{}dump d all custom 1 x.dump id bogus\n", three()));
    assert!(err.contains("dump custom column 'bogus' is not supported"), "{err}");
}

#[test]
fn dump_custom_vtk_writes_one_poly_data_file_per_step() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("post")).unwrap();
    run_dem(
        dir.path(),
        &format!(
            "{}fix integr all nve/sphere
dump v all custom/vtk 5 post/d*.vtk id type x y z vx vy vz fx fy fz radius
\
             dump x all custom/vtk 10 post/x*.vtp id x y z omegax omegay omegaz radius\nrun 10\n",
            three()
        ),
    );
    let mut names: Vec<String> = std::fs::read_dir(dir.path().join("post")).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    assert_eq!(
        names,
        ["d0.vtk", "d10.vtk", "d5.vtk", "dboundingBox_0.vtk", "dboundingBox_10.vtk", "dboundingBox_5.vtk", "x0.vtp", "x10.vtp", "xboundingBox_0.vtk", "xboundingBox_10.vtk"]
    );
    // Legacy VTK: points, one vertex per sphere, the arrays (v and f as vectors).
    let l = lines(&dir.path().join("post/d5.vtk"));
    assert_eq!(l[0], "# vtk DataFile Version 3.0");
    assert_eq!(&l[2..5], &["ASCII", "DATASET POLYDATA", "POINTS 3 double"]);
    assert_eq!(l[8], "VERTICES 3 6");
    assert_eq!(&l[9..12], &["1 0", "1 1", "1 2"]);
    assert_eq!(l[12], "POINT_DATA 3");
    let headers: Vec<&String> = l.iter().filter(|s| s.starts_with("SCALARS") || s.starts_with("VECTORS")).collect();
    assert_eq!(headers, ["SCALARS id int 1", "SCALARS type int 1", "VECTORS v double", "VECTORS f double", "SCALARS radius double 1"]);
    // Every array has one entry per point.
    let v = l.iter().position(|s| s == "VECTORS v double").unwrap();
    assert_eq!(l[v + 3].split_whitespace().count(), 3);
    assert!(l[v + 4].starts_with("VECTORS f"));
    let bb = lines(&dir.path().join("post/dboundingBox_5.vtk"));
    assert_eq!(&bb[3..5], &["DATASET RECTILINEAR_GRID", "DIMENSIONS 2 2 2"]);
    // XML poly data: well formed, with the omega vector.
    let x = std::fs::read_to_string(dir.path().join("post/x10.vtp")).unwrap();
    assert!(x.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\""), "{x}");
    assert!(x.contains("<Piece NumberOfPoints=\"3\" NumberOfVerts=\"3\""));
    assert!(x.contains("Name=\"omega\" NumberOfComponents=\"3\""));
    assert_eq!(x.matches("<DataArray").count(), x.matches("</DataArray>").count());
    let (_, _, err) = run_with_code(dir.path(), &format!("{}dump v all custom/vtk 5 post/d*.xyz id x y z\n", three()));
    assert!(err.contains("must end in .vtk (legacy VTK) or .vtp"), "{err}");
}

/// A run stopped by SIGINT or SIGTERM ends at the end of a step: every file complete up to
/// its last line, exit status 128 + the signal, one line on stderr.
#[test]
fn a_signal_stops_the_run_cleanly_with_every_file_complete() {
    for (signal, name, code) in [("-INT", "SIGINT", 130), ("-TERM", "SIGTERM", 143)] {
        let dir = tempfile::tempdir().unwrap();
        let deck = format!(
            "{}fix integr all nve/sphere
variable t equal step*dt
fix p all print 100 \"${{t}} $(step)\" file print.txt screen no\n\
             dump d all custom 100 dump.txt id x y z\nthermo 100\nrun 100000000\n",
            three()
        );
        std::fs::write(dir.path().join("in.long"), deck).unwrap();
        let bin = assert_cmd::cargo::cargo_bin("eepa-dem");
        let child = std::process::Command::new(bin)
            .args(["-in", "in.long", "-log", "log.long"])
            .current_dir(dir.path())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until the run is under way.
        let started = std::time::Instant::now();
        while lines_or_empty(&dir.path().join("print.txt")).len() < 20 {
            assert!(started.elapsed().as_secs() < 60, "the run did not start");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let kill = std::process::Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap();
        assert!(kill.success());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(&format!("in.long:31: run: interrupted by {name} at step")), "{err}");
        for f in ["print.txt", "dump.txt", "log.long"] {
            let text = std::fs::read_to_string(dir.path().join(f)).unwrap();
            assert!(text.ends_with('\n'), "{f} ends mid-line");
        }
        // The print file: one whole line per 100 steps; the dump: whole snapshots.
        let p = lines(&dir.path().join("print.txt"));
        for (k, line) in p.iter().enumerate().skip(1) {
            assert_eq!(line.split_whitespace().nth(1).unwrap(), (100 * k).to_string(), "{f:?}", f = line);
        }
        // Every snapshot has as many atom lines as its header says.
        let d = lines(&dir.path().join("dump.txt"));
        let mut k = 0;
        while k < d.len() {
            assert_eq!(d[k], "ITEM: TIMESTEP");
            let n: usize = d[k + 3].parse().unwrap();
            assert!(d[k + 8].starts_with("ITEM: ATOMS"));
            assert!(d[k + 9..k + 9 + n].iter().all(|l| l.split_whitespace().count() == 4), "snapshot at line {k}");
            k += 9 + n;
        }
    }
}

fn lines_or_empty(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path).map(|t| t.lines().map(String::from).collect()).unwrap_or_default()
}

/// On a terminal (a pseudo-terminal from util-linux's `script`), a run that takes more than
/// a second shows the progress line on stderr: step, simulated time, particles, rate; it is
/// erased at the end and never reaches stdout. (The quiet start is set to 0 s here, so the
/// test does not depend on how fast the build is.)
#[test]
fn progress_line_on_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let deck = format!(
        "{}{HOOKE}create_atoms 1 single 0 0 0 units box\nset type 1 diameter 0.001 density 2500\nfix integr all nve/sphere\nthermo 0\nrun 2000000 post no\n",
        deck_head(1, -0.01, 0.01)
    );
    std::fs::write(dir.path().join("in.prog"), deck).unwrap();
    let bin = assert_cmd::cargo::cargo_bin("eepa-dem");
    let command = format!("EEPA_DEM_PROGRESS_AFTER=0 {} -in in.prog -log none > screen.txt", bin.display());
    let status = std::process::Command::new("script")
        .args(["-qec", &command, "typescript"])
        .current_dir(dir.path())
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .status()
        .expect("util-linux 'script' is needed for this test (apt-get install util-linux)");
    assert!(status.success());
    let tty = String::from_utf8_lossy(&std::fs::read(dir.path().join("typescript")).unwrap()).to_string();
    let line = tty.split('\r').find(|l| l.contains("particle-steps/s")).unwrap_or_else(|| panic!("no progress line: {tty:?}"));
    let words: Vec<&str> = line.trim_start_matches("\x1b[2K").split_whitespace().collect();
    assert_eq!((words[0], words[2], words[3], words[6], words[7]), ("step", "t", "=", "1", "particles"), "{line:?}");
    assert!(words[1].parse::<u64>().unwrap() > 0 && words[8].parse::<f64>().unwrap() > 0.0, "{line:?}");
    assert!(tty.trim_end().ends_with("\x1b[2K") || tty.contains("\r\x1b[2K\n") || tty.contains("\r\x1b[2KScript done"), "the line is erased at the end: {tty:?}");
    let screen = std::fs::read_to_string(dir.path().join("screen.txt")).unwrap();
    assert!(!screen.contains('\x1b') && !screen.contains("particle-steps"), "{screen}");
}

/// `atom_modify sort N BINSIZE`: LIGGGHTS orders the particles by spatial bin at each run's
/// set-up and every N steps (default 1000, half the neighbour cutoff); dumps and data files
/// list them in that order. `sort 0 0` keeps the creation order.
#[test]
fn atom_sort_orders_particles_by_bin_at_set_up() {
    let deck = |sort: &str| {
        format!(
            "{}{HOOKE}{sort}create_atoms 1 single 0.005 0.005 0.005 units box\ncreate_atoms 1 single -0.005 0.005 0.005 units box\n\
             create_atoms 1 single 0.005 -0.005 -0.005 units box\nset type 1 diameter 0.001 density 2500\n\
             dump d all custom 1 order.dump id\nrun 0\n",
            deck_head(1, -0.01, 0.01)
        )
    };
    let order = |sort: &str| -> Vec<String> {
        let dir = tempfile::tempdir().unwrap();
        run_dem(dir.path(), &deck(sort));
        lines(&dir.path().join("order.dump"))[9..].iter().map(|l| l.trim().to_string()).collect()
    };
    // Bins z-major, then y, then x: atom 3 (low z), then 2 (low x), then 1.
    assert_eq!(order(""), ["3", "2", "1"]);
    assert_eq!(order("atom_modify sort 0 0\n"), ["1", "2", "3"]);
    assert_eq!(order("atom_modify sort 1000 0.05\n"), ["1", "2", "3"], "one bin: no sort");
}

#[test]
fn thermo_reads_the_box_volume_lengths_and_bounds() {
    let dir = tempfile::tempdir().unwrap();
    let screen = run_dem(dir.path(), &format!("{}thermo_style custom step vol lx lz xlo zhi\nthermo_modify norm yes\nrun 0\n", three()));
    let header = screen.lines().find(|l| l.trim_start().starts_with("Step")).expect("a thermo header");
    assert_eq!(header.split_whitespace().collect::<Vec<_>>(), ["Step", "Volume", "Lx", "Lz", "Xlo", "Zhi"]);
    let row = read_thermo(&dir.path().join("log.dem")).pop().expect("a thermo row");
    // The deck's box is [-0.01, 0.01]³ with fixed boundaries; the volume is not normalised.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
    assert!(close(row[1], 8e-6) && close(row[2], 0.02) && close(row[3], 0.02), "{row:?}");
    assert!(close(row[4], -0.01) && close(row[5], 0.01), "{row:?}");
}
