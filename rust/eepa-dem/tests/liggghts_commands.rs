//! Deck commands against LIGGGHTS 3.8 on the same deck: `group` (region, type, id, union,
//! subtract, used by `set`, `velocity`, fixes and dumps) and `reset_timestep` (step and time
//! re-based, the run carrying on). Dumps must agree to 1e-10 (bits in practice) and the thermo
//! tables (step, time) exactly. Fails with the install command when LIGGGHTS is missing.

mod common;

use common::*;

fn deck(file: &str) -> String {
    let mut atoms = String::new();
    for k in 0..8 {
        let (x, z) = (-0.004 + 0.0011 * k as f64, 0.0006 + 0.0004 * (k % 3) as f64);
        atoms += &format!("create_atoms {} single {x:e} 0 {z:e} units box\n", 1 + k % 2);
    }
    format!(
        "{head}{HERTZ}fix wall all wall/gran model hertz tangential history rolling_friction cdt primitive type 2 zplane 0\n\
         {atoms}set group all diameter 0.001 density 2500\n\
         region left block -0.01 0 -0.01 0.01 -0.01 0.01 units box\n\
         group left region left\ngroup two type 2\ngroup odd id 1:8:2\ngroup moving union left odd\n\
         group still subtract all moving\ngroup both intersect left two\n\
         velocity two set 0.02 0 -0.05 units box\nset group odd omegay 30\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr moving nve/sphere\n{dump}\
         thermo_style custom step time atoms\nthermo 100\nthermo_modify format float %.17g\n\
         run 600\nreset_timestep 100\nrun 400\nreset_timestep 0\nrun 300\n",
        head = deck_head(2, -0.01, 0.01),
        dump = dump_lines(file).replace("dump d all", "dump d moving"),
    )
}

#[test]
fn groups_and_reset_timestep_match_liggghts() {
    let dir = tempfile::tempdir().unwrap();
    run_liggghts(dir.path(), &deck("dump.liggghts"));
    let screen = run_dem(dir.path(), &deck("dump.dem"));
    for count in ["4 atoms in group left", "4 atoms in group two", "4 atoms in group odd", "6 atoms in group moving", "2 atoms in group still", "2 atoms in group both"] {
        assert!(screen.contains(count), "eepa-dem did not say '{count}':\n{screen}");
        let log = std::fs::read_to_string(dir.path().join("log.liggghts")).unwrap();
        assert!(log.contains(count), "LIGGGHTS did not say '{count}'");
    }
    assert_same_history(dir.path(), "groups, reset_timestep");
    // The three thermo tables (steps 0-600, 100-500, 0-300) and their times.
    let text = |f: &str| std::fs::read_to_string(dir.path().join(f)).unwrap();
    let rows = |t: String| t.lines().filter(|l| l.split_whitespace().count() == 3 && l.split_whitespace().all(|w| w.parse::<f64>().is_ok())).map(String::from).collect::<Vec<_>>();
    let (a, b) = (rows(text("log.liggghts")), rows(text("log.dem")));
    assert_eq!(a.len(), 16, "{a:?}");
    assert_eq!(a, b, "thermo step/time/atoms differ");
}

/// LIGGGHTS' packing tutorial to step 25000: insert/pack, then fix adapt growing every sphere
/// every 40 steps through an atom-style variable of `compute property/atom radius`. The
/// growth run keeps the neighbour cutoff of its set-up, so from step 24244 on some pairs of
/// grown spheres lie in bins the neighbour search does not reach; LIGGGHTS gives them no
/// force, and eepa-dem must not either. Positions, velocities, radii, forces and masses are
/// compared bit for bit every 250 steps (the growth changes every radius and mass).
#[test]
fn fix_adapt_growth_matches_liggghts_bit_for_bit_past_its_unsearched_pairs() {
    let path = "/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public/packing/in.packing";
    let tutorial = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{path}: {e}; install LIGGGHTS' tutorials with scripts/install-deps (Debian's liggghts-doc)"));
    let deck = |file: &str| {
        let fmt = ["%d"].into_iter().chain(std::iter::repeat("%.17g").take(11)).collect::<Vec<_>>().join(" ");
        let dump = format!("dump bits all custom 250 {file} id x y z vx vy vz radius fx fy fz mass\ndump_modify bits format \"{fmt}\"\nunfix\t\tins");
        let text = tutorial.replace("unfix\t\tins", &dump).replace("run\t\t${growts}", "run\t\t24999").replace("run\t\t${relaxts}", "run\t\t0");
        assert_eq!(text.matches("dump bits").count() + text.matches("run\t\t24999").count() + text.matches("run\t\t0\n").count(), 3, "the tutorial's lines changed");
        text.replace("post/packing_*.vtk", "packing_*.vtk")
    };
    let dir = tempfile::tempdir().unwrap();
    run_liggghts(dir.path(), &deck("dump.liggghts"));
    let screen = run_dem(dir.path(), &deck("dump.dem"));
    let err = String::from_utf8_lossy(&std::fs::read(dir.path().join("log.dem")).unwrap()).into_owned();
    assert!(err.contains("WARNING: step 24244: spheres have grown past") || screen.contains("WARNING: step 24244"), "no warning about the unsearched pairs");
    let a = read_dump(&dir.path().join("dump.liggghts"));
    let b = read_dump(&dir.path().join("dump.dem"));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "the dumps have different steps or atoms");
    assert_eq!(a.keys().next_back().map(|k| k.0), Some(25000));
    let differ: Vec<_> = a.iter().filter(|(k, v)| b[k] != **v).map(|(k, _)| *k).collect();
    assert!(differ.is_empty(), "{} of {} rows differ, the first at step {} atom {}", differ.len(), a.len(), differ[0].0, differ[0].1);
    // The spheres grew: by 1.0002629^626 = 1.179 from step 1 to step 25000.
    let first = *b.keys().next().unwrap();
    let (r0, r1) = (b[&first][6], b[&(25000, first.1)][6]);
    assert!(first.0 <= 250 && r1 > 1.17 * r0, "radius {r0} at step {} and {r1} at step 25000", first.0);
}

/// `compute pair/gran/local` written by `dump local`: eighteen spheres stacked in three
/// overlapping layers on a floor (Hertz with shear history and cdt rolling friction) spring
/// apart and settle; every 250 or 500 steps each touching pair's row, evaluated anew at
/// output time, must be LIGGGHTS' to the bit: the default fields (pos, vel, id, force,
/// torque, history, contactArea), then the others (delta, contactPoint, the normal and
/// tangential parts of force and torque, with `index`). LIGGGHTS allows one such compute per
/// run, so each set is its own run.
fn pair_local_deck(fields: &str, ncols: usize, every: u32, file: &str) -> String {
    let mut atoms = String::new();
    for k in 0..18 {
        let (iz, rest) = (k / 6, k % 6);
        let (ix, iy) = (rest / 2, rest % 2);
        let (x, y, z) = (-0.00099 + 0.00099 * ix as f64 + 0.0002 * iz as f64, -0.0005 + 0.00099 * iy as f64, 0.000499 + 0.00098 * iz as f64);
        atoms += &format!("create_atoms 1 single {x:e} {y:e} {z:e} units box\nset atom {} diameter 0.001 density 2500\n", k + 1);
    }
    let index = if fields.is_empty() { "" } else { "index " };
    let columns: Vec<String> = (1..=ncols).map(|k| format!("c_pgl[{k}]")).collect();
    let formats = (if fields.is_empty() { "" } else { "%d " }).to_string() + &vec!["%.17g"; ncols].join(" ");
    format!(
        "{head}{HERTZ}fix floor all wall/gran model hertz tangential history rolling_friction cdt primitive type 2 zplane 0\n\
         {atoms}compute pgl all pair/gran/local {fields}\nfix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n\
         dump pairs all local {every} {file} {index}{cols}\ndump_modify pairs format \"{formats}\"\n\
         dump vtk all local/gran/vtk {every} {file}_*.vtk pgl\nrun 3000\n",
        head = deck_head(2, -0.01, 0.01),
        cols = columns.join(" "),
    )
}

#[test]
fn pair_gran_local_rows_match_liggghts_bit_for_bit() {
    for (fields, ncols, every) in [("", 25, 500), ("delta contactPoint force_tangential torque_tangential force_normal torque_normal id pos", 25, 250)] {
        let dir = tempfile::tempdir().unwrap();
        run_liggghts(dir.path(), &pair_local_deck(fields, ncols, every, "pairs.liggghts"));
        run_dem(dir.path(), &pair_local_deck(fields, ncols, every, "pairs.dem"));
        let [a, b] = ["pairs.liggghts", "pairs.dem"].map(|f| std::fs::read_to_string(dir.path().join(f)).unwrap());
        assert_eq!(a, b, "dump local of pair/gran/local {fields:?} differs from LIGGGHTS'");
        // dump local/gran/vtk of the same compute: LIGGGHTS' VTK files, byte for byte (with
        // contactPoint three points and lines per contact).
        let files = same_vtk_files(dir.path(), "pairs.liggghts_", "pairs.dem_");
        let first = std::fs::read_to_string(dir.path().join("pairs.liggghts_0.vtk")).unwrap();
        assert!(files == 3000 / every as usize + 1 && first.contains("CELL_DATA"), "{fields:?}: {files} VTK files");
        // The dump holds pairs: touching rows at most of its snapshots.
        let rows = a.lines().filter(|l| l.split_whitespace().count() >= ncols).count();
        assert!(rows > 40, "{fields:?}: only {rows} pair rows");
    }
}

/// The thermo keywords of LIGGGHTS 3.8 beyond step, atoms and ke (elapsed, elaplong,
/// erotate, density, fmax, fnorm, xy, time) and the formula functions that read the run's
/// progress (ramp, swiggle, cwiggle, vdisplace), over two runs: every thermo row must be
/// LIGGGHTS' text at %.17g.
#[test]
fn thermo_keywords_and_run_progress_functions_match_liggghts() {
    let deck = pair_local_deck("", 25, 500, "unused")
        .replace("compute pgl all pair/gran/local \n", "")
        .replace("dump vtk all local/gran/vtk 500 unused_*.vtk pgl\n", "")
        .replace("dump pairs all local 500 unused ", "variable r equal ramp(1,3)\nvariable w equal swiggle(0.5,0.2,0.0004)+cwiggle(0,0.1,0.0007)+vdisplace(1,2)\n#")
        .replace("dump_modify pairs", "#")
        .replace(
            "run 3000\n",
            "thermo_style custom step elapsed elaplong atoms ke erotate density fmax fnorm xy v_r v_w time\nthermo 100\nthermo_modify format float %.17g\nrun 1000\nrun 700\n",
        );
    assert!(deck.contains("ramp(1,3)") && !deck.contains("pair/gran/local"), "{deck}");
    let dir = tempfile::tempdir().unwrap();
    run_liggghts(dir.path(), &deck);
    run_dem(dir.path(), &deck);
    let rows = |f: &str| -> Vec<String> {
        std::fs::read_to_string(dir.path().join(f)).unwrap().lines().filter(|l| l.split_whitespace().count() == 13 && l.split_whitespace().all(|w| w.parse::<f64>().is_ok())).map(String::from).collect()
    };
    let (a, b) = (rows("log.liggghts"), rows("log.dem"));
    assert_eq!(a.len(), 19, "{a:?}");
    assert_eq!(a, b, "thermo rows differ from LIGGGHTS'");
}

/// A bed poured into a walled box (or a box periodic in x and y), then `delete_atoms region`
/// (IDs renumbered: LIGGGHTS' contact histories keep naming partners by their old IDs, so
/// most are lost or land on another pair; eepa-dem must lose and misplace the same ones) and
/// `delete_atoms group ... compress no`, each followed by a run. Every dumped value must be
/// bit-identical.
fn delete_deck(file: &str, periodic: bool) -> String {
    let walls = if periodic {
        String::new()
    } else {
        ["xplane -0.005", "xplane 0.005", "yplane -0.004", "yplane 0.004"]
            .iter()
            .enumerate()
            .map(|(k, w)| format!("fix side{k} all wall/gran model hertz tangential history primitive type 2 {w}\n"))
            .collect()
    };
    format!(
        "atom_style granular\natom_modify map array\nboundary {}\nnewton off\ncommunicate single vel yes\nunits si\n\
         region domain block -0.005 0.005 -0.004 0.004 0 0.016 units box\ncreate_box 2 domain\n\
         neighbor 0.0002 bin\nneigh_modify delay 0\ntimestep 2e-6\n{HERTZ}\
         fix wall all wall/gran model hertz tangential history rolling_friction cdt primitive type 2 zplane 0\n{walls}\
         fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.0005\n\
         fix pts2 all particletemplate/sphere 15485867 atom_type 1 density constant 2500 radius constant 0.0004\n\
         fix pdd all particledistribution/discrete 32452843 2 pts 0.6 pts2 0.4\n\
         region ins block -0.0045 0.0045 -0.0035 0.0035 0.001 0.015 units box\n\
         fix ins all insert/pack seed 86028157 distributiontemplate pdd insert_every once overlapcheck yes vel constant 0.1 0.2 -0.3 particles_in_region 220 region ins\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n\
         dump d all custom 250 {file} {DUMP_COLUMNS}\ndump_modify d format \"%d{}\"\n\
         thermo_style custom step atoms ke\nthermo 1000\nthermo_modify format float %.17g\nrun 8000\n\
         region top block -0.003 0.003 -0.004 0.004 0.0025 0.016 units box\ndelete_atoms region top\nrun 4000\n\
         group few id 1:40:3\ndelete_atoms group few compress no\nrun 3000\n",
        if periodic { "p p m" } else { "m m m" },
        " %.17g".repeat(15)
    )
}

#[test]
fn delete_atoms_matches_liggghts_bit_for_bit_with_its_renumbered_histories() {
    for periodic in [false, true] {
        let label = if periodic { "delete_atoms, periodic box" } else { "delete_atoms, walled box" };
        let dir = tempfile::tempdir().unwrap();
        run_liggghts(dir.path(), &delete_deck("dump.liggghts", periodic));
        let screen = run_dem(dir.path(), &delete_deck("dump.dem", periodic));
        let deleted = |text: &str| text.lines().filter(|l| l.starts_with("Deleted ")).map(String::from).collect::<Vec<_>>();
        let log = std::fs::read_to_string(dir.path().join("log.liggghts")).unwrap();
        assert_eq!(deleted(&screen).len(), 2, "{label}: {screen}");
        assert_eq!(deleted(&screen), deleted(&log), "{label}: the deleted counts differ");
        assert_same_history(dir.path(), label);
        let (_, _, exact, total) = compare_dumps(&dir.path().join("dump.liggghts"), &dir.path().join("dump.dem"));
        assert_eq!(exact, total, "{label}: not bit-identical");
    }
}
