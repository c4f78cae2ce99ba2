//! The comparison and the report on a recorded harness run
//! (`validation/fixtures/ci-edinburgh-harness`, analysed without running anything).

use std::path::Path;
use std::process::Command;

use eepa_validate::compare::{ratio, Family};
use eepa_validate::curves::rms;
use eepa_validate::pipeline::{execute, Outcome};
use eepa_validate::report::{summary_markdown, write_report};

mod common;
use common::{copy_dir, fixture, fixture_config};

/// The fixture copied into a fresh output folder, analysed.
fn analysed(out: &Path) -> Outcome {
    copy_dir(&fixture(), out);
    let config = fixture_config(out);
    execute(config).unwrap()
}

#[test]
fn noise_floor_is_the_pooled_rms_of_the_twins_and_ratios_follow() {
    let dir = tempfile::tempdir().unwrap();
    let o = analysed(dir.path());
    assert_eq!(o.pipelines.len(), 4);
    assert_eq!(o.diffs.len(), 14);
    for v in &o.verdicts {
        let members: Vec<_> = o.diffs.iter().filter(|d| d.family == v.family).collect();
        let samples: Vec<f64> = members.iter().flat_map(|d| d.twins.clone()).collect();
        assert_eq!(v.samples, samples.len());
        assert!((v.floor.unwrap() - rms(&samples)).abs() < 1e-15);
        let cross: Option<Vec<f64>> = members.iter().map(|d| d.cross[0]).collect();
        match cross {
            Some(c) => {
                assert!((v.cross_rms[0].unwrap() - rms(&c)).abs() < 1e-15);
                assert_eq!(v.ratio[0], Some(ratio(rms(&c), v.floor.unwrap())));
                assert_eq!(v.pass, v.ratio[0].unwrap() <= 3.0);
            }
            None => assert!(!v.pass && v.ratio[0].is_none()),
        }
    }
    let family = |f: Family| o.verdicts.iter().find(|v| v.family == f).unwrap();
    // sigma_c at 20 kPa is missing in three runs (the deck stopped before the platen loaded
    // the sample): the family cannot pass; the others do, at these pinned ratios
    assert!(!family(Family::SigmaC).pass);
    assert_eq!(family(Family::SigmaC).samples, 6);
    let pinned = [
        (Family::BulkDensity, 0.0065, 1.80),
        (Family::ConfinedCurve, 0.0243, 1.77),
        (Family::UnconfinedCurves, 0.1850, 1.61),
    ];
    for (f, floor, r) in pinned {
        let v = family(f);
        assert!(
            (v.floor.unwrap() - floor).abs() < 5e-4,
            "{f}: floor {:?}",
            v.floor
        );
        assert!(
            (v.ratio[0].unwrap() - r).abs() < 0.01,
            "{f}: ratio {:?}",
            v.ratio
        );
        assert!(v.pass);
    }
    assert!(!o.pass);
    // the three premature stops and the density taken from the deck's log are reported
    assert_eq!(
        o.problems
            .iter()
            .filter(|p| p.contains("before the platen loaded the sample"))
            .count(),
        3
    );
    assert!(o.problems.iter().any(|p| p.starts_with(
        "liggghts-twin2: consolidation.txt ends before the first crossing of 80 kPa"
    )));
    let twin2 = o
        .analyses
        .iter()
        .find(|a| a.label == "liggghts-twin2")
        .unwrap();
    let l80 = twin2.level(80).unwrap();
    assert!(l80.density_from_log);
    assert_eq!(l80.bulk_density_kgm3, Some(2583.50526300961));
}

#[test]
fn summary_tables_show_engines_paper_floor_runs_and_versions() {
    let dir = tempfile::tempdir().unwrap();
    let o = analysed(dir.path());
    let md = summary_markdown(&o);
    assert!(md.starts_with("# Uniaxial consolidation test: ci scale, model `edinburgh`"));
    assert!(md.contains("Verdict: **FAIL** (K = 3): sigma_c."), "{md}");
    // sigma_c: harness value, the paper's DEM and experiment, % to the paper's DEM
    assert!(
        md.contains("| 40 kPa | 3.74 | 5.78 | 4.40 | 5.63 ± 0.29 | -15.0 % ✗ | +31.3 % ✗ |"),
        "{md}"
    );
    assert!(
        md.contains("| 20 kPa | 2.69 | – | 2.10 | 2.90 ± 0.27 | +28.0 % ✗ | – |"),
        "{md}"
    );
    // densities, with the initial density against the paper's 1880
    assert!(
        md.contains("| initial (at 3 kPa) | 2000 | 1991 | 1880 | – | +6.4 % ✗ | +5.9 % ✗ |"),
        "{md}"
    );
    assert!(
        md.contains("| 20 kPa | 2207 | 2205 | 2085 | 2251 ± 63 |"),
        "{md}"
    );
    assert!(
        md.contains("As filled, from the packing itself (shared by every engine): 1914 kg/m³"),
        "{md}"
    );
    // the floor table and the family verdicts
    assert!(
        md.contains("| bulk density at 40 kPa | +1.0 %, +1.1 % | +2.4 % |"),
        "{md}"
    );
    assert!(
        md.contains("| sigma_c | 58.3 % (6) | – | – | **no** |"),
        "{md}"
    );
    assert!(
        md.contains("| bulk density | 0.6 % (10) | 1.2 % | 1.80 | yes |"),
        "{md}"
    );
    // runs with wall times, the exact commands, the engine version
    assert!(md.contains("| liggghts | consolidate | 1 |"), "{md}");
    assert!(
        md.contains("-in in.unconfined -var scale ci -var model edinburgh -var out"),
        "{md}"
    );
    assert!(md.contains("LIGGGHTS LIGGGHTS-PUBLIC 3.8.0"), "{md}");
    assert!(md.contains("paper-tables.csv"), "{md}");
}

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.len() > 10_000,
        "{} is only {} bytes",
        path.display(),
        bytes.len()
    );
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    let be = |k: usize| u32::from_be_bytes(bytes[k..k + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
fn report_writes_every_curve_plot_and_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let o = analysed(dir.path());
    let files = write_report(&o).unwrap();
    let names: Vec<String> = files
        .plots
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "confined_stress_strain.png",
            "bulk_density_stress.png",
            "unconfined_stress_strain.png",
            "flow_function.png"
        ]
    );
    assert_eq!(png_size(&files.plots[0]), (1000, 700));
    assert_eq!(png_size(&files.plots[2]), (1400, 1000));
    for p in &files.plots {
        png_size(p);
    }
    // one CSV per curve: 4 pipelines x (confined + smoothed + 4 x 2 unconfined), and 2 tables
    assert_eq!(files.curves.len(), 4 * 10 + 2);
    let confined =
        std::fs::read_to_string(dir.path().join("curves/liggghts/confined.csv")).unwrap();
    assert!(confined.starts_with("time_s,platen_z_m,strain,stress_pa,bulk_density_kgm3\n"));
    let unconfined = std::fs::read_to_string(
        dir.path()
            .join("curves/liggghts@7/unconfined_40_smoothed.csv"),
    )
    .unwrap();
    assert!(unconfined.starts_with("strain,stress_pa\n"));
    let flow = std::fs::read_to_string(dir.path().join("curves/flow_function.csv")).unwrap();
    assert!(flow.contains("paper experiment,40.0,5.63,0.051"), "{flow}");
    let quantities = std::fs::read_to_string(&files.quantities).unwrap();
    assert_eq!(quantities.lines().count(), 1 + 14);
    assert!(std::fs::read_to_string(&files.summary)
        .unwrap()
        .contains("## Noise floor and cross-engine difference"));
}

#[test]
fn command_exits_1_when_the_engines_differ_beyond_the_floor() {
    let dir = tempfile::tempdir().unwrap();
    copy_dir(&fixture(), dir.path());
    let run = |k: &str| {
        Command::new(env!("CARGO_BIN_EXE_eepa-validate"))
            .args([
                "consolidation",
                "--scale",
                "ci",
                "--model",
                "edinburgh",
                "--engines",
                "liggghts,liggghts@7",
            ])
            .args(["--analyse-only", "--k", k, "--out"])
            .arg(dir.path())
            .output()
            .unwrap()
    };
    let failed = run("3");
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert_eq!(failed.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("sigma_c: floor 58.32 %, cross/floor – → FAIL"),
        "{stderr}"
    );
    assert!(dir.path().join("summary.md").is_file());
    // an unknown engine is a usage error, not a verdict
    let bad = Command::new(env!("CARGO_BIN_EXE_eepa-validate"))
        .args(["consolidation", "--engines", "lammps"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("unknown engine \"lammps\""));
}
