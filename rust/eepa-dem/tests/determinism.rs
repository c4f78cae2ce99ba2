//! Results do not depend on the number of threads: a deck large enough for the parallel pair
//! loop (more than 4096 listed pairs) gives bit-identical dumps with 1 and 2 rayon threads, for
//! both batched laws (`edinburgh/stiffness` with `cdt`, `eepa` with `edem` and with
//! `edem/implicit`, whose rolling bounds are summed block by block like the forces).

mod common;

use common::*;

/// ~2000 spheres on a jittered grid in a cylinder, settling on a plane under gravity, with
/// adhesion, friction and rolling friction (edinburgh/stiffness), Hertz walls.
pub fn dense_deck(file: &str, steps: u32) -> String {
    dense_deck_with(file, steps, false)
}

/// The paper's law instead (`model eepa tangential history rolling_friction edem`).
const EEPA_MATERIALS: &str = "\
fix m1 all property/global youngsModulus peratomtype 5e7 5e7
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.7 0.4 0.4 0.4
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.85 0.1 0.1 0.1
fix m6 all property/global eepaLoadingStiffness peratomtypepair 2 1000 1000 1000 1000
fix m7 all property/global eepaUnloadingStiffness peratomtypepair 2 25000 25000 25000 25000
fix m8 all property/global eepaAdhesionStiffness peratomtypepair 2 600 600 600 600
fix m9 all property/global eepaOverlapExponent peratomtypepair 2 1 1 1 1
fix m10 all property/global eepaAdhesionExponent peratomtypepair 2 1 1 1 1
fix m11 all property/global eepaPullOffForce peratomtypepair 2 0 0 0 0
fix m12 all property/global eepaTangentialStiffnessRatio peratomtypepair 2 0.2857142857142857 0.2857142857142857 0.2857142857142857 0.2857142857142857
pair_style gran model eepa tangential history rolling_friction edem
pair_coeff * *
fix base all wall/gran model hertz tangential history primitive type 2 zplane 0.0
fix tube all wall/gran model hertz tangential history primitive type 2 zcylinder 0.0065 0 0
";

fn dense_deck_with(file: &str, steps: u32, eepa: bool) -> String {
    dense_deck_rolling(file, steps, eepa, "edem")
}

fn dense_deck_rolling(file: &str, steps: u32, eepa: bool, rolling: &str) -> String {
    let mut s = deck_head(2, -0.008, 0.03);
    s.push_str(&if eepa {
        EEPA_MATERIALS.replace("rolling_friction edem", &format!("rolling_friction {rolling}"))
    } else {
        "fix m1 all property/global youngsModulus peratomtype 5e7 5e7\n\
         fix m2 all property/global poissonsRatio peratomtype 0.3 0.3\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5\n\
         fix m4 all property/global coefficientFriction peratomtypepair 2 0.7 0.4 0.4 0.4\n\
         fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.85 0.1 0.1 0.1\n\
         fix m6 all property/global LoadingStiffness peratomtypepair 2 1000 1000 1000 1000\n\
         fix m7 all property/global UnloadingStiffness peratomtypepair 2 25 25 25 25\n\
         fix m8 all property/global coefficientAdhesionStiffness peratomtypepair 2 0.6 0.6 0.6 0.6\n\
         fix m9 all property/global overlapExponent scalar 1\n\
         fix m10 all property/global adhesionExponent scalar 1\n\
         fix m11 all property/global pullOffForce peratomtypepair 2 0 0 0 0\n\
         fix m12 all property/global surfaceEnergy peratomtypepair 2 0 0 0 0\n\
         pair_style gran model edinburgh/stiffness tangential history rolling_friction cdt fixKc on limitForce off\n\
         pair_coeff * *\n\
         fix base all wall/gran model hertz tangential history primitive type 2 zplane 0.0\n\
         fix tube all wall/gran model hertz tangential history primitive type 2 zcylinder 0.0065 0 0\n"
            .to_string()
    });
    let mut seed = 42u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let spacing = 0.99e-3;
    let mut n = 0;
    let mut z = 0.5e-3;
    while n < 2000 {
        for i in -6i32..=6 {
            for j in -6i32..=6 {
                let (x, y) = (i as f64 * spacing + 2e-5 * rnd(), j as f64 * spacing + 2e-5 * rnd());
                if x * x + y * y <= 5.9e-3f64.powi(2) && n < 2000 {
                    s.push_str(&format!("create_atoms 1 single {x:.8e} {y:.8e} {:.8e} units box\n", z + 2e-5 * rnd()));
                    n += 1;
                }
            }
        }
        z += spacing;
    }
    s.push_str("set type 1 diameter 0.001 density 4350\nfix grav all gravity 9.81 vector 0 0 -1\nfix integr all nve/sphere\n");
    s.push_str(&format!("dump d all custom {steps} {file} {DUMP_COLUMNS}\n"));
    let formats = ["%d"].into_iter().chain(std::iter::repeat("%.17g").take(15)).collect::<Vec<_>>().join(" ");
    s.push_str(&format!("dump_modify d format \"{formats}\"\nthermo 100\nrun {steps}\n"));
    s
}

#[test]
fn one_and_two_threads_give_bit_identical_results() {
    for (eepa, rolling) in [(false, "cdt"), (true, "edem"), (true, "edem/implicit")] {
        let dir = tempfile::tempdir().unwrap();
        for (threads, file) in [("1", "dump.one"), ("2", "dump.two")] {
            std::fs::write(dir.path().join("in.dense"), dense_deck_rolling(file, 300, eepa, rolling)).unwrap();
            let mut cmd = assert_cmd::Command::cargo_bin("eepa-dem").unwrap();
            // The edinburgh deck sets the count through rayon's variable, the eepa deck
            // through the command line.
            if eepa {
                cmd.env_remove("RAYON_NUM_THREADS").args(["-threads", threads]);
            } else {
                cmd.env("RAYON_NUM_THREADS", threads);
            }
            let out = cmd.args(["-in", "in.dense", "-log", "none"]).current_dir(dir.path()).output().unwrap();
            let screen = String::from_utf8_lossy(&out.stdout).to_string();
            assert!(out.status.success(), "{screen}{}", String::from_utf8_lossy(&out.stderr));
            let first = screen.lines().next().unwrap_or_default();
            let want = if threads == "1" { ", 1 thread".to_string() } else { format!(", {threads} threads") };
            assert!(first.starts_with("eepa-dem ") && first.ends_with(&want), "first line: {first}");
            let neighbours: usize = screen
                .lines()
                .find_map(|l| l.strip_prefix("Total # of neighbors = "))
                .and_then(|v| v.trim().parse().ok())
                .expect("neighbour count");
            assert!(neighbours > 4096, "the deck must use the parallel pair loop, got {neighbours} pairs");
        }
        let one = std::fs::read_to_string(dir.path().join("dump.one")).unwrap();
        let two = std::fs::read_to_string(dir.path().join("dump.two")).unwrap();
        assert!(one.lines().count() > 2000);
        assert!(one == two, "the dumps differ between 1 and 2 threads (eepa: {eepa}, {rolling})");
    }
}
