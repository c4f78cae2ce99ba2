//! Computes: named measurements of the scene, read by thermo output and expressions as `c_ID`.
//! A compute implements [`Compute`]; this module has the ones the solver core needs.

use crate::scene::particles::INERTIA;
use crate::scene::Scene;

pub trait Compute {
    fn id(&self) -> &str;
    fn style(&self) -> &str;
    /// `c_ID`.
    fn scalar(&self, _scene: &Scene) -> Result<f64, String> {
        Err(format!("compute {} ({}) has no global scalar", self.id(), self.style()))
    }
    /// `c_ID[i]`, 1-based.
    fn vector(&self, _index: usize, _scene: &Scene) -> Result<f64, String> {
        Err(format!("compute {} ({}) has no global vector", self.id(), self.style()))
    }
}

/// `compute ID all erotate/sphere`: Σ ½ I ω², I = 0.4 m R² (compute_erotate_sphere.cpp).
pub struct ErotateSphere {
    pub id: String,
    pub groupbit: u32,
}

impl Compute for ErotateSphere {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "erotate/sphere"
    }
    fn scalar(&self, scene: &Scene) -> Result<f64, String> {
        let p = &scene.particles;
        let mut sum = 0.0;
        for i in 0..p.len() {
            if p.mask[i] & self.groupbit != 0 {
                let w = p.omega[i];
                sum += (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * p.radius[i] * p.radius[i] * p.mass[i];
            }
        }
        Ok(sum * (0.5 * 1.0 * INERTIA))
    }
}

/// Translational kinetic energy Σ ½ m v² of group `groupbit` (compute_ke.cpp; thermo `ke`).
pub fn kinetic_energy(scene: &Scene, groupbit: u32) -> f64 {
    let p = &scene.particles;
    let mut sum = 0.0;
    for i in 0..p.len() {
        if p.mask[i] & groupbit != 0 {
            let v = p.v[i];
            sum += p.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        }
    }
    sum * (0.5 * 1.0)
}
