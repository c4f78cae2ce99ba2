//! The contacts as `compute pair/gran/local` reports them (PairGran::compute_pgl): every
//! listed pair evaluated again with the current positions and velocities, as LIGGGHTS does
//! when the compute is invoked at output time, without changing any force, torque or history
//! (computeflag = shearupdate = 0). One record per touching pair, in the pair loop's order.

use eepa_law::contact::{ContactForces, Kinematics};
use eepa_law::Vec3;

use super::force::{self, ParticleView, Tally};
use super::{Settings, StepState};
use crate::scene::Scene;

/// One touching pair: particle indices, the contact's force and torque on i, its history
/// (the law's history values, `ResolvedGran::history_len` of them).
#[derive(Clone, Debug, PartialEq)]
pub struct PairRecord {
    pub i: usize,
    pub j: usize,
    pub force: Vec3,
    pub torque: Vec3,
    pub history: Vec<f64>,
}

/// A tally that keeps every pair contact it is shown, with the first `.1` history values.
struct Recorder(Vec<PairRecord>, usize);

impl<K> Tally<K> for Recorder {
    const RECORDS: bool = true;
    fn pair(&mut self, _: &K, i: usize, j: usize, _: u32, _: u32, _: &Kinematics, c: &ContactForces, _: f64, history: &[f64], _: f64, _: bool) {
        self.0.push(PairRecord { i, j, force: c.force_i, torque: c.torque_i, history: history[..self.1.min(history.len())].to_vec() });
    }
    fn wall(&mut self, _: &K, _: usize, _: u32, _: &Kinematics, _: &ContactForces, _: f64, _: &[f64], _: f64, _: Vec3, _: bool) {}
}

/// The touching pairs now, evaluated on copies of the contact state and into scratch force
/// arrays: the run goes on exactly as without the evaluation.
pub fn pair_contacts(scene: &Scene, state: &StepState, settings: &Settings) -> Vec<PairRecord> {
    let Some(law) = state.law.as_ref() else { return Vec::new() };
    let p = &scene.particles;
    // With periodic sides the pair list indexes the particles and their images (j may be an
    // image: `Images::particle` gives its particle). The particles are read as they are now,
    // the images as the last force evaluation left them, as LIGGGHTS' ghosts are read at
    // output time (their velocities are those before final_integrate).
    let images = scene.images.as_ref().map(|im| im.with_particles(p));
    let view = match &images {
        Some(im) => ParticleView { kind: &im.kind, x: &im.x, v: &im.v, omega: &im.omega, radius: &im.radius, mass: &im.mass },
        None => ParticleView { kind: &p.kind, x: &p.x, v: &p.v, omega: &p.omega, radius: &p.radius, mass: &p.mass },
    };
    let n = view.x.len();
    let mut contacts = state.contacts.clone();
    let (mut f, mut torque) = (vec![[0.0; 3]; n], vec![[0.0; 3]; n]);
    let mut bound = if state.implicit_rolling { vec![0.0; n] } else { Vec::new() };
    let mut recorder = Recorder(Vec::new(), law.history_len);
    crate::with_kernel!(law, k => {
        if contacts.constants.len() != contacts.pairs.len() {
            force::pair_constants(&k, view, &mut contacts);
        }
        force::pair_forces(&k, view, &mut contacts, &mut f, &mut torque, &mut bound, settings.dt, false, &mut recorder)
    });
    recorder.0
}

/// One touching sphere–triangle contact of a mesh wall, as `compute wall/gran/local` reports
/// it (FixWallGran::post_force_pgl): the particle, the mesh (its place in the wall fix's list),
/// the triangle, the nearest point's offset from the centre, the wall's velocity there, the
/// contact's force and torque on the particle and its history.
#[derive(Clone, Debug, PartialEq)]
pub struct WallRecord {
    pub i: usize,
    pub mesh: usize,
    pub tri: usize,
    pub delta: Vec3,
    pub gap: f64,
    pub wall_velocity: Vec3,
    pub force: Vec3,
    pub torque: Vec3,
    pub history: Vec<f64>,
}

/// A tally that keeps every mesh contact it is shown.
struct WallRecorder {
    records: Vec<WallRecord>,
    mesh: usize,
    history: usize,
}

impl<K> Tally<K> for WallRecorder {
    const RECORDS: bool = true;
    fn pair(&mut self, _: &K, _: usize, _: usize, _: u32, _: u32, _: &Kinematics, _: &ContactForces, _: f64, _: &[f64], _: f64, _: bool) {}
    fn wall(&mut self, _: &K, _: usize, _: u32, _: &Kinematics, _: &ContactForces, _: f64, _: &[f64], _: f64, _: Vec3, _: bool) {}
    fn mesh_contact(&mut self, i: usize, tri: usize, delta: Vec3, gap: f64, wall_velocity: Vec3, c: &ContactForces, history: &[f64]) {
        self.records.push(WallRecord {
            i,
            mesh: self.mesh,
            tri,
            delta,
            gap,
            wall_velocity,
            force: c.force_i,
            torque: c.torque_i,
            history: history[..self.history.min(history.len())].to_vec(),
        });
    }
}

/// The mesh contacts of wall fix `wall` now, evaluated on copies of the particles, the meshes
/// and the contact slots, without advancing any history: the run goes on exactly as without
/// the evaluation. Returns the records and the history values per contact.
pub fn wall_contacts(scene: &Scene, wall: &crate::step::fixes::wall_gran::WallGran, dt: f64) -> (Vec<WallRecord>, usize) {
    use crate::step::fixes::wall_gran::WallTarget;
    let WallTarget::Mesh { mesh_ids, contacts, candidates } = &wall.target else { return (Vec::new(), 0) };
    let history = wall.laws.first().map_or(0, |l| l.history_len);
    let stride = history.max(1);
    let mut particles = scene.particles.clone();
    let mut recorder = WallRecorder { records: Vec::new(), mesh: 0, history };
    for (m, mid) in mesh_ids.iter().enumerate() {
        let (Some(k), Some(law)) = (scene.mesh_index(mid), wall.laws.get(m)) else { continue };
        let mut mesh = scene.meshes[k].clone();
        let mut slots = contacts.get(m).cloned().unwrap_or_default();
        slots.resize(particles.len(), Vec::new());
        recorder.mesh = m;
        crate::with_kernel!(law, kernel => super::walls::mesh_wall(&kernel, &mut mesh, &candidates[m], &mut slots, stride, &mut particles, dt, false, &mut recorder));
    }
    (recorder.records, history)
}
