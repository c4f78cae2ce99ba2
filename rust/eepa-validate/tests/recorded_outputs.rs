//! Parsing and curve extraction on the recorded LIGGGHTS outputs of
//! `validation/fixtures/ci-edinburgh-liggghts` (CI scale, LIGGGHTS' native edinburgh model).
//!
//! That folder's consolidation.txt holds the loading up to the 20 kPa level and then 68 records
//! of another run (the platen rising and pressing again as in an unconfined run): the harness
//! keeps only the loading part, which the tests below pin.

use std::path::{Path, PathBuf};

use eepa_validate::analysis::{analyse, PipelineDirs};
use eepa_validate::curves::{self, ConfinedCurve, FailureState, Series, UnconfinedCurve};
use eepa_validate::records::{self, PrintTable};

fn fixtures() -> PathBuf {
    eepa_validate::compiled_repo().join("validation/fixtures/ci-edinburgh-liggghts")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn recorded_tables_have_the_decks_columns() {
    let t = PrintTable::read(&fixtures().join("fill.txt")).unwrap();
    assert_eq!(t.columns, ["time_s", "atoms", "kinetic_energy_J"]);
    assert_eq!(t.rows.len(), 800);
    assert_eq!(t.rows[0], vec![0.0005, 40.0, 1.16123560004675e-05]);
    let c = records::read_consolidation(&fixtures().join("consolidation.txt")).unwrap();
    assert_eq!(c.len(), 300);
    assert_eq!(c[0].platen_z_m, 0.0169085256145738);
    let u = records::read_unconfined(&fixtures().join("unconfined_40.txt")).unwrap();
    assert_eq!(u.len(), 152);
    assert_eq!(u[0].stress_pa, 31467.0644364463);
    // a consolidation file is not an unconfined one
    let e = records::read_unconfined(&fixtures().join("consolidation.txt")).unwrap_err();
    assert!(
        e.to_string().contains("consolidation.txt:1: columns"),
        "{e}"
    );
}

#[test]
fn recorded_logs_give_levels_peak_platen_and_version() {
    let log = read(&fixtures().join("log.consolidate"));
    let levels = records::parse_levels_reached(&log);
    let got: Vec<(u32, f64)> = levels
        .iter()
        .map(|l| (l.level_kpa, l.bulk_density_kgm3))
        .collect();
    assert_eq!(
        got,
        [
            (20, 2207.23651496324),
            (40, 2359.15651487577),
            (60, 2478.95939338624),
            (80, 2582.28011441974)
        ]
    );
    assert_eq!(levels[1].height_m, 0.0136583656145931);
    let peak =
        records::parse_unconfined_peak(&read(&fixtures().join("log.unconfined_40"))).unwrap();
    assert_eq!(peak.peak_stress_pa, 3919.27847848522);
    assert_eq!(
        records::parse_platen_file(&fixtures().join("level_40.platen")).unwrap(),
        0.0136583656145931
    );
    assert_eq!(
        records::engine_banners(&log),
        ["LIGGGHTS LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd, git commit unknown"]
    );
}

#[test]
fn confined_curve_is_the_loading_part_with_strain_from_the_onset_height() {
    let all = records::read_consolidation(&fixtures().join("consolidation.txt")).unwrap();
    let c = ConfinedCurve::new(&all).unwrap();
    // the loading ends with the record at the 20 kPa level (t = 0.126 s); then the platen rises
    assert_eq!(c.records.len(), 232);
    assert_eq!(c.dropped_records, 68);
    assert_eq!(c.records.last().unwrap().time_s, 0.126);
    // H0 lies between the two records around the first crossing of 0.5 kPa ...
    let first = c
        .records
        .iter()
        .position(|r| r.stress_pa >= curves::ONSET_STRESS_PA)
        .unwrap();
    let (above, below) = (c.records[first - 1].platen_z_m, c.records[first].platen_z_m);
    assert!(
        c.h0_m <= above && c.h0_m >= below,
        "H0 {} not in [{below}, {above}]",
        c.h0_m
    );
    assert!((c.h0_m - 0.016556641).abs() < 1e-9, "{}", c.h0_m);
    // ... strain is (H0 - h)/H0: negative before it, positive and increasing after it
    assert!(c.strain[first - 1] <= 0.0 && c.strain[first] >= 0.0);
    assert!(c.strain.windows(2).all(|w| w[1] > w[0]));
    let last = c.records.last().unwrap();
    assert!((c.strain.last().unwrap() - (c.h0_m - last.platen_z_m) / c.h0_m).abs() < 1e-15);
    // smoothing starts at strain 0 and keeps n - window + 1 points
    let s = c.smoothed(10);
    assert_eq!(s.x.len(), c.records.len() - first - 9);
    assert!(s.x[0] >= 0.0);
}

#[test]
fn density_at_a_level_is_interpolated_at_the_first_crossing() {
    let all = records::read_consolidation(&fixtures().join("consolidation.txt")).unwrap();
    let c = ConfinedCurve::new(&all).unwrap();
    // records at t = 0.1255 s (19855.34 Pa, 2205.7135 kg/m3) and 0.126 s (20120.52 Pa, 2207.2244)
    let expected = 2205.71350404087
        + (2207.2244192951 - 2205.71350404087) * (20000.0 - 19855.3393728532)
            / (20120.51598406 - 19855.3393728532);
    let d = c.density_at_stress(20_000.0).unwrap();
    assert!((d - expected).abs() < 1e-9, "{d} vs {expected}");
    // the deck saves the level at the end of its check chunk, one step on: within 1 kg/m3
    assert!((d - 2207.23651496324).abs() < 1.0);
    // this file's loading part never reaches 40 kPa
    assert_eq!(c.density_at_stress(40_000.0), None);
    let initial = c
        .density_at_stress(curves::INITIAL_DENSITY_STRESS_PA)
        .unwrap();
    assert!((initial - 1999.62).abs() < 0.01, "{initial}");
}

#[test]
fn unconfined_start_is_where_the_platen_turns_down() {
    let records = records::read_unconfined(&fixtures().join("unconfined_40.txt")).unwrap();
    let c = UnconfinedCurve::new(40, &records, 10).unwrap();
    let highest = records
        .iter()
        .map(|r| r.platen_z_m)
        .fold(f64::MIN, f64::max);
    assert_eq!(c.h_start_m, highest);
    assert!(records[c.start + 1].platen_z_m < c.h_start_m);
    assert!(records[c.start - 1].platen_z_m < c.h_start_m);
    // the deck printed `unloaded at ... height 0.0137584056145925 m`, one step after the record
    let log = read(&fixtures().join("log.unconfined_40"));
    let unloaded: f64 = log
        .lines()
        .find(|l| l.starts_with("unconfined 40 kPa: unloaded"))
        .and_then(|l| l.split_whitespace().rev().nth(1)?.parse().ok())
        .unwrap();
    assert!(
        (c.h_start_m - unloaded).abs() < 1e-6,
        "{} vs {unloaded}",
        c.h_start_m
    );
    assert_eq!(c.strain[0], 0.0);
    assert!(c.strain.windows(2).all(|w| w[1] > w[0]));
}

#[test]
fn sigma_c_per_level_from_the_recorded_curves() {
    let a = analyse("liggghts", &PipelineDirs::flat(&fixtures()), 10).unwrap();
    let sigma_c: Vec<f64> = a.levels.iter().map(|l| l.sigma_c_pa().unwrap()).collect();
    let pinned = [2687.005, 3740.807, 6742.597, 11418.939];
    for (got, want) in sigma_c.iter().zip(pinned) {
        assert!(
            (got - want).abs() < 0.01,
            "sigma_c {sigma_c:?}, pinned {pinned:?}"
        );
    }
    // against the deck's own chunk-mean peak at 40 kPa (a mean over 500 steps at the chunk's
    // end rather than over 10 recorded points): within 5 %, at nearly the same strain
    let l40 = a.level(40).unwrap();
    let deck = l40.deck_peak.unwrap();
    assert!((sigma_c[1] / deck.peak_stress_pa - 1.0).abs() < 0.05);
    let curve = l40.unconfined.as_ref().unwrap();
    assert!((curve.strain_at_peak - deck.strain_at_peak).abs() < 0.005);
    assert_eq!(curve.failure, FailureState::Failed);
    // smoothing lowers the peak of a noisy curve: the raw maximum is above it
    let raw = UnconfinedCurve::new(40, &curve.records, 1).unwrap();
    assert!(raw.sigma_c_pa > curve.sigma_c_pa);
}

#[test]
fn rms_difference_on_a_recorded_curve() {
    let records = records::read_unconfined(&fixtures().join("unconfined_60.txt")).unwrap();
    let c = UnconfinedCurve::new(60, &records, 10).unwrap();
    assert_eq!(curves::rms_difference(&c.smoothed, &c.smoothed), Some(0.0));
    let shifted = Series {
        x: c.smoothed.x.clone(),
        y: c.smoothed.y.iter().map(|y| y + 100.0).collect(),
    };
    let r = curves::rms_difference(&c.smoothed, &shifted).unwrap();
    assert!((r - 100.0).abs() < 1e-9, "{r}");
    // only the common strain range counts: a curve cut at half its strain is compared there
    let n = c.smoothed.x.len() / 2;
    let half = Series {
        x: c.smoothed.x[..n].to_vec(),
        y: c.smoothed.y[..n].iter().map(|y| y - 50.0).collect(),
    };
    let r = curves::rms_difference(&c.smoothed, &half).unwrap();
    assert!((r - 50.0).abs() < 1e-9, "{r}");
}
