//! The energy ledger (`eepa-dem -energy FILE`): kinetic + stored + dissipated energy against
//! the work of gravity and walls, on cases with known answers. Each test asserts the balance
//! residual, and the ones with a closed form assert the dissipated energy itself.

mod common;

use std::collections::HashMap;
use std::path::Path;

use common::*;

/// The ledger's rows, by column name.
fn read_ledger(path: &Path) -> Vec<HashMap<String, f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().expect("a header").split(',').map(String::from).collect();
    lines
        .map(|l| header.iter().cloned().zip(l.split(',').map(|v| v.parse::<f64>().expect("a number"))).collect())
        .collect()
}

/// Run eepa-dem on `deck` in `dir` with `-energy energy.csv`; the ledger's rows.
fn run_ledger(dir: &Path, deck: &str) -> Vec<HashMap<String, f64>> {
    std::fs::write(dir.join("in.energy"), deck).unwrap();
    let out = assert_cmd::Command::cargo_bin("eepa-dem")
        .unwrap()
        .args(["-in", "in.energy", "-log", "log.energy", "-screen", "none", "-energy", "energy.csv"])
        .current_dir(dir)
        .output()
        .expect("run eepa-dem");
    assert!(out.status.success(), "eepa-dem failed: {}", String::from_utf8_lossy(&out.stderr));
    read_ledger(&dir.join("energy.csv"))
}

fn max_abs(rows: &[HashMap<String, f64>], column: &str) -> f64 {
    rows.iter().map(|r| r[column].abs()).fold(0.0, f64::max)
}

fn sphere_mass(radius: f64, density: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) * density
}

/// Two spheres of 1 mm, 2500 kg/m³, head-on at 0.1 m/s relative, model eepa (n = 1).
fn head_on(dt: f64, restitution: f64, k2: f64, kadh: f64, steps: u32) -> String {
    format!(
        "{head}timestep {dt}\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 1 {restitution}\n\
         fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n\
         fix m6 all property/global eepaLoadingStiffness peratomtypepair 1 1e3\n\
         fix m7 all property/global eepaUnloadingStiffness peratomtypepair 1 {k2}\n\
         fix m8 all property/global eepaAdhesionStiffness peratomtypepair 1 {kadh}\n\
         fix m9 all property/global eepaOverlapExponent peratomtypepair 1 1\n\
         fix m11 all property/global eepaAdhesionExponent peratomtypepair 1 1\n\
         fix m12 all property/global eepaPullOffForce peratomtypepair 1 0\n\
         fix m10 all property/global eepaTangentialStiffnessRatio peratomtypepair 1 0.2857142857142857\n\
         pair_style gran model eepa tangential history\npair_coeff * *\n\
         create_atoms 1 single 0 0 0 units box\ncreate_atoms 1 single 0.001001 0 0 units box\n\
         set atom 1 diameter 0.001 density 2500 vx 0.05\nset atom 2 diameter 0.001 density 2500 vx -0.05\n\
         fix integr all nve/sphere\nthermo 1\nrun {steps}\n",
        head = deck_head(1, -0.01, 0.01),
    )
}

#[test]
fn elastic_collision_conserves_energy_to_second_order_in_dt() {
    let dir = tempfile::tempdir().unwrap();
    // k1 = k2, e = 1: no dissipation at all; contact time π sqrt(m*/k) ≈ 80 µs.
    let coarse = run_ledger(dir.path(), &head_on(1e-6, 1.0, 1e3, 0.0, 200));
    let fine = run_ledger(dir.path(), &head_on(0.5e-6, 1.0, 1e3, 0.0, 400));
    let ke0 = coarse[0]["ke_translational"];
    let expected_ke0 = 0.5 * sphere_mass(5e-4, 2500.0) * 2.0 * 0.05f64.powi(2);
    assert!((ke0 - expected_ke0).abs() < 1e-12 * expected_ke0);
    for rows in [&coarse, &fine] {
        for column in ["d_damping", "d_plastic", "d_friction", "d_rolling", "w_gravity", "w_walls", "w_other"] {
            assert!(max_abs(rows, column) <= 1e-12 * ke0, "{column} = {}", max_abs(rows, column));
        }
        // Apart again: everything is kinetic.
        let last = rows.last().unwrap();
        assert_eq!(last["stored_normal"], 0.0);
        assert!(rows.iter().any(|r| r["stored_normal"] > 0.9 * ke0), "the collision stores the energy");
    }
    let (rc, rf) = (max_abs(&coarse, "residual"), max_abs(&fine, "residual"));
    println!("elastic collision: max |residual| / KE = {:e} (dt 1e-6), {:e} (dt 5e-7)", rc / ke0, rf / ke0);
    assert!(rc < 2e-3 * ke0, "residual {rc:e} J against KE {ke0:e} J");
    // O(dt²): halving the step quarters the residual.
    assert!(rc / rf > 3.0 && rc / rf < 5.0, "residual ratio {} for dt halved", rc / rf);
    // The residual is the integrator's real energy error: the final KE differs from the
    // initial by exactly the final residual.
    let last = coarse.last().unwrap();
    assert!((last["ke_translational"] - ke0 - last["residual"]).abs() < 1e-9 * ke0);
}

#[test]
fn plastic_collision_dissipates_one_minus_e_squared() {
    let dir = tempfile::tempdir().unwrap();
    // k2 = 25 k1, no damping, no adhesion: e = sqrt(k1/k2) = 0.2.
    let (k1, k2) = (1e3, 2.5e4);
    let rows = run_ledger(dir.path(), &head_on(2e-7, 1.0, k2, 0.0, 750));
    let m_eff = 0.5 * sphere_mass(5e-4, 2500.0);
    let expected = 0.5 * m_eff * 0.1f64.powi(2) * (1.0 - k1 / k2);
    let last = rows.last().unwrap();
    let ke0 = rows[0]["ke_translational"];
    println!(
        "plastic collision: dissipated {:e} J, expected {expected:e} J; KE ratio {}; max |residual| / KE0 {:e}",
        last["d_plastic"],
        last["ke_translational"] / ke0,
        max_abs(&rows, "residual") / ke0
    );
    assert!((last["d_plastic"] / expected - 1.0).abs() < 1e-4, "plastic {:e} vs {expected:e}", last["d_plastic"]);
    assert!((last["ke_translational"] / ke0 - k1 / k2).abs() < 1e-3, "restitution² {}", last["ke_translational"] / ke0);
    assert!(max_abs(&rows, "residual") < 1e-4 * ke0);
    assert!(max_abs(&rows, "d_damping") == 0.0 && last["stored_normal"] == 0.0);
}

const HERTZ_WALL: &str = "\
fix m1 all property/global youngsModulus peratomtype 5e7 5e7
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.3 0.3 0.3 0.3
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.1 0.1 0.1 0.1
pair_style gran model hertz tangential history
pair_coeff * *
";

#[test]
fn damped_sphere_dropped_on_a_hertz_wall_dissipates_its_potential_energy() {
    let dir = tempfile::tempdir().unwrap();
    let deck = format!(
        "{head}{HERTZ_WALL}fix wall all wall/gran model hertz tangential history rolling_friction cdt primitive type 2 zplane 0.0\n\
         create_atoms 1 single 0 0 0.001 units box\nset atom 1 diameter 0.001 density 2500 vx 0.02 omegay 40\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n\
         dump d all custom 40000 dump.z id z\ndump_modify d format \"%d %.17g\"\n\
         thermo 100\nrun 40000\n",
        head = deck_head(2, -0.01, 0.01),
    );
    let rows = run_ledger(dir.path(), &deck);
    let mass = sphere_mass(5e-4, 2500.0);
    let z_end = read_dump(&dir.path().join("dump.z"))[&(40000, 1)][0];
    let last = rows.last().unwrap();
    // Gravity's work is m g times the drop (0.5 mm less the final overlap).
    let drop = mass * 9.81 * (0.001 - z_end);
    assert!((last["w_gravity"] / drop - 1.0).abs() < 1e-6, "gravity work {:e} vs m g Δz {drop:e}", last["w_gravity"]);
    let ke = last["ke_translational"] + last["ke_rotational"];
    let dissipated = last["d_damping"] + last["d_friction"] + last["d_rolling"];
    println!(
        "hertz drop: W_g {:e} J, dissipated {:e} (damping {:e}, friction {:e}, rolling {:e}), left {:e}, max |residual| {:e}",
        last["w_gravity"], dissipated, last["d_damping"], last["d_friction"], last["d_rolling"], ke + last["stored_normal"], max_abs(&rows, "residual")
    );
    // Settled: the potential energy went into dissipation, every channel dissipates.
    let input = last["w_gravity"] + rows[0]["ke_translational"] + rows[0]["ke_rotational"];
    assert!(ke < 1e-3 * input, "still moving: KE {ke:e}");
    assert!(last["d_damping"] > 0.3 * input && last["d_rolling"] > 0.0 && last["d_friction"] > 0.0);
    assert!(max_abs(&rows, "residual") < 1e-3 * input, "residual {:e} of {input:e}", max_abs(&rows, "residual"));
    assert_eq!(last["d_plastic"], 0.0);
}

#[test]
fn sphere_sliding_on_a_wall_loses_two_sevenths_of_its_energy_to_friction() {
    // A sphere launched sliding (v0, no spin) on a plane: Coulomb friction brakes it until it
    // rolls at 5/7 v0, which takes away ½ m v0² (1 − 5/7) = m v0² / 7 whatever μ is.
    let dir = tempfile::tempdir().unwrap();
    let (radius, v0) = (5e-4f64, 0.1);
    let mass = sphere_mass(radius, 2500.0);
    // Start at the static overlap of Hertz under gravity, so the sphere barely bounces.
    let y_eff = 1.0 / (2.0 * (1.0 - 0.09) / 5e7);
    let overlap = (mass * 9.81 / (4.0 / 3.0 * y_eff * radius.sqrt())).powf(2.0 / 3.0);
    let deck = format!(
        "{head}{HERTZ_WALL}fix wall all wall/gran model hertz tangential history primitive type 2 zplane 0.0\n\
         create_atoms 1 single -0.005 0 {z} units box\nset atom 1 diameter 0.001 density 2500 vx {v0}\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\nthermo 500\nrun 25000\n",
        head = deck_head(2, -0.01, 0.01),
        z = radius - overlap,
    );
    let rows = run_ledger(dir.path(), &deck);
    let last = rows.last().unwrap();
    let expected = mass * v0 * v0 / 7.0;
    let ke0 = rows[0]["ke_translational"];
    println!(
        "sliding sphere: friction {:e} J, expected m v0²/7 = {expected:e}; damping {:e}; KE rot/trans {}; max |residual| / KE0 {:e}",
        last["d_friction"],
        last["d_damping"],
        last["ke_rotational"] / last["ke_translational"],
        max_abs(&rows, "residual") / ke0
    );
    // Rolling: KE_rot / KE_trans = I ω² / m v² = 2/5.
    assert!((last["ke_rotational"] / last["ke_translational"] - 0.4).abs() < 0.01);
    assert!((last["d_friction"] / expected - 1.0).abs() < 0.02, "friction {:e} vs {expected:e}", last["d_friction"]);
    assert!(max_abs(&rows, "residual") < 1e-4 * ke0);
}

/// 48 spheres of the paper's law (k1 1e3, k2 2.5e4, kadh 600 N/m, e 0.5, μ 0.7, EDEM rolling
/// friction 0.85, kT = 2/7 kn) in a box of Hertz walls, settling under gravity.
fn packing(dump_file: &str) -> String {
    let mut atoms = String::new();
    let mut id = 0;
    for layer in 0..3 {
        for row in 0..4 {
            for col in 0..4 {
                id += 1;
                // A deterministic jitter, so the packing is not a lattice.
                let jitter = |k: u32| ((id * 7919 + k * 104729) % 1000) as f64 / 1000.0 - 0.5;
                let x = -0.0016 + 1.05e-3 * col as f64 + 5e-5 * jitter(1);
                let y = -0.0016 + 1.05e-3 * row as f64 + 5e-5 * jitter(2);
                let z = 0.00055 + 1.1e-3 * layer as f64;
                atoms += &format!(
                    "create_atoms 1 single {x} {y} {z} units box\nset atom {id} diameter 0.001 density 2500 vx {} vy {} vz {}\n",
                    0.02 * jitter(3),
                    0.02 * jitter(4),
                    -0.05
                );
            }
        }
    }
    let walls = [
        ("bottom", "zplane 0.0"),
        ("xlo", "xplane -0.0022"),
        ("xhi", "xplane 0.0022"),
        ("ylo", "yplane -0.0022"),
        ("yhi", "yplane 0.0022"),
    ]
    .iter()
    .map(|(id, w)| format!("fix {id} all wall/gran model hertz tangential history primitive type 2 {w}\n"))
    .collect::<String>();
    let dump = format!("dump d all custom 25000 {dump_file} {DUMP_COLUMNS}\ndump_modify d format \"%d{}\"\n", " %.17g".repeat(15));
    format!(
        "{head}\
         fix m1 all property/global youngsModulus peratomtype 5e7 5e7\n\
         fix m2 all property/global poissonsRatio peratomtype 0.3 0.3\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5\n\
         fix m4 all property/global coefficientFriction peratomtypepair 2 0.7 0.4 0.4 0.4\n\
         fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.85 0 0 0\n\
         fix m6 all property/global eepaLoadingStiffness peratomtypepair 2 1e3 1e3 1e3 1e3\n\
         fix m7 all property/global eepaUnloadingStiffness peratomtypepair 2 2.5e4 2.5e4 2.5e4 2.5e4\n\
         fix m8 all property/global eepaAdhesionStiffness peratomtypepair 2 600 600 600 600\n\
         fix m9 all property/global eepaOverlapExponent peratomtypepair 2 1 1 1 1\n\
         fix m11 all property/global eepaAdhesionExponent peratomtypepair 2 1 1 1 1\n\
         fix m12 all property/global eepaPullOffForce peratomtypepair 2 0 0 0 0\n\
         fix m10 all property/global eepaTangentialStiffnessRatio peratomtypepair 2 0.2857142857142857 0.2857142857142857 0.2857142857142857 0.2857142857142857\n\
         pair_style gran model eepa tangential history rolling_friction edem\npair_coeff * *\n\
         {walls}{atoms}fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n\
         {dump}thermo 250\nrun 25000\n",
        head = deck_head(2, -0.005, 0.005),
        dump = dump,
    )
}

#[test]
fn adhesive_packing_settling_under_gravity_balances_its_energy() {
    settling_packing_balances("edem");
}

/// The implicit rolling friction books its dissipation from each spin update (never negative)
/// and keeps the balance closed as tightly as the explicit form.
#[test]
fn adhesive_packing_with_implicit_rolling_friction_balances_its_energy() {
    settling_packing_balances("edem/implicit");
}

fn settling_packing_balances(rolling: &str) {
    let packing = |dump: &str| packing(dump).replace("rolling_friction edem\n", &format!("rolling_friction {rolling}\n"));
    let dir = tempfile::tempdir().unwrap();
    let rows = run_ledger(dir.path(), &packing("dump.energy"));
    // The implicit update can only take energy out. The explicit torque, reversing a spin
    // within a step, also puts some in (the chatter): its booked dissipation goes down at times.
    let decreasing = rows.windows(2).filter(|w| w[1]["d_rolling"] < w[0]["d_rolling"]).count();
    println!("{rolling}: rolling dissipation fell over {decreasing} of {} thermo intervals", rows.len() - 1);
    if rolling == "edem/implicit" {
        assert_eq!(decreasing, 0, "{rolling}: rolling dissipation decreased");
    }
    let last = rows.last().unwrap();
    let input = last["w_gravity"] + rows[0]["ke_translational"];
    let residual = max_abs(&rows, "residual");
    println!(
        "adhesive packing, {rolling}: input {input:e} J; plastic {:e}, damping {:e}, friction {:e}, rolling {:e}; stored {:e}; KE {:e}; max |residual| {:e} ({:e} of the input)",
        last["d_plastic"],
        last["d_damping"],
        last["d_friction"],
        last["d_rolling"],
        last["stored_normal"] + last["stored_tangential"],
        last["ke_translational"] + last["ke_rotational"],
        residual,
        residual / input
    );
    assert!(residual < 1e-3 * input, "residual {residual:e} of {input:e}");
    assert!(max_abs(&rows, "w_other") < 1e-9 * input, "all forces are attributed");
    for column in ["d_plastic", "d_damping", "d_friction", "d_rolling"] {
        assert!(last[column] > 1e-3 * input, "{column} = {:e}", last[column]);
    }
    // The ledger only reads: the same deck without it gives a bit-identical trajectory.
    run_dem(dir.path(), &packing("dump.plain"));
    let (worst, at, exact, total) = compare_dumps(&dir.path().join("dump.energy"), &dir.path().join("dump.plain"));
    assert!(exact == total, "the ledger changed the trajectory: {worst:e} at {at}");
}

/// A 2-triangle square of half-width `a` at z = 0.
fn plane_stl(a: f64) -> String {
    format!(
        "solid plane\n\
         facet normal 0 0 1\n outer loop\n  vertex -{a} -{a} 0\n  vertex {a} -{a} 0\n  vertex {a} {a} 0\n endloop\nendfacet\n\
         facet normal 0 0 1\n outer loop\n  vertex -{a} -{a} 0\n  vertex {a} {a} 0\n  vertex -{a} {a} 0\n endloop\nendfacet\n\
         endsolid plane\n"
    )
}

#[test]
fn moving_mesh_lifting_a_sphere_does_the_work_the_ledger_books() {
    // An STL plane moving up at 2 cm/s picks up a sphere resting on it: the wall's work goes
    // into potential energy (gravity's negative work), kinetic energy and the damped bounce.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plane.stl"), plane_stl(0.004)).unwrap();
    let (speed, steps, dt) = (0.02, 20000, 1e-6);
    let deck = format!(
        "{head}{HERTZ_WALL}fix plate all mesh/surface/stress file plane.stl type 2\n\
         fix wall all wall/gran model hertz tangential history mesh n_meshes 1 meshes plate\n\
         fix lift all move/mesh mesh plate linear 0 0 {speed}\n\
         create_atoms 1 single 0.0003 0.0002 0.0005 units box\nset atom 1 diameter 0.001 density 2500 vx 0.01\n\
         fix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n\
         dump d all custom {steps} dump.z id z\ndump_modify d format \"%d %.17g\"\n\
         thermo 200\nrun {steps}\n",
        head = deck_head(2, -0.01, 0.01),
    );
    let rows = run_ledger(dir.path(), &deck);
    let last = rows.last().unwrap();
    let mass = sphere_mass(5e-4, 2500.0);
    let z_end = read_dump(&dir.path().join("dump.z"))[&(steps, 1)][0];
    let lift = mass * 9.81 * (z_end - 0.0005);
    println!(
        "moving mesh: wall work {:e} J, m g Δz {lift:e} J, KE {:e}, damping {:e}, friction {:e}, max |residual| {:e}",
        last["w_walls"],
        last["ke_translational"] + last["ke_rotational"],
        last["d_damping"],
        last["d_friction"],
        max_abs(&rows, "residual")
    );
    assert!((-last["w_gravity"] / lift - 1.0).abs() < 1e-6);
    // Riding on the plate, the sphere gains m g v per second from the wall.
    let riding = mass * 9.81 * speed * steps as f64 * dt;
    assert!(last["w_walls"] > 0.95 * riding && last["w_walls"] < 1.5 * riding, "wall work {:e} vs {riding:e}", last["w_walls"]);
    assert!(last["d_damping"] > 0.0);
    assert!(max_abs(&rows, "residual") < 1e-4 * last["w_walls"]);
}

/// Two spheres (1 and 1.2 mm) 12 µm apart colliding obliquely at 0.1 m/s, the first spinning,
/// under `model`.
fn oblique(model: &str, materials: &str, dt: f64, steps: u32) -> String {
    format!(
        "{head}timestep {dt}\n{materials}\npair_style gran {model}\npair_coeff * *\n\
         create_atoms 1 single 0 0 0 units box\ncreate_atoms 1 single 0.001105 0.00012 0.00003 units box\n\
         set atom 1 diameter 0.001 density 4350 vx 0.05 vy 0.004 omegaz 10 omegax -3\n\
         set atom 2 diameter 0.0012 density 3000 vx -0.05\n\
         fix integr all nve/sphere\nthermo 20\nrun {steps}\n",
        head = deck_head(1, -0.01, 0.01),
    )
}

const EEPA_ADHESIVE: &str = "\
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.7
fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.85
fix m6 all property/global eepaLoadingStiffness peratomtypepair 1 1e3
fix m7 all property/global eepaUnloadingStiffness peratomtypepair 1 2.5e4
fix m8 all property/global eepaAdhesionStiffness peratomtypepair 1 600
fix m9 all property/global eepaOverlapExponent peratomtypepair 1 1
fix m11 all property/global eepaAdhesionExponent peratomtypepair 1 1
fix m12 all property/global eepaPullOffForce peratomtypepair 1 0
fix m10 all property/global eepaTangentialStiffnessRatio peratomtypepair 1 1";

const EDINBURGH_ADHESIVE: &str = "\
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.7
fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.85
fix m6 all property/global LoadingStiffness peratomtypepair 1 1000
fix m7 all property/global UnloadingStiffness peratomtypepair 1 25
fix m8 all property/global coefficientAdhesionStiffness peratomtypepair 1 0.6
fix m9 all property/global overlapExponent scalar 1
fix m10 all property/global adhesionExponent scalar 1
fix m11 all property/global pullOffForce peratomtypepair 1 0
fix m12 all property/global surfaceEnergy peratomtypepair 1 0";

#[test]
fn every_normal_model_balances_an_oblique_collision() {
    let dir = tempfile::tempdir().unwrap();
    let eepa_n15 = EEPA_ADHESIVE
        .replace("eepaLoadingStiffness peratomtypepair 1 1e3", "eepaLoadingStiffness peratomtypepair 1 1e5")
        .replace("eepaUnloadingStiffness peratomtypepair 1 2.5e4", "eepaUnloadingStiffness peratomtypepair 1 2.5e6")
        .replace("eepaAdhesionStiffness peratomtypepair 1 600", "eepaAdhesionStiffness peratomtypepair 1 6e3")
        .replace("eepaOverlapExponent peratomtypepair 1 1", "eepaOverlapExponent peratomtypepair 1 1.5")
        .replace("eepaAdhesionExponent peratomtypepair 1 1", "eepaAdhesionExponent peratomtypepair 1 1.2");
    let hooke = "fix m1 all property/global kn peratomtypepair 1 2000\nfix m2 all property/global kt peratomtypepair 1 800\n\
                 fix m3 all property/global gamman peratomtypepair 1 2000\nfix m4 all property/global gammat peratomtypepair 1 1000\n\
                 fix m5 all property/global coefficientFriction peratomtypepair 1 0.4\nfix m6 all property/global coefficientRollingFriction peratomtypepair 1 0.3";
    let hertz = "fix m1 all property/global youngsModulus peratomtype 5e7\nfix m2 all property/global poissonsRatio peratomtype 0.3\n\
                 fix m3 all property/global coefficientRestitution peratomtypepair 1 0.6\nfix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n\
                 fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.2";
    let hertz_epsd = format!("{hertz}\nfix m6 all property/global coefficientRollingViscousDamping peratomtypepair 1 0.4");
    let cases: [(&str, &str, &str, f64); 6] = [
        ("eepa", "model eepa tangential history rolling_friction edem", EEPA_ADHESIVE, 1e-6),
        ("eepa n 1.5 chi 1.2", "model eepa tangential history rolling_friction cdt", &eepa_n15, 2e-7),
        ("edinburgh", "model edinburgh/stiffness tangential history rolling_friction edem fixKc on limitForce off", EDINBURGH_ADHESIVE, 1e-6),
        ("hooke", "model hooke/stiffness tangential history rolling_friction epsd2", hooke, 1e-6),
        ("hertz", "model hertz tangential history rolling_friction cdt", hertz, 2e-7),
        ("hertz epsd", "model hertz tangential history rolling_friction epsd", &hertz_epsd, 2e-7),
    ];
    let mut plastic = HashMap::new();
    for (label, model, materials, dt) in cases {
        let steps = (4e-4 / dt) as u32;
        let rows = run_ledger(dir.path(), &oblique(model, materials, dt, steps));
        let ke0 = rows[0]["ke_translational"] + rows[0]["ke_rotational"];
        let last = rows.last().unwrap();
        let residual = max_abs(&rows, "residual");
        println!(
            "{label}: plastic {:e}, damping {:e}, friction {:e}, rolling {:e}, stored {:e}, KE {:e} of {ke0:e}; max |residual| / KE0 {:e}",
            last["d_plastic"],
            last["d_damping"],
            last["d_friction"],
            last["d_rolling"],
            last["stored_normal"] + last["stored_tangential"] + last["stored_rolling"],
            last["ke_translational"] + last["ke_rotational"],
            residual / ke0
        );
        assert!(residual < 2e-3 * ke0, "{label}: residual {residual:e} of {ke0:e}");
        assert!(max_abs(&rows, "w_other") < 1e-12 * ke0, "{label}: unattributed work");
        // Damping and plastic dissipation are closed forms of what only dissipates; rolling
        // (with the epsd and epsd2 springs) and friction are remainders, exact up to the step's error.
        for (column, floor) in [("d_damping", 1e-12), ("d_plastic", 1e-12), ("d_rolling", 1e-5), ("d_friction", 1e-5)] {
            let lowest = rows.iter().map(|r| r[column]).fold(f64::INFINITY, f64::min);
            assert!(lowest >= -floor * ke0, "{label}: {column} went down to {lowest:e}");
        }
        assert!(last["d_damping"] > 0.0 && last["d_rolling"] > 0.0, "{label}");
        plastic.insert(label, last["d_plastic"]);
    }
    // eepa with kT = kn is edinburgh/stiffness for n = 1: the same plastic dissipation.
    assert!(plastic["eepa"] > 0.0 && plastic["eepa n 1.5 chi 1.2"] > 0.0);
    assert!((plastic["eepa"] / plastic["edinburgh"] - 1.0).abs() < 1e-9, "{plastic:?}");
    assert_eq!((plastic["hooke"], plastic["hertz"], plastic["hertz epsd"]), (0.0, 0.0, 0.0));
}

#[test]
fn rain_of_inserted_spheres_brings_in_its_kinetic_energy() {
    // Two showers of 40 spheres at 0.5 m/s (insert/rate/region) falling into a hooke mould.
    let dir = tempfile::tempdir().unwrap();
    let deck = "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n\
         region domain block -0.01 0.01 -0.01 0.01 -0.001 0.07 units box\ncreate_box 1 domain\n\
         neighbor 0.0002 bin\nneigh_modify delay 0\ntimestep 2e-6\n\
         fix m1 all property/global kn peratomtypepair 1 2000\nfix m2 all property/global kt peratomtypepair 1 800\n\
         fix m3 all property/global gamman peratomtypepair 1 100\nfix m4 all property/global gammat peratomtypepair 1 50\n\
         fix m5 all property/global coefficientFriction peratomtypepair 1 0.4\n\
         pair_style gran model hooke/stiffness tangential history\npair_coeff * *\n\
         fix base all wall/gran model hooke/stiffness tangential history primitive type 1 zplane 0.0\n\
         fix mould all wall/gran model hooke/stiffness tangential history primitive type 1 zcylinder 0.003 0.0 0.0\n\
         fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n\
         fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 4350 radius constant 0.0005\n\
         fix pdd all particledistribution/discrete 32452843 1 pts 1.0\n\
         region rain cylinder z 0.0 0.0 0.0024 0.03 0.045 units box\n\
         fix ins all insert/rate/region seed 86028157 distributiontemplate pdd nparticles 80 particlerate 8000 \
         insert_every 2500 overlapcheck yes vel constant 0.0 0.0 -0.5 region rain ntry_mc 10000\n\
         fix integr all nve/sphere\nthermo 1000\nrun 60000\n";
    let rows = run_ledger(dir.path(), deck);
    let last = rows.last().unwrap();
    let expected = 80.0 * 0.5 * sphere_mass(5e-4, 4350.0) * 0.25;
    let input = last["w_inserted"] + last["w_gravity"];
    println!(
        "rain: inserted {:e} J (expected {expected:e}), gravity {:e}, damping {:e}, friction {:e}, KE {:e}, max |residual| / input {:e}",
        last["w_inserted"],
        last["w_gravity"],
        last["d_damping"],
        last["d_friction"],
        last["ke_translational"] + last["ke_rotational"],
        max_abs(&rows, "residual") / input
    );
    assert!((last["w_inserted"] / expected - 1.0).abs() < 1e-9);
    assert!(last["d_damping"] + last["d_friction"] > 0.9 * input, "the rain has landed");
    assert!(max_abs(&rows, "residual") < 1e-3 * input);
}

#[test]
fn what_the_deck_changes_between_runs_is_booked_and_the_residual_carries_on() {
    // An elastic collision in two runs; between them, mid-collision, the deck sets sphere 2's
    // velocity to −0.08 m/s. The ledger books the kinetic-energy jump as w_deck at the second
    // run's set-up, and the residual carries on as if nothing had happened.
    let dir = tempfile::tempdir().unwrap();
    let deck = head_on(1e-6, 1.0, 1e3, 0.0, 40).replace("run 40\n", "run 40\nset atom 2 vx -0.08\nrun 160\n");
    let rows = run_ledger(dir.path(), &deck);
    let at_40: Vec<_> = rows.iter().filter(|r| r["step"] == 40.0).collect();
    assert_eq!(at_40.len(), 2, "the end of run 1 and the set-up of run 2");
    let (end, setup) = (at_40[0], at_40[1]);
    let booked = setup["w_deck"] - end["w_deck"];
    let jump = setup["ke_translational"] - end["ke_translational"];
    let last = rows.last().unwrap();
    println!("deck change: w_deck {booked:e} J, KE jump {jump:e} J, max |residual| {:e}", max_abs(&rows, "residual"));
    assert!((booked - jump).abs() < 1e-12 * jump.abs() && setup["stored_normal"] == end["stored_normal"]);
    // Sphere 2 was nearly at rest mid-collision: the jump is close to ½ m (0.08 m/s)².
    let full = 0.5 * sphere_mass(5e-4, 2500.0) * 0.08f64.powi(2);
    assert!(booked > 0.5 * full && booked < full, "{booked:e} vs {full:e}");
    assert!(max_abs(&rows, "residual") < 2e-3 * last["ke_translational"]);
}

#[test]
fn the_ledger_starts_over_after_clear() {
    let dir = tempfile::tempdir().unwrap();
    let one = head_on(1e-6, 1.0, 1e3, 0.0, 100);
    let rows = run_ledger(dir.path(), &format!("{one}clear\n{one}"));
    let starts: Vec<usize> = rows.iter().enumerate().filter(|(_, r)| r["step"] == 0.0).map(|(k, _)| k).collect();
    assert_eq!(starts.len(), 2, "two simulations");
    let (first, second) = (&rows[starts[0]..starts[1]], &rows[starts[1]..]);
    assert_eq!(first.len(), second.len());
    for (a, b) in first.iter().zip(second) {
        assert_eq!(a, b, "the second simulation's ledger is the first's");
    }
}
