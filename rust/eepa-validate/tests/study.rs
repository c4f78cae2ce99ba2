//! `eepa-validate study`: its reading, judging and aggregation on recorded data (the CI-scale
//! harness fixture laid out as the points of a study, no simulation), the report written from
//! it by the command itself, and one small real run of the mini-solver.

use std::path::{Path, PathBuf};
use std::process::Command;

use eepa_validate::analysis::{analyse, PipelineDirs};
use eepa_validate::engines::{EngineKind, Model};
use eepa_validate::scale::Scale;
use eepa_validate::study::{
    self, collect, noise_floor, recommend, reference_index, stability_limits, Errors, Knob,
    Status, StudyConfig, StudyRow,
};

mod common;
use common::{copy_dir, fixture};

fn stages_csv(cpu_each: f64, stages: &[(&str, &str)]) -> String {
    let mut s = String::from("stage,wall_s,cpu_s,exit,command\n");
    for (stage, exit) in stages {
        s.push_str(&format!("{stage},{},{cpu_each},{exit},recorded\n", 2.0 * cpu_each));
    }
    s
}

const ALL_STAGES: [(&str, &str); 5] = [
    ("consolidate", "0"),
    ("unconfined 20 kPa", "0"),
    ("unconfined 40 kPa", "0"),
    ("unconfined 60 kPa", "0"),
    ("unconfined 80 kPa", "0"),
];

/// A study folder made of recorded runs: the paper variant at 1 and 2 us (LIGGGHTS from the
/// packing and from its perturbed copy), a blown-up run at 4 us (a clean exit whose thermo
/// output shows spheres leaving the box), a skipped 8 us, the twin at 2 us and a rolling-off
/// variant at 2 us (the other twin's records).
fn recorded_study(out: &Path) -> PathBuf {
    let runs = out.join("runs");
    let fx = fixture().join("runs");
    copy_dir(&fx.join("fill"), &runs.join("fill"));
    let point = |variant: &str, dt: &str| runs.join("liggghts").join(variant).join(format!("dt_{dt}us"));
    for (variant, dt, from, cpu) in [
        ("paper", "1", "liggghts", 10.0),
        ("paper", "2", "liggghts@7", 5.0),
        ("twin", "2", "liggghts-twin1", 5.0),
        ("rolling-off", "2", "liggghts-twin2", 4.0),
    ] {
        copy_dir(&fx.join(from), &point(variant, dt));
        std::fs::write(point(variant, dt).join("stages.csv"), stages_csv(cpu, &ALL_STAGES)).unwrap();
    }
    let blown = point("paper", "4");
    copy_dir(&fx.join("liggghts-twin1").join("consolidate"), &blown.join("consolidate"));
    std::fs::write(
        blown.join("consolidate").join("log.consolidate"),
        "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\n\
         Step Atoms KinEng f_platen[3] f_platen[9]\n\
         2500 400 1e-9 0.1 0.015\n\
         3000 400 1e-9 0.2 0.0149\n\
         Loop time of 1.0 on 1 procs for 500 steps with 400 atoms\n\
         run 500 pre no post no\n\
         Step Atoms KinEng f_platen[3] f_platen[9]\n\
         3000 400 1e-9 0.2 0.0149\n\
         3500 363 4.2 0.0 0.0148\n\
         4000 12 0.3 0.0 0.0147\n",
    )
    .unwrap();
    std::fs::write(blown.join("stages.csv"), stages_csv(1.0, &ALL_STAGES[..1])).unwrap();
    std::fs::create_dir_all(point("paper", "8")).unwrap();
    std::fs::write(point("paper", "8").join("skipped.txt"), "not run: the step 4 us of this sweep was unstable\n").unwrap();
    runs
}

fn config(out: &Path) -> StudyConfig {
    StudyConfig {
        repo: eepa_validate::compiled_repo(),
        decks: None,
        scale: "ci".into(),
        model: Model::Eepa,
        engines: vec![EngineKind::Liggghts],
        dts: vec![8e-6, 1e-6, 2e-6, 4e-6],
        vary: vec![Knob::Rolling],
        skins: vec![],
        wall_moduli: vec![],
        base_vars: Vec::new(),
        rolling: vec!["off".into()],
        vary_dts: vec![2e-6],
        fill_dts: vec![],
        twin: true,
        out: out.to_path_buf(),
        cores: 1,
        window: 10,
        timeout_s: 600.0,
        tolerance: 0.01,
        analyse_only: true,
        resume: false,
        invocation: "test".into(),
    }
}

#[test]
fn variants_steps_and_deck_variables() {
    let c = config(Path::new("/nonexistent"));
    let v = c.variants(2e-6).unwrap();
    let names: Vec<&str> = v.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["paper", "twin", "rolling-off"]);
    assert_eq!(v[0].dts, vec![1e-6, 2e-6, 4e-6, 8e-6], "sorted ascending");
    assert_eq!((v[1].dts.clone(), v[1].packing_seed), (vec![2e-6], Some(study::TWIN_SEED)));
    assert_eq!(v[2].vars, vec![("rolling".to_string(), "off".to_string())]);
    // cdt and epsd2 take twice EDEM's coefficient (lever arm R* = R/2)
    assert!(Knob::Rolling.vars("cdt").unwrap().contains(&("murpp".into(), "1.7".into())));
    assert!(Knob::Rolling.vars("hertz").unwrap_err().to_string().contains("expected edem"));
    assert!(Knob::Skin.vars("-1e-4").unwrap_err().to_string().contains("must be positive"));
    assert!(Knob::WallStiffness.vars("stiff").is_err());

    assert_eq!(study::parse_dts_us("0.25, 8").unwrap(), vec![0.25e-6, 8e-6]);
    assert!(study::parse_dts_us("0").unwrap_err().contains("positive"));
    assert!(study::parse_dts_us("fast").is_err());
    assert_eq!(study::dt_us(2.5e-7), "0.25");

    // chunk and recevery follow 1/dt; chunk stays a multiple of 10 for in.unconfined's average
    let scale = Scale::read(&eepa_validate::compiled_repo().join("inputs").join("consolidation"), "ci").unwrap();
    let vars = |dt: f64| -> Vec<String> { study::time_vars(&scale, dt).unwrap().into_iter().map(|(_, v)| v).collect() };
    assert_eq!(vars(2e-6), ["2e-6", "500", "250"]);
    assert_eq!(vars(0.25e-6), ["2.5e-7", "4000", "2000"]);
    assert_eq!(vars(8e-6), ["8e-6", "130", "63"]);
}

#[test]
fn thermo_rows_and_error_lines_are_read_from_logs() {
    let log = "Step Atoms KinEng\n0 400 1.0\n10 399 2.0\nLoop time of 1 on 1 procs\n\
               print \"Step Atoms\"\n5 6\nStep Atoms KinEng c_x\n20 398 1 2\n";
    // the echoed print is a header with one known column and no rows after it
    assert_eq!(eepa_validate::records::thermo_atoms(log), vec![(0.0, 400.0), (10.0, 399.0), (20.0, 398.0)]);
    assert_eq!(study::first_loss(log, 400), Some((10.0, 399.0)));
    assert_eq!(study::first_loss(log, 398), None);
    assert_eq!(
        study::first_error_line("a\nERROR: Lost atoms: original 400 current 2 (../thermo.cpp:423)\nb\n").unwrap(),
        "ERROR: Lost atoms: original 400 current 2 (../thermo.cpp:423)"
    );
    assert_eq!(study::first_error_line("all good\n"), None);
}

#[test]
fn recorded_points_are_judged_and_compared_with_the_finest_step() {
    let out = tempfile::tempdir().unwrap();
    let runs = recorded_study(out.path());
    let c = config(out.path());
    let variants = c.variants(2e-6).unwrap();
    let points = collect(&runs, &[EngineKind::Liggghts], &variants, 400, 10);
    let at = |variant: &str, dt: f64| {
        points
            .iter()
            .position(|p| p.variant == variant && (p.dt_s - dt).abs() < 1e-15)
            .unwrap()
    };

    // statuses
    assert_eq!(points.len(), 6);
    assert_eq!(points[at("paper", 1e-6)].status, Status::Stable);
    assert_eq!(points[at("paper", 2e-6)].status, Status::Stable);
    match &points[at("paper", 4e-6)].status {
        Status::Unstable { stage, how } => {
            assert_eq!(stage, "consolidate");
            // step 3500 at dt 4 us is t = 0.014 s; 400 - 12 = 388 lost by the end
            assert!(how.starts_with("spheres left the box from step 3500 (t = 0.0140 s)"), "{how}");
            assert!(how.ends_with("388 of 400 lost by the end"), "{how}");
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(&points[at("paper", 8e-6)].status, Status::Skipped { why } if why.contains("4 us")));
    assert!(points[at("paper", 4e-6)].errors.is_none(), "an unstable run has no errors");
    assert_eq!(points[at("paper", 1e-6)].cpu_s(), 50.0);

    // errors: against the finest stable step, exactly compare.rs' relative differences
    let r = reference_index(&points, EngineKind::Liggghts).unwrap();
    assert_eq!(points[r].dt_s, 1e-6);
    let fx = fixture().join("runs");
    let reference = analyse("r", &PipelineDirs::nested(&fx.join("liggghts")), 10).unwrap();
    let perturbed = analyse("p", &PipelineDirs::nested(&fx.join("liggghts@7")), 10).unwrap();
    let e = points[at("paper", 2e-6)].errors.clone().unwrap();
    let mut largest: f64 = 0.0;
    let mut any_missing = false;
    for (k, level) in [20, 40, 60, 80].into_iter().enumerate() {
        let (a, b) = (reference.level(level).unwrap().sigma_c_pa(), perturbed.level(level).unwrap().sigma_c_pa());
        match (a, b) {
            (Some(a), Some(b)) => {
                let d = (b - a) / a;
                assert!((e.sigma_c[k].unwrap() - d).abs() < 1e-12, "{level} kPa");
                largest = largest.max(d.abs());
            }
            (Some(_), None) => {
                assert_eq!(e.sigma_c[k], None);
                assert!(e.missing.contains(&format!("sigma_c at {level} kPa")), "{:?}", e.missing);
                any_missing = true;
            }
            _ => assert_eq!(e.sigma_c[k], None),
        }
    }
    assert_eq!(e.sigma_c_max, Some(largest));
    let d80 = (perturbed.level(80).unwrap().bulk_density_kgm3.unwrap()
        - reference.level(80).unwrap().bulk_density_kgm3.unwrap())
        / reference.level(80).unwrap().bulk_density_kgm3.unwrap();
    assert!(e.bulk_density.unwrap() >= d80.abs() / 5f64.sqrt() - 1e-15, "the RMS over five densities holds the 80 kPa one");
    assert!(e.confined_curve.unwrap() > 0.0 && e.unconfined_curves.unwrap() > 0.0);
    assert_eq!(e.sigma_c_within(1.0), !any_missing);
    let own = points[r].errors.clone().unwrap();
    assert_eq!((own.sigma_c_max, own.confined_curve), (Some(0.0), Some(0.0)));

    // the floor is the twin against the paper variant at its step (2 us), not the reference
    let (dt, floor) = noise_floor(&points, EngineKind::Liggghts).unwrap();
    assert_eq!(dt, 2e-6);
    let twin = analyse("t", &PipelineDirs::nested(&fx.join("liggghts-twin1")), 10).unwrap();
    assert_eq!(floor, Errors::between(&perturbed, &twin));

    // measured limits
    let limits = stability_limits(&points);
    assert_eq!(limits.len(), 2, "the twin has no limit of its own");
    assert_eq!(limits[0].largest_stable_dt_s, Some(2e-6));
    assert_eq!(limits[0].first_unstable.as_ref().map(|u| (u.0, u.1.as_str())), Some((4e-6, "consolidate")));
    assert_eq!((limits[1].variant.as_str(), limits[1].largest_stable_dt_s, limits[1].first_unstable.clone()), ("rolling-off", Some(2e-6), None));

    // recommendation: the cheapest point within the tolerance, against the paper set-up (1 us)
    let tight = recommend(&points, EngineKind::Liggghts, 1e-9);
    assert_eq!(tight.largest_paper_dt_s, Some(1e-6), "only the reference itself is within 1e-9");
    assert_eq!(tight.cheapest, Some(r));
    assert_eq!(tight.speedup, Some(1.0));
    let loose = recommend(&points, EngineKind::Liggghts, 10.0);
    let within: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].stable() && points[i].variant != "twin" && points[i].errors.as_ref().unwrap().sigma_c_within(10.0))
        .collect();
    let cheapest = *within.iter().min_by(|a, b| points[**a].cpu_s().total_cmp(&points[**b].cpu_s())).unwrap();
    assert_eq!(loose.cheapest, Some(cheapest));
    assert_eq!(loose.paper_cpu_s, Some(50.0));
    assert_eq!(loose.speedup, Some(50.0 / points[cheapest].cpu_s()));

    // the CSV rows carry the same numbers and read back unchanged
    let rows = study::rows(&points);
    let path = out.path().join("rows.csv");
    let mut w = csv::Writer::from_path(&path).unwrap();
    for row in &rows {
        w.serialize(row).unwrap();
    }
    w.flush().unwrap();
    let back: Vec<StudyRow> = csv::Reader::from_path(&path).unwrap().deserialize().map(|r| r.unwrap()).collect();
    assert_eq!(back, rows);
    let row = &rows[at("paper", 2e-6)];
    assert_eq!((row.dt_us, row.status.as_str(), row.cpu_s, row.err_sigma_c_max), (2.0, "stable", 25.0, e.sigma_c_max));
}

#[test]
fn study_command_reports_recorded_points() {
    let out = tempfile::tempdir().unwrap();
    recorded_study(out.path());
    let run = Command::new(env!("CARGO_BIN_EXE_eepa-validate"))
        .args(["study", "--scale", "ci", "--engines", "liggghts", "--dt", "1,2,4,8", "--vary", "rolling", "--rolling", "off", "--vary-dt", "2", "--analyse-only", "--out"])
        .arg(out.path())
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let md = std::fs::read_to_string(out.path().join("study.md")).unwrap();
    assert!(md.contains("| paper | 4 | unstable: consolidate: spheres left the box from step 3500"), "{md}");
    assert!(md.contains("| liggghts | paper | 2 | 4 | consolidate |"), "{md}");
    assert!(md.contains("Noise floor (the paper variant at dt 2 us"), "{md}");
    let csv = std::fs::read_to_string(out.path().join("study.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6);
    for plot in ["error_vs_cost", "sigma_c_vs_dt"] {
        let path = out.path().join("plots").join(format!("{plot}.png"));
        assert!(std::fs::metadata(&path).map(|m| m.len() > 10_000).unwrap_or(false), "{}", path.display());
    }
    // a knob without a hook in the decks is refused, not silently ignored
    let decks = out.path().join("decks");
    copy_dir(&eepa_validate::compiled_repo().join("inputs").join("consolidation"), &decks);
    let setup = std::fs::read_to_string(decks.join("setup.in")).unwrap();
    std::fs::write(decks.join("setup.in"), setup.replace("${skin}", "0.0002")).unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_eepa-validate"))
        .args(["study", "--engines", "liggghts", "--vary", "skin", "--analyse-only", "--decks"])
        .arg(&decks)
        .arg("--out")
        .arg(out.path())
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("never use ${skin}"), "{}", String::from_utf8_lossy(&run.stderr));
}

/// One real point: the fill and the CI-scale test at dt 4 us in the mini-solver (about 20 s of
/// CPU). The point is its own reference, so every error is exactly zero; the step reaches the
/// decks through -var with the schedule scaled to it.
#[test]
fn study_smoke_run_of_the_mini_solver_at_one_step() {
    // The mini-solver is the one built into the eepa-validate under test.
    let out = tempfile::tempdir().unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_eepa-validate"))
        .env_remove("EEPA_DEM")
        .args(["study", "--scale", "ci", "--engines", "dem", "--dt", "4", "--no-twin", "--fill-dt", "", "--out"])
        .arg(out.path())
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let rows: Vec<StudyRow> = csv::Reader::from_path(out.path().join("study.csv"))
        .unwrap()
        .deserialize()
        .map(|r| r.unwrap())
        .collect();
    assert_eq!(rows.len(), 1);
    let row = &rows[0];
    assert_eq!((row.engine.as_str(), row.variant.as_str(), row.dt_us), ("dem", "paper", 4.0));
    assert_eq!(row.status, "stable", "{}", row.failure);
    assert!(row.cpu_s > 0.0 && row.wall_s > 0.0);
    assert!(row.sigma_c_80_pa.unwrap() > 0.0);
    assert_eq!((row.err_sigma_c_max, row.err_confined_curve), (Some(0.0), Some(0.0)));
    let stages = std::fs::read_to_string(out.path().join("runs/dem/paper/dt_4us/stages.csv")).unwrap();
    assert_eq!(stages.lines().count(), 1 + 5, "{stages}");
    assert!(stages.contains("-var dt 4e-6 -var chunk 250 -var recevery 125"), "{stages}");
    assert!(stages.contains("eepa-validate eepa-dem -in in.consolidate"), "{stages}");
}
