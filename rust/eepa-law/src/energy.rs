//! Energies of a contact, for energy bookkeeping: the elastic energy the hysteretic law stores
//! at a state (δ, δmax), the plastic dissipation of one step of the law, and the closed forms
//! of the other springs (Hertz, linear, shear spring).
//!
//! Written in x = δ^n, the unloading/reloading line through the turning point (x_max, k1 x_max)
//! is f = k2 (x − x_p), x_p = (1 − k1/k2) x_max, zero at δp = x_p^(1/n). On it the force is the
//! derivative of the stored energy
//!
//! ```text
//! E(δ, δmax) = ∫_δp^δ k2 (s^n − x_p) ds = k2 [(δ^(n+1) − δp^(n+1)) / (n+1) − x_p (δ − δp)]   (≥ 0)
//! ```
//!
//! (½ k2 (δ − δp)² for n = 1), positive on both sides of δp: compressed above it, stretched in
//! tension below it. Moving along the line dissipates nothing; the law dissipates only where
//! δmax moves:
//!
//! - virgin loading from δmax = a to b: D = ∫_a^b k1 s^n ds − [E(b, b) − E(a, a)]
//!   = (k1/(n+1) − c) (b^(n+1) − a^(n+1)), with E(δ, δ) = c δ^(n+1);
//! - the adhesive limit from δa (where the old line meets −kadh δ^χ) down to δ: D = ∫ kadh s^χ ds
//!   over [δ, δa] + E(δa, old line) − E(δ, new line).
//!
//! Each is the exact work of the law's force along its own path minus the change of E, so a
//! closed loop dissipates its area: loading to δmax and unloading elastically dissipates
//! ½ k1 δmax² (1 − k1/k2) for n = 1, i.e. the fraction 1 − e² with e = sqrt(k1/k2).

#![allow(clippy::neg_cmp_op_on_partial_ord)] // `!(δ > 0)` also catches NaN, as in `normal`.

use crate::model::Branch;
use crate::model::NormalEnergy;
use crate::params::NormalLaw;
use crate::vector::Vec3;

/// The constants of a hysteretic normal law (the paper's Eq. 1, or LIGGGHTS'
/// `edinburgh/stiffness`): what its energies need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HystereticEnergy {
    /// k1, N/m^n.
    pub k1: f64,
    /// k2, N/m^n (≥ k1).
    pub k2: f64,
    /// kadh, N/m^χ.
    pub kadh: f64,
    /// f0, N: a constant force while touching, with potential f0·δ.
    pub f0: f64,
    /// n.
    pub n: f64,
    /// χ.
    pub chi: f64,
}

impl HystereticEnergy {
    /// The energies of the project's law.
    pub fn of_law(law: &NormalLaw) -> Self {
        let (n, chi) = law.shape.exponents();
        HystereticEnergy { k1: law.k1, k2: law.k2, kadh: law.kadh, f0: law.f0, n, chi }
    }

    #[inline]
    fn pow(&self, overlap: f64, exponent: f64) -> f64 {
        if exponent == 1.0 {
            overlap
        } else {
            overlap.powf(exponent)
        }
    }

    /// x_p = (1 − k1/k2) δmax^n, the plastic overlap to the power n.
    #[inline]
    fn plastic_pow_n(&self, max_overlap: f64) -> f64 {
        (1.0 - self.k1 / self.k2) * self.pow(max_overlap, self.n)
    }

    /// E(δ, δmax), J: the energy stored on the unloading/reloading line of δmax at overlap
    /// δ, f0·δ not included. Zero for δ ≤ 0 (no contact).
    pub fn line_energy(&self, overlap: f64, max_overlap: f64) -> f64 {
        if !(overlap > 0.0) {
            return 0.0;
        }
        let xp = self.plastic_pow_n(max_overlap.max(0.0));
        let n = self.n;
        if n == 1.0 {
            let d = overlap - xp;
            return 0.5 * self.k2 * d * d;
        }
        let dp = xp.powf(1.0 / n);
        self.k2 * ((overlap.powf(n + 1.0) - dp.powf(n + 1.0)) / (n + 1.0) - xp * (overlap - dp))
    }

    /// The elastic energy of a contact at (δ, δmax), J: the line's energy plus f0·δ.
    pub fn elastic_energy(&self, overlap: f64, max_overlap: f64) -> f64 {
        if !(overlap > 0.0) {
            return 0.0;
        }
        self.line_energy(overlap, max_overlap) + self.f0 * overlap
    }

    /// c of E(δ, δ) = c δ^(n+1): the energy stored at a point of the virgin branch.
    fn virgin_energy_factor(&self) -> f64 {
        let n = self.n;
        let q = 1.0 - self.k1 / self.k2;
        let qn = q.powf(1.0 / n);
        self.k2 * ((1.0 - qn * q) / (n + 1.0) - q * (1.0 - qn))
    }

    /// Where the unloading line of `max_overlap` meets the adhesive limit −kadh δ^χ, m: the
    /// root of k2 δ^n + kadh δ^χ = (k2 − k1) δmax^n, at or above `below` (an overlap the law
    /// found on the adhesive branch).
    fn adhesive_meeting_point(&self, max_overlap: f64, below: f64) -> f64 {
        let target = (self.k2 - self.k1) * self.pow(max_overlap, self.n);
        if self.chi == self.n {
            let x = target / (self.k2 + self.kadh);
            return if self.n == 1.0 { x } else { x.powf(1.0 / self.n) };
        }
        // χ ≠ n: the left side grows with δ; bisect [below, δmax].
        let (mut lo, mut hi) = (below.max(0.0), max_overlap.max(below));
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if self.k2 * self.pow(mid, self.n) + self.kadh * self.pow(mid, self.chi) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Energy dissipated by one evaluation of the law, J: the contact had maximum overlap
    /// `max_before`, is now at `overlap` on `branch` with maximum overlap `max_after`. Elastic
    /// and separated steps dissipate nothing; a virgin step dissipates the area between the
    /// virgin branch and the unloading lines it passes; an adhesive step the work done against
    /// the adhesive limit less the stored energy it gives up (module docs).
    pub fn plastic_dissipation(&self, max_before: f64, overlap: f64, max_after: f64, branch: Branch) -> f64 {
        match branch {
            Branch::Virgin => {
                let a = max_before.max(0.0).min(overlap);
                let pn1 = |d: f64| d * self.pow(d, self.n);
                (self.k1 / (self.n + 1.0) - self.virgin_energy_factor()) * (pn1(overlap) - pn1(a))
            }
            Branch::Adhesive => {
                let meet = self.adhesive_meeting_point(max_before, overlap).max(overlap);
                let pc1 = |d: f64| d * self.pow(d, self.chi);
                self.kadh * (pc1(meet) - pc1(overlap)) / (self.chi + 1.0) + self.line_energy(meet, max_before)
                    - self.line_energy(overlap, max_after)
            }
            Branch::Elastic | Branch::Separated => 0.0,
        }
    }
}

impl HystereticEnergy {
    /// The energy of one evaluation of the law: stored at (δ, δmax after), and dissipated
    /// from δmax before to after on `branch`.
    pub fn normal_energy(&self, overlap: f64, max_before: f64, max_after: f64, branch: Branch) -> NormalEnergy {
        NormalEnergy {
            stored: self.elastic_energy(overlap, max_after),
            plastic: self.plastic_dissipation(max_before, overlap, max_after, branch),
        }
    }
}

/// Energy of a Hertz contact of stiffness kn = 4/3 Y* sqrt(R* δ) at overlap δ, J: the integral
/// of 4/3 Y* sqrt(R*) δ^(3/2), i.e. (2/5) kn δ².
#[inline]
pub fn hertz_energy(stiffness: f64, overlap: f64) -> f64 {
    if !(overlap > 0.0) {
        return 0.0;
    }
    0.4 * stiffness * overlap * overlap
}

/// Energy of a linear spring k·δ, J.
#[inline]
pub fn linear_energy(stiffness: f64, overlap: f64) -> f64 {
    if !(overlap > 0.0) {
        return 0.0;
    }
    0.5 * stiffness * overlap * overlap
}

/// Energy of a spring of stiffness k stretched by the vector s, J: ½ k |s|² (the tangential
/// history spring with s the shear displacement; the epsd2 rolling spring with s its torque
/// and k = 1/kr).
#[inline]
pub fn spring_energy(stiffness: f64, s: Vec3) -> f64 {
    0.5 * stiffness * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::normal::{hysteresis, Linear, Power, PowerChi};
    use crate::params::NormalParams;

    fn law(n: f64, chi: Option<f64>, k1: f64, k2: f64, kadh: f64) -> NormalLaw {
        NormalParams {
            loading_stiffness: k1,
            unloading_stiffness: k2,
            adhesion_stiffness: kadh,
            overlap_exponent: n,
            adhesion_exponent: chi,
            ..NormalParams::default()
        }
        .validate()
        .unwrap()
    }

    /// Drive the law through δ(t) in many small steps: the work of its force (midpoint rule)
    /// must equal the change of stored energy plus the summed plastic dissipation.
    fn cycle_balance(law: &NormalLaw, path: &[f64], steps: usize) -> (f64, f64, f64) {
        let en = HystereticEnergy::of_law(law);
        let mut max = 0.0;
        let mut work = 0.0;
        let mut dissipated = 0.0;
        let mut prev_delta = 0.0;
        let mut prev_force = 0.0;
        let force_at = |d: f64, max: &mut f64| -> (f64, Branch) {
            let h = crate::with_shape!(law.shape, e => hysteresis(e, law, d, max));
            (h.force, h.branch)
        };
        for w in path.windows(2) {
            for s in 1..=steps {
                let d = w[0] + (w[1] - w[0]) * s as f64 / steps as f64;
                let before = max;
                let (f, branch) = force_at(d, &mut max);
                dissipated += en.plastic_dissipation(before, d, max, branch);
                work += 0.5 * (f + prev_force) * (d - prev_delta);
                prev_delta = d;
                prev_force = f;
            }
        }
        let stored = en.line_energy(prev_delta, max);
        (work, stored, dissipated)
    }

    #[test]
    fn elastic_law_stores_what_is_done_on_it() {
        let l = law(1.0, None, 1e3, 1e3, 0.0);
        let (work, stored, dissipated) = cycle_balance(&l, &[0.0, 2e-5, 1e-5], 1000);
        assert_eq!(dissipated, 0.0);
        assert!((stored - 0.5 * 1e3 * 1e-10).abs() < 1e-12 * 1e-7);
        assert!((work - stored).abs() < 1e-9 * stored, "{work} {stored}");
    }

    #[test]
    fn loading_and_elastic_unloading_dissipates_one_minus_e_squared() {
        let (k1, k2, dmax) = (1e3, 2.5e4, 1e-5);
        let l = law(1.0, None, k1, k2, 0.0);
        let (work, stored, dissipated) = cycle_balance(&l, &[0.0, dmax, 0.5e-6], 2000);
        // Unloaded to below δp = (1 − k1/k2) δmax: the line's energy is back to (nearly) zero
        // only at δp; compare the dissipation with the loop area.
        let expected = 0.5 * k1 * dmax * dmax * (1.0 - k1 / k2);
        assert!((dissipated - expected).abs() < 1e-12 * expected, "{dissipated} {expected}");
        assert!((work - stored - dissipated).abs() < 1e-6 * expected, "{work} {stored} {dissipated}");
    }

    #[test]
    fn adhesive_cycles_balance_for_every_shape() {
        let cases = [
            law(1.0, None, 1e3, 2.5e4, 600.0),
            law(1.5, None, 1e5, 2.5e6, 6e4),
            law(1.5, Some(1.2), 1e5, 2.5e6, 6e3),
            law(2.0, Some(1.0), 1e7, 1e8, 10.0),
        ];
        for l in cases {
            // Load, unload onto the adhesive branch, part, reload, unload again.
            let path = [0.0, 1e-5, 2e-6, 5e-6, 1.2e-5, 1e-9];
            let (work, stored, dissipated) = cycle_balance(&l, &path, 20_000);
            let scale = dissipated.abs() + stored;
            assert!(dissipated > 0.0, "{l:?}");
            assert!((work - stored - dissipated).abs() < 1e-6 * scale, "{l:?}: work {work} stored {stored} dissipated {dissipated}");
        }
    }

    #[test]
    fn stored_energy_is_the_integral_of_the_line() {
        // For n = 1.5 compare E with a numerical integral of the line from δp.
        let l = law(1.5, None, 1e5, 2.5e6, 0.0);
        let e = HystereticEnergy::of_law(&l);
        let (d, dmax): (f64, f64) = (3e-6, 1e-5);
        let xp = (1.0 - 1e5 / 2.5e6) * dmax.powf(1.5);
        let dp = xp.powf(1.0 / 1.5);
        let n = 100_000;
        let mut integral = 0.0;
        for k in 0..n {
            let s = dp + (d - dp) * (k as f64 + 0.5) / n as f64;
            integral += 2.5e6 * (s.powf(1.5) - xp) * (d - dp) / n as f64;
        }
        assert!((e.line_energy(d, dmax) - integral).abs() < 1e-8 * integral);
        let _ = (Linear, Power::new(1.5), PowerChi::new(1.5, 1.2));
    }

    #[test]
    fn hertz_energy_is_the_integral_of_its_force() {
        // F = kn δ with kn = c sqrt(δ): ∫ c δ^1.5 = 0.4 c δ^2.5.
        let c = 1e9;
        let d: f64 = 1e-6;
        assert!((hertz_energy(c * d.sqrt(), d) - 0.4 * c * d.powf(2.5)).abs() < 1e-15);
    }
}
