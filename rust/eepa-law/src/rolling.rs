//! Rolling friction: LIGGGHTS' `cdt` and `epsd2`, and the constant directional torque of
//! EDEM that the paper used. Each returns the torques on body i and body j, N m.

use crate::vector::{norm, remove_normal, scale, Vec3};

/// Torques on the two bodies.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RollingTorque {
    pub torque_i: Vec3,
    pub torque_j: Vec3,
}

impl RollingTorque {
    /// LIGGGHTS applies a rolling torque `r` as −r on i and +r on j.
    #[inline(always)]
    fn opposed(r: Vec3) -> Self {
        RollingTorque { torque_i: [-r[0], -r[1], -r[2]], torque_j: r }
    }
}

/// Effective lever arm R* = Ri Rj / (Ri + Rj) of LIGGGHTS' rolling models (Ri at a wall).
#[inline(always)]
pub fn effective_radius(radius_i: f64, radius_j: Option<f64>) -> f64 {
    match radius_j {
        Some(radius_j) => radius_i * radius_j / (radius_i + radius_j),
        None => radius_i,
    }
}

/// `rolling_friction cdt` (rolling_model_cdt.h): |r| = μr · kn·δ · R* along the relative spin
/// ω_rel = ωi − ωj, torsion (normal) part removed. It takes the normal force as kn·δ, not the
/// actual force: on unloading and on the adhesive branch it resists more than |Fn| would.
#[inline(always)]
pub fn cdt(
    en: Vec3,
    relative_spin: Vec3,
    normal_stiffness: f64,
    overlap: f64,
    effective_radius: f64,
    rolling_friction: f64,
) -> RollingTorque {
    let spin = norm(relative_spin);
    if !(spin > 0.0) {
        return RollingTorque::default();
    }
    // Same grouping as LIGGGHTS: rmu*kn*deltan*reff/|w|.
    let magnitude_over_spin = rolling_friction * normal_stiffness * overlap * effective_radius / spin;
    let r = remove_normal(scale(relative_spin, magnitude_over_spin), en);
    RollingTorque::opposed(r)
}

/// EDEM's default rolling friction, the paper's choice: each body gets −μr |Fn| R_k ω̂_k,
/// with its own radius as lever arm and its own spin direction (no torque while not spinning).
/// `radius_j` / `omega_j` are ignored at a wall (`None`).
#[inline(always)]
pub fn edem(
    normal_force: f64,
    rolling_friction: f64,
    radius_i: f64,
    omega_i: Vec3,
    body_j: Option<(f64, Vec3)>,
) -> RollingTorque {
    let resistance = rolling_friction * normal_force.abs();
    let own = |radius: f64, omega: Vec3| -> Vec3 {
        let spin = norm(omega);
        if spin > 0.0 {
            scale(omega, -resistance * radius / spin)
        } else {
            [0.0; 3]
        }
    };
    RollingTorque {
        torque_i: own(radius_i, omega_i),
        torque_j: match body_j {
            Some((radius_j, omega_j)) => own(radius_j, omega_j),
            None => [0.0; 3],
        },
    }
}

/// `rolling_friction epsd2` (rolling_model_epsd2.h, torsion torque off): a rotational spring
/// kr = kt R*² driven by the tangential part of the relative spin, capped at μr |Fn| R*.
/// `spring` (history, N m) holds the spring torque.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn epsd2(
    spring: &mut Vec3,
    en: Vec3,
    relative_spin: Vec3,
    tangential_stiffness: f64,
    effective_radius: f64,
    normal_force: f64,
    rolling_friction: f64,
    dt: f64,
    update: bool,
) -> RollingTorque {
    let spin = remove_normal(relative_spin, en);
    let kr = tangential_stiffness * effective_radius * effective_radius;
    let increment = scale(spin, dt * kr);
    let mut r = [spring[0] + increment[0], spring[1] + increment[1], spring[2] + increment[2]];
    let magnitude = norm(r);
    let limit = normal_force.abs() * effective_radius * rolling_friction;
    if magnitude > limit {
        r = scale(r, limit / magnitude);
    }
    if update {
        *spring = r;
    }
    RollingTorque::opposed(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cdt_with_twice_the_coefficient_matches_edem_while_loading_equal_spheres() {
        // Equal spheres, ω_j = 0, virgin branch Fn = k1 δ: cdt(2 μr) on R/2 = EDEM(μr) on R.
        let (k1, delta, radius) = (1e3, 1e-5, 5e-4);
        let omega = [0.0, 3.0, 0.0];
        let en = [0.0, 0.0, 1.0];
        let c = cdt(en, omega, k1, delta, effective_radius(radius, Some(radius)), 1.7);
        let e = edem(k1 * delta, 0.85, radius, omega, Some((radius, [0.0; 3])));
        assert!((c.torque_i[1] - e.torque_i[1]).abs() < 1e-18);
        assert_eq!(e.torque_j, [0.0; 3]);
        assert_eq!(c.torque_j[1], -c.torque_i[1]);
    }

    #[test]
    fn cdt_removes_torsion() {
        let c = cdt([0.0, 0.0, 1.0], [0.0, 0.0, 5.0], 1e3, 1e-5, 2.5e-4, 1.0);
        assert_eq!(c.torque_i, [-0.0, -0.0, -0.0]);
    }

    #[test]
    fn epsd2_spring_is_capped() {
        let mut spring = [0.0; 3];
        let r = epsd2(&mut spring, [0.0, 0.0, 1.0], [1e6, 0.0, 0.0], 1e3, 2.5e-4, 1e-2, 0.5, 1e-6, true);
        let limit = 1e-2 * 2.5e-4 * 0.5;
        assert!((norm(spring) - limit).abs() < 1e-18);
        assert_eq!(r.torque_i[0], -spring[0]);
    }
}
