//! Property tests over random overlap paths, and the hard inputs that break careless
//! implementations of elasto-plastic adhesive laws.

use eepa_law::{hysteresis, normal_force, with_shape, Branch, NormalLaw, NormalParams};
use proptest::prelude::*;

fn law(k1: f64, k2_over_k1: f64, kadh_over_k2: f64, n: f64, chi: Option<f64>) -> NormalLaw {
    NormalParams {
        loading_stiffness: k1,
        unloading_stiffness: k1 * k2_over_k1,
        adhesion_stiffness: k1 * k2_over_k1 * kadh_over_k2,
        overlap_exponent: n,
        adhesion_exponent: chi,
        restitution: 0.5,
        ..Default::default()
    }
    .validate()
    .unwrap()
}

fn any_law() -> impl Strategy<Value = NormalLaw> {
    (
        1e-2f64..1e8,
        prop_oneof![Just(1.0), 1.0f64..1000.0],
        prop_oneof![Just(0.0), 0.0f64..0.999],
        prop_oneof![Just(1.0), Just(1.5), Just(2.0), 0.3f64..3.0],
        prop_oneof![Just(None), (0.3f64..3.0).prop_map(Some)],
    )
        .prop_map(|(k1, r, a, n, chi)| law(k1, r, a, n, chi))
}

/// Overlap paths: random walks with jumps, separations and tiny values, up to 1 mm.
fn any_path() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(
        prop_oneof![
            8 => 0.0f64..1e-4,
            1 => 1e-4f64..1e-3,
            1 => Just(0.0),
            1 => -1e-5f64..0.0,
            1 => (0u32..200).prop_map(|k| f64::MIN_POSITIVE * 2f64.powi(-(k as i32) / 4)),
        ],
        1..200,
    )
}

fn pow(x: f64, e: f64) -> f64 {
    if e == 1.0 {
        x
    } else {
        x.powf(e)
    }
}

fn exponents(law: &NormalLaw) -> (f64, f64) {
    law.shape.exponents()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// Force is always between the adhesive limit and the virgin branch, finite, and history
    /// moves only where the law says: up to δ on virgin loading, to the adhesive update on the
    /// adhesive branch, to 0 at separation.
    #[test]
    fn force_stays_between_branches_and_history_moves_only_by_the_law(law in any_law(), path in any_path()) {
        let (n, chi) = exponents(&law);
        let mut max = 0.0f64;
        for &d in &path {
            let before = max;
            let h = with_shape!(law.shape, e => hysteresis(e, &law, d, &mut max));
            prop_assert!(h.force.is_finite() && max.is_finite(), "δ = {d:e}: F = {}, δmax = {max:e}", h.force);
            if d <= 0.0 {
                prop_assert_eq!(h.branch, Branch::Separated);
                prop_assert_eq!(max, 0.0);
                prop_assert_eq!(h.force, 0.0);
                continue;
            }
            let virgin = law.k1 * pow(d, n);
            let adhesive = -law.kadh * pow(d, chi);
            let slack = 1e-12 * virgin.abs().max(adhesive.abs()) + 1e-300;
            prop_assert!(h.force <= virgin + slack, "F {} above virgin {virgin} at δ {d:e}", h.force);
            prop_assert!(h.force >= adhesive - slack, "F {} below adhesive {adhesive} at δ {d:e}", h.force);
            match h.branch {
                Branch::Virgin => prop_assert_eq!(max, before.max(d)),
                Branch::Elastic => prop_assert_eq!(max, before.max(d)),
                Branch::Adhesive => {
                    // δmax is re-solved so that this point lies on the unloading line (checked
                    // where δmax is a normal float: a subnormal one has too few bits to say).
                    let x_max = pow(max, n);
                    if max < f64::MIN_POSITIVE { continue; }
                    let line = law.k2 * (pow(d, n) - x_max) + law.k1 * x_max;
                    prop_assert!((line - h.force).abs() <= 1e-9 * h.force.abs().max(law.k2 * x_max) + 1e-300,
                        "adhesive update off the line: {line} vs {}", h.force);
                    prop_assert!(max <= before.max(d) * (1.0 + 1e-12) + 1e-300, "adhesive update raised δmax");
                }
                Branch::Separated => prop_assert!(false, "separated at δ = {d:e} > 0"),
            }
        }
    }

    /// With damping and any finite velocity and mass, the total force is finite.
    #[test]
    fn damped_force_is_finite(law in any_law(), path in any_path(), v in -100.0f64..100.0, m in 1e-12f64..1e3) {
        let mut max = 0.0;
        for &d in &path {
            let f = with_shape!(law.shape, e => normal_force(e, &law, d, v, m, &mut max));
            prop_assert!(f.force.is_finite() && f.damping.is_finite() && f.stiffness.is_finite());
        }
    }
}

#[test]
fn zero_negative_and_denormal_overlaps() {
    for n in [1.0, 1.5, 0.5] {
        let law = law(1e3, 25.0, 0.024, n, None);
        let mut max = 0.0;
        for d in [0.0, -0.0, -1e-3, f64::MIN_POSITIVE / 1024.0, f64::MIN_POSITIVE, 5e-324] {
            let f = with_shape!(law.shape, e => normal_force(e, &law, d, -1.0, 1e-6, &mut max));
            assert!(f.force.is_finite() && f.force >= 0.0, "n {n}, δ {d:e}: {f:?}");
        }
    }
}

#[test]
fn overlap_below_plastic_overlap_with_n_not_one_gives_no_nan() {
    // δ < δp: a careless (δ − δp)^n takes a negative base to a fractional power.
    let law = law(1e3, 25.0, 0.0, 1.5, None);
    let mut max = 0.0;
    with_shape!(law.shape, e => hysteresis(e, &law, 1e-5, &mut max));
    let h = with_shape!(law.shape, e => hysteresis(e, &law, 0.5e-5, &mut max));
    assert_eq!(h.force, 0.0); // kadh = 0: the adhesive limit is 0
    assert_eq!(h.branch, Branch::Adhesive);
}

#[test]
fn huge_overlap_on_the_linear_law_is_finite() {
    let law = law(1e3, 25.0, 0.024, 1.0, None);
    let mut max = 0.0;
    let h = with_shape!(law.shape, e => hysteresis(e, &law, 1e3, &mut max));
    assert_eq!(h.force, 1e6);
}

#[test]
fn k2_equal_k1_is_elastic_both_ways() {
    let law = law(1e3, 1.0, 0.5, 1.0, None);
    assert_eq!(law.adhesive_update, 0.0);
    let mut max = 0.0;
    for d in [1e-5, 0.5e-5, 1e-9, 0.7e-5] {
        let h = with_shape!(law.shape, e => hysteresis(e, &law, d, &mut max));
        assert!((h.force - 1e3 * d).abs() <= 1e-12 * 1e3 * d, "{} vs {}", h.force, 1e3 * d);
        assert_ne!(h.branch, Branch::Adhesive);
    }
}

#[test]
fn adhesion_stiffness_close_to_unloading_stiffness() {
    // kadh → k2: the adhesive branch is nearly parallel to nothing in particular but the update
    // factor (k2 + kadh)/(k2 − k1) stays finite and the contact still separates cleanly.
    let law = law(1e3, 25.0, 0.999_999, 1.0, None);
    let mut max = 0.0;
    for d in [1e-5, 0.99e-5, 0.9e-5, 0.5e-5, 1e-7, 0.0] {
        let h = with_shape!(law.shape, e => hysteresis(e, &law, d, &mut max));
        assert!(h.force.is_finite() && h.force >= -law.kadh * d * (1.0 + 1e-12));
    }
    assert_eq!(max, 0.0);
}
