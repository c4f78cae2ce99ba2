//! summary.md: the results against the paper, the noise floor and the cross-engine
//! differences, the decks' own numbers, the definitions, the runs and the engines; one
//! function per section or table.

use std::fmt::Write as _;

use crate::analysis::Analysis;
use crate::compare::{ratio, Family};
use crate::curves::{self, LEVELS_KPA};
use crate::pipeline::{NoiseMethod, Outcome, Role, PERTURBATION_M};

fn percent(x: Option<f64>) -> String {
    x.map(|v| format!("{:+.1} %", 100.0 * v))
        .unwrap_or_else(|| "–".into())
}

fn fixed(x: Option<f64>, digits: usize) -> String {
    x.map(|v| format!("{v:.digits$}"))
        .unwrap_or_else(|| "–".into())
}

fn units(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_infinite() => "∞".into(),
        Some(v) => format!("{v:.2}"),
        None => "–".into(),
    }
}

fn rel(value: Option<f64>, reference: f64) -> Option<f64> {
    value.map(|v| (v - reference) / reference)
}

fn goal_mark(d: Option<f64>, tolerance: f64) -> &'static str {
    match d {
        Some(d) if d.abs() <= tolerance => " ✓",
        Some(_) => " ✗",
        None => "",
    }
}

/// Engines and non-twin pipelines in report order.
fn engines_shown(outcome: &Outcome) -> Vec<&Analysis> {
    outcome
        .pipelines
        .iter()
        .zip(&outcome.analyses)
        .filter(|(p, _)| !matches!(p.role, Role::Twin { .. }))
        .map(|(_, a)| a)
        .collect()
}

/// The markdown summary: one section after the other.
pub fn summary_markdown(outcome: &Outcome) -> String {
    let shown = engines_shown(outcome);
    let mut md = String::new();
    heading(&mut md, outcome);
    sigma_c_table(&mut md, outcome, &shown);
    density_table(&mut md, outcome, &shown);
    fill_notes(&mut md, outcome);
    let _ = writeln!(md, "\n✓/✗: within the issue's goal of 2 % of the paper's DEM.\n");
    let _ = writeln!(md, "## Noise floor and cross-engine difference\n");
    let _ = writeln!(
        md,
        "Relative differences to the reference: scalars (x − x_ref)/x_ref; curves RMS(curve − curve_ref)/max(curve_ref). \
         The floor of a family is the RMS of the twins' differences over the family's quantities; \
         a family passes when the RMS of the cross-engine differences over it is at most K = {} floors.\n",
        outcome.config.k
    );
    differences_table(&mut md, outcome);
    verdicts_table(&mut md, outcome);
    left_out_notes(&mut md, outcome);
    deck_numbers_table(&mut md, outcome);
    definitions(&mut md, outcome);
    runs_table(&mut md, outcome);
    commands(&mut md, outcome);
    engines_list(&mut md, outcome);
    paper_sources(&mut md, outcome);
    problems(&mut md, outcome);
    let _ = writeln!(
        md,
        "\n## Files\n\n- `curves/<pipeline>/confined.csv`, `confined_smoothed.csv`, `unconfined_L.csv`, `unconfined_L_smoothed.csv`; `curves/flow_function.csv`, `curves/bulk_density_levels.csv`\n\
         - `plots/confined_stress_strain.png`, `bulk_density_stress.png`, `unconfined_stress_strain.png`, `flow_function.png`\n\
         - `quantities.csv` (every difference), `runs.csv` (every run), `runs/` (the engines' own outputs and logs)"
    );
    md
}

/// The verdict of the comparison, in words.
fn verdict(outcome: &Outcome) -> String {
    let k = outcome.config.k;
    if outcome.others().is_empty() {
        "no second engine: nothing to compare (noise floor only)".to_string()
    } else if outcome.pass {
        format!("**PASS**: every quantity family's cross-engine difference is within K = {k} noise floors")
    } else {
        let failed: Vec<String> = outcome
            .verdicts
            .iter()
            .filter(|v| !v.pass)
            .map(|v| v.family.to_string())
            .collect();
        format!("**FAIL** (K = {k}): {}", failed.join(", "))
    }
}

/// What the noise floor is measured from.
fn noise_source(outcome: &Outcome) -> String {
    let twins = outcome.twins();
    match outcome.config.noise {
        NoiseMethod::Perturb => format!(
            "{} twin{} started from the shared packing with every sphere moved by {:.0e} m",
            twins.len(),
            if twins.len() == 1 { "" } else { "s" },
            PERTURBATION_M
        ),
        NoiseMethod::Np2 => {
            "the same engine under another MPI domain decomposition (-np 1 against -np 2)".into()
        }
    }
}

/// Title, verdict, what is compared with what, and the decks.
fn heading(md: &mut String, outcome: &Outcome) {
    let c = &outcome.config;
    let others = outcome.others();
    let _ = writeln!(
        md,
        "# Uniaxial consolidation test: {} scale, model `{}`\n",
        c.scale,
        c.model.name()
    );
    let _ = writeln!(md, "Verdict: {}.\n", verdict(outcome));
    let _ = writeln!(
        md,
        "Reference engine `{}`; compared: {}; noise floor: {}.\n",
        outcome.reference().label,
        if others.is_empty() {
            "none".into()
        } else {
            others
                .iter()
                .map(|a| format!("`{}`", a.label))
                .collect::<Vec<_>>()
                .join(", ")
        },
        noise_source(outcome)
    );
    let _ = writeln!(
        md,
        "Decks: `{}` (scale-{}.in).\n",
        c.decks().display(),
        c.scale
    );
}

/// The header of a table of each engine's value against the paper's: `| FIRST | engines |
/// paper DEM | paper experiment | each engine vs paper DEM |`, and its rule.
fn paper_table_header(first: &str, shown: &[&Analysis]) -> String {
    let mut header = format!("| {first} | ");
    for a in shown {
        let _ = write!(header, "{} | ", a.label);
    }
    header.push_str("paper DEM | paper experiment (± CoV) |");
    for a in shown {
        let _ = write!(header, " {} vs paper DEM |", a.label);
    }
    format!("{header}\n|{}", "---|".repeat(3 + 2 * shown.len()))
}

/// sigma_c of each engine at each level, against the paper's DEM and experiment.
fn sigma_c_table(md: &mut String, outcome: &Outcome, shown: &[&Analysis]) {
    let _ = writeln!(md, "## Unconfined yield strength σc (kPa)\n");
    let _ = writeln!(md, "{}", paper_table_header("consolidation", shown));
    for (i, &level) in LEVELS_KPA.iter().enumerate() {
        let mut row = format!("| {level} kPa | ");
        let values: Vec<Option<f64>> = shown
            .iter()
            .map(|a| {
                a.level(level)
                    .and_then(|l| l.sigma_c_pa())
                    .map(|s| s / 1000.0)
            })
            .collect();
        for v in &values {
            let _ = write!(row, "{} | ", fixed(*v, 2));
        }
        match &outcome.paper {
            Some(p) => {
                let _ = write!(
                    row,
                    "{:.2} | {:.2} ± {:.2} |",
                    p.dem_sigma_c_kpa[i],
                    p.test_sigma_c_kpa[i],
                    p.test_sigma_c_kpa[i] * p.test_sigma_c_cov[i]
                );
                for v in &values {
                    let d = rel(*v, p.dem_sigma_c_kpa[i]);
                    let _ = write!(row, " {}{} |", percent(d), goal_mark(d, 0.10));
                }
            }
            None => {
                row.push_str("– | – |");
                row.push_str(&" – |".repeat(shown.len()));
            }
        }
        let _ = writeln!(md, "{row}");
    }
    let _ = writeln!(
        md,
        "\n✓/✗: within the issue's goal of 10 % of the paper's DEM.\n"
    );
}

/// One row of the density table: the state, each engine's value, the paper's DEM value and
/// its experimental mean and CoV.
type DensityLine = (String, Vec<Option<f64>>, Option<(f64, Option<(f64, f64)>)>);

/// The density table's rows: the initial state, then each level.
fn density_lines(outcome: &Outcome, shown: &[&Analysis]) -> Vec<DensityLine> {
    let mut rows: Vec<DensityLine> = Vec::new();
    rows.push((
        "initial (at 3 kPa)".into(),
        shown.iter().map(|a| a.initial_density_kgm3).collect(),
        outcome
            .paper
            .as_ref()
            .and_then(|p| p.dem_initial_density_kgm3)
            .map(|d| (d, None)),
    ));
    for (i, &level) in LEVELS_KPA.iter().enumerate() {
        rows.push((
            format!("{level} kPa"),
            shown
                .iter()
                .map(|a| a.level(level).and_then(|l| l.bulk_density_kgm3))
                .collect(),
            outcome.paper.as_ref().map(|p| {
                (
                    p.dem_density_kgm3[i],
                    Some((p.test_density_kgm3[i], p.test_density_cov[i])),
                )
            }),
        ));
    }
    rows
}

/// Bulk density of each engine, initial and at each level, against the paper's.
fn density_table(md: &mut String, outcome: &Outcome, shown: &[&Analysis]) {
    let _ = writeln!(md, "## Bulk density (kg/m³)\n");
    let _ = writeln!(md, "{}", paper_table_header("state", shown));
    for (state, values, paper) in density_lines(outcome, shown) {
        let mut row = format!("| {state} | ");
        for v in &values {
            let _ = write!(row, "{} | ", fixed(*v, 0));
        }
        match paper {
            Some((dem, test)) => {
                let test = test
                    .map(|(m, cov)| format!("{m:.0} ± {:.0}", m * cov))
                    .unwrap_or_else(|| "–".into());
                let _ = write!(row, "{dem:.0} | {test} |");
                for v in &values {
                    let d = rel(*v, dem);
                    let _ = write!(row, " {}{} |", percent(d), goal_mark(d, 0.02));
                }
            }
            None => {
                row.push_str("– | – |");
                row.push_str(&" – |".repeat(values.len()));
            }
        }
        let _ = writeln!(md, "{row}");
    }
}

/// The as-filled density of the shared packing and how its settling ended.
fn fill_notes(md: &mut String, outcome: &Outcome) {
    if let Some(d) = outcome.fill.packing_density_kgm3 {
        let _ = writeln!(
            md,
            "\nAs filled, from the packing itself (shared by every engine): {d:.0} kg/m³ \
             ({} spheres, total mass / (π R² · top of the highest sphere = {:.3} mm)).",
            outcome.fill.spheres,
            outcome.fill.top_m.unwrap_or(f64::NAN) * 1000.0
        );
    }
    if let Some(end) = &outcome.fill.end {
        let _ = writeln!(
            md,
            "The fill's settling ended {} at t = {} s with kinetic energy {:.3e} J.",
            if end.by_time_cap {
                "by the time cap"
            } else {
                "below the kinetic-energy limit"
            },
            end.time_s,
            end.kinetic_energy_j
        );
    }
}

/// Every quantity: the twins' differences and each engine's, also in floor units.
fn differences_table(md: &mut String, outcome: &Outcome) {
    let others = outcome.others();
    let mut head = String::from("| quantity | twin − base |");
    for o in &others {
        let _ = write!(
            head,
            " {} − {} | in floor units |",
            o.label,
            outcome.reference().label
        );
    }
    let _ = writeln!(md, "{head}");
    let _ = writeln!(md, "|---|---|{}", "---|---|".repeat(others.len()));
    for d in &outcome.diffs {
        let floor = outcome
            .verdicts
            .iter()
            .find(|v| v.family == d.family)
            .and_then(|v| v.floor);
        // Curve differences are RMS values: no sign.
        let show = |x: Option<f64>| match d.family {
            Family::ConfinedCurve | Family::UnconfinedCurves => {
                percent(x).trim_start_matches('+').to_string()
            }
            _ => percent(x),
        };
        let twins: Vec<String> = d.twins.iter().map(|t| show(Some(*t))).collect();
        let mut row = format!(
            "| {} | {} |",
            d.name,
            if twins.is_empty() {
                "–".into()
            } else {
                twins.join(", ")
            }
        );
        for x in &d.cross {
            let _ = write!(
                row,
                " {} | {} |",
                show(*x),
                units(x.and_then(|x| Some(ratio(x, floor?))))
            );
        }
        let _ = writeln!(md, "{row}");
    }
    let _ = writeln!(md);
}

/// Every family: its floor, each engine's RMS difference and ratio, and whether it passes.
fn verdicts_table(md: &mut String, outcome: &Outcome) {
    let others = outcome.others();
    let mut head = String::from("| family | noise floor (samples) |");
    for o in &others {
        let _ = write!(head, " {} RMS difference | ratio |", o.label);
    }
    head.push_str(" pass |");
    let _ = writeln!(md, "{head}");
    let _ = writeln!(md, "|---|---|{}---|", "---|---|".repeat(others.len()));
    for v in &outcome.verdicts {
        let mut row = format!(
            "| {} | {} ({}) |",
            v.family,
            percent(v.floor).trim_start_matches('+'),
            v.samples
        );
        for (x, r) in v.cross_rms.iter().zip(&v.ratio) {
            let _ = write!(
                row,
                " {} | {} |",
                percent(*x).trim_start_matches('+'),
                units(*r)
            );
        }
        let _ = write!(
            row,
            " {} |",
            if others.is_empty() {
                "–"
            } else if v.pass {
                "yes"
            } else {
                "**no**"
            }
        );
        let _ = writeln!(md, "{row}");
    }
}

/// The values the comparison left out, and why.
fn left_out_notes(md: &mut String, outcome: &Outcome) {
    let mut notes: Vec<&String> = outcome.diffs.iter().flat_map(|d| &d.notes).collect();
    notes.sort();
    notes.dedup();
    if !notes.is_empty() {
        let _ = writeln!(md, "\nValues left out:\n");
        for n in notes {
            let _ = writeln!(md, "- {n}");
        }
    }
}

/// What the decks printed themselves beside what the harness computed (a cross-check).
fn deck_numbers_table(md: &mut String, outcome: &Outcome) {
    let _ = writeln!(md, "\n## The decks' own numbers (cross-check)\n");
    let _ = writeln!(md, "| pipeline | level | deck: level reached, density kg/m³ | deck: chunk-mean peak kPa | harness σc kPa |");
    let _ = writeln!(md, "|---|---|---|---|---|");
    for a in &outcome.analyses {
        for l in &a.levels {
            let reached = a
                .levels_reached
                .iter()
                .find(|r| r.level_kpa == l.level_kpa)
                .map(|r| r.bulk_density_kgm3);
            let _ = writeln!(
                md,
                "| {} | {} kPa | {} | {} | {} |",
                a.label,
                l.level_kpa,
                fixed(reached, 0),
                fixed(l.deck_peak.map(|p| p.peak_stress_pa / 1000.0), 2),
                fixed(l.sigma_c_pa().map(|s| s / 1000.0), 2)
            );
        }
    }
}

/// How strains, densities, sigma_c and curve differences are defined.
fn definitions(md: &mut String, outcome: &Outcome) {
    let window = outcome.config.window;
    let _ = writeln!(md, "\n## Definitions\n");
    let _ = writeln!(
        md,
        "- Confined strain ε = (H0 − h)/H0, H0 the platen height where the stress first exceeds {} kPa (interpolated); h the platen height (the sample height: the base is z = 0). The confined curve ends where the platen first moves up.\n\
         - Bulk density at a level: the recorded density (mass / (π R² h)) interpolated at the first crossing of that stress; initial density at the first crossing of {} kPa.\n\
         - Unconfined strain ε = (h_start − h)/h_start, h_start the platen height where it turns from lifting (unloading) to pressing.\n\
         - σc: the maximum of the compression stress smoothed by a centred moving average of {} recorded points; the deck stops a compression once the sample has failed (its chunk-mean stress 20 % below its maximum, 2 % strain past it); a run that stopped within {} smoothed points of its maximum recorded no failure, and one whose maximum is below {} % of the consolidation stress never loaded the sample: their σc is left out.\n\
         - Curves are compared after the same smoothing, interpolated on {} strain points from 0 to the smaller of the two curves' last strains.",
        curves::ONSET_STRESS_PA / 1000.0,
        curves::INITIAL_DENSITY_STRESS_PA / 1000.0,
        window,
        window,
        curves::MIN_STRENGTH_FRACTION * 100.0,
        curves::GRID_POINTS
    );
}

/// Every run: stage, ranks, wall time, exit; and their sum.
fn runs_table(md: &mut String, outcome: &Outcome) {
    let _ = writeln!(md, "\n## Runs and wall times\n");
    let _ = writeln!(md, "| pipeline | stage | np | wall time, s | exit | |");
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for r in &outcome.runs {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            r.pipeline,
            r.stage,
            r.np,
            if r.wall_s.is_finite() {
                format!("{:.1}", r.wall_s)
            } else {
                "–".into()
            },
            r.exit,
            if r.reused { "reused" } else { "" }
        );
    }
    // Runs reused without a record of their wall time count as nothing.
    let total: f64 = outcome
        .runs
        .iter()
        .map(|r| r.wall_s)
        .filter(|w| w.is_finite())
        .fold(0.0, |sum, w| sum + w);
    let _ = writeln!(
        md,
        "\nSum of the runs' wall times: {total:.0} s (up to {} run at once).",
        outcome.config.cores
    );
}

/// The harness's command line and every engine command it ran.
fn commands(md: &mut String, outcome: &Outcome) {
    let _ = writeln!(md, "\n## Commands\n\n```sh\n{}\n", outcome.config.invocation);
    for r in &outcome.runs {
        let _ = writeln!(md, "{}", r.command);
    }
    let _ = writeln!(md, "```\n");
}

/// Each pipeline's engine: what it is, its program, its ranks and the versions its logs name.
fn engines_list(md: &mut String, outcome: &Outcome) {
    let _ = writeln!(md, "## Engines\n");
    for p in &outcome.pipelines {
        let a = outcome.analyses.iter().find(|a| a.label == p.label);
        let banners = a.map(|a| a.banners.join("; ")).unwrap_or_default();
        let _ = writeln!(
            md,
            "- `{}`: {} — `{}`; np {}; {}",
            p.label,
            p.engine.description,
            p.engine.program_line(),
            p.np,
            if banners.is_empty() {
                "no version banner in its logs".into()
            } else {
                banners
            }
        );
    }
    if !outcome.fill.banners.is_empty() {
        let _ = writeln!(md, "- fill: {}", outcome.fill.banners.join("; "));
    }
}

/// Where the paper's numbers were read from, or why they could not be.
fn paper_sources(md: &mut String, outcome: &Outcome) {
    match (&outcome.paper, &outcome.paper_error) {
        (Some(p), _) => {
            let _ = writeln!(
                md,
                "\nThe paper's numbers: {}.",
                p.sources
                    .iter()
                    .map(|s| format!("`{}`", s.display()))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        (None, Some(e)) => {
            let _ = writeln!(md, "\nThe paper's numbers could not be read: {e}");
        }
        _ => {}
    }
}

/// What went wrong in the harness run, if anything.
fn problems(md: &mut String, outcome: &Outcome) {
    if !outcome.problems.is_empty() {
        let _ = writeln!(md, "\n## Problems\n");
        for p in &outcome.problems {
            let _ = writeln!(md, "- {p}");
        }
    }
}
