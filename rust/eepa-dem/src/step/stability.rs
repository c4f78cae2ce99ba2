//! The instability detector: stops a run as soon as a contact overlaps by more than
//! [`MAX_OVERLAP_FRACTION`] of the smaller radius, naming the step, the particles, the overlap
//! and the time step against the smallest stable estimate (`timestep::estimates`).
//!
//! Why overlaps: above a contact's stable step, velocity Verlet amplifies the contact's
//! oscillation geometrically (by 2.4 per step at 1.1 × 2√(m*/k) for a linear spring, faster
//! above), so some overlap passes any fixed fraction of the radius within a few steps,
//! hundreds of steps before a value overflows into the NaN the finiteness check would see.
//! The limit is the geometric one (the smaller sphere's centre reaches the other's surface, a
//! sphere's centre reaches the wall), which no stable run comes near: the paper's
//! consolidation at 80 kPa, whose k1 = 1e3 N/m contacts are soft, peaks at 37 % (CI scale).
//!
//! Cost: the exact check (a pass over the contacts, with a square root each) runs only when it
//! could find something. After each check the detector knows the smallest distance of any
//! contact to the limit (the margin, m). During a step an overlap grows by at most the two
//! bodies' displacements, and the next step's displacement of every particle is known at the
//! end of this one (velocity Verlet: Δx = (v + ½ f/m dt) dt), so each step subtracts
//! 2 max|Δx| + the meshes' displacement from the margin, from one pass over `v` and `f`
//! (as cheap as the finiteness check's), and checks again when it is used up: every step in
//! a run that blows up, every few hundred to thousands of steps in a stable one.
//!
//! Assumes what the step itself does: the neighbour lists are valid (every overlapping pair is
//! listed and was evaluated at this step's positions, every wall contact is a candidate), and
//! particles move only by `fix nve/sphere`; a new run, or particles added or removed, checks
//! at once.

use std::time::Instant;

use eepa_law::timestep::{MAX_OVERLAP_FRACTION, MAX_STEP_FRACTION};

use super::timestep::EstimateOf;
use crate::scene::materials::ResolvedGran;
use crate::scene::Scene;
use crate::step::contacts::PairContacts;
use crate::step::fix::Fix;
use crate::step::fixes::wall_gran::{WallGran, WallTarget};

/// What the detector reads at the end of a step.
pub struct View<'a> {
    pub scene: &'a Scene,
    pub fixes: &'a [Box<dyn Fix>],
    /// The pair style's laws (for the time-step estimates of the message).
    pub law: Option<&'a ResolvedGran>,
    pub contacts: &'a PairContacts,
    /// Time step, s.
    pub dt: f64,
    /// Current step number.
    pub step: u64,
}

/// What the detector carries between steps (in `StepState`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Monitor {
    /// The run the margin belongs to (its start, `StepState::run_started`).
    run: Option<Instant>,
    /// Particles at the last check.
    count: usize,
    /// Lower bound of every contact's distance to the limit, m; ≤ 0: check now.
    margin: f64,
    /// Smallest particle mass and radius at the last check, kg and m.
    min_mass: f64,
    min_radius: f64,
    /// Exact checks in this process (for tests of the schedule).
    checks: u64,
}

impl Monitor {
    /// Exact checks so far.
    pub fn checks(&self) -> u64 {
        self.checks
    }
}

/// A contact that overlaps more than the detector accepts.
#[derive(Clone, Debug, PartialEq)]
pub struct Excess {
    /// Index of the particle (i of the pair).
    pub i: usize,
    pub partner: Partner,
    /// Overlap, m.
    pub overlap: f64,
    /// The smaller radius of the two bodies (the sphere's at a wall), m.
    pub radius: f64,
}

/// The other body of a contact.
#[derive(Clone, Debug, PartialEq)]
pub enum Partner {
    /// Another particle, by index.
    Particle(usize),
    /// A wall, by fix ID.
    Wall(String),
}

impl Excess {
    fn fraction(&self) -> f64 {
        self.overlap / self.radius
    }
}

/// End of a step: check the contacts if the margin is used up, then take the next step's
/// largest possible overlap growth from the margin. `Err` stops the run.
pub fn check(view: &View, stored: &mut Monitor, run: Option<Instant>) -> Result<(), String> {
    let n = view.scene.particles.len();
    let mut monitor = *stored;
    if monitor.run != run || monitor.count != n || !(monitor.margin > 0.0) {
        monitor.checks += 1;
        let (margin, worst) = scan(view);
        if let Some(e) = worst {
            return Err(report(view, &e));
        }
        let p = &view.scene.particles;
        monitor = Monitor {
            run,
            count: n,
            margin,
            min_mass: p.mass.iter().copied().fold(f64::INFINITY, f64::min),
            min_radius: p.radius.iter().copied().fold(f64::INFINITY, f64::min),
            checks: monitor.checks,
        };
    }
    let (growth, bound) = next_growth(view, monitor.min_mass);
    if bound > MAX_STEP_FRACTION * monitor.min_radius {
        if let Some((i, travel)) = fastest(view) {
            return Err(report_travel(view, i, travel));
        }
    }
    // 1 % for the rounding of the bound itself.
    monitor.margin -= 1.01 * growth;
    *stored = monitor;
    Ok(())
}

/// The particle whose next step moves it furthest relative to its radius, if that is more
/// than [`MAX_STEP_FRACTION`] of it: (index, displacement in m). Only called when the
/// global bound says it may be.
fn fastest(view: &View) -> Option<(usize, f64)> {
    let p = &view.scene.particles;
    let dt = view.dt;
    let mut worst: Option<(usize, f64)> = None;
    for i in 0..p.len() {
        let kick = 0.5 * dt / p.mass[i];
        let d = [0, 1, 2].map(|k| (p.v[i][k] + kick * p.f[i][k]) * dt);
        let travel = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if travel > MAX_STEP_FRACTION * p.radius[i] && worst.is_none_or(|(w, t)| travel / p.radius[i] > t / p.radius[w]) {
            worst = Some((i, travel));
        }
    }
    worst
}

/// The largest growth of any overlap in the next step, m: twice the largest particle
/// displacement (both bodies of a pair may approach) plus the largest mesh displacement; and
/// the bound on the particle displacement itself, m.
/// |Δx| = |v + ½ f/m dt| dt ≤ (|v| + ½ |f| dt / m_min) dt, from the largest |v| and |f|: two
/// passes without a division.
fn next_growth(view: &View, min_mass: f64) -> (f64, f64) {
    let p = &view.scene.particles;
    let dt = view.dt;
    let max_sq = |a: &[[f64; 3]]| a.iter().fold(0.0f64, |m, v| m.max(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    let speed = max_sq(&p.v).sqrt() + 0.5 * dt * max_sq(&p.f).sqrt() / min_mass;
    let mesh_speed = view
        .scene
        .meshes
        .iter()
        .map(|m| m.max_node_speed_sq().sqrt())
        .fold(0.0, f64::max);
    let growth = (2.0 * speed + mesh_speed) * dt;
    // A NaN velocity is the finiteness check's to report; here it only forces a check.
    if growth.is_finite() {
        (growth, speed * dt)
    } else {
        (f64::INFINITY, 0.0)
    }
}

/// Every contact's distance to the limit: the smallest (the margin, m), and the worst contact
/// past the limit, if any. Pairs that do not touch are at least α R_min away.
fn scan(view: &View) -> (f64, Option<Excess>) {
    let p = &view.scene.particles;
    let min_radius = p.radius.iter().copied().fold(f64::INFINITY, f64::min);
    let mut margin = MAX_OVERLAP_FRACTION * min_radius;
    let mut worst: Option<Excess> = None;
    let mut seen = |slack: f64, e: &dyn Fn() -> Excess| {
        margin = margin.min(slack);
        if slack < 0.0 {
            let e = e();
            if worst.as_ref().is_none_or(|w| e.fraction() > w.fraction()) {
                worst = Some(e);
            }
        }
    };
    let c = view.contacts;
    // The pair list indexes the particles and, with periodic sides, their images.
    let (x, r) = match &view.scene.images {
        Some(im) => (&im.x[..], &im.radius[..]),
        None => (&p.x[..], &p.radius[..]),
    };
    let particle = |k: usize| view.scene.images.as_ref().map_or(k, |im| im.particle(k));
    for (pair, &touched) in c.pairs.iter().zip(&c.touched) {
        let (i, j) = (pair[0] as usize, pair[1] as usize);
        if !touched || i >= x.len() || j >= x.len() {
            continue;
        }
        let d = [x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]];
        let overlap = r[i] + r[j] - (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let radius = r[i].min(r[j]);
        let j = particle(j);
        seen(MAX_OVERLAP_FRACTION * radius - overlap, &|| Excess { i, partner: Partner::Particle(j), overlap, radius });
    }
    for fix in view.fixes {
        let Some(wall) = fix.as_any().downcast_ref::<WallGran>() else { continue };
        let wall_excess = |i: usize, overlap: f64| Excess { i, partner: Partner::Wall(wall.id.clone()), overlap, radius: p.radius[i] };
        match &wall.target {
            WallTarget::Primitive { shape, candidates, .. } => {
                for &i in candidates.iter().filter(|&&i| (i as usize) < p.len()) {
                    let i = i as usize;
                    let overlap = -shape.resolve(p.x[i], p.radius[i]).0;
                    seen(MAX_OVERLAP_FRACTION * p.radius[i] - overlap, &|| wall_excess(i, overlap));
                }
            }
            WallTarget::Mesh { mesh_ids, contacts, .. } => {
                for (m, id) in mesh_ids.iter().enumerate() {
                    let (Some(k), Some(slots)) = (view.scene.mesh_index(id), contacts.get(m)) else { continue };
                    let mesh = &view.scene.meshes[k];
                    for (i, particle_slots) in slots.iter().enumerate().take(p.len()) {
                        for s in particle_slots.iter().filter(|s| s.tri >= 0) {
                            let overlap = -mesh.resolve(s.tri as usize, p.x[i], p.radius[i]).gap;
                            seen(MAX_OVERLAP_FRACTION * p.radius[i] - overlap, &|| wall_excess(i, overlap));
                        }
                    }
                }
            }
        }
    }
    (margin, worst)
}

/// The message for a particle that would travel more than [`MAX_STEP_FRACTION`] of its radius.
fn report_travel(view: &View, i: usize, travel: f64) -> String {
    let g = |v: f64, digits: usize| eepa_deck::format_g(v, digits);
    let p = &view.scene.particles;
    format!(
        "unstable run at step {}: atom {} would travel {} m in the next step, {} % of its radius {} m (the limit is {} %); {}",
        view.step,
        p.id[i],
        g(travel, 4),
        g(100.0 * travel / p.radius[i], 3),
        g(p.radius[i], 4),
        g(100.0 * MAX_STEP_FRACTION, 3),
        diagnosis(view, None)
    )
}

/// The message that stops the run: step, particles, overlap against the limit, and dt
/// against the smallest stable estimate, with what that tells.
pub fn report(view: &View, e: &Excess) -> String {
    let g = |v: f64, digits: usize| eepa_deck::format_g(v, digits);
    let p = &view.scene.particles;
    let contact = match &e.partner {
        Partner::Particle(j) => format!("the contact of atoms {} and {}", p.id[e.i], p.id[*j]),
        Partner::Wall(id) => format!("the contact of atom {} with wall fix {id}", p.id[e.i]),
    };
    format!(
        "unstable run at step {}: {contact} overlaps by {} m, {} % of the smaller radius {} m (the limit is {} %); {diagnosis}",
        view.step,
        g(e.overlap, 4),
        g(100.0 * e.fraction(), 3),
        g(e.radius, 4),
        g(100.0 * MAX_OVERLAP_FRACTION, 3),
        diagnosis = diagnosis(view, Some(e)),
    )
}

/// The time step against the stable estimates: the contact's own (its type pair, or its type
/// against its wall) and the smallest of the run, with what the comparison tells.
fn diagnosis(view: &View, contact: Option<&Excess>) -> String {
    let g = |v: f64, digits: usize| eepa_deck::format_g(v, digits);
    let dt = view.dt;
    let p = &view.scene.particles;
    let estimates = super::timestep::estimates(view.scene, view.law, view.fixes);
    let finite = || estimates.iter().filter(|s| s.seconds.is_finite());
    let smallest = finite().min_by(|a, b| a.seconds.total_cmp(&b.seconds));
    let own = contact.and_then(|e| {
        let of = match &e.partner {
            Partner::Particle(j) => {
                let (a, b) = (p.kind[e.i].min(p.kind[*j]), p.kind[e.i].max(p.kind[*j]));
                EstimateOf::Pair(a, b)
            }
            Partner::Wall(id) => EstimateOf::Wall(p.kind[e.i], id.clone()),
        };
        finite().find(|s| s.of == of)
    });
    let Some(reference) = own.or(smallest) else {
        return format!("the time step is {} s (these contact laws give no stable estimate)", g(dt, 4));
    };
    let mut text = format!(
        "the time step {} s is {} x the stable estimate {} s of {}",
        g(dt, 4),
        g(dt / reference.seconds, 3),
        g(reference.seconds, 4),
        reference.what
    );
    if let Some(s) = smallest.filter(|s| s.seconds < reference.seconds) {
        text += &format!(" ({} x the smallest, {} s of {})", g(dt / s.seconds, 3), g(s.seconds, 4), s.what);
    }
    text += if dt > reference.seconds {
        ": the integration is unstable; reduce the time step below the estimate"
    } else {
        ": a particle with several stiff contacts can be unstable below the one-contact estimate (reduce the time step), or the contacts are too soft for the loads"
    };
    text
}
