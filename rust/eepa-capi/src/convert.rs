//! Between the C structs of the header and the law's Rust types, with the input checks the
//! boundary makes before any kernel runs.

use std::ffi::{c_char, CStr};

use eepa_law::{Branch, FrictionLimit, Law, NormalLaw, NormalParams, PairParams, RollingModel, Shape, TangentialModel, Vec3};

use crate::ffi::*;
use crate::guard::Error;

/// "EEPA" in ASCII: marks an eepa_prepared that eepa_prepare filled.
const MAGIC: u32 = 0x4545_5041;

pub fn params_to_c(p: &PairParams) -> eepa_params {
    eepa_params {
        loading_stiffness: p.normal.loading_stiffness,
        unloading_stiffness: p.normal.unloading_stiffness,
        adhesion_stiffness: p.normal.adhesion_stiffness,
        overlap_exponent: p.normal.overlap_exponent,
        adhesion_exponent: p.normal.adhesion_exponent.unwrap_or(0.0),
        pull_off_force: p.normal.pull_off_force,
        restitution: p.normal.restitution,
        tangential_stiffness_ratio: p.tangential_stiffness_ratio,
        friction: p.friction,
        rolling_friction: p.rolling_friction,
        tangential_model: match p.tangential {
            TangentialModel::Off => eepa_tangential_model_EEPA_TANGENTIAL_OFF,
            TangentialModel::History => eepa_tangential_model_EEPA_TANGENTIAL_HISTORY,
            TangentialModel::NoHistory => eepa_tangential_model_EEPA_TANGENTIAL_NO_HISTORY,
        } as i32,
        rolling_model: match p.rolling {
            RollingModel::Off => eepa_rolling_model_EEPA_ROLLING_OFF,
            RollingModel::Cdt => eepa_rolling_model_EEPA_ROLLING_CDT,
            RollingModel::Edem => eepa_rolling_model_EEPA_ROLLING_EDEM,
            RollingModel::Epsd2 => eepa_rolling_model_EEPA_ROLLING_EPSD2,
        } as i32,
        friction_limit: match p.friction_limit {
            FrictionLimit::Coulomb => eepa_friction_limit_EEPA_FRICTION_COULOMB,
            FrictionLimit::Eepa => eepa_friction_limit_EEPA_FRICTION_EEPA,
        } as i32,
        tangential_damping: p.tangential_damping as i32,
    }
}

fn params_from_c(c: &eepa_params) -> Result<PairParams, Error> {
    let bad_enum = |name: &str, value: i32, allowed: &str| {
        Error::InvalidParam(format!("parameter {name} = {value} is invalid: must be one of {allowed}"))
    };
    let tangential = match c.tangential_model as u32 {
        eepa_tangential_model_EEPA_TANGENTIAL_OFF => TangentialModel::Off,
        eepa_tangential_model_EEPA_TANGENTIAL_HISTORY => TangentialModel::History,
        eepa_tangential_model_EEPA_TANGENTIAL_NO_HISTORY => TangentialModel::NoHistory,
        _ => return Err(bad_enum("tangential_model", c.tangential_model, "0 (off), 1 (history), 2 (no_history)")),
    };
    let rolling = match c.rolling_model as u32 {
        eepa_rolling_model_EEPA_ROLLING_OFF => RollingModel::Off,
        eepa_rolling_model_EEPA_ROLLING_CDT => RollingModel::Cdt,
        eepa_rolling_model_EEPA_ROLLING_EDEM => RollingModel::Edem,
        eepa_rolling_model_EEPA_ROLLING_EPSD2 => RollingModel::Epsd2,
        _ => return Err(bad_enum("rolling_model", c.rolling_model, "0 (off), 1 (cdt), 2 (edem), 3 (epsd2)")),
    };
    let friction_limit = match c.friction_limit as u32 {
        eepa_friction_limit_EEPA_FRICTION_COULOMB => FrictionLimit::Coulomb,
        eepa_friction_limit_EEPA_FRICTION_EEPA => FrictionLimit::Eepa,
        _ => return Err(bad_enum("friction_limit", c.friction_limit, "0 (coulomb), 1 (eepa)")),
    };
    if c.tangential_damping != 0 && c.tangential_damping != 1 {
        return Err(bad_enum("tangential_damping", c.tangential_damping, "0, 1"));
    }
    Ok(PairParams {
        normal: NormalParams {
            loading_stiffness: c.loading_stiffness,
            unloading_stiffness: c.unloading_stiffness,
            adhesion_stiffness: c.adhesion_stiffness,
            overlap_exponent: c.overlap_exponent,
            // 0 means "same as n" in the header.
            adhesion_exponent: if c.adhesion_exponent == 0.0 { None } else { Some(c.adhesion_exponent) },
            pull_off_force: c.pull_off_force,
            restitution: c.restitution,
        },
        tangential_stiffness_ratio: c.tangential_stiffness_ratio,
        friction: c.friction,
        rolling_friction: c.rolling_friction,
        tangential,
        rolling,
        friction_limit,
        tangential_damping: c.tangential_damping == 1,
    })
}

/// Validate and derive: the only way to an eepa_prepared with the magic mark.
pub fn prepared_from_params(c: &eepa_params) -> Result<eepa_prepared, Error> {
    let law = params_from_c(c)?.validate().map_err(|e| Error::InvalidParam(e.to_string()))?;
    let (n, chi) = match law.normal.shape {
        Shape::Linear => (1.0, 1.0),
        Shape::Power { n } => (n, n),
        Shape::PowerChi { n, chi } => (n, chi),
    };
    Ok(eepa_prepared {
        params: *c,
        adhesion_exponent: chi,
        damping_factor: law.normal.damping_factor,
        adhesive_update: law.normal.adhesive_update,
        inverse_exponent: 1.0 / n,
        history_size: law.history_layout().len() as u32,
        magic: MAGIC,
    })
}

pub unsafe fn checked_prepared<'a>(ptr: *const eepa_prepared) -> Result<&'a eepa_prepared, Error> {
    // SAFETY: null is checked; otherwise the header requires a valid eepa_prepared.
    let prepared = unsafe { ptr.as_ref() }.ok_or(Error::NullPointer("prepared"))?;
    if prepared.magic != MAGIC {
        return Err(Error::NotPrepared);
    }
    Ok(prepared)
}

/// The normal law of a prepared struct, without validating again (it was validated when the
/// magic mark was written): field copies and two compares, cheap enough for every contact.
#[inline(always)]
pub fn normal_law_from_prepared(p: &eepa_prepared) -> NormalLaw {
    let c = &p.params;
    let n = c.overlap_exponent;
    let chi = p.adhesion_exponent;
    let shape = if n == 1.0 && chi == 1.0 {
        Shape::Linear
    } else if chi == n {
        Shape::Power { n }
    } else {
        Shape::PowerChi { n, chi }
    };
    NormalLaw {
        k1: c.loading_stiffness,
        k2: c.unloading_stiffness,
        kadh: c.adhesion_stiffness,
        f0: c.pull_off_force,
        shape,
        damping_factor: p.damping_factor,
        adhesive_update: p.adhesive_update,
    }
}

/// The whole law of a prepared struct. The sub-model codes were checked by eepa_prepare; the
/// fallbacks below are never taken for a struct it filled.
#[inline]
pub fn law_from_prepared(p: &eepa_prepared) -> Law {
    let c = &p.params;
    let tangential = match c.tangential_model as u32 {
        eepa_tangential_model_EEPA_TANGENTIAL_HISTORY => TangentialModel::History,
        eepa_tangential_model_EEPA_TANGENTIAL_NO_HISTORY => TangentialModel::NoHistory,
        _ => TangentialModel::Off,
    };
    let rolling = match c.rolling_model as u32 {
        eepa_rolling_model_EEPA_ROLLING_CDT => RollingModel::Cdt,
        eepa_rolling_model_EEPA_ROLLING_EDEM => RollingModel::Edem,
        eepa_rolling_model_EEPA_ROLLING_EPSD2 => RollingModel::Epsd2,
        _ => RollingModel::Off,
    };
    let friction_limit = if c.friction_limit as u32 == eepa_friction_limit_EEPA_FRICTION_EEPA {
        FrictionLimit::Eepa
    } else {
        FrictionLimit::Coulomb
    };
    let normal = normal_law_from_prepared(p);
    Law {
        params: PairParams {
            normal: NormalParams {
                loading_stiffness: c.loading_stiffness,
                unloading_stiffness: c.unloading_stiffness,
                adhesion_stiffness: c.adhesion_stiffness,
                overlap_exponent: c.overlap_exponent,
                adhesion_exponent: Some(p.adhesion_exponent),
                pull_off_force: c.pull_off_force,
                restitution: c.restitution,
            },
            tangential_stiffness_ratio: c.tangential_stiffness_ratio,
            friction: c.friction,
            rolling_friction: c.rolling_friction,
            tangential,
            rolling,
            friction_limit,
            tangential_damping: c.tangential_damping != 0,
        },
        normal,
    }
}

pub fn branch_code(b: Branch) -> i32 {
    b as i32
}

pub fn check_finite(name: &str, value: f64) -> Result<(), Error> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::InvalidInput(format!("{name} = {value} is not a finite number")))
    }
}

pub fn vec_finite(v: Vec3) -> bool {
    eepa_law::vector::is_finite(v)
}

fn check_vec(name: &str, v: Vec3) -> Result<(), Error> {
    // Hot path: one test; the component is named (and its name formatted) only on failure.
    if vec_finite(v) {
        return Ok(());
    }
    for (k, value) in v.iter().enumerate() {
        check_finite(&format!("{name}[{k}]"), *value)?;
    }
    Ok(())
}

fn check_positive(name: &str, value: f64) -> Result<(), Error> {
    check_finite(name, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidInput(format!("{name} = {value:e} must be > 0")))
    }
}

pub fn check_max_overlap(max_overlap: f64) -> Result<(), Error> {
    if max_overlap.is_finite() && max_overlap >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidInput(format!("history[0] (max_overlap) = {max_overlap} must be a finite number >= 0")))
    }
}

pub fn check_contact_input(i: &eepa_contact_input) -> Result<(), Error> {
    check_vec("input.delta", i.delta)?;
    check_positive("input.radius_i", i.radius_i)?;
    check_positive("input.radius_j", i.radius_j)?;
    check_positive("input.mass_i", i.mass_i)?;
    check_positive("input.mass_j", i.mass_j)?;
    check_vec("input.velocity_i", i.velocity_i)?;
    check_vec("input.velocity_j", i.velocity_j)?;
    check_vec("input.omega_i", i.omega_i)?;
    check_vec("input.omega_j", i.omega_j)?;
    check_positive("input.dt", i.dt)
}

pub fn check_rolling_input(i: &eepa_rolling_input) -> Result<(), Error> {
    check_vec("input.normal", i.normal)?;
    check_finite("input.overlap", i.overlap)?;
    check_finite("input.normal_force", i.normal_force)?;
    check_finite("input.normal_stiffness", i.normal_stiffness)?;
    check_finite("input.tangential_stiffness", i.tangential_stiffness)?;
    check_positive("input.radius_i", i.radius_i)?;
    check_finite("input.radius_j", i.radius_j)?;
    check_vec("input.omega_i", i.omega_i)?;
    check_vec("input.omega_j", i.omega_j)?;
    check_finite("input.dt", i.dt)
}

/// Static C strings of the history names (eepa_history_name hands out pointers to them).
pub fn history_name_ptr(label: &str) -> *const c_char {
    const NAMES: [&CStr; 7] = [
        c"max_overlap [m]",
        c"shear_x [m]",
        c"shear_y [m]",
        c"shear_z [m]",
        c"rolling_torque_x [N m]",
        c"rolling_torque_y [N m]",
        c"rolling_torque_z [N m]",
    ];
    NAMES.iter().find(|c| c.to_bytes() == label.as_bytes()).copied().unwrap_or(c"unknown").as_ptr()
}

