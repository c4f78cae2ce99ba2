//! The time step against the stable estimates of the contact laws (eepa_law::timestep): the
//! spring branch 2√(m*/k) of the stiffest branch for the spring laws, and the Rayleigh time
//! πR√(ρ/G)/(0.1631ν + 0.8766) for Hertz. A run whose step exceeds the smallest estimate gets
//! one warning naming the contact type that limits it.

use eepa_law::timestep::{rayleigh_time, spring_timestep};

use crate::scene::materials::{NormalLaws, ResolvedGran};
use crate::scene::Scene;
use crate::step::fix::Fix;
use crate::step::fixes::wall_gran::{WallGran, WallTarget};

/// One estimate: seconds and what it is.
#[derive(Clone, Debug)]
pub struct Estimate {
    pub seconds: f64,
    pub what: String,
    /// The contacts it is for.
    pub of: EstimateOf,
}

/// Which contacts an estimate is for.
#[derive(Clone, Debug, PartialEq)]
pub enum EstimateOf {
    /// Particle pairs of types (i, j), i ≤ j, 1-based.
    Pair(u32, u32),
    /// Particles of type i (1-based) against the wall of this fix ID.
    Wall(u32, String),
}

/// Smallest mass and radius per type among the particles (None for absent types).
fn per_type(scene: &Scene, ntypes: usize) -> Vec<Option<(f64, f64, f64)>> {
    let p = &scene.particles;
    let mut out: Vec<Option<(f64, f64, f64)>> = vec![None; ntypes];
    for i in 0..p.len() {
        let t = p.kind[i] as usize - 1;
        if t >= ntypes {
            continue;
        }
        let entry = out[t].get_or_insert((f64::INFINITY, f64::INFINITY, p.density[i]));
        entry.0 = entry.0.min(p.mass[i]);
        entry.1 = entry.1.min(p.radius[i]);
        entry.2 = p.density[i];
    }
    out
}

fn estimates_of(scene: &Scene, law: &ResolvedGran, wall: Option<(&str, u32)>, out: &mut Vec<Estimate>) {
    let Ok(domain) = scene.domain() else { return };
    let n = domain.ntypes;
    let types = per_type(scene, n);
    let mut counts = vec![0usize; n];
    for &t in &scene.particles.kind {
        if let Some(c) = counts.get_mut(t as usize - 1) {
            *c += 1;
        }
    }
    let contact = |i: usize, j: usize| match wall {
        None => format!("particle-particle contacts of types {i}-{j} (pair_style gran model {})", law.spec.normal.name()),
        Some((id, _)) => format!("particle-wall contacts of type {i} with fix {id} (model {})", law.spec.normal.name()),
    };
    let pairs: Vec<(usize, usize)> = match wall {
        None => (1..=n).flat_map(|i| (i..=n).map(move |j| (i, j))).collect(),
        Some(_) => (1..=n).map(|i| (i, 0)).collect(),
    };
    for (i, j) in pairs {
        let Some((mi, ri, rho)) = types[i - 1] else { continue };
        let of = match wall {
            None => EstimateOf::Pair(i as u32, j as u32),
            Some((id, _)) => EstimateOf::Wall(i as u32, id.to_string()),
        };
        let (mj, label_j) = match wall {
            // A pair of one type needs two particles of it: a lone sphere on a wall has no
            // particle-particle contact to limit its step.
            None if i == j && counts[i - 1] < 2 => continue,
            None => match types[j - 1] {
                Some((m, _, _)) => (Some(m), j),
                None => continue,
            },
            Some((_, wt)) => (None, wt as usize),
        };
        let meff = match mj {
            Some(mj) => mi * mj / (mi + mj),
            None => mi,
        };
        let idx = |table_n: usize| match wall {
            None => (i - 1) * table_n + (j - 1),
            Some(_) => i - 1,
        };
        match &law.normal {
            NormalLaws::Edinburgh { params, .. } => {
                let p = &params.values[idx(params.n)];
                let k2 = p.k1 * p.unloading_ratio;
                out.push(Estimate { seconds: 2.0 * (meff / k2).sqrt(), what: format!("{}, spring of the unloading branch 2*sqrt(m*/k2)", contact(i, label_j)), of: of.clone() });
            }
            NormalLaws::Hooke(params) => {
                let p = &params.values[idx(params.n)];
                out.push(Estimate { seconds: 2.0 * (meff / p.kn).sqrt(), what: format!("{}, spring 2*sqrt(m*/kn)", contact(i, label_j)), of: of.clone() });
            }
            NormalLaws::Eepa { laws, .. } => {
                let l = &laws.values[idx(laws.n)];
                let (m1, m2) = match mj {
                    Some(mj) => (mi, mj),
                    // A wall: m* = m, i.e. an infinitely heavy partner.
                    None => (mi, f64::INFINITY),
                };
                let e = spring_timestep(&l.normal, m1, if m2.is_finite() { m2 } else { 1e300 }, 0.01 * ri);
                out.push(Estimate { seconds: e.spring_damped, what: format!("{}, spring of the unloading branch", contact(i, label_j)), of: of.clone() });
            }
            // hooke's kn is fitted to Hertz: Hertz's bound holds.
            NormalLaws::Hertz(_) | NormalLaws::HookeFitted(_) | NormalLaws::HookeHysteresis(_) => {
                let props = &scene.properties;
                let (Ok(youngs), Ok(poisson)) = (props.per_type("youngsModulus", n, "timestep"), props.per_type("poissonsRatio", n, "timestep")) else {
                    continue;
                };
                let nu = poisson[i - 1];
                let shear = youngs[i - 1] / (2.0 * (1.0 + nu));
                out.push(Estimate { seconds: rayleigh_time(ri, rho, shear, nu), what: format!("{}, Rayleigh time", contact(i, label_j)), of: of.clone() });
            }
        }
    }
}

/// All estimates of the current set-up: the pair style's laws `pair` and those of the wall
/// fixes among `fixes`.
pub fn estimates(scene: &Scene, pair: Option<&ResolvedGran>, fixes: &[Box<dyn Fix>]) -> Vec<Estimate> {
    let mut out = Vec::new();
    if let Some(law) = pair {
        estimates_of(scene, law, None, &mut out);
    }
    for f in fixes {
        if let Some(w) = f.as_any().downcast_ref::<WallGran>() {
            let wall_types: Vec<u32> = match &w.target {
                WallTarget::Primitive { .. } => vec![w.wall_type],
                WallTarget::Mesh { mesh_ids, .. } => mesh_ids
                    .iter()
                    .filter_map(|m| scene.mesh_index(m).map(|k| scene.meshes[k].wall_type))
                    .collect(),
            };
            for (law, wt) in w.laws.iter().zip(wall_types) {
                estimates_of(scene, law, Some((&w.id, wt)), &mut out);
            }
        }
    }
    out
}

/// The warnings for the current time step (none when it is below every estimate).
pub fn check(scene: &Scene, pair: Option<&ResolvedGran>, fixes: &[Box<dyn Fix>], dt: f64) -> Vec<String> {
    let all = estimates(scene, pair, fixes);
    let Some(limit) = all.iter().filter(|e| e.seconds.is_finite()).min_by(|a, b| a.seconds.total_cmp(&b.seconds)) else {
        return Vec::new();
    };
    if dt > limit.seconds {
        vec![format!(
            "timestep {} s exceeds the stable estimate {} s of {}; the run may be unstable",
            eepa_deck::format_g(dt, 6),
            eepa_deck::format_g(limit.seconds, 3),
            limit.what
        )]
    } else {
        Vec::new()
    }
}
