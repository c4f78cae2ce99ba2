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
