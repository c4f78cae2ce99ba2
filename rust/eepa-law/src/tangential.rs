//! Tangential force: LIGGGHTS' `tangential history` (incremental spring, Coulomb limit) and
//! `tangential no_history` (viscous, Coulomb limit), and what each declares as a sub-model
//! (history, stored energy). The friction limit itself (μ|Fn| or the EEPA form) comes from
//! the normal model ([`crate::model::NormalContact::friction_normal_force`]).

use crate::energy::spring_energy;
use crate::model::HistoryValue;
use crate::params::TangentialModel;
use crate::vector::{dot, norm, Vec3};

/// `tangential history`'s shear displacement: a vector in the tangent plane, so it changes
/// sign seen from the other body.
const SHEAR: [HistoryValue; 3] = [
    HistoryValue { label: c"shear_x [m]", flips_on_swap: true },
    HistoryValue { label: c"shear_y [m]", flips_on_swap: true },
    HistoryValue { label: c"shear_z [m]", flips_on_swap: true },
];

impl TangentialModel {
    /// The model's history doubles: the shear displacement for `history`, none otherwise.
    pub const fn history(self) -> &'static [HistoryValue] {
        match self {
            TangentialModel::History => &SHEAR,
            TangentialModel::Off | TangentialModel::NoHistory => &[],
        }
    }

    /// Energy the tangential spring stores, J: ½ kt |s|² for `history` (`history` is the
    /// model's share, `tangential_stiffness` kt in N/m), nothing for the viscous models.
    pub fn stored_energy(self, tangential_stiffness: f64, history: &[f64]) -> f64 {
        match self {
            TangentialModel::History => spring_energy(tangential_stiffness, [history[0], history[1], history[2]]),
            TangentialModel::Off | TangentialModel::NoHistory => 0.0,
        }
    }
}

/// Tangential force on body i, N, and whether the friction limit was active.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangential {
    pub force: Vec3,
    pub sliding: bool,
}

/// Incremental shear spring. `shear` (history, m) is advanced by the relative tangential
/// velocity at the contact point `vtr` over `dt` and projected back onto the current tangent
/// plane (the contact rotates), then Ft = −kt·shear is capped at `friction_limit` (N). While
/// sliding, the spring is shortened so that it holds exactly the capped force; while sticking,
/// viscous damping −γt·vtr is added. `update` false evaluates without touching history
/// (LIGGGHTS' `shearupdate` off).
#[inline(always)]
pub fn history_spring(
    shear: &mut Vec3,
    en: Vec3,
    vtr: Vec3,
    dt: f64,
    kt: f64,
    gammat: f64,
    friction_limit: f64,
    update: bool,
) -> Tangential {
    if update {
        shear[0] += vtr[0] * dt;
        shear[1] += vtr[1] * dt;
        shear[2] += vtr[2] * dt;
        // Rotate onto the tangent plane by removing the normal part.
        let along = dot(*shear, en);
        shear[0] -= along * en[0];
        shear[1] -= along * en[1];
        shear[2] -= along * en[2];
    }
    // While the spring clearly sticks (kt²|s|² below (1 − 1e-12) of the squared limit) the
    // sticking branch needs no |s|: skip the square root. The margin keeps every decision
    // where LIGGGHTS' kt|s| > limit takes it, so the result is the same bit for bit.
    let shear_sq = shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2];
    if kt * kt * shear_sq < friction_limit * friction_limit * (1.0 - 1e-12) {
        let force = [
            -(kt * shear[0]) - gammat * vtr[0],
            -(kt * shear[1]) - gammat * vtr[1],
            -(kt * shear[2]) - gammat * vtr[2],
        ];
        return Tangential { force, sliding: false };
    }
    let shear_length = shear_sq.sqrt();
    let mut force = [-(kt * shear[0]), -(kt * shear[1]), -(kt * shear[2])];
    let spring_force = kt * shear_length;
    if spring_force > friction_limit {
        if shear_length != 0.0 {
            let ratio = friction_limit / spring_force;
            force = [force[0] * ratio, force[1] * ratio, force[2] * ratio];
            if update {
                *shear = [-force[0] / kt, -force[1] / kt, -force[2] / kt];
            }
        } else {
            force = [0.0; 3];
        }
        Tangential { force, sliding: true }
    } else {
        force[0] -= gammat * vtr[0];
        force[1] -= gammat * vtr[1];
        force[2] -= gammat * vtr[2];
        Tangential { force, sliding: false }
    }
}

/// Viscous tangential force −γ·vtr with γ reduced so that |Ft| ≤ `friction_limit`.
#[inline(always)]
pub fn viscous(vtr: Vec3, gammat: f64, friction_limit: f64) -> Tangential {
    let speed = norm(vtr);
    let (gamma, sliding) =
        if friction_limit < gammat * speed { (friction_limit / speed, true) } else { (gammat, false) };
    Tangential { force: [-gamma * vtr[0], -gamma * vtr[1], -gamma * vtr[2]], sliding }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sticking_spring_is_minus_kt_times_displacement() {
        let mut shear = [0.0; 3];
        let t = history_spring(&mut shear, [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], 1e-6, 100.0, 0.0, 1.0, true);
        assert_eq!(shear, [1e-6, 0.0, 0.0]);
        assert_eq!(t.force, [-(100.0 * 1e-6), -0.0, -0.0]);
        assert!(!t.sliding);
    }

    #[test]
    fn sliding_caps_force_and_shortens_the_spring() {
        let mut shear = [1.0, 0.0, 0.0];
        let t = history_spring(&mut shear, [0.0, 0.0, 1.0], [0.0; 3], 1e-6, 10.0, 0.0, 2.0, true);
        assert!(t.sliding);
        assert_eq!(t.force, [-2.0, 0.0, 0.0]);
        assert_eq!(shear, [0.2, 0.0, 0.0]);
    }

    #[test]
    fn shear_is_projected_onto_the_new_tangent_plane() {
        let mut shear = [1e-6, 0.0, 1e-6];
        history_spring(&mut shear, [0.0, 0.0, 1.0], [0.0; 3], 1e-6, 10.0, 0.0, 1.0, true);
        assert_eq!(shear, [1e-6, 0.0, 0.0]);
    }

    /// tangential_model_history.h written out plainly, without the sticking shortcut.
    fn reference(shear: &mut Vec3, en: Vec3, vtr: Vec3, dt: f64, kt: f64, gammat: f64, limit: f64, update: bool) -> Tangential {
        if update {
            for k in 0..3 {
                shear[k] += vtr[k] * dt;
            }
            let along = dot(*shear, en);
            for k in 0..3 {
                shear[k] -= along * en[k];
            }
        }
        let shrmag = norm(*shear);
        let mut f = [-(kt * shear[0]), -(kt * shear[1]), -(kt * shear[2])];
        if kt * shrmag > limit {
            if shrmag != 0.0 {
                let ratio = limit / (kt * shrmag);
                f = [f[0] * ratio, f[1] * ratio, f[2] * ratio];
                if update {
                    *shear = [-f[0] / kt, -f[1] / kt, -f[2] / kt];
                }
            } else {
                f = [0.0; 3];
            }
            Tangential { force: f, sliding: true }
        } else {
            Tangential { force: [f[0] - gammat * vtr[0], f[1] - gammat * vtr[1], f[2] - gammat * vtr[2]], sliding: false }
        }
    }

    #[test]
    fn sticking_shortcut_equals_liggghts_plain_form() {
        // Sticking, sliding, zero friction, and the sliding boundary.
        let en = [0.0, 0.6, 0.8];
        let cases = [
            ([1e-6, -2e-6, 1.5e-6], [0.01, -0.02, 0.005], 1e3, 0.5, 1.0),
            ([1e-4, -2e-4, 1.5e-4], [0.01, -0.02, 0.005], 1e3, 0.5, 1e-3),
            ([1e-6, 0.0, 0.0], [0.0; 3], 1e3, 0.5, 0.0),
            ([0.0; 3], [0.0; 3], 1e3, 0.5, 0.0),
            ([1e-6, 0.0, 0.0], [0.0; 3], 1e3, 0.0, 1e-3),
        ];
        for (shear0, vtr, kt, gammat, limit) in cases {
            for update in [false, true] {
                let (mut a, mut b) = (shear0, shear0);
                let ta = history_spring(&mut a, en, vtr, 1e-6, kt, gammat, limit, update);
                let tb = reference(&mut b, en, vtr, 1e-6, kt, gammat, limit, update);
                assert_eq!(ta, tb, "{shear0:?} {limit}");
                assert_eq!(a, b);
            }
        }
    }

    #[test]
    fn zero_friction_limit_gives_no_force() {
        let mut shear = [0.0; 3];
        let t = history_spring(&mut shear, [0.0, 0.0, 1.0], [0.0; 3], 1e-6, 10.0, 0.0, 0.0, true);
        assert_eq!(t.force, [0.0; 3]);
        let v = viscous([0.0; 3], 1.0, 0.0);
        assert_eq!(v.force, [-0.0; 3]);
    }
}
