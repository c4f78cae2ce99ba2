//! study.md: the study's tables and conclusions in words.

use std::fmt::Write as _;

use crate::curves::LEVELS_KPA;
use crate::engines::EngineKind;
use crate::study::assess::Status;
use crate::study::conclusions::{estimates, noise_floor, recommend, stability_limits, StabilityLimit};
use crate::study::points::{reference_index, PointResult};
use crate::study::run::StudyOutcome;
use crate::study::variants::{dt_us, PAPER, TWIN};

pub fn pct(x: Option<f64>) -> String {
    x.map(|v| format!("{:.2} %", 100.0 * v)).unwrap_or_else(|| "–".into())
}

pub fn signed_pct(x: Option<f64>) -> String {
    x.map(|v| format!("{:+.2} %", 100.0 * v)).unwrap_or_else(|| "–".into())
}

pub fn secs(x: f64) -> String {
    if x >= 100.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.1}")
    }
}

fn point_name(p: &PointResult) -> String {
    format!("{} at dt {} us", p.variant, dt_us(p.dt_s))
}

/// sigma_c at the four levels, `a / b / c / d` kPa.
fn sigma_c_levels(p: &PointResult) -> String {
    LEVELS_KPA
        .iter()
        .map(|&l| p.sigma_c_pa(l).map(|x| format!("{:.2}", x / 1000.0)).unwrap_or("–".into()))
        .collect::<Vec<_>>()
        .join(" / ")
}

/// A status for a table cell (`|` would end the cell).
fn status_cell(status: &Status) -> String {
    match status {
        Status::Stable => "stable".to_string(),
        other => format!("{}: {}", other.label(), other.detail().replace('|', "/")),
    }
}

/// The study's markdown report.
pub fn markdown(o: &StudyOutcome) -> String {
    let mut s = String::new();
    intro(&mut s, o);
    for engine in &o.engines {
        engine_section(&mut s, o, engine.kind);
    }
    stability_section(&mut s, o);
    recommendation_section(&mut s, o);
    let _ = writeln!(s, "Plots: `plots/error_vs_cost.png` (log10 of each error against log10 of the CPU time, the paper variant's step sweep, one line per engine; the knob variants as markers), `plots/sigma_c_vs_dt.png`. Every number: `study.csv`. Commands and logs: `runs/<engine>/<variant>/dt_<D>us/stages.csv` and the stage folders.");
    s
}

/// Title, command, and what the numbers mean.
fn intro(s: &mut String, o: &StudyOutcome) {
    let c = &o.config;
    let _ = writeln!(s, "# Speed against error: the consolidation test at {} scale\n", c.scale);
    let _ = writeln!(
        s,
        "`{}` ({} spheres; model {}; engines {}).\n",
        c.invocation,
        o.spheres,
        c.model.name(),
        o.engines.iter().map(|e| e.description.as_str()).collect::<Vec<_>>().join("; ")
    );
    let _ = writeln!(s, "One fill at the decks' defaults (CPU {} s), shared by every run; each point is the consolidation and the four unconfined compressions at its step and setting. Errors are relative to the engine's **reference**, the `paper` variant (the decks' defaults: wall E = 2.6e10 Pa, skin 2e-4 m, EDEM rolling friction) at its smallest stable step: sigma_c per level, bulk density (RMS over the initial density and the four levels), the confined curve and the unconfined curves (RMS difference over the common strain range / the reference's maximum, RMS over the levels). Cost is the CPU time of the five stages of a point (measured per process; the machine was shared, wall times are in study.csv). The decks' `chunk` and `recevery` are scaled with 1/dt so that checks and records stay at the same simulated times.\n",
        o.fill_cpu_s.map(secs).unwrap_or_else(|| "–".into()));
}

/// One engine: its reference, its noise floor and the table of its points.
fn engine_section(s: &mut String, o: &StudyOutcome, kind: EngineKind) {
    let _ = writeln!(s, "## {}\n", kind.name());
    match reference_index(&o.points, kind) {
        Some(r) => {
            let p = &o.points[r];
            let _ = writeln!(
                s,
                "Reference: {} — sigma_c {} kPa at 20/40/60/80 kPa; bulk density at 80 kPa {} kg/m³.\n",
                point_name(p),
                sigma_c_levels(p),
                p.density_kgm3(80).map(|d| format!("{d:.0}")).unwrap_or("–".into())
            );
        }
        None => {
            let _ = writeln!(s, "No stable run of the paper variant: no reference, no errors.\n");
        }
    }
    if let Some((dt, f)) = noise_floor(&o.points, kind) {
        let _ = writeln!(
            s,
            "Noise floor (the paper variant at dt {} us from the packing moved by 1e-12 m, against the unmoved one): sigma_c max {} ({}), bulk density {}, confined curve {}, unconfined curves {}. Differences of this size are chaos, not step error.\n",
            dt_us(dt),
            pct(f.sigma_c_max),
            f.sigma_c.iter().map(|x| signed_pct(*x)).collect::<Vec<_>>().join(", "),
            pct(f.bulk_density),
            pct(f.confined_curve),
            pct(f.unconfined_curves)
        );
    }
    points_table(s, o, kind);
}

/// Every point of one engine: cost, results and errors.
fn points_table(s: &mut String, o: &StudyOutcome, kind: EngineKind) {
    let _ = writeln!(s, "| variant | dt (us) | status | CPU (s) | wall (s) | sigma_c 20/40/60/80 kPa (kPa) | bulk density at 80 kPa (kg/m³) | sigma_c error 20/40/60/80 kPa | max | bulk density | confined curve | unconfined curves |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for p in o.points.iter().filter(|p| p.engine == kind) {
        let e = p.errors.clone().unwrap_or_default();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            p.variant,
            dt_us(p.dt_s),
            status_cell(&p.status),
            if p.stages.is_empty() { "–".into() } else { secs(p.cpu_s()) },
            if p.stages.is_empty() { "–".into() } else { secs(p.wall_s()) },
            if p.stable() { sigma_c_levels(p) } else { "–".into() },
            match (p.stable(), p.density_kgm3(80)) {
                (true, Some(d)) => format!("{d:.0}"),
                _ => "–".into(),
            },
            if e.sigma_c.is_empty() { "–".into() } else { e.sigma_c.iter().map(|x| signed_pct(*x)).collect::<Vec<_>>().join(", ") },
            pct(e.sigma_c_max),
            pct(e.bulk_density),
            pct(e.confined_curve),
            pct(e.unconfined_curves),
        );
    }
    let _ = writeln!(s);
}

/// The measured stability limits, the fill alone, the estimates and which contact limits.
fn stability_section(s: &mut String, o: &StudyOutcome) {
    let _ = writeln!(s, "## Largest stable step, measured\n");
    let limits = stability_limits(&o.points);
    limits_table(s, &limits);
    if !o.fills.is_empty() {
        fills_table(s, o);
    }
    let moduli: Vec<f64> = std::iter::once(2.6e10)
        .chain(o.config.wall_moduli.iter().filter_map(|m| m.parse().ok()))
        .collect();
    let _ = writeln!(s, "Estimates (for comparison with the measured limits):\n");
    for (what, t) in estimates(&o.scale, &moduli) {
        let _ = writeln!(s, "- {what}: {:.3} us", t * 1e6);
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "{}", limiting_contact(&limits));
    let _ = writeln!(s, "*Stable* means only that nothing blew up (no failed stage, no sphere lost): a stable run at a step near its limit can still be far from the converged result (see its errors above).\n");
}

/// Each sweep's largest stable step and how the next one failed.
fn limits_table(s: &mut String, limits: &[StabilityLimit]) {
    let _ = writeln!(s, "The largest step of each sweep that ran every stage without failing, and how the next one failed (stage, and the engine's message or the spheres lost).\n");
    let _ = writeln!(s, "| engine | variant | largest stable dt (us) | first unstable dt (us) | failed stage | how | the engine's own warning at the largest stable step |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for l in limits {
        let (dt, stage, how) = match &l.first_unstable {
            Some((dt, stage, how)) => (dt_us(*dt), stage.clone(), how.replace('|', "/")),
            None => ("none in the sweep".into(), "–".into(), "–".into()),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |",
            l.engine.name(),
            l.variant,
            l.largest_stable_dt_s.map(dt_us).unwrap_or("none".into()),
            dt,
            stage,
            how,
            l.warning.as_deref().unwrap_or("none").replace('|', "/")
        );
    }
    let _ = writeln!(s);
}

/// The fill alone at each step.
fn fills_table(s: &mut String, o: &StudyOutcome) {
    let _ = writeln!(s, "The fill alone (in.fill at the step, the decks' other defaults; the shared packing was filled at the scale's own step, as-filled bulk density {} kg/m³):\n", o.fill_density_kgm3.map(|d| format!("{d:.0}")).unwrap_or("–".into()));
    let _ = writeln!(s, "| engine | dt (us) | status | CPU (s) | as-filled bulk density (kg/m³) |");
    let _ = writeln!(s, "|---|---|---|---|---|");
    for f in &o.fills {
        let _ = writeln!(s, "| {} | {} | {} | {} | {} |", f.engine.name(), dt_us(f.dt_s), status_cell(&f.status), secs(f.cpu_s), f.density_kgm3.map(|d| format!("{d:.0}")).unwrap_or("–".into()));
    }
    let _ = writeln!(s);
}

/// The cheapest configurations within the tolerance on sigma_c, and on bulk density.
fn recommendation_section(s: &mut String, o: &StudyOutcome) {
    let c = &o.config;
    let _ = writeln!(s, "## Recommendation (sigma_c within {:.0} % of the reference at every level)\n", 100.0 * c.tolerance);
    for engine in &o.engines {
        sigma_c_recommendations(s, o, engine.kind);
    }
    for engine in &o.engines {
        density_recommendation(s, o, engine.kind);
    }
    let _ = writeln!(s);
    if let Some(f) = o.engines.iter().find_map(|e| noise_floor(&o.points, e.kind).and_then(|(_, f)| f.sigma_c_max)) {
        if f > c.tolerance {
            let _ = writeln!(s, "At this scale the noise floor of sigma_c ({}) exceeds the tolerance: a point within the tolerance is within it by chance as much as by accuracy; the raised-tolerance line is the one the data support.\n", pct(Some(f)));
        }
    }
}

/// One engine's recommendation at the tolerance, and again at its noise floor when that is
/// larger.
fn sigma_c_recommendations(s: &mut String, o: &StudyOutcome, kind: EngineKind) {
    let c = &o.config;
    let floor = noise_floor(&o.points, kind).and_then(|(_, f)| f.sigma_c_max);
    for (label, tol) in [("", c.tolerance), (" (tolerance raised to the noise floor)", floor.unwrap_or(0.0).max(c.tolerance))] {
        if !label.is_empty() && tol <= c.tolerance {
            continue;
        }
        let r = recommend(&o.points, kind, tol);
        let cheapest = r.cheapest.map(|i| &o.points[i]);
        let _ = writeln!(
            s,
            "- **{}**{label}, tolerance {:.2} %: largest step of the paper variant {}; cheapest configuration {}{}{}.",
            kind.name(),
            100.0 * tol,
            r.largest_paper_dt_s.map(|d| format!("{} us", dt_us(d))).unwrap_or("none".into()),
            cheapest.map(|p| format!("{} (CPU {} s, sigma_c max error {})", point_name(p), secs(p.cpu_s()), pct(p.errors.as_ref().and_then(|e| e.sigma_c_max)))).unwrap_or("none".into()),
            r.paper_cpu_s.map(|c| format!("; the paper's set-up (dt 1 us) takes {} s", secs(c))).unwrap_or_default(),
            r.speedup
                .map(|x| if x >= 1.0 { format!(": {x:.2}× faster") } else { format!(": {:.2}× slower (the reference is finer than the paper's step)", 1.0 / x) })
                .unwrap_or_default(),
        );
    }
}

/// One engine's cheapest point within the tolerance (or its noise floor) on bulk density.
fn density_recommendation(s: &mut String, o: &StudyOutcome, kind: EngineKind) {
    let floor = noise_floor(&o.points, kind).and_then(|(_, f)| f.bulk_density);
    let tol = floor.unwrap_or(0.0).max(o.config.tolerance);
    let best = o
        .points
        .iter()
        .filter(|p| p.engine == kind && p.variant != TWIN && p.stable())
        .filter(|p| p.errors.as_ref().and_then(|e| e.bulk_density).is_some_and(|d| d <= tol))
        .min_by(|a, b| a.cpu_s().total_cmp(&b.cpu_s()));
    let _ = writeln!(
        s,
        "- **{}**, bulk density instead (RMS error within {:.2} %, the larger of the tolerance and its noise floor {}): cheapest {}.",
        kind.name(),
        100.0 * tol,
        pct(floor),
        best.map(|p| format!("{} (CPU {} s, error {})", point_name(p), secs(p.cpu_s()), pct(p.errors.as_ref().and_then(|e| e.bulk_density)))).unwrap_or("none".into())
    );
}

/// The sentence on which contact limits the step, from the measured limits: if softer walls
/// raise the largest stable step of the paper set-up, the particle-wall Hertz contacts limit it.
pub fn limiting_contact(limits: &[StabilityLimit]) -> String {
    let mut s = String::new();
    let mut engines: Vec<EngineKind> = limits.iter().map(|l| l.engine).collect();
    engines.dedup();
    for engine in engines {
        let of = |v: &str| limits.iter().find(|l| l.engine == engine && l.variant == v);
        let Some(paper) = of(PAPER) else { continue };
        let walls: Vec<&StabilityLimit> = limits
            .iter()
            .filter(|l| l.engine == engine && l.variant.starts_with("wall-stiffness-"))
            .collect();
        let p = paper.largest_stable_dt_s;
        let fmt = |d: Option<f64>| d.map(|d| format!("{} us", dt_us(d))).unwrap_or("none".into());
        if walls.is_empty() {
            let _ = writeln!(s, "- {}: the paper set-up is stable up to {} (no wall-stiffness variant ran, so which contact limits it is not measured).", engine.name(), fmt(p));
            continue;
        }
        let raised: Vec<&&StabilityLimit> = walls
            .iter()
            .filter(|w| match (w.largest_stable_dt_s, p) {
                (Some(w), Some(p)) => w > p * (1.0 + 1e-9),
                (Some(_), None) => true,
                _ => false,
            })
            .collect();
        let list = walls
            .iter()
            .map(|w| format!("{} → {}", w.variant.trim_start_matches("wall-stiffness-"), fmt(w.largest_stable_dt_s)))
            .collect::<Vec<_>>()
            .join(", ");
        if raised.is_empty() {
            let _ = writeln!(s, "- {}: the paper set-up is stable up to {}; softer walls (E in Pa → largest stable step: {list}) do not raise it, so the particle-wall Hertz contacts are not what limits it.", engine.name(), fmt(p));
        } else {
            let _ = writeln!(s, "- {}: the paper set-up is stable up to {}; softer walls raise the limit (E in Pa → largest stable step: {list}): the stiff particle-wall Hertz contacts limit the paper's step. Where softening stops helping, the particle-particle contacts (k2) take over.", engine.name(), fmt(p));
        }
    }
    s
}
