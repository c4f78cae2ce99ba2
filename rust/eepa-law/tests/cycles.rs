//! Analytic force–overlap cycles of Eq. 1 (n = 1.5) and Eq. 2 (n = 1): load into the plastic
//! range, unload onto the adhesive branch, separate; and reload from the adhesive branch.
//! Forces at chosen points are checked against values computed by hand from the paper's
//! formulas, written here independently of the kernel's form.

use eepa_law::{hysteresis, with_shape, Branch, NormalLaw, NormalParams};

const K1: f64 = 1.0e3;
const K2: f64 = 2.5e4;
const KADH: f64 = 6.0e2;

fn law(n: f64) -> NormalLaw {
    NormalParams { overlap_exponent: n, ..Default::default() }.validate().unwrap()
}

/// One step of the law: (force, branch), updating `max_overlap`.
fn force(law: &NormalLaw, overlap: f64, max_overlap: &mut f64) -> (f64, Branch) {
    let h = with_shape!(law.shape, e => hysteresis(e, law, overlap, max_overlap));
    (h.force, h.branch)
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

#[test]
fn linear_cycle_hits_hand_computed_points() {
    let law = law(1.0);
    let d_max = 1.0e-5;
    let mut max = 0.0;
    // Virgin loading: F = k1 δ.
    assert_eq!(force(&law, 0.5e-5, &mut max), (5.0e-3, Branch::Virgin));
    assert_eq!(force(&law, d_max, &mut max), (1.0e-2, Branch::Virgin));
    // Unloading along k2: F = k2 (δ − δp), δp = (1 − k1/k2) δmax = 0.96e-5 m.
    let dp = (1.0 - K1 / K2) * d_max;
    assert!(close(dp, 0.96e-5, 1e-14));
    let (f, b) = force(&law, 0.98e-5, &mut max);
    assert!(close(f, K2 * (0.98e-5 - dp), 1e-12) && b == Branch::Elastic, "{f}");
    assert!(close(f, 5.0e-3, 1e-10));
    // Zero force exactly at the plastic overlap.
    let (f, _) = force(&law, dp, &mut max);
    assert!(f.abs() < 1e-15, "{f}");
    // Onto the adhesive branch where k2 (δ − δp) = −kadh δ: δ* = k2 δp / (k2 + kadh) = 0.9375e-5.
    let d_star = K2 * dp / (K2 + KADH);
    assert!(close(d_star, 0.9375e-5, 1e-14));
    let (f, b) = force(&law, 0.94e-5, &mut max);
    assert!(close(f, K2 * (0.94e-5 - dp), 1e-12) && b == Branch::Elastic);
    let (f, b) = force(&law, 0.9e-5, &mut max);
    assert!(close(f, -KADH * 0.9e-5, 1e-14) && b == Branch::Adhesive);
    assert!(close(f, -5.4e-3, 1e-12));
    // The unloading line through this point is the new reloading line: δmax' = (k2+kadh)/(k2−k1) δ.
    assert!(close(max, (K2 + KADH) / (K2 - K1) * 0.9e-5, 1e-15));
    // Further down the adhesive branch, then separation resets everything.
    let (f, b) = force(&law, 0.2e-5, &mut max);
    assert!(close(f, -1.2e-3, 1e-12) && b == Branch::Adhesive);
    assert_eq!(force(&law, 0.0, &mut max), (0.0, Branch::Separated));
    assert_eq!(max, 0.0);
    // A fresh contact starts on the virgin branch again.
    assert_eq!(force(&law, 1e-6, &mut max), (1e-3, Branch::Virgin));
}

#[test]
fn linear_reload_from_adhesive_branch_rejoins_virgin_at_its_turning_point() {
    let law = law(1.0);
    let mut max = 0.0;
    force(&law, 1.0e-5, &mut max);
    let d_a = 0.5e-5; // deep on the adhesive branch
    let (f_a, b) = force(&law, d_a, &mut max);
    assert_eq!(b, Branch::Adhesive);
    assert!(close(f_a, -3.0e-3, 1e-12));
    // Reload: k2 from (δa, −kadh δa); the line k2(δ − δa) − kadh δa meets k1 δ at
    // δ = (k2 + kadh) δa / (k2 − k1) = the new δmax.
    let turning = (K2 + KADH) * d_a / (K2 - K1);
    let (f, b) = force(&law, 0.52e-5, &mut max);
    assert_eq!(b, Branch::Elastic);
    assert!(close(f, K2 * (0.52e-5 - d_a) - KADH * d_a, 1e-10), "{f}");
    assert!(close(f, 2.0e-3, 1e-9));
    let (f, b) = force(&law, turning * (1.0 - 1e-9), &mut max);
    assert_eq!(b, Branch::Elastic);
    assert!(close(f, K1 * turning, 1e-6));
    let (f, b) = force(&law, turning * (1.0 + 1e-9), &mut max);
    assert_eq!(b, Branch::Virgin);
    assert!(close(f, K1 * turning, 1e-6));
}

#[test]
fn power_cycle_n_1_5_hits_hand_computed_points() {
    let n = 1.5;
    let law = law(n);
    let p = |d: f64| d.powf(n);
    let d_max = 1.0e-5;
    let mut max = 0.0;
    let (f, b) = force(&law, d_max, &mut max);
    assert!(close(f, K1 * p(d_max), 1e-14) && b == Branch::Virgin);
    // δp^n = (1 − k1/k2) δmax^n.
    let dp_n = (1.0 - K1 / K2) * p(d_max);
    let (f, b) = force(&law, 0.98e-5, &mut max);
    assert!(close(f, K2 * (p(0.98e-5) - dp_n), 1e-11) && b == Branch::Elastic, "{f}");
    // The adhesive branch starts at δ*^n = k2 δp^n / (k2 + kadh).
    let d_star = (K2 * dp_n / (K2 + KADH)).powf(1.0 / n);
    let (f, b) = force(&law, d_star * 1.001, &mut max);
    assert_eq!(b, Branch::Elastic);
    assert!(f < 0.0 && f > -KADH * p(d_star * 1.001));
    let (f, b) = force(&law, 0.9e-5, &mut max);
    assert!(close(f, -KADH * p(0.9e-5), 1e-14) && b == Branch::Adhesive);
    // General-n update: δmax'^n = (k2 + kadh)/(k2 − k1) δ^n.
    assert!(close(p(max), (K2 + KADH) / (K2 - K1) * p(0.9e-5), 1e-13));
    // Reload from there along k2 in δ^n: F = k2 (δ^n − δa^n) − kadh δa^n.
    let d_a = 0.9e-5;
    let (f, b) = force(&law, 0.91e-5, &mut max);
    assert_eq!(b, Branch::Elastic);
    assert!(close(f, K2 * (p(0.91e-5) - p(d_a)) - KADH * p(d_a), 1e-9), "{f}");
    assert_eq!(force(&law, -1e-9, &mut max).1, Branch::Separated);
}

#[test]
fn chi_differs_from_n() {
    let law = NormalParams { overlap_exponent: 1.5, adhesion_exponent: Some(1.0), ..Default::default() }
        .validate()
        .unwrap();
    let mut max = 0.0;
    force(&law, 1e-5, &mut max);
    // With χ = 1 < n the adhesive limit kadh δ is reached only deep down: at δ = 1e-6 m the
    // unloading line gives k2 (δ^1.5 − δmax^1.5) + k1 δmax^1.5 ≈ −6.8e-4 N < −kadh δ = −6e-4 N.
    let (f, b) = force(&law, 0.1e-5, &mut max);
    assert_eq!(b, Branch::Adhesive);
    assert!(close(f, -KADH * 0.1e-5, 1e-14));
    // The new turning point puts (δ, −kadh δ^χ) on the unloading line.
    let x_max = max.powf(1.5);
    let on_line = K2 * (0.1e-5f64.powf(1.5) - x_max) + K1 * x_max;
    assert!(close(on_line, f, 1e-9), "{on_line} vs {f}");
}

/// Sweep a path finely and check that the force never jumps more than the stiffest branch
/// allows: the law is continuous at every branch switch.
fn assert_continuous(law: &NormalLaw, path: &[f64], n: f64) {
    let mut max = 0.0;
    let mut previous: Option<(f64, f64, Branch)> = None;
    let mut switches = 0;
    for &d in path {
        let (f, b) = force(law, d, &mut max);
        if let Some((d0, f0, b0)) = previous {
            if b != b0 {
                switches += 1;
            }
            let dd = (d - d0).abs();
            let slope = n * K2 * d.max(d0).powf(n - 1.0);
            assert!((f - f0).abs() <= slope * dd * 1.0001 + 1e-15, "jump {f0} -> {f} at δ = {d} ({b0:?} -> {b:?})");
        }
        previous = Some((d, f, b));
    }
    assert!(switches >= 4, "the path must cross the branches ({switches} switches)");
}

fn sweep(points: &[f64], steps: usize) -> Vec<f64> {
    let mut path = Vec::new();
    for w in points.windows(2) {
        for k in 0..steps {
            path.push(w[0] + (w[1] - w[0]) * k as f64 / steps as f64);
        }
    }
    path.push(*points.last().unwrap());
    path
}

#[test]
fn force_is_continuous_at_every_branch_switch() {
    let path = sweep(&[1e-12, 1e-5, 0.3e-5, 0.8e-5, 1.2e-5, 1e-12], 20_000);
    assert_continuous(&law(1.0), &path, 1.0);
    assert_continuous(&law(1.5), &path, 1.5);
}
