//! Every rejected deck stops with one line naming file, line, command and reason; runaway
//! values stop the run with the step, the particles and the quantity; a time step above the
//! laws' stable estimate is warned about, naming the limiting contact type.

mod common;

use assert_cmd::Command;

const HEAD: &str = "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n\
communicate single vel yes\nunits si\nregion domain block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box\n\
create_box 1 domain\nneighbor 0.0002 bin\nneigh_modify delay 0\ntimestep 1e-6\n";

const HOOKE: &str = "fix m1 all property/global kn peratomtypepair 1 2000\n\
fix m2 all property/global kt peratomtypepair 1 800\n\
fix m3 all property/global gamman peratomtypepair 1 100\n\
fix m4 all property/global gammat peratomtypepair 1 50\n\
fix m5 all property/global coefficientFriction peratomtypepair 1 0.4\n\
pair_style gran model hooke/stiffness tangential history\npair_coeff * *\n";

/// Run a deck; returns (exit code, stdout, stderr).
fn run(deck: &str) -> (i32, String, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.deck"), deck).unwrap();
    let out = Command::cargo_bin("eepa-dem").unwrap().args(["-in", "in.deck", "-log", "none"]).current_dir(dir.path()).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

/// The deck fails with exactly one error line on stderr that contains every piece of `expect`.
fn fails_with(deck: &str, expect: &[&str]) {
    let (code, _, err) = run(deck);
    assert_eq!(code, 1, "expected a deck error, stderr: {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "expected one error line, got: {err}");
    for e in expect {
        assert!(lines[0].contains(e), "'{}' does not contain '{e}'", lines[0]);
    }
}

#[test]
fn unsupported_command_names_file_line_and_command() {
    fails_with(&format!("{HEAD}fix_modify x y\n"), &["ERROR: in.deck:12: fix_modify:", "command 'fix_modify' is not supported"]);
}

#[test]
fn unsupported_styles_and_keywords_are_named() {
    fails_with(&format!("{HEAD}fix f all freeze\n"), &["in.deck:12: fix:", "fix style 'freeze' is not supported"]);
    fails_with(&format!("{HEAD}pair_style gran model luding tangential history\n"), &["in.deck:12: pair_style:", "'luding'"]);
    fails_with(&format!("{HEAD}pair_style gran model hertz tangential history bogus on\n"), &["in.deck:12:", "setting 'bogus'"]);
    fails_with(&format!("{HEAD}units lj\n"), &["in.deck:12: units:", "'lj'"]);
    fails_with("atom_style granular\nboundary pf p p\n", &["in.deck:2: boundary:", "both sides of a periodic boundary must be periodic"]);
    fails_with(&format!("{HEAD}neigh_modify exclude type 1 1\n"), &["in.deck:12: neigh_modify:", "'exclude'"]);
    fails_with(&format!("{HEAD}fix w all wall/gran model hertz tangential history primitive type 1 sphere 1\n"), &["in.deck:12: fix:", "'sphere'"]);
    fails_with(
        &format!("{HEAD}pair_style gran model edinburgh/stiffness tangential history\n"),
        &["in.deck:12: pair_style:", "fixKc on"],
    );
    fails_with(
        &format!("{HEAD}pair_style gran model eepa tangential history eepaFrictionLimit on eepaRepulsiveFriction on\n"),
        &["in.deck:12: pair_style:", "'eepaFrictionLimit on' and 'eepaRepulsiveFriction on' are alternatives"],
    );
    fails_with(
        &format!("{HEAD}pair_style gran model hertz tangential history eepaRepulsiveFriction on\n"),
        &["in.deck:12: pair_style:", "setting 'eepaRepulsiveFriction' is not supported by model hertz"],
    );
    fails_with(&format!("{HEAD}pair_style gran model eepa tangential history eepaRepulsiveFriction maybe\n"), &["in.deck:12: pair_style:", "for eepaRepulsiveFriction, got 'maybe'"]);
}

#[test]
fn wrong_argument_counts_are_errors() {
    fails_with(&format!("{HEAD}fix p all property/global kn peratomtypepair 1 1 2\n"), &["in.deck:12: fix:", "needs 1 values, got 2"]);
    fails_with(&format!("{HEAD}create_atoms 1 single 0 0 units box\n"), &["in.deck:12: create_atoms:", "number"]);
    fails_with(&format!("{HEAD}fix g all gravity 9.81 vector 0 0\n"), &["in.deck:12: fix:", "3 direction components"]);
    fails_with(&format!("{HEAD}timestep\n"), &["in.deck:12: timestep:"]);
}

#[test]
fn missing_property_is_named_when_the_run_sets_up() {
    let deck = format!(
        "{HEAD}pair_style gran model hooke/stiffness tangential history\npair_coeff * *\n\
         fix m1 all property/global kn peratomtypepair 1 2000\ncreate_atoms 1 single 0 0 0 units box\nrun 1\n"
    );
    fails_with(&deck, &["in.deck:16: run:", "property 'kt'", "property/global kt"]);
}

#[test]
fn undefined_variable_and_bad_expression_name_the_line() {
    fails_with(&format!("{HEAD}timestep ${{dt}}\n"), &["in.deck:12:"]);
    fails_with(&format!("{HEAD}variable a equal 2*(3\nprint \"$a\"\n"), &["in.deck:13:"]);
}

#[test]
fn coincident_spheres_stop_the_run_naming_step_particles_and_quantity() {
    let deck = format!(
        "{HEAD}{HOOKE}create_atoms 1 single 0 0 0 units box\ncreate_atoms 1 single 0 0 0 units box\n\
         set type 1 diameter 0.001 density 2500\nfix integr all nve/sphere\nrun 10\n"
    );
    let (code, out, err) = run(&deck);
    assert_eq!(code, 1, "{out}{err}");
    assert!(err.contains("in.deck:23: run:"), "{err}");
    assert!(err.contains("non-finite force at step 0: atom 1"), "{err}");
    assert!(err.contains("contact with atom 2"), "{err}");
}

#[test]
fn unstable_timestep_is_warned_about_before_the_run() {
    // dt far above 2 sqrt(m*/kn) of the hooke/stiffness pair.
    let deck = format!(
        "{HEAD}{HOOKE}timestep 1e-3\ncreate_atoms 1 single 0 0 0 units box\ncreate_atoms 1 single 0.002 0 0 units box\n\
         set type 1 diameter 0.001 density 2500\nfix integr all nve/sphere\nrun 10\n"
    );
    let (code, out, err) = run(&deck);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("WARNING: timestep 0.001 s exceeds the stable estimate")
            && out.contains("particle-particle contacts of types 1-1 (pair_style gran model hooke/stiffness), spring 2*sqrt(m*/kn)"),
        "{out}"
    );
}

#[test]
fn timestep_warning_names_the_limiting_contact_type() {
    let deck = format!(
        "{HEAD}fix m1 all property/global youngsModulus peratomtype 2.6e10\n\
         fix m2 all property/global poissonsRatio peratomtype 0.3\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5\n\
         fix m6 all property/global LoadingStiffness peratomtypepair 1 1000\n\
         fix m7 all property/global UnloadingStiffness peratomtypepair 1 25\n\
         fix m8 all property/global coefficientAdhesionStiffness peratomtypepair 1 0.6\n\
         fix m9 all property/global overlapExponent scalar 1\nfix m10 all property/global adhesionExponent scalar 1\n\
         fix m11 all property/global pullOffForce peratomtypepair 1 0\nfix m12 all property/global surfaceEnergy peratomtypepair 1 0\n\
         pair_style gran model edinburgh/stiffness fixKc on\npair_coeff * *\n\
         hard_particles yes\nfix w all wall/gran model hertz primitive type 1 zplane -0.005\n\
         create_atoms 1 single 0 0 0 units box\nset type 1 diameter 0.001 density 4350\nfix integr all nve/sphere\n\
         timestep 2e-5\nrun 1\ntimestep 2e-6\nrun 1\n"
    );
    let (code, out, err) = run(&deck);
    assert_eq!(code, 0, "{out}{err}");
    let warnings: Vec<&str> = out.lines().filter(|l| l.starts_with("WARNING")).collect();
    // dt = 2e-5 s: above both the spring limit of 1-1 pairs (about 1.3e-5 s) and the Rayleigh
    // time of the wall (about 1.1e-6 s); the wall limits. dt = 2e-6 s: still above Rayleigh.
    assert_eq!(warnings.len(), 2, "{out}");
    assert!(warnings[0].contains("particle-wall contacts of type 1 with fix w (model hertz), Rayleigh time"), "{}", warnings[0]);
}

#[test]
fn no_progress_output_when_stderr_is_not_a_terminal() {
    let deck = format!("{HEAD}{HOOKE}create_atoms 1 single 0 0 0 units box\nfix integr all nve/sphere\nrun 5000\n");
    let (code, _, err) = run(&deck);
    assert_eq!(code, 0);
    assert!(err.is_empty(), "stderr should be empty, got: {err}");
}

#[test]
fn bad_command_line_exits_with_2() {
    let out = Command::cargo_bin("eepa-dem").unwrap().args(["-in"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = Command::cargo_bin("eepa-dem").unwrap().args(["-in", "x", "-bogus"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("-bogus"));
}

#[test]
fn hooke_hysteresis_and_cohesion_errors_name_the_line_and_what_is_wrong() {
    let materials = "fix m1 all property/global youngsModulus peratomtype 5e6\n\
        fix m2 all property/global poissonsRatio peratomtype 0.45\n\
        fix m3 all property/global coefficientRestitution peratomtypepair 1 0.9\n\
        fix m4 all property/global coefficientFriction peratomtypepair 1 0.05\n";
    let run = "create_atoms 1 single 0 0 0 units box\nrun 1\n";
    fails_with(&format!("{HEAD}pair_style gran model hertz tangential history cohesion easo/capillary/viscous\n"), &["in.deck:12: pair_style:", "cohesion model 'easo/capillary/viscous' is not supported (supported: sjkr, sjkr2, off)"]);
    fails_with(&format!("{HEAD}pair_style gran model hertz tangential history cohesion sjkr tangential_reduce on\n"), &["in.deck:12: pair_style:", "'tangential_reduce on' is not supported"]);
    fails_with(&format!("{HEAD}pair_style gran model hertz tangential history tangential_reduce off\n"), &["in.deck:12: pair_style:", "setting 'tangential_reduce' is not supported by model hertz"]);
    fails_with(&format!("{HEAD}pair_style gran model hooke tangential history viscous on\n"), &["in.deck:12: pair_style:", "'viscous on'"]);
    fails_with(
        &format!("{HEAD}pair_style gran model eepa tangential history cohesion sjkr\n"),
        &["in.deck:12: pair_style:", "cohesion sjkr is not available with model eepa or rolling_friction edem", "cohesion off only"],
    );
    fails_with(&format!("{HEAD}pair_style gran model hertz tangential history cohesion sjkr2 rolling_friction edem\n"), &["in.deck:12: pair_style:", "cohesion sjkr2 is not available"]);
    // Properties are read when the run sets up (line 19 here).
    fails_with(&format!("{HEAD}{materials}pair_style gran model hooke tangential history\npair_coeff * *\n{run}"), &["in.deck:19: run:", "property 'characteristicVelocity'"]);
    fails_with(
        &format!("{HEAD}{materials}fix m5 all property/global characteristicVelocity scalar 0.001\npair_style gran model hooke tangential history\npair_coeff * *\n{run}"),
        &["in.deck:20: run:", "characteristicVelocity >= 1e-2 required for SI units, got 0.001"],
    );
    fails_with(
        &format!("{HEAD}{materials}fix m5 all property/global characteristicVelocity scalar 2\npair_style gran model hertz tangential history cohesion sjkr2\npair_coeff * *\n{run}"),
        &["in.deck:20: run:", "cohesion model", "property 'cohesionEnergyDensity'"],
    );
    fails_with(
        &format!(
            "{HEAD}{materials}fix m5 all property/global characteristicVelocity scalar 2\n\
             fix m6 all property/global coefficientMaxElasticStiffness peratomtypepair 1 0.5\n\
             fix m7 all property/global coefficientAdhesionStiffness peratomtypepair 1 0.2\n\
             fix m8 all property/global coefficientPlasticityDepth peratomtypepair 1 0.05\n\
             pair_style gran model hooke/hysteresis tangential history\npair_coeff * *\n{run}"
        ),
        &["in.deck:23: run:", "model hooke/hysteresis", "coefficientMaxElasticStiffness (k2max/kn) must be > 1, got 0.5"],
    );
}

/// Like [`fails_with`], with a two-triangle `plane.stl` next to the deck.
fn fails_with_plane(deck: &str, expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let stl = "solid p\nfacet normal 0 0 1\n outer loop\n  vertex -0.004 -0.004 0\n  vertex 0.004 -0.004 0\n  vertex 0.004 0.004 0\n endloop\nendfacet\n\
facet normal 0 0 1\n outer loop\n  vertex -0.004 -0.004 0\n  vertex 0.004 0.004 0\n  vertex -0.004 0.004 0\n endloop\nendfacet\nendsolid p\n";
    std::fs::write(dir.path().join("plane.stl"), stl).unwrap();
    std::fs::write(dir.path().join("in.deck"), deck).unwrap();
    let out = Command::cargo_bin("eepa-dem").unwrap().args(["-in", "in.deck", "-log", "none"]).current_dir(dir.path()).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "expected a deck error, stderr: {err}");
    let line = err.lines().find(|l| l.starts_with("ERROR:")).unwrap_or_else(|| panic!("no error line: {err}"));
    for e in expect {
        assert!(line.contains(e), "'{line}' does not contain '{e}'");
    }
}

#[test]
fn mesh_options_check_timestep_and_mesh_dumps_name_their_errors() {
    let hertz = "fix m1 all property/global youngsModulus peratomtype 5e7\nfix m2 all property/global poissonsRatio peratomtype 0.3\n\
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.6\nfix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n\
pair_style gran model hertz tangential history\npair_coeff * *\n";
    let head = format!("{HEAD}{hertz}");
    // HEAD and the materials are lines 1-17: the lines below start at 18.
    fails_with_plane(&format!("{head}fix ts all check/timestep/gran 100 0.1\n"), &["in.deck:18: fix:", "not enough arguments"]);
    fails_with_plane(&format!("{head}fix ts all check/timestep/gran 0 0.1 0.1\n"), &["in.deck:18:", "interval must be > 0"]);
    fails_with_plane(&format!("{head}fix ts all check/timestep/gran 100 0.1 0.1 warn maybe\n"), &["in.deck:18:", "'yes' or 'no' after 'warn'"]);
    fails_with_plane(&format!("{head}fix ts all check/timestep/gran 100 0.1 0.1 fast yes\n"), &["in.deck:18:", "unknown keyword 'fast'"]);
    fails_with_plane(
        &format!("{HEAD}{HOOKE}fix ts all check/timestep/gran 100 0.1 0.1\nrun 1\n"),
        &["in.deck:20: run:", "defines youngsModulus and poissonsRatio"],
    );
    // error yes: a time step of 0.2 % of the Rayleigh time against a limit of 0.1 %.
    fails_with_plane(
        &format!("{head}create_atoms 1 single 0 0 0 units box\nset atom 1 diameter 0.001 density 2500\nfix ts all check/timestep/gran 10 0.001 0.5 error yes\nrun 20\n"),
        &["in.deck:21: run:", "fix ts (check/timestep/gran) at step 10: time-step is", "% of rayleigh time"],
    );
    fails_with_plane(&format!("{head}fix belt all mesh/surface file plane.stl type 1 surface_vel v_a 0 0\n"), &["in.deck:18: fix:", "Variable name for fix mesh/surface surface_vel does not exist: 'a'"]);
    fails_with_plane(&format!("{head}fix belt all mesh/surface file plane.stl type 1 rotate axis 0 0 0 angle 30\n"), &["in.deck:18:", "illegal magnitude of rotation axis"]);
    fails_with_plane(&format!("{head}fix belt all mesh/surface file plane.stl type 1 rotate axis 1 0 0 30 2\n"), &["in.deck:18:", "expecting keyword 'angle'"]);
    fails_with_plane(
        &format!("{head}fix belt all mesh/surface file plane.stl type 1 surface_vel 1 0 0\nfix mv all move/mesh mesh belt linear 0 0 1\n"),
        &["in.deck:19: fix:", "has a 'surface_vel' or 'surface_ang_vel': it cannot move as well"],
    );
    fails_with_plane(&format!("{head}fix belt all mesh/surface file plane.stl type 1\ndump s all mesh/stl 100 mesh.stl\n"), &["in.deck:19: dump:", "filename like 'dump*.stl'"]);
    fails_with_plane(&format!("{head}fix belt all mesh/surface file plane.stl type 1\ndump s all mesh/stl 100 m*.stl nope\n"), &["in.deck:19: dump:", "mesh 'nope'"]);
    fails_with_plane(&format!("{head}fix belt all mesh/surface file plane.stl type 1\ndump s all mesh/stl 100 m*.stl binary\n"), &["in.deck:19: dump:", "'binary' is not supported"]);
    fails_with_plane(&format!("{head}fix cad all mesh/surface/stress file plane.stl type 1 wear archard\n"), &["in.deck:18: fix:", "expecting 'finnie' or 'off' as wear argument"]);
    fails_with_plane(
        &format!("{head}fix cad all mesh/surface/stress file plane.stl type 1 wear finnie\nrun 1\n"),
        &["in.deck:19: run:", "k_finnie"],
    );
    let stress = format!("{head}fix cad all mesh/surface/stress file plane.stl type 1 wear finnie\n");
    fails_with_plane(&format!("{stress}dump m all mesh/gran/VTK 100 m_*.vtk cad\n"), &["in.deck:19: dump:", "No dump quantity selected"]);
    fails_with_plane(&format!("{stress}dump m all mesh/gran/VTK 100 m_*.vtk vel cad\n"), &["in.deck:19: dump:", "quantity 'vel' is not supported"]);
    fails_with_plane(&format!("{stress}dump m all mesh/gran/VTK 100 m_*.vtp stress cad\n"), &["in.deck:19: dump:", "must end in .vtk"]);
    fails_with_plane(&format!("{stress}dump m all mesh/gran/VTK 100 m_*.vtk stress nope\n"), &["in.deck:19: dump:", "mesh 'nope'"]);
}

#[test]
fn atom_variables_and_fix_adapt_name_their_errors() {
    // HEAD and HOOKE are lines 1-18: the lines below start at 19.
    let head = format!("{HEAD}{HOOKE}");
    fails_with(&format!("{head}variable d atom 2*r\nvariable q equal v_d\nprint \"${{q}}\"\n"), &["in.deck:21: print:", "Atom-style variable 'd' in equal-style variable formula"]);
    fails_with(&format!("{head}variable d atom 2*r\nprint \"${{d}}\"\n"), &["in.deck:20: print:", "Substitution for illegal variable: 'd' is atom-style"]);
    fails_with(&format!("{head}fix grow all adapt 10 atom diameter 0.002\n"), &["in.deck:19: fix:", "needs a variable 'v_NAME'"]);
    fails_with(&format!("{head}fix grow all adapt 10 pair gran cutoff * * v_c\n"), &["in.deck:19: fix:", "'atom diameter' only"]);
    let atom = format!("{head}create_atoms 1 single 0 0 0 units box\nset atom 1 diameter 0.001 density 2500\nfix integr all nve/sphere\n");
    // Lines 19-21 above: the fix is line 22, the run line 23.
    fails_with(&format!("{atom}fix grow all adapt 10 atom diameter v_nope\nrun 10\n"), &["in.deck:23: run:", "fix grow: variable 'nope' does not exist"]);
    fails_with(
        &format!("{atom}variable s string x\nfix grow all adapt 10 atom diameter v_s\nrun 10\n"),
        &["in.deck:24: run:", "variable 's' is neither equal- nor atom-style"],
    );
    fails_with(
        &format!("{atom}variable d atom 1e-3-step*3e-4\nfix grow all adapt 5 atom diameter v_d\nrun 20\n"),
        &["in.deck:24: run:", "fix grow adapt: variable d gives atom 1 the diameter -0.000499", "at step 5"],
    );
    fails_with(
        &format!("{atom}compute rad all property/atom radius\nvariable d atom sqrt(c_rad-1)\nfix grow all adapt 5 atom diameter v_d\nrun 20\n"),
        &["in.deck:25: run:", "Sqrt of negative value in variable formula 'sqrt(c_rad-1)'", "(via v_d)"],
    );
}

#[test]
fn move_mesh_styles_name_their_errors() {
    // HEAD and HOOKE are lines 1-18, the mesh line 19: the move/mesh line is 20.
    let head = format!("{HEAD}{HOOKE}fix plate all mesh/surface file plane.stl type 1\n");
    let fails = |style: &str, expect: &[&str]| fails_with_plane(&format!("{head}fix mv all move/mesh mesh plate {style}\n"), expect);
    fails("wiggle amplitude 0 0 1e-4 per 0.01", &["in.deck:20: fix:", "Expected keyword 'period' in movement type wiggle, got 'per'"]);
    fails("wiggle amplitude 0 0 1e-4 period", &["in.deck:20:", "Not enough arguments for movement type wiggle"]);
    fails("wiggle amplitude 0 0 1e-4 period 0", &["in.deck:20:", "the wiggle period must not be zero"]);
    fails("riggle origin 0 0 0 axis 0 0 0 period 0.1 amplitude 5", &["in.deck:20:", "the rotation axis must not be zero"]);
    fails("riggle origin 0 0 0 axis 0 0 1 period 0.1 angle 5", &["in.deck:20:", "Expected keyword 'amplitude' in movement type riggle"]);
    fails("linear/variable v_vx 0 v_vz", &["in.deck:20:", "Variable name 1 for fix move/mesh linear/variable does not exist"]);
    fails("linear/variable v_ 0 0", &["in.deck:20:", "linear/variable needs three variables 'v_NAME', got 'v_'"]);
    fails("viblin axis 0 0 1 order 1 amplitude 1e-4 phase 0 period 0.01", &["in.deck:20:", "move/mesh style 'viblin' is not supported (linear, linear/variable, wiggle, rotate, riggle)"]);
    fails_with_plane(
        &format!("{head}variable s string fast\nvariable z equal 0\nfix mv all move/mesh mesh plate linear/variable v_z v_s v_z\n"),
        &["in.deck:22: fix:", "variable 's' for fix move/mesh linear/variable is not equal-style"],
    );
    // A variable that fails during the run stops it at the run line.
    fails_with_plane(
        &format!("{head}variable z equal 0\nvariable bad equal 1/(step-3)\nfix mv all move/mesh mesh plate linear/variable v_z v_z v_bad\nrun 10\n"),
        &["in.deck:23: run:", "fix mv:", "Divide by 0"],
    );
}

#[test]
fn servo_walls_and_mesh_unfix_name_their_errors() {
    // HEAD and HOOKE are lines 1-18: the mesh line is 19.
    let head = format!("{HEAD}{HOOKE}");
    let servo = "fix servo all mesh/surface/stress/servo file plane.stl type 1 com 0 0 0 ctrlPV force axis 0 0 1";
    fails_with_plane(&format!("{head}{servo} target_val -1\n"), &["in.deck:19: fix:", "please define 'vel_max' for the mesh"]);
    fails_with_plane(&format!("{head}{servo} target_val -1 vel_max 0.1 mode auto ratio 0.01\n"), &["in.deck:19: fix:", "mode auto", "not supported"]);
    fails_with_plane(&format!("{head}fix servo all mesh/surface/stress/servo file plane.stl type 1 wear off\n"), &["in.deck:19: fix:", "please define 'ctrlPV'"]);
    // The time step is 1e-6 s and the skin 0.2 mm: vel_max must stay below 100 m/s.
    fails_with_plane(
        &format!("{head}{servo} target_val -1 vel_max 200\nfix wall all wall/gran model hooke/stiffness tangential history mesh n_meshes 1 meshes servo\nrun 1\n"),
        &["in.deck:21: run:", "vel_max < skin/(2.*dt) required"],
    );
    fails_with_plane(
        &format!("{head}variable zero equal 0\n{servo} target_val v_zero vel_max 1\nfix wall all wall/gran model hooke/stiffness tangential history mesh n_meshes 1 meshes servo\nrun 1\n"),
        &["in.deck:22: run:", "fix servo:", "target_val variable is 0"],
    );
    fails_with_plane(
        &format!("{head}fix plate all mesh/surface file plane.stl type 1\nfix wall all wall/gran model hooke/stiffness tangential history mesh n_meshes 1 meshes plate\nunfix plate\n"),
        &["in.deck:21: unfix:", "can not unfix while fix wall/gran command is active on mesh; need to unfix fix wall/gran (wall) first"],
    );
}

#[test]
fn pair_gran_local_and_dump_local_name_their_errors() {
    // HEAD and HOOKE are lines 1-18: the lines below start at 19.
    let head = format!("{HEAD}{HOOKE}");
    let pgl = "compute pgl all pair/gran/local force\n";
    fails_with(&format!("{head}run 1\n{pgl}"), &["in.deck:20: compute:", "Need to define this compute before first run"]);
    fails_with(&format!("{head}{pgl}compute p2 all pair/gran/local\n"), &["in.deck:20: compute:", "only one compute of type pair/local"]);
    fails_with(&format!("{head}compute pgl all pair/gran/local forces\n"), &["in.deck:19:", "illegal/unrecognized keyword 'forces'"]);
    fails_with(&format!("{head}compute pgl all pair/gran/local heatFlux\n"), &["in.deck:19:", "'heatFlux' is not supported"]);
    fails_with(&format!("{head}{pgl}dump d all local 10 pairs.txt c_pgl\n"), &["in.deck:20: dump:", "does not calculate local vector: name a column, c_pgl[k]"]);
    fails_with(&format!("{head}compute e all erotate/sphere\ndump d all local 10 pairs.txt c_e[1]\n"), &["in.deck:20: dump:", "Dump local compute 'e' does not compute local info"]);
    fails_with(&format!("{head}{pgl}dump d all local 10 pairs.txt index x\n"), &["in.deck:20: dump:", "dump local column 'x' is not supported"]);
    fails_with(&format!("{head}{pgl}dump d all custom 10 atoms.txt id c_pgl[1]\n"), &["in.deck:20: dump:", "Dump custom compute 'pgl' does not compute per-atom info"]);
    // dump local/gran/vtk: the compute's ID (not c_ID), a pair/gran/local compute that writes positions.
    fails_with(&format!("{head}{pgl}dump d all local/gran/vtk 10 p*.vtk c_pgl\n"), &["in.deck:20: dump:", "requires a valid ID of a compute pair/gran/local", "no compute 'c_pgl'"]);
    fails_with(&format!("{head}{pgl}dump d all local/gran/vtk 10 p*.vtk pgl\n"), &["in.deck:20: dump:", "that writes the positions", "no 'pos'"]);
    fails_with(&format!("{head}compute e all erotate/sphere\ndump d all local/gran/vtk 10 p*.vtk e\n"), &["in.deck:20: dump:", "(compute 'e' is erotate/sphere)"]);
    fails_with(&format!("{head}dump d all local/gran/vtk 10 p*.vtk\n"), &["in.deck:19: dump:", "dump local/gran/vtk requires 6 arguments"]);
    fails_with(&format!("{head}dump d all local/gran/vtk 10 p*.vtk local_gran\n"), &["in.deck:19: dump:", "dump local/gran is missing arguments"]);
    fails_with(&format!("{head}compute pgl all pair/gran/local pos\ndump d all local/gran/vtk 10 p*.vtk pgl id\n"), &["in.deck:20: dump:", "Could not find follow-up keyword in local/gran"]);
    fails_with(&format!("{head}compute pgl all pair/gran/local pos\ndump d all local/gran/vtk 10 p*.vtp pgl\n"), &["in.deck:20: dump:", "legacy .vtk files only"]);
    fails_with(&format!("{head}{pgl}dump d all local 10 pairs.txt c_pgl[4]\nrun 1\n"), &["in.deck:21: run:", "dump d: compute pgl has no local column 4"]);
}

#[test]
fn thermo_keywords_liggghts_lacks_are_refused_where_it_refuses_them() {
    // HEAD and HOOKE are lines 1-18: the thermo_style line is 19.
    let head = format!("{HEAD}{HOOKE}");
    for k in ["pe", "press", "temp", "etotal"] {
        fails_with(&format!("{head}thermo_style custom step {k}\n"), &["in.deck:19: thermo_style:", &format!("Invalid keyword in thermo_style custom command: '{k}' (LIGGGHTS 3.8 has no pe, press, temp")]);
    }
    fails_with(&format!("{head}thermo_style custom step kinetic\n"), &["in.deck:19:", "'kinetic' (eepa-dem knows step, elapsed"]);
    fails_with(&format!("{head}variable r equal ramp(0,1)\nprint \"${{r}}\"\n"), &["in.deck:20: print:", "can only be used during a run"]);
}

#[test]
fn surface_motion_and_curvature_name_their_errors() {
    // HEAD and HOOKE are lines 1-18: the mesh line is 19.
    let head = format!("{HEAD}{HOOKE}");
    let plate = "fix plate all mesh/surface file plane.stl type 1";
    fails_with_plane(&format!("{head}{plate} curvature 70\n"), &["in.deck:19: fix:", "0° < curvature < 60° required"]);
    fails_with_plane(&format!("{head}{plate} curvature_tolerant maybe\n"), &["in.deck:19:", "'yes' or 'no' after 'curvature_tolerant'"]);
    // The plane's triangles have 45° corners: a curvature of 50° makes the mesh bad.
    fails_with_plane(
        &format!("{head}{plate} curvature 50\nfix wall all wall/gran model hooke/stiffness tangential history mesh n_meshes 1 meshes plate\nrun 1\n"),
        &["in.deck:21: run:", "Mesh plate: The minimum angle of the mesh element at line 2 (45.000°) is lower than the specified curvature (50.000000°)", "curvature_tolerant yes"],
    );
    fails_with_plane(&format!("{head}{plate} surface_ang_vel origin 0 0 0 axis 0 0 1\n"), &["in.deck:19:", "not enough arguments for 'surface_ang_vel'"]);
    fails_with_plane(&format!("{head}{plate} surface_ang_vel center 0 0 0 axis 0 0 1 omega 2\n"), &["in.deck:19:", "expecting keyword 'origin'"]);
    fails_with_plane(&format!("{head}{plate} surface_ang_vel origin 0 0 0 axis 0 0 0 omega 2\n"), &["in.deck:19:", "'axis' vector must me non-zero"]);
    fails_with_plane(&format!("{head}{plate} surface_ang_vel origin 0 0 0 axis 0 0 1 omega v_w\n"), &["in.deck:19:", "surface_ang_vel omega does not exist: 'w'"]);
    fails_with_plane(&format!("{head}variable s string x\n{plate} surface_vel v_s 0 0\n"), &["in.deck:20:", "surface_vel has invalid style (not equal-style): 's'"]);
    fails_with_plane(&format!("{head}{plate} surface_vel 1 0 0 surface_ang_vel origin 0 0 0 axis 0 0 1 omega 2\n"), &["in.deck:19:", "cannot use 'surface_vel' and 'surface_ang_vel' together"]);
    fails_with_plane(
        &format!("{head}{plate} surface_ang_vel origin 0 0 0 axis 0 0 1 omega 2\nfix mv all move/mesh mesh plate linear 0 0 1\n"),
        &["in.deck:20: fix:", "'surface_ang_vel': it cannot move as well"],
    );
    fails_with_plane(
        &format!("{head}fix servo all mesh/surface/stress/servo file plane.stl type 1 surface_vel 1 0 0 com 0 0 0 ctrlPV force axis 0 0 1 target_val -1 vel_max 1\n"),
        &["in.deck:19:", "a servo wall cannot have a 'surface_vel'"],
    );
}

#[test]
fn ave_time_mode_vector_names_its_errors() {
    // HEAD and HOOKE are lines 1-18: the lines below start at 19.
    let head = format!("{HEAD}{HOOKE}");
    let red = "compute red all reduce sum vx vy vz\ncompute one all reduce sum vx\ncompute e all erotate/sphere\n";
    fails_with(&format!("{head}{red}fix a all ave/time 1 1 10 c_e mode vector\n"), &["in.deck:22: fix:", "Fix ave/time compute e does not calculate a vector"]);
    fails_with(&format!("{head}{red}fix a all ave/time 1 1 10 c_red c_one mode vector\n"), &["in.deck:22:", "Fix ave/time compute one does not calculate a vector"]);
    fails_with(&format!("{head}{red}compute two all reduce sum vx vy\nfix a all ave/time 1 1 10 c_red c_two mode vector\n"), &["in.deck:23:", "columns are inconsistent lengths"]);
    fails_with(&format!("{head}{red}variable v equal 1\nfix a all ave/time 1 1 10 v_v mode vector\n"), &["in.deck:23:", "mode vector takes c_ID and f_ID"]);
    fails_with(&format!("{head}{red}fix a all ave/time 1 1 10 c_red[1] mode vector\n"), &["in.deck:22:", "a column of a global array"]);
    fails_with(&format!("{head}{red}fix a all ave/time 1 1 10 c_red mode matrix\n"), &["in.deck:22:", "mode 'matrix' is not one of scalar, vector"]);
    // f_a[i][j] of a one-vector average, and out of range.
    fails_with(
        &format!("{head}{red}fix a all ave/time 1 1 10 c_red mode vector\nthermo_style custom step f_a[1][1]\nrun 10\n"),
        &["in.deck:24: run:", "fix a has no global array"],
    );
    fails_with(
        &format!("{head}{red}fix a all ave/time 1 1 10 c_red c_red mode vector\nthermo_style custom step f_a[4][1]\nrun 10\n"),
        &["in.deck:24: run:", "global array of 3 rows and 2 columns, [4][1] is out of range"],
    );
}

#[test]
fn a_new_thermo_style_drops_the_thermo_modify_settings_with_liggghts_warning() {
    let head = format!("{HEAD}{HOOKE}");
    let (code, out, err) = run(&format!("{head}thermo_modify format float %.3f\nthermo_style custom step ke\nthermo 5\nrun 10\n"));
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("WARNING: New thermo_style command, previous thermo_modify settings will be lost") || out.contains("WARNING: New thermo_style command"), "{out}{err}");
    // The float format is LIGGGHTS' default again (%14.8g: 0 prints as 0, not 0.000).
    assert!(out.lines().any(|l| l.split_whitespace().collect::<Vec<_>>() == ["10", "0"]), "{out}");
}

#[test]
fn delete_atoms_names_its_errors() {
    fails_with("atom_style granular\ndelete_atoms region r\n", &["in.deck:2: delete_atoms:", "before simulation box is defined"]);
    fails_with(&format!("{HEAD}delete_atoms region nowhere\n"), &["in.deck:12: delete_atoms:", "Could not find delete_atoms region ID 'nowhere'"]);
    fails_with(&format!("{HEAD}delete_atoms group none\n"), &["in.deck:12: delete_atoms:", "Could not find delete_atoms group ID 'none'"]);
    fails_with(&format!("{HEAD}delete_atoms overlap 0.001 all all\n"), &["in.deck:12: delete_atoms:", "'overlap' is not supported"]);
    fails_with(&format!("{HEAD}delete_atoms group all compress maybe\n"), &["in.deck:12: delete_atoms:", "expecting 'yes' or 'no' after 'compress'"]);
    fails_with(&format!("{HEAD}delete_atoms group all mol yes\n"), &["in.deck:12: delete_atoms:", "'mol' is not supported"]);
    fails_with(&format!("{HEAD}delete_atoms\n"), &["in.deck:12: delete_atoms:", "expected 'delete_atoms region ID | group ID"]);
}

#[test]
fn wall_gran_local_names_its_errors() {
    fails_with(&format!("{HEAD}{HOOKE}compute wl all wall/gran/local\n"), &["in.deck:19: compute:", "requires a fix of type wall/gran using one or more mesh walls"]);
    fails_with(
        &format!("{HEAD}{HOOKE}fix w all wall/gran model hooke/stiffness tangential history primitive type 1 zplane 0\ncompute wl all wall/gran/local\n"),
        &["in.deck:20: compute:", "requires a fix of type wall/gran using one or more mesh walls"],
    );
    fails_with(&format!("{HEAD}{HOOKE}compute wl all wall/gran/local pos bogus\n"), &["in.deck:19: compute:", "illegal/unrecognized keyword 'bogus'"]);
}

#[test]
fn rolling_friction_epsd_names_its_errors() {
    let materials = "fix m1 all property/global youngsModulus peratomtype 5e6\n\
        fix m2 all property/global poissonsRatio peratomtype 0.3\n\
        fix m3 all property/global coefficientRestitution peratomtypepair 1 0.9\n\
        fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n\
        fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.2\n";
    let pair = "pair_style gran model hertz tangential history rolling_friction epsd\npair_coeff * *\n";
    let run = "create_atoms 1 single 0 0 0 units box\nrun 1\n";
    // The dashpot's coefficient is read when the run sets up (line 20 here).
    fails_with(
        &format!("{HEAD}{materials}{pair}{run}"),
        &["in.deck:20: run:", "rolling_friction model epsd", "property 'coefficientRollingViscousDamping'"],
    );
    fails_with(
        &format!("{HEAD}{materials}fix m6 all property/global coefficientRollingViscousDamping peratomtypepair 1 -0.2\n{pair}{run}"),
        &["in.deck:21: run:", "coefficientRollingViscousDamping must be a finite number >= 0, got -0.2"],
    );
    fails_with(&format!("{HEAD}pair_style gran model hertz tangential history rolling_friction epsd torsionTorque on\n"), &["in.deck:12: pair_style:", "'torsionTorque on' is not supported"]);
    fails_with(&format!("{HEAD}pair_style gran model hertz tangential history rolling_friction epsd3\n"), &["in.deck:12: pair_style:", "rolling_friction model 'epsd3' is not supported (supported: cdt, epsd, epsd2, edem, edem/implicit, off)"]);
}
