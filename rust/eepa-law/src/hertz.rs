//! Hertz–Mindlin without adhesion, as LIGGGHTS' `model hertz tangential history` computes it:
//! the paper's particle–wall contact (and usable particle–particle).
//!
//! kn = 4/3 Y* sqrt(R* δ), kt = 8 G* sqrt(R* δ), γn = −2 sqrt(5/6) β sqrt(2 Y* sqrt(R* δ) m*),
//! γt = −2 sqrt(5/6) β sqrt(kt m*), β = ln e / sqrt(ln² e + π²), Fn = kn δ − γn vn.

use std::f64::consts::PI;

use crate::contact::{assemble, Bodies, ContactForces, Kinematics};
use crate::normal::{Branch, NormalForce};
use crate::params::{ParamError, RollingModel};
use crate::rolling::{self, RollingTorque};
use crate::tangential;
use crate::vector::Vec3;

/// One side of a Hertz contact: a particle type or a wall type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// E, Pa.
    pub youngs_modulus: f64,
    /// ν.
    pub poisson_ratio: f64,
}

/// Hertz–Mindlin parameters of one type pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HertzParams {
    pub material_i: Material,
    pub material_j: Material,
    /// e in (0, 1].
    pub restitution: f64,
    /// μ ≥ 0.
    pub friction: f64,
    /// μr ≥ 0.
    pub rolling_friction: f64,
    pub rolling: RollingModel,
    /// LIGGGHTS' `tangential_damping` (default on).
    pub tangential_damping: bool,
}

/// Validated Hertz constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HertzLaw {
    pub params: HertzParams,
    /// Y* = 1 / ((1 − νi²)/Ei + (1 − νj²)/Ej), Pa.
    pub effective_youngs_modulus: f64,
    /// G* = 1 / (2(2 − νi)(1 + νi)/Ei + 2(2 − νj)(1 + νj)/Ej), Pa.
    pub effective_shear_modulus: f64,
    /// β = ln e / sqrt(ln² e + π²) (≤ 0).
    pub damping_ratio: f64,
}

impl HertzParams {
    pub fn validate(&self) -> Result<HertzLaw, ParamError> {
        let bad = |parameter: &'static str, value: f64, rule: &str| {
            Err(ParamError { parameter, value, rule: rule.to_string() })
        };
        for (name_e, name_nu, m) in [
            ("youngs_modulus_i", "poisson_ratio_i", self.material_i),
            ("youngs_modulus_j", "poisson_ratio_j", self.material_j),
        ] {
            if !(m.youngs_modulus.is_finite() && m.youngs_modulus > 0.0) {
                return bad(name_e, m.youngs_modulus, "must be a finite number > 0");
            }
            if !(m.poisson_ratio.is_finite() && m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5) {
                return bad(name_nu, m.poisson_ratio, "must be in (-1, 0.5)");
            }
        }
        let e = self.restitution;
        if !(e.is_finite() && e > 0.0 && e <= 1.0) {
            return bad("restitution", e, "must be in (0, 1]");
        }
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return bad("friction", self.friction, "must be a finite number >= 0");
        }
        if !(self.rolling_friction.is_finite() && self.rolling_friction >= 0.0) {
            return bad("rolling_friction", self.rolling_friction, "must be a finite number >= 0");
        }
        let (mi, mj) = (self.material_i, self.material_j);
        let (ei, vi, ej, vj) = (mi.youngs_modulus, mi.poisson_ratio, mj.youngs_modulus, mj.poisson_ratio);
        let log_e = e.ln();
        Ok(HertzLaw {
            params: *self,
            effective_youngs_modulus: 1.0 / ((1.0 - vi * vi) / ei + (1.0 - vj * vj) / ej),
            effective_shear_modulus: 1.0 / (2.0 * (2.0 - vi) * (1.0 + vi) / ei + 2.0 * (2.0 - vj) * (1.0 + vj) / ej),
            damping_ratio: log_e / (log_e * log_e + PI * PI).sqrt(),
        })
    }
}

const SQRT_FIVE_OVER_SIX: f64 = 0.912_870_929_175_276_9;

/// Normal Hertz force and the stiffnesses and damping coefficients of the contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HertzNormal {
    pub normal: NormalForce,
    /// kt = 8 G* sqrt(R* δ), N/m.
    pub tangential_stiffness: f64,
    /// γt, kg/s.
    pub tangential_damping: f64,
}

#[inline(always)]
pub fn hertz_normal(law: &HertzLaw, effective_radius: f64, effective_mass: f64, overlap: f64, normal_velocity: f64) -> HertzNormal {
    let sqrtval = (effective_radius * overlap).sqrt();
    let sn = 2.0 * law.effective_youngs_modulus * sqrtval;
    let st = 8.0 * law.effective_shear_modulus * sqrtval;
    let kn = 4.0 / 3.0 * law.effective_youngs_modulus * sqrtval;
    let gamman = -2.0 * SQRT_FIVE_OVER_SIX * law.damping_ratio * (sn * effective_mass).sqrt();
    let gammat = if law.params.tangential_damping {
        -2.0 * SQRT_FIVE_OVER_SIX * law.damping_ratio * (st * effective_mass).sqrt()
    } else {
        0.0
    };
    let contact = kn * overlap;
    let force = -gamman * normal_velocity + contact;
    HertzNormal {
        normal: NormalForce {
            force,
            elastic_force: contact,
            adhesion: 0.0,
            stiffness: kn,
            damping: gamman,
            branch: Branch::Elastic,
        },
        tangential_stiffness: st,
        tangential_damping: gammat,
    }
}

/// A sphere (radius `bodies.radius_i`, mass `mass_i`) against a wall, `tangential history`.
/// `history` = shear (3 doubles), then the epsd2 rolling spring (3 more) if that model is on.
#[inline(always)]
pub fn wall_contact(law: &HertzLaw, kin: &Kinematics, bodies: &Bodies, mass_i: f64, dt: f64, history: &mut [f64], update: bool) -> ContactForces {
    let reff = bodies.radius_i;
    let h = hertz_normal(law, reff, mass_i, kin.overlap, kin.normal_velocity);
    let friction_limit = law.params.friction * h.normal.force.abs();
    let shear: &mut Vec3 = (&mut history[0..3]).try_into().expect("wall history holds the shear");
    let tangential = tangential::history_spring(
        shear,
        kin.en,
        kin.tangential_velocity,
        dt,
        h.tangential_stiffness,
        h.tangential_damping,
        friction_limit,
        update,
    );
    let p = &law.params;
    let rolling = match p.rolling {
        RollingModel::Off => RollingTorque::default(),
        RollingModel::Cdt => rolling::cdt(kin.en, kin.contact_spin, h.normal.stiffness, kin.overlap, reff, p.rolling_friction),
        RollingModel::Edem => rolling::edem(h.normal.force, p.rolling_friction, reff, bodies.omega_i, None),
        RollingModel::Epsd2 => {
            let spring: &mut Vec3 = (&mut history[3..6]).try_into().expect("wall history holds the spring");
            rolling::epsd2(spring, kin.en, kin.contact_spin, h.tangential_stiffness, reff, h.normal.force, p.rolling_friction, dt, update)
        }
    };
    let mut forces = assemble(kin, h.normal, tangential, rolling);
    forces.torque_j = [0.0; 3];
    forces
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_wall() -> HertzLaw {
        let m = Material { youngs_modulus: 2.6e10, poisson_ratio: 0.3 };
        HertzParams {
            material_i: m,
            material_j: m,
            restitution: 0.5,
            friction: 0.4,
            rolling_friction: 0.0,
            rolling: RollingModel::Off,
            tangential_damping: true,
        }
        .validate()
        .unwrap()
    }

    #[test]
    fn hertz_force_is_four_thirds_y_sqrt_r_delta_cubed() {
        let law = paper_wall();
        let (r, d) = (5e-4, 1e-6);
        let h = hertz_normal(&law, r, 1e-6, d, 0.0);
        let expected = 4.0 / 3.0 * law.effective_youngs_modulus * (r * d * d * d).sqrt();
        assert!((h.normal.force - expected).abs() < 1e-12 * expected);
        // Y* of two equal materials: E / (2 (1 − ν²)).
        assert!((law.effective_youngs_modulus - 2.6e10 / (2.0 * 0.91)).abs() < 1.0);
    }

    #[test]
    fn approach_is_damped_repulsively() {
        let law = paper_wall();
        let h = hertz_normal(&law, 5e-4, 1e-6, 1e-6, -0.1);
        assert!(h.normal.damping > 0.0);
        assert!(h.normal.force > h.normal.elastic_force);
    }

    #[test]
    fn invalid_poisson_ratio_is_named() {
        let mut p = paper_wall().params;
        p.material_j.poisson_ratio = 0.5;
        assert_eq!(p.validate().unwrap_err().parameter, "poisson_ratio_j");
    }
}
