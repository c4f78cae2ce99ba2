//! The C ABI from Rust: invalid parameters, hard inputs and random contacts never produce a
//! NaN, an infinity or a panic; errors name what is wrong.

use std::ffi::CStr;

use eepa_capi::ffi::{
    eepa_contact_input, eepa_contact_output, eepa_normal_input, eepa_normal_output, eepa_params, eepa_prepared,
    eepa_status_EEPA_ERR_INVALID_INPUT, eepa_status_EEPA_ERR_INVALID_PARAM, EEPA_ABI_VERSION, EEPA_MAX_HISTORY,
};
use eepa_capi::{
    eepa_abi_version, eepa_contact, eepa_default_params, eepa_implicit_spin_kick, eepa_last_error, eepa_last_error_param,
    eepa_normal_force, eepa_prepare,
};
use proptest::prelude::*;

fn last_error() -> String {
    unsafe { CStr::from_ptr(eepa_last_error()) }.to_string_lossy().into_owned()
}

fn defaults() -> eepa_params {
    let mut p = eepa_params::default();
    assert_eq!(unsafe { eepa_default_params(&mut p) }, 0);
    p
}

fn prepare(p: &eepa_params) -> Result<eepa_prepared, (i32, String)> {
    let mut out = eepa_prepared::default();
    match unsafe { eepa_prepare(p, &mut out) } {
        0 => Ok(out),
        s => Err((s, last_error())),
    }
}

#[test]
fn each_invalid_parameter_is_refused_with_its_name() {
    let base = defaults();
    let cases: Vec<(eepa_params, &str)> = vec![
        (eepa_params { loading_stiffness: -1.0, ..base }, "loading_stiffness"),
        (eepa_params { unloading_stiffness: 10.0, ..base }, "unloading_stiffness"),
        (eepa_params { adhesion_stiffness: -5.0, ..base }, "adhesion_stiffness"),
        (eepa_params { overlap_exponent: 0.0, ..base }, "overlap_exponent"),
        (eepa_params { adhesion_exponent: -1.0, ..base }, "adhesion_exponent"),
        (eepa_params { restitution: 0.0, ..base }, "restitution"),
        (eepa_params { restitution: f64::NAN, ..base }, "restitution"),
        (eepa_params { tangential_stiffness_ratio: 0.0, ..base }, "tangential_stiffness_ratio"),
        (eepa_params { friction: -0.1, ..base }, "friction"),
        (eepa_params { rolling_friction: f64::INFINITY, ..base }, "rolling_friction"),
        (eepa_params { pull_off_force: f64::NAN, ..base }, "pull_off_force"),
        (eepa_params { tangential_model: 7, ..base }, "tangential_model"),
        (eepa_params { friction_limit: -1, ..base }, "friction_limit"),
        (eepa_params { tangential_damping: 2, ..base }, "tangential_damping"),
    ];
    for (params, name) in cases {
        let (status, message) = prepare(&params).unwrap_err();
        assert_eq!(status, eepa_status_EEPA_ERR_INVALID_PARAM as i32, "{name}");
        assert!(message.contains(name), "{name}: {message}");
        // The code names the same field, so that a host needs no message to name its input.
        let code = eepa_last_error_param();
        let named = PARAMS.iter().find(|p| **p as i32 == code).map(|p| p.name());
        assert_eq!(named, Some(name), "code {code}");
    }
}

const PARAMS: [eepa_law::Param; 14] = {
    use eepa_law::Param::*;
    [
        LoadingStiffness,
        UnloadingStiffness,
        AdhesionStiffness,
        OverlapExponent,
        AdhesionExponent,
        PullOffForce,
        Restitution,
        TangentialStiffnessRatio,
        Friction,
        RollingFriction,
        TangentialModel,
        RollingModel,
        FrictionLimit,
        TangentialDamping,
    ]
};

#[test]
fn non_finite_history_is_refused_and_left_alone() {
    let prepared = prepare(&defaults()).unwrap();
    let input = eepa_normal_input { overlap: 1e-5, normal_velocity: 0.0, effective_mass: 1e-6 };
    let mut out = eepa_normal_output::default();
    for bad in [f64::NAN, f64::INFINITY, -1e-6] {
        let mut history = [bad, 0.0, 0.0, 0.0];
        let status = unsafe { eepa_normal_force(&prepared, &input, history.as_mut_ptr(), &mut out) };
        assert_eq!(status, eepa_status_EEPA_ERR_INVALID_INPUT as i32);
        assert!(last_error().contains("max_overlap"), "{}", last_error());
        assert!(history[0].is_nan() || history[0] == bad);
    }
}

#[test]
fn an_overlap_that_overflows_is_an_error_not_an_infinity() {
    let prepared = prepare(&eepa_params { overlap_exponent: 2.0, ..defaults() }).unwrap();
    let input = eepa_normal_input { overlap: 1e200, normal_velocity: 0.0, effective_mass: 1e-6 };
    let mut history = [0.0; 4];
    let mut out = eepa_normal_output::default();
    let status = unsafe { eepa_normal_force(&prepared, &input, history.as_mut_ptr(), &mut out) };
    assert_eq!(status, eepa_status_EEPA_ERR_INVALID_INPUT as i32);
    assert!(last_error().contains("overflows"), "{}", last_error());
    assert_eq!(history[0], 0.0, "history untouched on error");
}

#[test]
fn abi_version_matches_the_header() {
    assert_eq!(eepa_abi_version(), EEPA_ABI_VERSION);
}

fn finite_vec(range: f64) -> impl Strategy<Value = [f64; 3]> {
    [-range..range, -range..range, -range..range]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    /// Any finite contact of any valid parameters gives a finite answer or a clear error.
    #[test]
    fn random_contacts_are_finite(
        n in prop_oneof![Just(1.0), Just(1.5), 0.5f64..2.5],
        ratio in 1.0f64..1000.0,
        rolling in 0i32..4,
        tangential in 0i32..3,
        limit in 0i32..3,
        e in 0.05f64..1.0,
        delta in finite_vec(1.2e-3),
        vi in finite_vec(10.0), vj in finite_vec(10.0), wi in finite_vec(1e3), wj in finite_vec(1e3),
        steps in 1usize..20,
    ) {
        let params = eepa_params {
            overlap_exponent: n,
            unloading_stiffness: 1e3 * ratio,
            rolling_model: rolling,
            tangential_model: tangential,
            friction_limit: limit,
            restitution: e,
            ..defaults()
        };
        let prepared = prepare(&params).unwrap();
        let mut history = [0.0; EEPA_MAX_HISTORY as usize];
        let mut input = eepa_contact_input {
            delta, radius_i: 5e-4, radius_j: 6e-4, mass_i: 2.3e-6, mass_j: 3.9e-6,
            velocity_i: vi, velocity_j: vj, omega_i: wi, omega_j: wj, dt: 1e-6, update_history: 1,
        };
        for _ in 0..steps {
            let mut out = eepa_contact_output::default();
            let status = unsafe { eepa_contact(&prepared, &input, history.as_mut_ptr(), &mut out) };
            prop_assert_eq!(status, 0, "{}", last_error());
            prop_assert!(out.force_i.iter().chain(&out.torque_i).chain(&out.torque_j).all(|v| v.is_finite()));
            prop_assert!(history.iter().all(|h| h.is_finite()));
            for k in 0..3 { input.delta[k] += (vi[k] - vj[k]) * 1e-6; }
        }
    }
}

#[test]
fn adhesion_force_is_reported_on_the_virgin_branch_for_the_eepa_friction_limit() {
    let params = eepa_params { friction_limit: 1, ..defaults() };
    let prepared = prepare(&params).unwrap();
    let input = eepa_normal_input { overlap: 1e-5, normal_velocity: 0.0, effective_mass: 1e-6 };
    let mut history = [0.0; 4];
    let mut out = eepa_normal_output::default();
    assert_eq!(unsafe { eepa_normal_force(&prepared, &input, history.as_mut_ptr(), &mut out) }, 0);
    assert_eq!(out.branch, 1);
    assert!((out.adhesion_force - 600.0 * 1e-5).abs() < 1e-18, "{}", out.adhesion_force);
}

#[test]
fn eepa_friction_limit_is_the_normal_force_the_sub_models_read() {
    // Virgin branch at δ = 1e-5 m: Fn = k1 δ, the friction normal force Fn + kadh δ − f0.
    let params = eepa_params { friction_limit: 1, pull_off_force: -1e-4, ..defaults() };
    let prepared = prepare(&params).unwrap();
    let input = eepa_normal_input { overlap: 1e-5, normal_velocity: 0.0, effective_mass: 1e-6 };
    let mut history = [0.0; 4];
    let mut out = eepa_normal_output::default();
    assert_eq!(unsafe { eepa_normal_force(&prepared, &input, history.as_mut_ptr(), &mut out) }, 0);
    assert_eq!(out.friction_normal_force, out.force + 600.0 * 1e-5 - -1e-4);
}

#[test]
fn repulsive_friction_limit_reads_max_fn_zero_and_unknown_limits_are_refused() {
    // On the adhesive branch (δ = 5e-6 after δmax = 1e-5) Fn = −kadh δ < 0: no friction.
    let prepared = prepare(&eepa_params { friction_limit: 2, ..defaults() }).unwrap();
    let input = eepa_normal_input { overlap: 5e-6, normal_velocity: 0.0, effective_mass: 1e-6 };
    let mut history = [1e-5, 0.0, 0.0, 0.0];
    let mut out = eepa_normal_output::default();
    assert_eq!(unsafe { eepa_normal_force(&prepared, &input, history.as_mut_ptr(), &mut out) }, 0);
    assert!(out.force < 0.0, "{}", out.force);
    assert_eq!(out.friction_normal_force, 0.0);
    // Pushing, it is Fn.
    let input = eepa_normal_input { overlap: 2e-5, ..input };
    assert_eq!(unsafe { eepa_normal_force(&prepared, &input, history.as_mut_ptr(), &mut out) }, 0);
    assert_eq!(out.friction_normal_force, out.force);
    let mut p = eepa_prepared::default();
    let status = unsafe { eepa_prepare(&eepa_params { friction_limit: 3, ..defaults() }, &mut p) };
    assert_eq!(status, eepa_status_EEPA_ERR_INVALID_PARAM as i32);
    assert!(last_error().contains("2 (repulsive)"), "{}", last_error());
}

#[test]
fn contact_rolling_reads_the_eepa_friction_normal_force_as_both_engines_do() {
    // EDEM rolling on i: −μr |sidata.Fn| Ri ω̂i, with sidata.Fn = Fn + kadh δ − f0 under the
    // EEPA limit (what LIGGGHTS' rolling models read from the shim, and eepa-dem's assembly).
    let base = eepa_params { rolling_model: 2, tangential_model: 0, ..defaults() };
    let input = eepa_contact_input {
        delta: [0.0, 0.0, 1e-3 - 1e-5],
        radius_i: 5e-4,
        radius_j: 5e-4,
        mass_i: 2.3e-6,
        mass_j: 2.3e-6,
        velocity_i: [0.0; 3],
        velocity_j: [0.0; 3],
        omega_i: [2.0, 0.0, 0.0],
        omega_j: [0.0; 3],
        dt: 1e-6,
        update_history: 1,
    };
    let torque = |limit: i32| {
        let prepared = prepare(&eepa_params { friction_limit: limit, ..base }).unwrap();
        let mut history = [0.0; EEPA_MAX_HISTORY as usize];
        let mut out = eepa_contact_output::default();
        assert_eq!(unsafe { eepa_contact(&prepared, &input, history.as_mut_ptr(), &mut out) }, 0, "{}", last_error());
        (out.torque_i[0], out.normal_force)
    };
    let (coulomb, fn_coulomb) = torque(0);
    let (eepa, fn_eepa) = torque(1);
    assert_eq!(fn_coulomb, fn_eepa);
    let overlap = 1e-5;
    assert!((coulomb + 0.85 * fn_coulomb * 5e-4).abs() < 1e-18, "{coulomb}");
    assert!((eepa + 0.85 * (fn_eepa + 600.0 * overlap) * 5e-4).abs() < 1e-15 * 0.85 * 5e-4, "{eepa}");
}

#[test]
fn the_implicit_rolling_model_reports_bounds_and_the_spin_kick_applies_them() {
    // edem/implicit: no torque, each body's bound share μr |Fn| R (contact output and
    // eepa_rolling_torque alike), and eepa_implicit_spin_kick stops or shortens a spin.
    let prepared = prepare(&eepa_params { rolling_model: 4, tangential_model: 0, ..defaults() }).unwrap();
    let input = eepa_contact_input {
        delta: [0.0, 0.0, 1e-3 - 1e-5],
        radius_i: 5e-4,
        radius_j: 4e-4,
        mass_i: 2.3e-6,
        mass_j: 1.2e-6,
        velocity_i: [0.0; 3],
        velocity_j: [0.0; 3],
        omega_i: [2.0, 0.0, 0.0],
        omega_j: [0.0, 1.0, 0.0],
        dt: 1e-6,
        update_history: 1,
    };
    let mut history = [0.0; EEPA_MAX_HISTORY as usize];
    let mut out = eepa_contact_output::default();
    assert_eq!(unsafe { eepa_contact(&prepared, &input, history.as_mut_ptr(), &mut out) }, 0, "{}", last_error());
    assert_eq!(out.torque_i, [0.0; 3]);
    assert!((out.rolling_bound_i - 0.85 * out.normal_force.abs() * 5e-4).abs() < 1e-18);
    assert!((out.rolling_bound_j - 0.85 * out.normal_force.abs() * 4e-4).abs() < 1e-18);

    let d = 0.5e-6 / (0.4 * 2.3e-6 * 5e-4 * 5e-4);
    let mut omega = [2.0, 0.0, 0.0];
    assert_eq!(unsafe { eepa_implicit_spin_kick(omega.as_mut_ptr(), [0.0; 3].as_ptr(), d, 3.0 / d) }, 0);
    assert_eq!(omega, [0.0; 3]);
    let mut omega = [2.0, 0.0, 0.0];
    assert_eq!(unsafe { eepa_implicit_spin_kick(omega.as_mut_ptr(), [0.0; 3].as_ptr(), d, 0.5 / d) }, 0);
    assert!((omega[0] - 1.5).abs() < 1e-12);
    // Bad input is refused and leaves the spin alone.
    for (torque, dtirotate, bound) in [([f64::NAN, 0.0, 0.0], d, 1.0), ([0.0; 3], 0.0, 1.0), ([0.0; 3], d, -1.0), ([0.0; 3], d, f64::INFINITY)] {
        let mut omega = [2.0, 0.0, 0.0];
        let status = unsafe { eepa_implicit_spin_kick(omega.as_mut_ptr(), torque.as_ptr(), dtirotate, bound) };
        assert_eq!(status, eepa_status_EEPA_ERR_INVALID_INPUT as i32, "{torque:?} {dtirotate} {bound}");
        assert_eq!(omega, [2.0, 0.0, 0.0]);
        assert!(!last_error().is_empty());
    }
    assert_ne!(unsafe { eepa_implicit_spin_kick(std::ptr::null_mut(), [0.0; 3].as_ptr(), d, 1.0) }, 0);
}
