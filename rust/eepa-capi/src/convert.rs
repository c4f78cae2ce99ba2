//! Between the C structs of the header and the law's Rust types, with the input checks the
//! boundary makes before any kernel runs.

use eepa_law::{Branch, FrictionLimit, Law, NormalParams, PairParams, Param, RollingModel, TangentialModel, Vec3};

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
            RollingModel::Epsd => eepa_rolling_model_EEPA_ROLLING_EPSD,
            RollingModel::EdemImplicit => eepa_rolling_model_EEPA_ROLLING_EDEM_IMPLICIT,
        } as i32,
        friction_limit: match p.friction_limit {
            FrictionLimit::Coulomb => eepa_friction_limit_EEPA_FRICTION_COULOMB,
            FrictionLimit::Eepa => eepa_friction_limit_EEPA_FRICTION_EEPA,
            FrictionLimit::Repulsive => eepa_friction_limit_EEPA_FRICTION_REPULSIVE,
        } as i32,
        tangential_damping: p.tangential_damping as i32,
        rolling_viscous_damping: p.rolling_viscous_damping,
    }
}

/// The eepa_param code of a law parameter: the numbers are the same (checked below).
fn param_code(p: Param) -> eepa_param {
    p as i32 as eepa_param
}

const _: () = {
    assert!(Param::LoadingStiffness as u32 == eepa_param_EEPA_PARAM_LOADING_STIFFNESS);
    assert!(Param::UnloadingStiffness as u32 == eepa_param_EEPA_PARAM_UNLOADING_STIFFNESS);
    assert!(Param::AdhesionStiffness as u32 == eepa_param_EEPA_PARAM_ADHESION_STIFFNESS);
    assert!(Param::OverlapExponent as u32 == eepa_param_EEPA_PARAM_OVERLAP_EXPONENT);
    assert!(Param::AdhesionExponent as u32 == eepa_param_EEPA_PARAM_ADHESION_EXPONENT);
    assert!(Param::PullOffForce as u32 == eepa_param_EEPA_PARAM_PULL_OFF_FORCE);
    assert!(Param::Restitution as u32 == eepa_param_EEPA_PARAM_RESTITUTION);
    assert!(Param::TangentialStiffnessRatio as u32 == eepa_param_EEPA_PARAM_TANGENTIAL_STIFFNESS_RATIO);
    assert!(Param::Friction as u32 == eepa_param_EEPA_PARAM_FRICTION);
    assert!(Param::RollingFriction as u32 == eepa_param_EEPA_PARAM_ROLLING_FRICTION);
    assert!(Param::TangentialModel as u32 == eepa_param_EEPA_PARAM_TANGENTIAL_MODEL);
    assert!(Param::RollingModel as u32 == eepa_param_EEPA_PARAM_ROLLING_MODEL);
    assert!(Param::FrictionLimit as u32 == eepa_param_EEPA_PARAM_FRICTION_LIMIT);
    assert!(Param::TangentialDamping as u32 == eepa_param_EEPA_PARAM_TANGENTIAL_DAMPING);
    assert!(Param::RollingViscousDamping as u32 == eepa_param_EEPA_PARAM_ROLLING_VISCOUS_DAMPING);
};

fn params_from_c(c: &eepa_params) -> Result<PairParams, Error> {
    let bad_enum = |param: Param, value: i32, allowed: &str| {
        Error::InvalidParam(
            param_code(param),
            format!("parameter {} = {value} is invalid: must be one of {allowed}", param.name()),
        )
    };
    let tangential = match c.tangential_model as u32 {
        eepa_tangential_model_EEPA_TANGENTIAL_OFF => TangentialModel::Off,
        eepa_tangential_model_EEPA_TANGENTIAL_HISTORY => TangentialModel::History,
        eepa_tangential_model_EEPA_TANGENTIAL_NO_HISTORY => TangentialModel::NoHistory,
        _ => return Err(bad_enum(Param::TangentialModel, c.tangential_model, "0 (off), 1 (history), 2 (no_history)")),
    };
    let rolling = match c.rolling_model as u32 {
        eepa_rolling_model_EEPA_ROLLING_OFF => RollingModel::Off,
        eepa_rolling_model_EEPA_ROLLING_CDT => RollingModel::Cdt,
        eepa_rolling_model_EEPA_ROLLING_EDEM => RollingModel::Edem,
        eepa_rolling_model_EEPA_ROLLING_EPSD2 => RollingModel::Epsd2,
        eepa_rolling_model_EEPA_ROLLING_EDEM_IMPLICIT => RollingModel::EdemImplicit,
        eepa_rolling_model_EEPA_ROLLING_EPSD => RollingModel::Epsd,
        _ => return Err(bad_enum(Param::RollingModel, c.rolling_model, "0 (off), 1 (cdt), 2 (edem), 3 (epsd2), 4 (edem/implicit), 5 (epsd)")),
    };
    let friction_limit = match c.friction_limit as u32 {
        eepa_friction_limit_EEPA_FRICTION_COULOMB => FrictionLimit::Coulomb,
        eepa_friction_limit_EEPA_FRICTION_EEPA => FrictionLimit::Eepa,
        eepa_friction_limit_EEPA_FRICTION_REPULSIVE => FrictionLimit::Repulsive,
        _ => return Err(bad_enum(Param::FrictionLimit, c.friction_limit, "0 (coulomb), 1 (eepa), 2 (repulsive)")),
    };
    if c.tangential_damping != 0 && c.tangential_damping != 1 {
        return Err(bad_enum(Param::TangentialDamping, c.tangential_damping, "0, 1"));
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
        rolling_viscous_damping: c.rolling_viscous_damping,
        tangential,
        rolling,
        friction_limit,
        tangential_damping: c.tangential_damping == 1,
    })
}

// The validated law lives in eepa_prepared's `law` doubles: they must hold it.
const LAW_DOUBLES: usize = EEPA_PREPARED_LAW_DOUBLES as usize;
const _: () = assert!(std::mem::size_of::<Law>() <= std::mem::size_of::<[f64; LAW_DOUBLES]>());
const _: () = assert!(std::mem::align_of::<Law>() <= std::mem::align_of::<f64>());

/// Validate once and keep the law: the only way to an eepa_prepared with the magic mark.
pub fn prepared_from_params(c: &eepa_params) -> Result<eepa_prepared, Error> {
    let law = params_from_c(c)?
        .validate()
        .map_err(|e| Error::InvalidParam(param_code(e.parameter), e.to_string()))?;
    let mut out = eepa_prepared { history_size: law.layout().len() as u32, magic: MAGIC, law: [0.0; LAW_DOUBLES] };
    // SAFETY: `law` is an array of doubles, aligned for f64 and large enough for a Law (both
    // asserted above); ptr::write stores the Law without reading what was there.
    unsafe { std::ptr::write(out.law.as_mut_ptr().cast::<Law>(), law) };
    Ok(out)
}

pub unsafe fn checked_prepared<'a>(ptr: *const eepa_prepared) -> Result<&'a eepa_prepared, Error> {
    // SAFETY: null is checked; otherwise the header requires a valid eepa_prepared.
    let prepared = unsafe { ptr.as_ref() }.ok_or(Error::NullPointer("prepared"))?;
    if prepared.magic != MAGIC {
        return Err(Error::NotPrepared);
    }
    Ok(prepared)
}

/// The validated law a prepared struct keeps: no validation or derivation again, cheap
/// enough for every contact.
#[inline(always)]
pub unsafe fn law_of<'a>(ptr: *const eepa_prepared) -> Result<(&'a Law, u32), Error> {
    // SAFETY: as checked_prepared.
    let prepared = unsafe { checked_prepared(ptr) }?;
    // SAFETY: only prepared_from_params writes the magic mark, and it writes a Law into `law`
    // with it; a copy of the struct copies those bytes, and the header forbids writing them.
    let law = unsafe { &*prepared.law.as_ptr().cast::<Law>() };
    Ok((law, prepared.history_size))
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

pub fn check_positive(name: &str, value: f64) -> Result<(), Error> {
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
    check_finite("input.mass_i", i.mass_i)?;
    check_finite("input.mass_j", i.mass_j)?;
    check_vec("input.omega_i", i.omega_i)?;
    check_vec("input.omega_j", i.omega_j)?;
    check_finite("input.dt", i.dt)
}
