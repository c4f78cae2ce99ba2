//! The CI-scale consolidation test run for real: one fill, then consolidation and four
//! unconfined compressions in two engines and in two noise-floor twins (the reference engine
//! from packings moved by 1e-12 m), compared in units of the floor (K = 3). A few minutes on two
//! cores.
//!
//! STATE: both engines run the decks, so `TWO_ENGINES` is true and the test is LIGGGHTS +
//! eepa (the shim) against eepa-dem. (With it false the test runs LIGGGHTS + eepa against
//! LIGGGHTS + eepa again from a perturbed packing, `liggghts@7`, a stand-in second engine.)
//!
//! A missing engine fails the test (it is not skipped), naming the command that installs or
//! builds it.

use std::process::Command;

use eepa_validate::engines::{Engine, EngineKind, Model};

const TWO_ENGINES: bool = true;

#[test]
fn ci_consolidation_cross_engine() {
    cross_engine(&[]);
}

/// The same with the implicit rolling friction (`rolling_friction edem/implicit`, through
/// every stage): LIGGGHTS + eepa with the plugin's per-sphere pass against eepa-dem.
#[test]
fn ci_consolidation_cross_engine_with_implicit_rolling_friction() {
    cross_engine(&["--set", "rolling=edem/implicit"]);
}

fn cross_engine(extra: &[&str]) {
    let repo = eepa_validate::compiled_repo();
    let (model, engines, kinds) = if TWO_ENGINES {
        (
            Model::Eepa,
            "liggghts,dem",
            vec![EngineKind::Liggghts, EngineKind::Dem],
        )
    } else {
        (
            Model::Eepa,
            "liggghts,liggghts@7",
            vec![EngineKind::Liggghts],
        )
    };
    // The mini-solver is built into the eepa-validate under test; only LIGGGHTS can be missing.
    for kind in kinds.into_iter().filter(|&k| k != EngineKind::Dem) {
        if let Err(missing) = Engine::locate(kind, model, &repo) {
            panic!("{missing}");
        }
    }
    let out = tempfile::tempdir().unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_eepa-validate"))
        .args([
            "consolidation",
            "--scale",
            "ci",
            "--model",
            model.name(),
            "--engines",
            engines,
            "--twins",
            "2",
        ])
        .args(extra)
        .arg("--out")
        .arg(out.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    let summary = std::fs::read_to_string(out.path().join("summary.md")).unwrap_or_default();
    assert!(
        run.status.success(),
        "the engines differ by more than K noise floors, or a run failed (exit {:?}):\n{stderr}\n{summary}",
        run.status.code()
    );
    assert!(summary.contains("Verdict: **PASS**"), "{summary}");
    for plot in [
        "confined_stress_strain",
        "bulk_density_stress",
        "unconfined_stress_strain",
        "flow_function",
    ] {
        let path = out.path().join("plots").join(format!("{plot}.png"));
        assert!(
            std::fs::metadata(&path)
                .map(|m| m.len() > 10_000)
                .unwrap_or(false),
            "{}",
            path.display()
        );
    }
}
