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

/// `rolling_friction epsd` at a primitive wall and between particles: two spheres dropped
/// spinning on a `zplane` (inertia 1.4 m R² at the wall), the second one landing on the first.
#[test]
fn spinning_spheres_on_a_zplane_with_epsd_match_liggghts() {
    let deck = |file: &str| {
        format!(
            "{head}{materials}fix m6 all property/global coefficientRollingViscousDamping peratomtypepair 2 0.3 0.5 0.5 0.8\n\
             fix wall all wall/gran model hertz tangential history rolling_friction epsd primitive type 2 zplane 0.0\n\
             create_atoms 1 single 0 0 0.00052 units box\nset atom 1 diameter 0.001 density 2500 vx 0.05 omegay 80 omegaz 5\n\
             create_atoms 1 single 0.0003 0.0001 0.0016 units box\nset atom 2 diameter 0.001 density 2500 vz -0.1 omegax 40\n\
             fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n{dump}\
             thermo 200\nthermo_modify format float %.17g\nrun 6000\n",
            head = deck_head(2, -0.01, 0.01),
            materials = HERTZ.replace("rolling_friction cdt", "rolling_friction epsd"),
            dump = dump_lines(file),
        )
    };
    let dir = tempfile::tempdir().unwrap();
    run_liggghts(dir.path(), &deck("dump.liggghts"));
    run_dem(dir.path(), &deck("dump.dem"));
    assert_same_history(dir.path(), "hertz zplane, epsd");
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

/// The cell arrays of a legacy VTK mesh file, LIGGGHTS' (`FIELD FieldData N` with `name 1 n
/// double`) or eepa-dem's (`SCALARS name double 1`).
fn mesh_vtk_arrays(path: &std::path::Path) -> std::collections::BTreeMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let w: Vec<&str> = text.split_whitespace().collect();
    let mut out = std::collections::BTreeMap::new();
    if let Some(i) = w.iter().position(|&x| x == "FIELD") {
        let n: usize = w[i + 2].parse().unwrap();
        let mut k = i + 3;
        for _ in 0..n {
            let (nc, nt): (usize, usize) = (w[k + 1].parse().unwrap(), w[k + 2].parse().unwrap());
            out.insert(w[k].to_string(), w[k + 4..k + 4 + nc * nt].iter().map(|x| x.parse().unwrap()).collect());
            k += 4 + nc * nt;
        }
    } else {
        let ncell: usize = w[w.iter().position(|&x| x == "CELL_DATA").unwrap() + 1].parse().unwrap();
        for (i, &x) in w.iter().enumerate() {
            if x == "SCALARS" {
                out.insert(w[i + 1].to_string(), w[i + 6..i + 6 + ncell].iter().map(|x| x.parse().unwrap()).collect());
            }
        }
    }
    out
}

/// Two spheres bouncing and then sliding over a `mesh/surface/stress ... wear finnie` plate,
/// one per triangle:
/// the contacts bit for bit, and every `dump mesh/gran/VTK` snapshot's normal and shear
/// stress and Finnie wear per triangle as LIGGGHTS writes them (to its 12 printed digits).
fn wear_deck(file: &str) -> String {
    format!(
        "{head}{HERTZ}fix m6 all property/global k_finnie peratomtypepair 2 1.0 0.7 0.7 0.5\n\
         fix plate all mesh/surface/stress file plane.stl type 2 wear finnie\n\
         fix wall all wall/gran model hertz tangential history rolling_friction cdt mesh n_meshes 1 meshes plate\n\
         create_atoms 1 single 0.0013 -0.0012 0.000499 units box\n\
         set atom 1 diameter 0.001 density 2500 vx -0.3 vy 0.05\n\
         create_atoms 1 single -0.002 0.0015 0.000598 units box\n\
         set atom 2 diameter 0.0012 density 2500 vx 0.2 vz -0.01\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n{dump}\
         dump dm all mesh/gran/VTK 500 mesh_*.vtk stress wear plate\n\
         thermo_style custom step atoms ke f_plate[1] f_plate[2] f_plate[3]\n\
         thermo 500\nthermo_modify format float %.17g\nrun 20000\n",
        head = deck_head(2, -0.01, 0.01),
        dump = dump_lines(file),
    )
}

#[test]
fn finnie_wear_and_mesh_stresses_match_liggghts() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plane.stl"), plane_stl(0.004)).unwrap();
    run_liggghts(dir.path(), &wear_deck("dump.liggghts"));
    let steps: Vec<u64> = (0..=40).map(|k| 500 * k).collect();
    for s in &steps {
        std::fs::rename(dir.path().join(format!("mesh_{s}.vtk")), dir.path().join(format!("liggghts_{s}.vtk"))).unwrap();
    }
    run_dem(dir.path(), &wear_deck("dump.dem"));
    assert_same_history(dir.path(), "hertz spheres sliding on a wear finnie plate");
    assert_same_thermo(dir.path(), "mesh/surface/stress force");
    let (mut worn, mut loaded, mut sheared) = (0.0, 0, 0);
    for s in &steps {
        let a = mesh_vtk_arrays(&dir.path().join(format!("liggghts_{s}.vtk")));
        let b = mesh_vtk_arrays(&dir.path().join(format!("mesh_{s}.vtk")));
        assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "arrays at step {s}");
        for (name, va) in &a {
            let vb = &b[name];
            assert_eq!(va.len(), 2, "{name} at step {s}");
            for (x, y) in va.iter().zip(vb) {
                assert!((x - y).abs() <= 1e-10 * x.abs().max(1e-300), "{name} at step {s}: LIGGGHTS {x}, eepa-dem {y}");
            }
        }
        worn = b["wear"].iter().sum::<f64>();
        loaded += b["normal_stress_average"].iter().filter(|&&v| v > 0.0).count();
        sheared += b["shear_stress_average"].iter().filter(|&&v| v > 0.0).count();
    }
    assert!(worn > 0.0 && loaded > 4 && sheared > 4, "wear {worn}, loaded {loaded}, sheared {sheared} triangle-snapshots");
}

/// A turntable: the STL plane spinning about a tilted axis through a point off its centre
/// (`move/mesh rotate`), a sphere resting on it dragged along by the node velocities ω × r,
/// with `mesh/surface/stress` whose reference point turns with the mesh: between rebuilds the
/// stored edge vectors and normals turn with the quaternion, at rebuilds they are recomputed
/// from the nodes, as in LIGGGHTS.
fn turntable_deck(file: &str) -> String {
    format!(
        "{head}{HERTZ}fix table all mesh/surface/stress file plane.stl type 2 move 0 0 -0.002 reference_point 0.001 0 -0.002\n\
         fix wall all wall/gran model hertz tangential history rolling_friction cdt mesh n_meshes 1 meshes table\n\
         create_atoms 1 single 0.0025 0.001 -0.0015 units box\n\
         set atom 1 diameter 0.001 density 2500\n\
         create_atoms 1 single -0.001 -0.002 -0.0014 units box\n\
         set atom 2 diameter 0.0012 density 2500\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n\
         thermo_style custom step atoms ke f_table[1] f_table[2] f_table[3] f_table[4] f_table[5] f_table[6] f_table[7] f_table[8] f_table[9]\n\
         thermo 100\nthermo_modify format float %.17g\nrun 1000\n\
         fix spin all move/mesh mesh table rotate origin 0.0005 0.0002 -0.002 axis 0.05 0 1 period 0.1\n{dump}run 5000\n",
        head = deck_head(2, -0.01, 0.01),
        dump = dump_lines(file),
    )
}

#[test]
fn spheres_on_a_turntable_match_liggghts() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plane.stl"), plane_stl(0.004)).unwrap();
    run_liggghts(dir.path(), &turntable_deck("dump.liggghts"));
    run_dem(dir.path(), &turntable_deck("dump.dem"));
    assert_same_history(dir.path(), "hertz spheres on a move/mesh rotate turntable");
    assert_same_thermo(dir.path(), "turning mesh/surface/stress force, torque and reference point");
    // The table dragged sphere 1 round: its velocity turned from zero to ω × r.
    let d = read_dump(&dir.path().join("dump.dem"));
    let last = d.iter().filter(|(k, _)| k.1 == 1).last().map(|(_, v)| v.clone()).unwrap();
    assert!(last[3].abs() + last[4].abs() > 0.005, "sphere 1 velocity {:?}", &last[3..6]);
}

/// A shaker: the STL plane under two spheres wiggles up and down (`move/mesh wiggle`), then
/// rocks about a tilted axis (`riggle`), then follows a velocity that equal-style variables of
/// `time` and `step` give it (`linear/variable`), each from an `unfix` and a new move/mesh. The
/// wiggle and riggle phases run from the fix's own clock, which starts at its creation. The
/// accelerations stay below g, so that the spheres ride the plate rather than fly off it.
fn shaker_deck(file: &str) -> String {
    format!(
        "{head}{HERTZ}fix plate all mesh/surface/stress file plane.stl type 2 move 0 0 -0.002 reference_point 0.001 0 -0.002\n\
         fix wall all wall/gran model hertz tangential history rolling_friction cdt mesh n_meshes 1 meshes plate\n\
         create_atoms 1 single 0.0015 0.001 -0.0015 units box\n\
         set atom 1 diameter 0.001 density 2500\n\
         create_atoms 1 single -0.001 -0.002 -0.0014 units box\n\
         set atom 2 diameter 0.0012 density 2500\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n\
         thermo_style custom step atoms ke f_plate[1] f_plate[2] f_plate[3] f_plate[4] f_plate[5] f_plate[6] f_plate[7] f_plate[8] f_plate[9]\n\
         thermo 100\nthermo_modify format float %.17g\nrun 1000\n{dump}\
         fix shake all move/mesh mesh plate wiggle amplitude 1e-6 0 2e-6 period 0.004\nrun 2500\nunfix shake\n\
         fix rock all move/mesh mesh plate riggle origin 0.0005 0.0002 -0.002 axis 0.2 1 0 period 0.003 amplitude 0.01\nrun 2500\nunfix rock\n\
         variable vx equal 0.002*cos(2*PI*time/0.002)\nvariable vz equal 2e-7*(step-6000)\nvariable zero equal 0\n\
         fix drive all move/mesh mesh plate linear/variable v_vx v_zero v_vz\nrun 2000\n",
        head = deck_head(2, -0.01, 0.01),
        dump = dump_lines(file),
    )
}

#[test]
fn spheres_on_a_wiggling_rocking_and_driven_plate_match_liggghts() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plane.stl"), plane_stl(0.004)).unwrap();
    run_liggghts(dir.path(), &shaker_deck("dump.liggghts"));
    run_dem(dir.path(), &shaker_deck("dump.dem"));
    assert_same_history(dir.path(), "hertz spheres on a move/mesh wiggle, riggle and linear/variable plate");
    assert_same_thermo(dir.path(), "moving mesh/surface/stress force, torque and reference point");
    // The spheres press on the plate in every phase (its force, f_plate[3], in the thermo rows).
    let log = std::fs::read_to_string(dir.path().join("log.dem")).unwrap();
    let rows: Vec<Vec<f64>> = log.lines().filter_map(|l| l.split_whitespace().map(|w| w.parse::<f64>().ok()).collect::<Option<Vec<_>>>()).filter(|r| r.len() == 12).collect();
    for (from, to) in [(1100.0, 3500.0), (3600.0, 6000.0), (6100.0, 8000.0)] {
        let pressed = rows.iter().filter(|r| r[0] >= from && r[0] <= to && r[5] != 0.0).count();
        assert!(pressed > 5, "steps {from}-{to}: {pressed} thermo rows with a force on the plate");
    }
    // The plate carried the spheres: friction drags sphere 1 along its x oscillation (2 mm/s).
    let d = read_dump(&dir.path().join("dump.dem"));
    let vx = d.iter().filter(|(k, _)| k.1 == 1 && k.0 > 6000).map(|(_, v)| v[3].abs()).fold(0.0, f64::max);
    assert!(vx > 5e-4, "sphere 1 reached only {vx} m/s along x");
}

/// A servo wall (`mesh/surface/stress/servo`): the STL plane comes down on four spheres on a
/// floor and presses them with a target force, its velocity from LIGGGHTS' PID controller
/// (kp, ki, kd all in play, saturated at vel_max while it falls freely); a second run sets up
/// anew (the set-up positions the nodes move from) and follows a target of an equal-style
/// variable of time. Positions, velocities and forces of the spheres are compared bit for
/// bit, and the wall's force, torque, reference point and centre (f_servo[1..12]).
fn servo_deck(file: &str) -> String {
    let mut atoms = String::new();
    for (k, (x, y)) in [(-0.0006, -0.0006), (0.0006, -0.0006), (-0.0006, 0.0006), (0.00062, 0.00058)].iter().enumerate() {
        atoms += &format!("create_atoms 1 single {x} {y} 0.0005 units box\nset atom {} diameter 0.001 density 2500\n", k + 1);
    }
    let columns: String = (1..=12).map(|k| format!(" f_servo[{k}]")).collect();
    format!(
        "{head}{HERTZ}fix floor all wall/gran model hertz tangential history rolling_friction cdt primitive type 2 zplane 0\n\
         fix servo all mesh/surface/stress/servo file plane.stl type 2 move 0 0 0.0013 com 0.0001 0 0.0013 ctrlPV force axis 0 0 1 target_val -0.02 vel_max 0.4 kp 1 ki 1000 kd 1e-6\n\
         fix wall all wall/gran model hertz tangential history rolling_friction cdt mesh n_meshes 1 meshes servo\n\
         {atoms}fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n{dump}\
         thermo_style custom step atoms ke{columns}\nthermo 100\nthermo_modify format float %.17g\nrun 2500\n\
         variable load equal -0.02-20*time\nunfix wall\nunfix servo\n\
         fix servo all mesh/surface/stress/servo file plane.stl type 2 move 0 0 0.0013 com 0.0001 0 0.0013 ctrlPV force axis 0 0 1 target_val v_load vel_max 0.4 kp 1 ki 1000 kd 1e-6\n\
         fix wall all wall/gran model hertz tangential history rolling_friction cdt mesh n_meshes 1 meshes servo\nrun 1500\n",
        head = deck_head(2, -0.01, 0.01),
        dump = dump_lines(file),
    )
}

#[test]
fn a_servo_wall_pressing_spheres_matches_liggghts() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plane.stl"), plane_stl(0.004)).unwrap();
    run_liggghts(dir.path(), &servo_deck("dump.liggghts"));
    run_dem(dir.path(), &servo_deck("dump.dem"));
    assert_same_history(dir.path(), "hertz spheres under a mesh/surface/stress/servo wall");
    assert_same_thermo(dir.path(), "servo wall force, torque, reference point and centre");
    // The wall came down and pressed: its centre sank below 1.2 mm and it carried a force.
    let rows = read_thermo(&dir.path().join("log.dem"));
    let last = rows.last().unwrap();
    assert!(last[12] < 0.0012 && last[5].abs() > 0.01, "centre z {} force z {}", last[12], last[5]);
}

/// Surface motion without moving nodes: a roller-like plate (`surface_ang_vel` about an
/// off-centre vertical axis, ω from an equal-style variable of time) under two spheres, then
/// the same plate as a belt whose x speed is a variable (`surface_vel v_vx 0.001 0`, with
/// `curvature 30`): LIGGGHTS sets such velocities anew before every step's forces, and the
/// variable parts are 0 until the first step. Compared bit for bit.
fn roller_deck(file: &str) -> String {
    format!(
        "{head}{HERTZ}variable w equal 5+2000*time\nvariable vx equal -0.002+3*time\n\
         fix plate all mesh/surface/stress file plane.stl type 2 move 0 0 -0.002 surface_ang_vel origin 0.0005 -0.0003 -0.002 axis 0 0.1 1 omega v_w\n\
         fix wall all wall/gran model hertz tangential history rolling_friction cdt mesh n_meshes 1 meshes plate\n\
         create_atoms 1 single 0.0015 0.001 -0.0015 units box\nset atom 1 diameter 0.001 density 2500\n\
         create_atoms 1 single -0.001 -0.002 -0.0014 units box\nset atom 2 diameter 0.0012 density 2500\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n{dump}\
         thermo_style custom step atoms ke f_plate[1] f_plate[2] f_plate[3]\nthermo 100\nthermo_modify format float %.17g\nrun 2500\n\
         unfix wall\nunfix plate\n\
         fix plate all mesh/surface/stress file plane.stl type 2 move 0 0 -0.002 surface_vel v_vx 0.001 0 curvature 30\n\
         fix wall all wall/gran model hertz tangential history rolling_friction cdt mesh n_meshes 1 meshes plate\nrun 2500\n",
        head = deck_head(2, -0.01, 0.01),
        dump = dump_lines(file),
    )
}

#[test]
fn spheres_on_a_roller_and_a_variable_belt_match_liggghts() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plane.stl"), plane_stl(0.004)).unwrap();
    run_liggghts(dir.path(), &roller_deck("dump.liggghts"));
    run_dem(dir.path(), &roller_deck("dump.dem"));
    assert_same_history(dir.path(), "hertz spheres on a surface_ang_vel roller and a surface_vel belt, both from variables");
    assert_same_thermo(dir.path(), "roller and belt force");
    // The surface dragged the spheres: sphere 1 moved in x and y during the roller phase.
    let d = read_dump(&dir.path().join("dump.dem"));
    let at = |step: u64| d[&(step, 1)].clone();
    let moved = (at(2500)[0] - at(0)[0]).hypot(at(2500)[1] - at(0)[1]);
    assert!(moved > 1e-6, "sphere 1 moved {moved} m on the roller");
}

/// `fix ave/time ... mode vector`: the plate's nine stress values (force, torque, reference
/// point) averaged element by element, one vector alone and the same vector twice (a global
/// array, `f_av2[row][value]`, with `ave running`), and a compute reduce's vector with
/// `ave window 3`; the files and the thermo columns that read them must be LIGGGHTS'.
fn ave_vector_deck(file: &str) -> String {
    turntable_deck(file).replace(
        "fix spin all move/mesh",
        "compute red all reduce sum vx vy vz\n\
         fix av all ave/time 10 5 100 f_table mode vector file av.txt\n\
         fix av2 all ave/time 20 2 100 f_table f_table mode vector ave running file av2.txt title3 \"# rows\"\n\
         fix av3 all ave/time 1 1 50 c_red mode vector ave window 3 file av3.txt\n\
         thermo_style custom step atoms f_av[3] f_av2[3][2] f_av2[9][1] f_av3[1] f_av3[3] f_av[1] f_av[2] f_av[7] f_av2[1][1] f_av3[2]\nthermo_modify format float %.17g\n\
         fix spin all move/mesh",
    )
}

#[test]
fn ave_time_mode_vector_matches_liggghts() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plane.stl"), plane_stl(0.004)).unwrap();
    let deck = ave_vector_deck("dump.liggghts");
    assert!(deck.contains("mode vector file av.txt"), "the turntable deck changed");
    let read = |f: &str| std::fs::read_to_string(dir.path().join(f)).unwrap();
    run_liggghts(dir.path(), &deck);
    let liggghts: Vec<String> = ["av.txt", "av2.txt", "av3.txt"].iter().map(|f| read(f)).collect();
    run_dem(dir.path(), &ave_vector_deck("dump.dem"));
    for (k, f) in ["av.txt", "av2.txt", "av3.txt"].iter().enumerate() {
        assert_eq!(liggghts[k], read(f), "{f} differs from LIGGGHTS'");
        assert!(liggghts[k].lines().count() > 50, "{f}: {}", liggghts[k]);
    }
    assert_same_thermo(dir.path(), "ave/time mode vector and array values");
}

/// `compute wall/gran/local` with every column it has for mesh walls, on the belt-and-ramp
/// deck: contact point and centre, wall and sphere velocity (the belt's surface_vel), mesh
/// index, triangle and atom ID, force and torque with their normal and tangential parts, the
/// shear history, contact area and overlap, re-evaluated at output time as LIGGGHTS'
/// post_force_pgl does. Every row must be LIGGGHTS' text, and so must the same rows written
/// by `dump local/gran/vtk`.
#[test]
fn wall_gran_local_rows_match_liggghts() {
    const FIELDS: &str = "pos vel id force force_normal force_tangential torque torque_normal torque_tangential history contactArea delta";
    const NCOL: usize = 38;
    let deck = |file: &str, local: &str| {
        let cols: Vec<String> = (1..=NCOL).map(|k| format!("c_wl[{k}]")).collect();
        belt_deck(file).replace(
            "thermo_style",
            &format!(
                "compute wl all wall/gran/local {FIELDS}\ndump wl all local 100 {local} {}\ndump_modify wl format \"{}\"\n\
                 dump wv all local/gran/vtk 100 {local}_*.vtk wl\nthermo_style",
                cols.join(" "),
                vec!["%.17g"; NCOL].join(" ")
            ),
        )
    };
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plane.stl"), plane_stl(0.004)).unwrap();
    run_liggghts(dir.path(), &deck("dump.liggghts", "wl.liggghts"));
    run_dem(dir.path(), &deck("dump.dem", "wl.dem"));
    let rows = |f: &str| -> Vec<Vec<f64>> {
        std::fs::read_to_string(dir.path().join(f))
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with("ITEM") && l.split_whitespace().count() == NCOL)
            .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
            .collect()
    };
    let (a, b) = (rows("wl.liggghts"), rows("wl.dem"));
    println!("wall/gran/local: {} rows of {NCOL} values", a.len());
    assert!(a.len() >= 20, "too few wall contacts reported: {}", a.len());
    assert!(a.iter().any(|r| r[12] == 0.0) && a.iter().any(|r| r[12] == 1.0), "both meshes should be reported");
    assert!(a.iter().any(|r| r[6] != 0.0), "the belt's surface velocity should show");
    assert_eq!(a, b, "the wall/gran/local rows differ");
    // To the byte, zeros' signs included (LIGGGHTS' walls add into zeroed sums: no −0).
    let text = |f: &str| std::fs::read_to_string(dir.path().join(f)).unwrap();
    assert!(text("wl.liggghts") == text("wl.dem"), "the wall/gran/local dumps differ in their text");
    // `dump local/gran/vtk` of the wall compute: LIGGGHTS' files, byte for byte.
    let files = same_vtk_files(dir.path(), "wl.liggghts_", "wl.dem_");
    println!("wall/gran/local: {files} local/gran/vtk files identical");
    // Evaluating the compute changes nothing in either run.
    assert_same_history(dir.path(), "belt and ramp with wall/gran/local");
}
