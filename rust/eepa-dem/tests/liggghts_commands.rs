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
