//! # eepa-capi
//!
//! The C ABI of the eepa contact law: the functions declared in `liggghts/include/eepa.h`.
//! The header is the contract; `build.rs` generates [`ffi`] from it with bindgen, and
//! [`signatures_match_the_header`] fails to compile if an exported function here differs from
//! its declaration there.
//!
//! Every exported function runs inside [`guard::call`]: a panic becomes `EEPA_ERR_INTERNAL`,
//! a null pointer `EEPA_ERR_NULL_POINTER`, a NaN or infinite input `EEPA_ERR_INVALID_INPUT`,
//! and the detailed message is kept for [`eepa_last_error`]. Outputs and history are written
//! only on success.
//!
//! Modules: [`ffi`] (the header's declarations), `guard` (the boundary: panics, null pointers,
//! status codes, the last error), `convert` (the header's structs to and from the law's types,
//! with the input checks); this file holds the exported functions.

#![allow(clippy::missing_safety_doc)] // the safety contract of each function is the header's
#![allow(non_upper_case_globals)] // bindgen's constant names for the C enums

pub mod ffi {
    //! Declarations generated from `liggghts/include/eepa.h`.
    #![allow(non_upper_case_globals, non_camel_case_types, non_snake_case, dead_code)]
    include!(concat!(env!("OUT_DIR"), "/eepa_bindings.rs"));
}

mod convert;
mod guard;

use std::ffi::{c_char, CStr};

use eepa_law::rolling::{self, RollingInput};
use eepa_law::{pair_kinematics, timestep, with_shape, Bodies, EepaNormal, NormalModel, RollingModel};

use crate::convert::{branch_code, check_finite, law_of, prepared_from_params, vec_finite};
use crate::ffi::*;
use crate::guard::{call, Error};

/// Library version, NUL-terminated for C.
const VERSION: &CStr = match CStr::from_bytes_with_nul(concat!("eepa ", env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
    Ok(v) => v,
    Err(_) => panic!("version string"),
};

// The header's instability limits are the law's: the LIGGGHTS shim and eepa-dem stop at the
// same overlap.
const _: () = assert!(EEPA_MAX_OVERLAP_FRACTION == timestep::MAX_OVERLAP_FRACTION);
const _: () = assert!(EEPA_MAX_STEP_FRACTION == timestep::MAX_STEP_FRACTION);

// What ABI 4 promises about its structs: a change of the header's structs that keeps
// EEPA_ABI_VERSION fails to compile here (bump it, then update these sizes).
const _: () = {
    use std::mem::size_of;
    assert!(EEPA_ABI_VERSION == 4);
    assert!(size_of::<eepa_params>() == 104);
    assert!(size_of::<eepa_prepared>() == 8 + 8 * EEPA_PREPARED_LAW_DOUBLES as usize);
    assert!(size_of::<eepa_normal_input>() == 24);
    assert!(size_of::<eepa_normal_output>() == 72);
    assert!(size_of::<eepa_contact_input>() == 168);
    assert!(size_of::<eepa_contact_output>() == 112);
    assert!(size_of::<eepa_rolling_input>() == 152);
    assert!(size_of::<eepa_rolling_output>() == 64);
    assert!(size_of::<eepa_timestep_estimate>() == 16);
};

#[no_mangle]
pub extern "C" fn eepa_abi_version() -> u32 {
    EEPA_ABI_VERSION
}

#[no_mangle]
pub extern "C" fn eepa_version() -> *const c_char {
    VERSION.as_ptr()
}

#[no_mangle]
pub extern "C" fn eepa_status_message(status: i32) -> *const c_char {
    guard::status_message(status).as_ptr()
}

#[no_mangle]
pub extern "C" fn eepa_last_error() -> *const c_char {
    guard::last_error_ptr()
}

#[no_mangle]
pub extern "C" fn eepa_last_error_param() -> i32 {
    guard::last_error_param() as i32
}

#[no_mangle]
pub unsafe extern "C" fn eepa_default_params(out: *mut eepa_params) -> i32 {
    call(|| {
        let out = guard::out_ptr(out, "out")?;
        *out = convert::params_to_c(&eepa_law::PairParams::default());
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn eepa_prepare(params: *const eepa_params, out: *mut eepa_prepared) -> i32 {
    call(|| {
        let params = guard::in_ptr(params, "params")?;
        let out = guard::out_ptr(out, "out")?;
        *out = prepared_from_params(params)?;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn eepa_history_size(prepared: *const eepa_prepared, count: *mut u32) -> i32 {
    call(|| {
        let prepared = convert::checked_prepared(prepared)?;
        let count = guard::out_ptr(count, "count")?;
        *count = prepared.history_size;
        Ok(())
    })
}

/// History value `index` of a prepared law, or an out-of-range error naming the size.
unsafe fn history_value(prepared: *const eepa_prepared, index: u32) -> Result<eepa_law::HistoryValue, Error> {
    // SAFETY: the header's contract for `prepared`; law_of checks null and the magic mark.
    let (law, _) = unsafe { law_of(prepared) }?;
    let layout = law.layout();
    layout.get(index as usize).ok_or_else(|| {
        Error::OutOfRange(format!(
            "history index {index} is past the end: this configuration keeps {} doubles",
            layout.len()
        ))
    })
}

#[no_mangle]
pub unsafe extern "C" fn eepa_history_name(prepared: *const eepa_prepared, index: u32, name: *mut *const c_char) -> i32 {
    call(|| {
        let value = history_value(prepared, index)?;
        let name = guard::out_ptr(name, "name")?;
        // The labels are static C strings: the pointer stays valid.
        *name = value.label.as_ptr();
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn eepa_history_flips(prepared: *const eepa_prepared, index: u32, flips: *mut i32) -> i32 {
    call(|| {
        let value = history_value(prepared, index)?;
        let flips = guard::out_ptr(flips, "flips")?;
        *flips = value.flips_on_swap as i32;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn eepa_normal_force(
    prepared: *const eepa_prepared,
    input: *const eepa_normal_input,
    history: *mut f64,
    out: *mut eepa_normal_output,
) -> i32 {
    // The LIGGGHTS shim calls this once per contact and step: it is the hot path of the
    // plugin. Checks are one combined test on the way in and one on the way out; only when
    // one fails are the inputs examined one by one to name the culprit.
    call(|| {
        let (law, _) = law_of(prepared)?;
        let input = guard::in_ptr(input, "input")?;
        let history = guard::out_ptr(history, "history")?;
        let out = guard::out_ptr(out, "out")?;
        let max_overlap_in = *history;
        let inputs_ok = (input.overlap + input.normal_velocity + input.effective_mass + max_overlap_in).is_finite()
            && input.effective_mass > 0.0
            && max_overlap_in >= 0.0;
        if !inputs_ok {
            check_finite("input.overlap", input.overlap)?;
            check_finite("input.normal_velocity", input.normal_velocity)?;
            check_finite("input.effective_mass", input.effective_mass)?;
            if !(input.effective_mass > 0.0) {
                return Err(Error::InvalidInput(format!(
                    "input.effective_mass = {:e} must be > 0",
                    input.effective_mass
                )));
            }
            convert::check_max_overlap(max_overlap_in)?;
        }
        let mut max_overlap = max_overlap_in;
        // The same evaluation as eepa-dem's: the law as a normal model, with the pair's
        // constants of this effective mass (R* is not the normal law's business).
        let evaluation = with_shape!(law.normal.shape, e => {
            let model = EepaNormal { law, exponents: e };
            let constants = model.pair_constants(input.effective_mass, 0.0);
            model.evaluate(input.overlap, input.normal_velocity, &constants, &mut max_overlap)
        });
        let (f, c) = (&evaluation.normal, &evaluation.contact);
        if !(f.force + f.damping + c.tangential_damping + max_overlap).is_finite() {
            return Err(Error::InvalidInput(format!(
                "the normal force at overlap {:e} m overflows with these parameters",
                input.overlap
            )));
        }
        *history = max_overlap;
        *out = eepa_normal_output {
            force: f.force,
            friction_normal_force: c.friction_normal_force,
            elastic_force: f.elastic_force,
            adhesion_force: evaluation.adhesion,
            normal_stiffness: f.stiffness,
            tangential_stiffness: c.tangential_stiffness,
            normal_damping: f.damping,
            tangential_damping: c.tangential_damping,
            branch: branch_code(f.branch),
        };
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn eepa_contact(
    prepared: *const eepa_prepared,
    input: *const eepa_contact_input,
    history: *mut f64,
    out: *mut eepa_contact_output,
) -> i32 {
    call(|| {
        let (law, n_history) = law_of(prepared)?;
        let input = guard::in_ptr(input, "input")?;
        let out = guard::out_ptr(out, "out")?;
        let n_history = n_history as usize;
        let history = guard::slice_ptr(history, n_history, "history")?;
        convert::check_contact_input(input)?;
        for (value, declared) in history.iter().zip(law.layout().iter()) {
            check_finite(declared.name(), *value)?;
        }
        convert::check_max_overlap(history[0])?;
        let bodies = Bodies {
            delta: input.delta,
            radius_i: input.radius_i,
            radius_j: input.radius_j,
            velocity_i: input.velocity_i,
            velocity_j: input.velocity_j,
            omega_i: input.omega_i,
            omega_j: input.omega_j,
            mass_i: input.mass_i,
            mass_j: input.mass_j,
        };
        let Some(kin) = pair_kinematics(&bodies) else {
            // Apart: no force, and the contact's history ends (LIGGGHTS drops it).
            history.fill(0.0);
            *out = eepa_contact_output {
                overlap: (input.radius_i + input.radius_j) - eepa_law::vector::norm(input.delta),
                branch: branch_code(eepa_law::Branch::Separated),
                ..Default::default()
            };
            return Ok(());
        };
        let mut scratch = [0.0; EEPA_MAX_HISTORY as usize];
        scratch[..n_history].copy_from_slice(history);
        let f = law.pair_contact(&kin, &bodies, input.dt, &mut scratch[..n_history], input.update_history != 0);
        let result = eepa_contact_output {
            force_i: f.force_i,
            torque_i: f.torque_i,
            torque_j: f.torque_j,
            overlap: kin.overlap,
            normal_force: f.normal.force,
            branch: branch_code(f.normal.branch),
            sliding: f.sliding as i32,
            rolling_bound_i: f.rolling_bound_i,
            rolling_bound_j: f.rolling_bound_j,
        };
        if !(vec_finite(result.force_i) && vec_finite(result.torque_i) && vec_finite(result.torque_j))
            || scratch.iter().any(|h| !h.is_finite())
        {
            return Err(Error::InvalidInput(format!(
                "the contact at overlap {:e} m overflows with these parameters (non-finite force)",
                kin.overlap
            )));
        }
        history.copy_from_slice(&scratch[..n_history]);
        *out = result;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn eepa_rolling_torque(
    prepared: *const eepa_prepared,
    input: *const eepa_rolling_input,
    history: *mut f64,
    out: *mut eepa_rolling_output,
) -> i32 {
    call(|| {
        let (law, _) = law_of(prepared)?;
        let input = guard::in_ptr(input, "input")?;
        let out = guard::out_ptr(out, "out")?;
        convert::check_rolling_input(input)?;
        let p = &law.params;
        let wall = !(input.radius_j > 0.0);
        let body_j = (!wall).then_some((input.radius_j, input.omega_j));
        let rolling_input = RollingInput {
            en: input.normal,
            spin: if wall { input.omega_i } else { eepa_law::vector::sub(input.omega_i, input.omega_j) },
            overlap: input.overlap,
            normal_force: input.normal_force,
            normal_stiffness: input.normal_stiffness,
            tangential_stiffness: input.tangential_stiffness,
            effective_radius: rolling::effective_radius(input.radius_i, body_j.map(|(radius, _)| radius)),
            radius_i: input.radius_i,
            omega_i: input.omega_i,
            body_j,
            mass_i: input.mass_i,
            mass_j: input.mass_j,
            dt: input.dt,
        };
        let update = input.update_history != 0;
        let (mu_r, eta_r) = (p.rolling_friction, p.rolling_viscous_damping);
        if p.rolling == RollingModel::Epsd {
            convert::check_positive("input.mass_i", input.mass_i)?;
            if !wall {
                convert::check_positive("input.mass_j", input.mass_j)?;
            }
        }
        let torque = if p.rolling.history().is_empty() {
            p.rolling.torque(&rolling_input, mu_r, eta_r, &mut [], update)
        } else {
            let spring = guard::slice_ptr(history, 3, "history")?;
            let mut state = [spring[0], spring[1], spring[2]];
            check_finite("history (rolling spring)", state[0] + state[1] + state[2])?;
            let t = p.rolling.torque(&rolling_input, mu_r, eta_r, &mut state, update);
            spring.copy_from_slice(&state);
            t
        };
        *out = eepa_rolling_output { torque_i: torque.torque_i, torque_j: torque.torque_j, bound_i: torque.bound_i, bound_j: torque.bound_j };
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn eepa_implicit_spin_kick(omega: *mut f64, torque: *const f64, dtirotate: f64, bound: f64) -> i32 {
    call(|| {
        // SAFETY (both): the header asks for three doubles at each pointer; null is checked.
        let spin = unsafe { guard::out_ptr(omega.cast::<[f64; 3]>(), "omega") }?;
        let torque = unsafe { guard::in_ptr(torque.cast::<[f64; 3]>(), "torque") }?;
        let (w, t) = (*spin, *torque);
        if !(vec_finite(w) && vec_finite(t)) {
            return Err(Error::InvalidInput(format!("non-finite spin {w:?} or torque {t:?}")));
        }
        if !(dtirotate > 0.0 && dtirotate.is_finite()) {
            return Err(Error::InvalidInput(format!("dtirotate {dtirotate:e} is not a positive number")));
        }
        if !(bound >= 0.0 && bound.is_finite()) {
            return Err(Error::InvalidInput(format!("rolling bound {bound:e} N m is not a finite number >= 0")));
        }
        let (kicked, _) = rolling::implicit_spin_kick(w, t, dtirotate, bound);
        *spin = kicked;
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn eepa_stable_timestep(
    prepared: *const eepa_prepared,
    mass_i: f64,
    mass_j: f64,
    overlap: f64,
    out: *mut eepa_timestep_estimate,
) -> i32 {
    call(|| {
        let (law, _) = law_of(prepared)?;
        let out = guard::out_ptr(out, "out")?;
        for (name, value) in [("mass_i", mass_i), ("mass_j", mass_j), ("overlap", overlap)] {
            check_finite(name, value)?;
            if !(value > 0.0) {
                return Err(Error::InvalidInput(format!("{name} = {value:e} must be > 0")));
            }
        }
        let est = timestep::spring_timestep(&law.normal, mass_i, mass_j, overlap);
        *out = eepa_timestep_estimate { spring: est.spring, spring_damped: est.spring_damped };
        Ok(())
    })
}

#[no_mangle]
pub unsafe extern "C" fn eepa_rayleigh_time(
    radius: f64,
    density: f64,
    shear_modulus: f64,
    poisson_ratio: f64,
    out: *mut f64,
) -> i32 {
    call(|| {
        let out = guard::out_ptr(out, "out")?;
        for (name, value) in [("radius", radius), ("density", density), ("shear_modulus", shear_modulus)] {
            check_finite(name, value)?;
            if !(value > 0.0) {
                return Err(Error::InvalidInput(format!("{name} = {value:e} must be > 0")));
            }
        }
        check_finite("poisson_ratio", poisson_ratio)?;
        if !(poisson_ratio > -1.0 && poisson_ratio < 0.5) {
            return Err(Error::InvalidInput(format!("poisson_ratio = {poisson_ratio} must be in (-1, 0.5)")));
        }
        *out = timestep::rayleigh_time(radius, density, shear_modulus, poisson_ratio);
        Ok(())
    })
}

/// Compile-time proof that every exported function has exactly the type the header declares.
#[allow(dead_code)]
fn signatures_match_the_header() {
    // Each pair of casts must unify argument by argument and in the return type.
    fn same<T>(_: T, _: T) {}
    same(ffi::eepa_abi_version as unsafe extern "C" fn() -> u32, eepa_abi_version as unsafe extern "C" fn() -> u32);
    same(ffi::eepa_version as unsafe extern "C" fn() -> _, eepa_version as unsafe extern "C" fn() -> _);
    same(ffi::eepa_last_error as unsafe extern "C" fn() -> _, eepa_last_error as unsafe extern "C" fn() -> _);
    same(ffi::eepa_status_message as unsafe extern "C" fn(_) -> _, eepa_status_message as unsafe extern "C" fn(_) -> _);
    same(ffi::eepa_default_params as unsafe extern "C" fn(_) -> _, eepa_default_params as unsafe extern "C" fn(_) -> _);
    same(ffi::eepa_prepare as unsafe extern "C" fn(_, _) -> _, eepa_prepare as unsafe extern "C" fn(_, _) -> _);
    same(ffi::eepa_history_size as unsafe extern "C" fn(_, _) -> _, eepa_history_size as unsafe extern "C" fn(_, _) -> _);
    same(ffi::eepa_history_name as unsafe extern "C" fn(_, _, _) -> _, eepa_history_name as unsafe extern "C" fn(_, _, _) -> _);
    same(ffi::eepa_history_flips as unsafe extern "C" fn(_, _, _) -> _, eepa_history_flips as unsafe extern "C" fn(_, _, _) -> _);
    same(ffi::eepa_last_error_param as unsafe extern "C" fn() -> i32, eepa_last_error_param as unsafe extern "C" fn() -> i32);
    same(
        ffi::eepa_normal_force as unsafe extern "C" fn(_, _, _, _) -> _,
        eepa_normal_force as unsafe extern "C" fn(_, _, _, _) -> _,
    );
    same(ffi::eepa_contact as unsafe extern "C" fn(_, _, _, _) -> _, eepa_contact as unsafe extern "C" fn(_, _, _, _) -> _);
    same(
        ffi::eepa_rolling_torque as unsafe extern "C" fn(_, _, _, _) -> _,
        eepa_rolling_torque as unsafe extern "C" fn(_, _, _, _) -> _,
    );
    same(
        ffi::eepa_implicit_spin_kick as unsafe extern "C" fn(_, _, _, _) -> _,
        eepa_implicit_spin_kick as unsafe extern "C" fn(_, _, _, _) -> _,
    );
    same(
        ffi::eepa_stable_timestep as unsafe extern "C" fn(_, _, _, _, _) -> _,
        eepa_stable_timestep as unsafe extern "C" fn(_, _, _, _, _) -> _,
    );
    same(
        ffi::eepa_rayleigh_time as unsafe extern "C" fn(_, _, _, _, _) -> _,
        eepa_rayleigh_time as unsafe extern "C" fn(_, _, _, _, _) -> _,
    );
}
