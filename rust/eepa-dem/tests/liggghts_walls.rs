//! Particle–wall decks run by LIGGGHTS 3.8 and by eepa-dem, compared step by step: a sphere
//! dropped on a `zplane`, one thrown against a `zcylinder`, and spheres on an STL plane that
//! moves up (`move/mesh linear`) — one rolling across the shared diagonal (coplanar history
//! hand-over), one on the outer edge (edge contact) — whose `mesh/surface/stress` force, torque and reference point
//! are compared through thermo output. Fails with the install command when LIGGGHTS is missing.

mod common;

use common::*;

fn primitive_deck(wall: &str, atoms: &str, steps: u32, file: &str) -> String {
    format!(
        "{head}{HERTZ}fix wall all wall/gran model hertz tangential history rolling_friction cdt primitive type 2 {wall}\n\
         {atoms}fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n{dump}\
         thermo 200\nthermo_modify format float %.17g\nrun {steps}\n",
        head = deck_head(2, -0.01, 0.01),
        dump = dump_lines(file),
    )
}

fn compare_primitive(label: &str, wall: &str, atoms: &str, steps: u32) {
    let dir = tempfile::tempdir().unwrap();
    run_liggghts(dir.path(), &primitive_deck(wall, atoms, steps, "dump.liggghts"));
    run_dem(dir.path(), &primitive_deck(wall, atoms, steps, "dump.dem"));
    assert_same_history(dir.path(), label);
}

#[test]
fn sphere_dropped_on_a_zplane_matches_liggghts() {
    compare_primitive(
        "hertz zplane",
        "zplane 0.0",
        "create_atoms 1 single 0 0 0.00055 units box\nset atom 1 diameter 0.001 density 2500 vz -0.2 vx 0.05 omegay 30\n",
        4000,
    );
}

#[test]
fn sphere_thrown_at_a_zcylinder_matches_liggghts() {
    compare_primitive(
        "hertz zcylinder",
        "zcylinder 0.004 0.0005 -0.0002",
        "create_atoms 1 single 0.0035 0.0 0.002 units box\nset atom 1 diameter 0.001 density 2500 vx 0.3 vy 0.1 omegaz 20\n",
        3000,
    );
}

/// A 2-triangle square, diagonal from (-a, -a) to (a, a).
fn plane_stl(a: f64) -> String {
    format!(
        "solid plane\n\
         facet normal 0 0 1\n outer loop\n  vertex -{a} -{a} 0\n  vertex {a} -{a} 0\n  vertex {a} {a} 0\n endloop\nendfacet\n\
         facet normal 0 0 1\n outer loop\n  vertex -{a} -{a} 0\n  vertex {a} {a} 0\n  vertex -{a} {a} 0\n endloop\nendfacet\n\
         endsolid plane\n"
    )
}

fn mesh_deck(file: &str) -> String {
    format!(
        "{head}{HERTZ}fix plate all mesh/surface/stress file plane.stl type 2 move 0 0 -0.002 reference_point 0 0.001 -0.002\n\
         fix wall all wall/gran model hertz tangential history rolling_friction cdt mesh n_meshes 1 meshes plate\n\
         fix lift all move/mesh mesh plate linear 0 0 0.02\n\
         create_atoms 1 single 0.0003 0.00028 -0.00148 units box\n\
         set atom 1 diameter 0.001 density 2500 vx -0.03 vy -0.02 vz -0.05 omegax 5\n\
         create_atoms 1 single 0.002 -0.001 -0.0014 units box\n\
         set atom 2 diameter 0.0012 density 2500 vx 0.01\n\
         create_atoms 1 single 0.0042 0.0 -0.0016 units box\n\
         set atom 3 diameter 0.001 density 2500 vy 0.01\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n{dump}\
         thermo_style custom step atoms ke f_plate[1] f_plate[2] f_plate[3] f_plate[4] f_plate[5] f_plate[6] f_plate[7] f_plate[8] f_plate[9]\n\
         thermo 50\nthermo_modify format float %.17g\nrun 4000\n",
        head = deck_head(2, -0.01, 0.01),
        dump = dump_lines(file),
    )
}

#[test]
fn spheres_on_a_moving_stl_plane_match_liggghts() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plane.stl"), plane_stl(0.004)).unwrap();
    run_liggghts(dir.path(), &mesh_deck("dump.liggghts"));
    run_dem(dir.path(), &mesh_deck("dump.dem"));
    assert_same_history(dir.path(), "hertz STL plane, move/mesh");
    assert_same_thermo(dir.path(), "mesh/surface/stress vector");
}

/// Spheres on two meshes: a belt (`surface_vel`, the nodes stay, the contact sees the
/// velocity's part in each triangle's plane) and a ramp given at load `scale`, `rotate` (about
/// two axes: LIGGGHTS' quaternion products and its π of 3.14159265) and `move`, on which the
/// sphere rolls across the diagonal. With `fix check/timestep/gran` in the thermo output and
/// `dump mesh/stl` of both meshes (the rotated nodes and normals, LIGGGHTS' `%g` text).
fn belt_deck(file: &str) -> String {
    format!(
        "{head}{HERTZ}fix belt all mesh/surface file plane.stl type 2 move 0 0 -0.004 surface_vel 0.03 0.01 0.02\n\
         fix ramp all mesh/surface/stress file plane.stl type 2 scale 0.8 rotate axis 1 0 0 angle -20 rotate axis 0 0 1 angle 30 move 0.0 0.0 0.002\n\
         fix wall all wall/gran model hertz tangential history rolling_friction cdt mesh n_meshes 2 meshes belt ramp\n\
         create_atoms 1 single 0.0003 0.00028 -0.0034 units box\n\
         set atom 1 diameter 0.001 density 2500 vx -0.01\n\
         create_atoms 1 single -0.0005 0.0004 0.00248 units box\n\
         set atom 2 diameter 0.0012 density 2500 vy 0.01\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n\
         fix ts all check/timestep/gran 100 0.1 0.1\n{dump}\
         dump stl all mesh/stl 6000 mesh*.stl\n\
         thermo_style custom step atoms ke f_ts[1] f_ts[2] f_ts[3] f_ramp[1] f_ramp[2] f_ramp[3]\n\
         thermo 100\nthermo_modify format float %.17g\nrun 12000\n",
        head = deck_head(2, -0.01, 0.01),
        dump = dump_lines(file),
    )
}

#[test]
fn spheres_on_a_belt_and_a_rotated_mesh_match_liggghts() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plane.stl"), plane_stl(0.004)).unwrap();
    run_liggghts(dir.path(), &belt_deck("dump.liggghts"));
    for step in [0, 6000, 12000] {
        let f = dir.path().join(format!("mesh{step}.stl"));
        std::fs::rename(&f, dir.path().join(format!("liggghts{step}.stl"))).unwrap_or_else(|e| panic!("LIGGGHTS wrote no {}: {e}", f.display()));
    }
    run_dem(dir.path(), &belt_deck("dump.dem"));
    assert_same_history(dir.path(), "hertz belt (surface_vel) and rotated ramp");
    assert_same_thermo(dir.path(), "check/timestep/gran and mesh/surface/stress vectors");
    for step in [0, 6000, 12000] {
        let a = std::fs::read_to_string(dir.path().join(format!("liggghts{step}.stl"))).unwrap();
        let b = std::fs::read_to_string(dir.path().join(format!("mesh{step}.stl"))).unwrap();
        assert_eq!(a, b, "dump mesh/stl at step {step}");
    }
    // The belt dragged sphere 1 along (0.03, 0.01) and the ramp rolled sphere 2 down.
    let d = read_dump(&dir.path().join("dump.dem"));
    let last = |id: u32| d.iter().filter(|(k, _)| k.1 == id).last().map(|(_, v)| v.clone()).unwrap();
    assert!(last(1)[3] > 0.0 && last(1)[4] > 0.0, "sphere 1 velocity {:?}", &last(1)[3..6]);
    assert!(last(2)[3] != 0.0, "sphere 2 velocity {:?}", &last(2)[3..6]);
    let t = read_thermo(&dir.path().join("log.dem"));
    assert!(t.last().unwrap()[6].abs() > 0.0 && t.iter().all(|r| r[3] > 0.0 || r[0] == 0.0), "ramp force and check/timestep/gran in the thermo");
}
