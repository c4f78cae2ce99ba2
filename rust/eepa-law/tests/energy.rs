//! Energy of closed cycles: the work the contact force does over load → unload → adhesive
//! branch → separation equals the area between the branches, in closed form; k1 = k2 with
//! kadh = 0 dissipates nothing.

use eepa_law::{hysteresis, with_shape, NormalLaw, NormalParams};

/// ∫ F dδ along `path` by the trapezoid rule, with F from the law.
fn work_along(law: &NormalLaw, path: &[f64]) -> f64 {
    let mut max = 0.0;
    let mut work = 0.0;
    let mut last: Option<(f64, f64)> = None;
    for &d in path {
        let f = with_shape!(law.shape, e => hysteresis(e, law, d, &mut max).force);
        if let Some((d0, f0)) = last {
            work += 0.5 * (f + f0) * (d - d0);
        }
        last = Some((d, f));
    }
    work
}

fn line(from: f64, to: f64, steps: usize) -> impl Iterator<Item = f64> {
    (0..=steps).map(move |k| from + (to - from) * k as f64 / steps as f64)
}

/// Dissipated energy of loading to δmax and unloading to separation, in closed form:
/// ∫0^δmax k1 δ^n − ∫δ*^δmax [k2 δ^n − (k2 − k1) δmax^n] − ∫0^δ* (−kadh δ^n),
/// with δ*^n = (k2 − k1) δmax^n / (k2 + kadh).
fn loop_area(k1: f64, k2: f64, kadh: f64, n: f64, d_max: f64) -> f64 {
    let m = n + 1.0;
    let x_max = d_max.powf(n);
    let d_star = ((k2 - k1) * x_max / (k2 + kadh)).powf(1.0 / n);
    let loading = k1 * d_max.powf(m) / m;
    let unloading = k2 * (d_max.powf(m) - d_star.powf(m)) / m - (k2 - k1) * x_max * (d_max - d_star);
    let adhesive = -kadh * d_star.powf(m) / m;
    loading - unloading - adhesive
}

#[test]
fn dissipated_energy_equals_the_loop_area() {
    for n in [1.0, 1.5] {
        let params = NormalParams { overlap_exponent: n, ..Default::default() };
        let law = params.validate().unwrap();
        let d_max = 1e-5;
        let steps = 200_000;
        let path: Vec<f64> = line(0.0, d_max, steps).chain(line(d_max, 0.0, steps)).collect();
        // The work the contact force does on the separating bodies is minus the dissipation.
        let dissipated = work_along(&law, &path);
        let expected = loop_area(1e3, 2.5e4, 6e2, n, d_max);
        assert!(expected > 0.0);
        let rel = (dissipated - expected).abs() / expected;
        assert!(rel < 1e-6, "n = {n}: {dissipated} vs {expected} ({rel:e})");
    }
}

#[test]
fn elastic_law_dissipates_nothing() {
    for n in [1.0, 1.5] {
        let law = NormalParams {
            loading_stiffness: 1e3,
            unloading_stiffness: 1e3,
            adhesion_stiffness: 0.0,
            overlap_exponent: n,
            ..Default::default()
        }
        .validate()
        .unwrap();
        let path: Vec<f64> = line(0.0, 1e-5, 10_000).chain(line(1e-5, 0.0, 10_000)).collect();
        let w = work_along(&law, &path);
        assert!(w.abs() < 1e-22, "n = {n}: {w}");
    }
}

#[test]
fn adhesion_from_k1_equal_k2_is_never_reached() {
    // With k2 = k1 the unloading line is the virgin branch: no plastic overlap, no pull.
    let law = NormalParams { unloading_stiffness: 1e3, ..Default::default() }.validate().unwrap();
    let mut max = 0.0;
    for d in line(1e-5, 1e-12, 1000) {
        let h = with_shape!(law.shape, e => hysteresis(e, &law, d, &mut max));
        assert!(h.force >= 0.0);
    }
}
