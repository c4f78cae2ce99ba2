//! Fixes: the objects a deck attaches to the scene that act at fixed points of every step.
//!
//! A fix implements [`Fix`]; every hook has a no-op default, so a fix implements only the
//! stages it acts in. The step runs the hooks of all fixes in deck order, as LIGGGHTS'
//! `Modify` does: `initial_integrate` → (neighbour rebuild → `post_rebuild`) → force clear →
//! `pre_force` → pair forces → `post_force` → `final_integrate` → `end_of_step`.
//! Per-step state that other parts of the scene must see (a mesh's force) lives in the
//! [`Scene`]; a fix holds only its own state (a wall's contact history).

use std::any::Any;

use eepa_law::Vec3;

use super::materials::{GranSpec, MaterialContext, ResolvedGran};
use super::mesh::TriContact;
use super::walls::Primitive;
use super::Scene;
use crate::step::energy::{Layout, WallLedger, WallTally};
use crate::step::force::{ContactKernel, ParticleView};
use crate::with_kernel;

/// What a hook may read and change.
pub struct FixContext<'a> {
    pub scene: &'a mut Scene,
    /// Screen and log, for the messages LIGGGHTS' fixes print (insertion statistics).
    pub out: &'a mut crate::output::Output,
    /// Time step, s.
    pub dt: f64,
    /// Current step number.
    pub step: u64,
    /// Neighbour skin, m.
    pub skin: f64,
    /// False during a run's set-up force evaluation (LIGGGHTS' `shearupdate = 0`).
    pub update: bool,
}

/// Something a fix needs the deck to evaluate at the end of a step: LIGGGHTS' fixes that call
/// `input->substitute` (fix print) or `variable->compute_equal` and read computes and fixes
/// (fix ave/time). The engine answers between this fix's `end_of_step` and the next fix's.
#[derive(Clone, Debug, PartialEq)]
pub enum DeckRequest {
    /// `$` substitution of a text.
    Substitute(String),
    /// The value of `v_NAME`, `c_ID`, `c_ID[i]`, `f_ID` or `f_ID[i]`.
    Value(String),
}

/// The engine's answer to a [`DeckRequest`], in the same order.
#[derive(Clone, Debug, PartialEq)]
pub enum DeckAnswer {
    Text(String),
    Number(f64),
}

/// A fix. IDs are unique; `style` is the LIGGGHTS style name.
pub trait Fix: Any {
    fn id(&self) -> &str;
    fn style(&self) -> &str;
    /// Set-up at the start of a `run` (LIGGGHTS' init + setup): resolve materials, check.
    fn init(&mut self, _ctx: &mut FixContext) -> Result<(), String> {
        Ok(())
    }
    fn initial_integrate(&mut self, _ctx: &mut FixContext) {}
    /// LIGGGHTS' `pre_exchange`: at a neighbour rebuild during a run, before the box is reset
    /// and the lists are built (particle insertion). Returns whether particles were added.
    fn pre_exchange(&mut self, _ctx: &mut FixContext) -> Result<bool, String> {
        Ok(false)
    }
    /// Whether this fix needs a neighbour rebuild now (checked after `initial_integrate`).
    fn wants_rebuild(&self, _ctx: &FixContext) -> bool {
        false
    }
    /// The neighbour lists were rebuilt (positions are those of the build).
    fn post_rebuild(&mut self, _ctx: &mut FixContext) {}
    fn pre_force(&mut self, _ctx: &mut FixContext) {}
    fn post_force(&mut self, _ctx: &mut FixContext) {}
    fn final_integrate(&mut self, _ctx: &mut FixContext) {}
    fn end_of_step(&mut self, _ctx: &mut FixContext) -> Result<(), String> {
        Ok(())
    }
    /// What this fix needs evaluated now: at the end of step `step`, or during a run's set-up
    /// (`setup`, LIGGGHTS' `Fix::setup`). Empty for most fixes.
    fn deck_requests(&self, _step: u64, _setup: bool) -> Vec<DeckRequest> {
        Vec::new()
    }
    /// The answers to [`Fix::deck_requests`], in order.
    fn deck_answers(&mut self, _step: u64, _answers: Vec<DeckAnswer>, _ctx: &mut FixContext) -> Result<(), String> {
        Ok(())
    }
    /// The state `write_restart` keeps for this fix (LIGGGHTS' `write_restart` and per-atom
    /// restart data); `None` when the fix keeps nothing.
    fn save_state(&self, _scene: &Scene) -> Option<Vec<u8>> {
        None
    }
    /// Take the state a restart file kept for a fix of this ID and style (LIGGGHTS'
    /// `Fix::restart`, called when the deck re-creates the fix after `read_restart`).
    fn load_state(&mut self, _data: &[u8], _scene: &mut Scene) -> Result<(), String> {
        Ok(())
    }
    /// Largest radius of the particles this fix will insert, m (LIGGGHTS' `Fix::max_rad`:
    /// the pair style's neighbour cutoff counts future particles).
    fn insertion_radius(&self) -> f64 {
        0.0
    }
    /// Particles were removed or reordered: `kept[new] = old` index.
    fn particles_removed(&mut self, _kept: &[usize]) {}
    /// `f_ID` (no index).
    fn scalar(&self, _scene: &Scene) -> Result<f64, String> {
        Err(format!("fix {} ({}) has no global scalar", self.id(), self.style()))
    }
    /// `f_ID[i]`, 1-based.
    fn vector(&self, _index: usize, _scene: &Scene) -> Result<f64, String> {
        Err(format!("fix {} ({}) has no global vector", self.id(), self.style()))
    }
    /// `unfix`: undo what the fix put into the scene.
    fn remove(&mut self, _scene: &mut Scene) {}
    /// Whether the fix integrates particle motion (`fix nve/sphere`).
    fn integrates(&self) -> bool {
        false
    }
    fn as_any(&self) -> &dyn Any;
}

/// `fix ID all property/global ...`: its data lives in `scene.properties`.
pub struct PropertyGlobal {
    pub id: String,
    pub name: String,
}

impl Fix for PropertyGlobal {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "property/global"
    }
    fn remove(&mut self, scene: &mut Scene) {
        scene.properties.remove_fix(&self.id);
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// `fix ID all nve/sphere`.
pub struct NveSphere {
    pub id: String,
    pub groupbit: u32,
    pub cache: crate::step::integrate::Cache,
}

impl Fix for NveSphere {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "nve/sphere"
    }
    fn init(&mut self, ctx: &mut FixContext) -> Result<(), String> {
        if let Some(i) = ctx.scene.particles.radius.iter().position(|&r| !(r > 0.0)) {
            return Err(format!(
                "fix {} nve/sphere requires extended particles: atom {} has radius 0",
                self.id, ctx.scene.particles.id[i]
            ));
        }
        self.cache.invalidate();
        Ok(())
    }
    fn post_rebuild(&mut self, _ctx: &mut FixContext) {
        self.cache.invalidate();
    }
    fn initial_integrate(&mut self, ctx: &mut FixContext) {
        crate::step::integrate::initial_integrate(&mut ctx.scene.particles, self.groupbit, ctx.dt, &mut self.cache);
    }
    fn final_integrate(&mut self, ctx: &mut FixContext) {
        crate::step::integrate::final_integrate(&mut ctx.scene.particles, self.groupbit, ctx.dt, &mut self.cache);
    }
    fn integrates(&self) -> bool {
        true
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// `fix ID all gravity MAGNITUDE vector X Y Z` (m/s²).
pub struct Gravity {
    pub id: String,
    pub groupbit: u32,
    /// m/s², LIGGGHTS' xacc, yacc, zacc = magnitude · direction / |direction|.
    pub acceleration: Vec3,
}

impl Gravity {
    pub fn parse(id: &str, groupbit: u32, args: &[String]) -> Result<Gravity, String> {
        use super::parse::number;
        if args.len() < 2 {
            return Err("expected 'gravity MAGNITUDE vector X Y Z'".into());
        }
        let magnitude = number(&args[0], "gravity magnitude")?;
        let dir = match args[1].as_str() {
            "vector" => {
                if args.len() != 5 {
                    return Err("'gravity M vector X Y Z' takes exactly 3 direction components".into());
                }
                super::parse::vec3(args, 2, "gravity direction")?
            }
            other => return Err(format!("gravity style '{other}' is not supported (only 'vector')")),
        };
        let length = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
        if length == 0.0 {
            return Err("gravity direction vector is zero".into());
        }
        let g = [dir[0] / length, dir[1] / length, dir[2] / length];
        Ok(Gravity { id: id.to_string(), groupbit, acceleration: [magnitude * g[0], magnitude * g[1], magnitude * g[2]] })
    }
}

impl Fix for Gravity {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "gravity"
    }
    fn post_force(&mut self, ctx: &mut FixContext) {
        let p = &mut ctx.scene.particles;
        let a = self.acceleration;
        let bit = self.groupbit;
        for ((f, &m), &mask) in p.f.iter_mut().zip(&p.mass).zip(&p.mask) {
            if mask & bit != 0 {
                f[0] += m * a[0];
                f[1] += m * a[1];
                f[2] += m * a[2];
            }
        }
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// `fix ID all mesh/surface[/stress] file F.stl type N ...`: the mesh lives in `scene.meshes`.
pub struct MeshSurface {
    pub id: String,
    pub stress: bool,
    /// The mesh moved more than half the skin: rebuild at the next step (LIGGGHTS sets
    /// next_reneighbor = step + 1 in pre_force).
    pub rebuild_pending: bool,
}

impl MeshSurface {
    fn mesh<'s>(&self, scene: &'s Scene) -> Option<&'s super::mesh::Mesh> {
        scene.mesh_index(&self.id).map(|k| &scene.meshes[k])
    }
}

impl Fix for MeshSurface {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        if self.stress {
            "mesh/surface/stress"
        } else {
            "mesh/surface"
        }
    }
    fn wants_rebuild(&self, _ctx: &FixContext) -> bool {
        self.rebuild_pending
    }
    fn post_rebuild(&mut self, ctx: &mut FixContext) {
        if let Some(k) = ctx.scene.mesh_index(&self.id) {
            ctx.scene.meshes[k].store_nodes();
        }
        self.rebuild_pending = false;
    }
    fn pre_force(&mut self, ctx: &mut FixContext) {
        if let Some(k) = ctx.scene.mesh_index(&self.id) {
            let mesh = &mut ctx.scene.meshes[k];
            if mesh.moved_too_far(ctx.skin) {
                self.rebuild_pending = true;
            }
            mesh.begin_forces();
        }
    }
    fn final_integrate(&mut self, ctx: &mut FixContext) {
        if let Some(k) = ctx.scene.mesh_index(&self.id) {
            ctx.scene.meshes[k].finish_forces();
        }
    }
    fn vector(&self, index: usize, scene: &Scene) -> Result<f64, String> {
        if !self.stress {
            return Err(format!("fix {} (mesh/surface) has no global vector; use mesh/surface/stress", self.id));
        }
        self.mesh(scene).ok_or_else(|| format!("fix {}: mesh is gone", self.id))?.vector(index)
    }
    fn remove(&mut self, scene: &mut Scene) {
        if let Some(k) = scene.mesh_index(&self.id) {
            scene.meshes.remove(k);
        }
    }
    fn save_state(&self, scene: &Scene) -> Option<Vec<u8>> {
        let mut w = crate::state::codec::Writer::default();
        self.mesh(scene)?.save_state(&mut w);
        Some(w.bytes)
    }
    fn load_state(&mut self, data: &[u8], scene: &mut Scene) -> Result<(), String> {
        let k = scene.mesh_index(&self.id).ok_or_else(|| format!("fix {}: mesh is gone", self.id))?;
        let mut r = crate::state::codec::Reader::new(data, "the restart state of a mesh");
        scene.meshes[k].load_state(&mut r)
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// `fix ID all move/mesh mesh MESH_ID linear VX VY VZ`.
pub struct MoveMesh {
    pub id: String,
    pub mesh_id: String,
    /// m/s.
    pub velocity: Vec3,
}

impl Fix for MoveMesh {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "move/mesh"
    }
    fn init(&mut self, ctx: &mut FixContext) -> Result<(), String> {
        let k = ctx.scene.mesh_index(&self.mesh_id).ok_or_else(|| format!("fix {}: mesh fix '{}' is gone", self.id, self.mesh_id))?;
        ctx.scene.meshes[k].moving = true;
        // fix move/mesh setup: node velocities are zero until the first initial_integrate.
        ctx.scene.meshes[k].velocity = None;
        Ok(())
    }
    fn initial_integrate(&mut self, ctx: &mut FixContext) {
        if let Some(k) = ctx.scene.mesh_index(&self.mesh_id) {
            let v = self.velocity;
            let dx = [v[0] * ctx.dt, v[1] * ctx.dt, v[2] * ctx.dt];
            let mesh = &mut ctx.scene.meshes[k];
            mesh.velocity = Some(v);
            mesh.translate(dx);
            // The reference point is a global property of frame 'general': it moves too.
            let p = mesh.reference_point;
            mesh.reference_point = [p[0] + dx[0], p[1] + dx[1], p[2] + dx[2]];
        }
    }
    fn remove(&mut self, scene: &mut Scene) {
        if let Some(k) = scene.mesh_index(&self.mesh_id) {
            scene.meshes[k].velocity = None;
            scene.meshes[k].moving = false;
        }
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// Largest history a wall contact keeps (normal 1 + shear 3 + rolling spring 3).
pub const MAX_WALL_HISTORY: usize = 8;

/// One sphere–triangle contact (fix_contact_history_mesh): which triangle, its history, and
/// whether it was seen this step.
#[derive(Clone, Copy, Debug)]
pub struct MeshContact {
    /// Triangle index, or −1 for a free slot.
    pub tri: i32,
    pub keep: bool,
    pub history: [f64; MAX_WALL_HISTORY],
}

/// What a wall/gran fix touches.
pub enum WallTarget {
    /// One primitive wall; history per particle (`stride` doubles each).
    Primitive { shape: Primitive, candidates: Vec<u32>, history: Vec<f64> },
    /// Meshes by fix ID; per mesh, per particle, the contact slots, and the (triangle,
    /// particle) candidates of the last neighbour build, triangle-major.
    Mesh { mesh_ids: Vec<String>, contacts: Vec<Vec<Vec<MeshContact>>>, candidates: Vec<Vec<(u32, u32)>> },
}

/// `fix ID all wall/gran model ... primitive type N STYLE args | mesh n_meshes K meshes IDs`.
pub struct WallGran {
    pub id: String,
    pub spec: GranSpec,
    /// `primitive type N` (mesh walls take the mesh's type).
    pub wall_type: u32,
    pub target: WallTarget,
    /// Resolved per mesh (mesh walls) or once (primitive), at `init`.
    pub laws: Vec<ResolvedGran>,
    pub groupbit: u32,
}

impl WallGran {
    fn stride(&self) -> usize {
        self.laws.first().map_or(1, |l| l.history_len.max(1))
    }
}

impl Fix for WallGran {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "wall/gran"
    }
    fn init(&mut self, ctx: &mut FixContext) -> Result<(), String> {
        let scene = &*ctx.scene;
        let domain = scene.domain()?;
        let mctx = MaterialContext { properties: &scene.properties, ntypes: domain.ntypes, hard_particles: scene.hard_particles };
        let caller = format!("fix {} wall/gran", self.id);
        self.laws = match &self.target {
            WallTarget::Primitive { .. } => vec![ResolvedGran::resolve(&self.spec, &mctx, Some(self.wall_type), &caller)?],
            WallTarget::Mesh { mesh_ids, .. } => {
                let mut laws = Vec::new();
                for mid in mesh_ids {
                    let k = scene.mesh_index(mid).ok_or_else(|| format!("{caller}: mesh fix '{mid}' does not exist"))?;
                    laws.push(ResolvedGran::resolve(&self.spec, &mctx, Some(scene.meshes[k].wall_type), &caller)?);
                }
                laws
            }
        };
        if self.stride() > MAX_WALL_HISTORY {
            return Err(format!("{caller}: contact history of {} doubles is too long", self.stride()));
        }
        let n = scene.particles.len();
        let stride = self.stride();
        match &mut self.target {
            WallTarget::Primitive { history, .. } => history.resize(n * stride, 0.0),
            WallTarget::Mesh { mesh_ids, contacts, candidates } => {
                contacts.resize(mesh_ids.len(), Vec::new());
                candidates.resize(mesh_ids.len(), Vec::new());
                for c in contacts.iter_mut() {
                    c.resize(n, Vec::new());
                }
            }
        }
        Ok(())
    }

    fn post_rebuild(&mut self, ctx: &mut FixContext) {
        let scene = &*ctx.scene;
        let p = &scene.particles;
        let n = p.len();
        let stride = self.stride();
        match &mut self.target {
            WallTarget::Primitive { shape, candidates, history } => {
                history.resize(n * stride, 0.0);
                candidates.clear();
                for i in 0..n {
                    if p.mask[i] & self.groupbit != 0 && shape.is_near(p.x[i], p.radius[i], ctx.skin) {
                        candidates.push(i as u32);
                    }
                }
            }
            WallTarget::Mesh { mesh_ids, contacts, candidates } => {
                for (m, mid) in mesh_ids.iter().enumerate() {
                    contacts[m].resize(n, Vec::new());
                    candidates[m].clear();
                    let Some(k) = scene.mesh_index(mid) else { continue };
                    let mesh = &scene.meshes[k];
                    let rmax = p.max_radius();
                    let grid = crate::step::neighbour::CellGrid::build(&p.x, 2.0 * rmax + ctx.skin);
                    for (t, tri) in mesh.tris.iter().enumerate() {
                        let reach = tri.r_bound + rmax + ctx.skin;
                        let lo = [tri.center[0] - reach, tri.center[1] - reach, tri.center[2] - reach];
                        let hi = [tri.center[0] + reach, tri.center[1] + reach, tri.center[2] + reach];
                        let mut near: Vec<u32> = Vec::new();
                        grid.for_each_in_box(&lo, &hi, |j| {
                            let i = j as usize;
                            if p.mask[i] & self.groupbit != 0 && mesh.is_near(t, p.x[i], p.radius[i], ctx.skin) {
                                near.push(j);
                            }
                        });
                        near.sort_unstable();
                        candidates[m].extend(near.into_iter().map(|j| (t as u32, j)));
                    }
                }
            }
        }
    }

    fn post_force(&mut self, ctx: &mut FixContext) {
        let stride = self.stride();
        let groupbit = self.groupbit;
        let WallGran { laws, target, .. } = self;
        match target {
            WallTarget::Primitive { shape, candidates, history } => {
                let law = &laws[0];
                let Scene { particles: p, energy, .. } = &mut *ctx.scene;
                history.resize(p.len() * stride, 0.0);
                // The energy ledger's tally, chosen once per call: `()` when it is off.
                match energy.as_deref_mut() {
                    Some(ledger) => {
                        let mut tally = WallLedger { ledger, layout: Layout::of(law) };
                        with_kernel!(law, k => primitive_wall(&k, *shape, candidates, history, stride, p, ctx.dt, ctx.update, &mut tally))
                    }
                    None => with_kernel!(law, k => primitive_wall(&k, *shape, candidates, history, stride, p, ctx.dt, ctx.update, &mut ())),
                }
            }
            WallTarget::Mesh { mesh_ids, contacts, candidates } => {
                for (m, mid) in mesh_ids.iter().enumerate() {
                    let Some(mk) = ctx.scene.mesh_index(mid) else { continue };
                    let law = &laws[m];
                    let Scene { particles, meshes, energy, .. } = &mut *ctx.scene;
                    contacts[m].resize(particles.len(), Vec::new());
                    let mesh = &mut meshes[mk];
                    match energy.as_deref_mut() {
                        Some(ledger) => {
                            let mut tally = WallLedger { ledger, layout: Layout::of(law) };
                            with_kernel!(law, k => mesh_wall(&k, mesh, &candidates[m], &mut contacts[m], stride, particles, groupbit, ctx.dt, ctx.update, &mut tally))
                        }
                        None => with_kernel!(law, k => mesh_wall(&k, mesh, &candidates[m], &mut contacts[m], stride, particles, groupbit, ctx.dt, ctx.update, &mut ())),
                    }
                }
            }
        }
    }

    fn save_state(&self, scene: &Scene) -> Option<Vec<u8>> {
        let mut w = crate::state::codec::Writer::default();
        w.u64(scene.particles.len() as u64);
        match &self.target {
            WallTarget::Primitive { history, .. } => {
                w.u8(0);
                w.f64s(history);
            }
            WallTarget::Mesh { mesh_ids, contacts, .. } => {
                w.u8(1);
                w.u64(mesh_ids.len() as u64);
                for (m, mid) in mesh_ids.iter().enumerate() {
                    w.str(mid);
                    let per_particle = contacts.get(m).map_or(&[][..], |c| &c[..]);
                    w.u64(per_particle.len() as u64);
                    for slots in per_particle {
                        w.u64(slots.len() as u64);
                        for s in slots {
                            w.i32(s.tri);
                            w.bool(s.keep);
                            for &h in &s.history {
                                w.f64(h);
                            }
                        }
                    }
                }
            }
        }
        Some(w.bytes)
    }

    fn load_state(&mut self, data: &[u8], scene: &mut Scene) -> Result<(), String> {
        let mut r = crate::state::codec::Reader::new(data, "the restart state of a wall/gran fix");
        let n = r.u64()? as usize;
        if n != scene.particles.len() {
            return Err(format!("the restart file's wall history is for {n} particles, there are {}", scene.particles.len()));
        }
        match (r.u8()?, &mut self.target) {
            (0, WallTarget::Primitive { history, .. }) => *history = r.f64s()?,
            (1, WallTarget::Mesh { mesh_ids, contacts, .. }) => {
                let nm = r.u64()? as usize;
                let mut saved = Vec::with_capacity(nm);
                for _ in 0..nm {
                    let mid = r.str()?;
                    let np = r.u64()? as usize;
                    let mut per_particle = Vec::with_capacity(np);
                    for _ in 0..np {
                        let ns = r.u64()? as usize;
                        let mut slots = Vec::with_capacity(ns);
                        for _ in 0..ns {
                            let tri = r.i32()?;
                            let keep = r.bool()?;
                            let mut history = [0.0; MAX_WALL_HISTORY];
                            for h in history.iter_mut() {
                                *h = r.f64()?;
                            }
                            slots.push(MeshContact { tri, keep, history });
                        }
                        per_particle.push(slots);
                    }
                    saved.push((mid, per_particle));
                }
                if saved.iter().map(|(m, _)| m).ne(mesh_ids.iter()) {
                    return Err("the restart file's wall fix uses other meshes".into());
                }
                *contacts = saved.into_iter().map(|(_, c)| c).collect();
            }
            _ => return Err("the restart file's wall fix is of another kind (primitive vs mesh)".into()),
        }
        Ok(())
    }

    fn particles_removed(&mut self, kept: &[usize]) {
        let stride = self.stride();
        match &mut self.target {
            WallTarget::Primitive { history, candidates, .. } => {
                let mut new = vec![0.0; kept.len() * stride];
                for (i, &old) in kept.iter().enumerate() {
                    if (old + 1) * stride <= history.len() {
                        new[i * stride..(i + 1) * stride].copy_from_slice(&history[old * stride..(old + 1) * stride]);
                    }
                }
                *history = new;
                candidates.clear();
            }
            WallTarget::Mesh { contacts, candidates, .. } => {
                for c in contacts.iter_mut() {
                    *c = kept.iter().map(|&old| c.get(old).cloned().unwrap_or_default()).collect();
                }
                for c in candidates.iter_mut() {
                    c.clear();
                }
            }
        }
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// A primitive wall's contacts (fix_wall_gran.cpp post_force_primitive): in ascending particle
/// order, each touching candidate adds its force to the particle's; a candidate that does not
/// touch loses its history.
#[allow(clippy::too_many_arguments)]
fn primitive_wall<K: ContactKernel, T: WallTally<K>>(
    kernel: &K,
    shape: Primitive,
    candidates: &[u32],
    history: &mut [f64],
    stride: usize,
    p: &mut super::particles::Particles,
    dt: f64,
    update: bool,
    tally: &mut T,
) {
    for &i in candidates {
        let i = i as usize;
        let h = &mut history[i * stride..(i + 1) * stride];
        let (gap, delta) = shape.resolve(p.x[i], p.radius[i]);
        if gap > 0.0 {
            h.iter_mut().for_each(|v| *v = 0.0);
            continue;
        }
        let to_centre = [-delta[0], -delta[1], -delta[2]];
        let kin = eepa_law::contact::wall_kinematics(to_centre, -gap, p.radius[i], p.v[i], [0.0; 3], p.omega[i]);
        let before = h.first().copied().unwrap_or(0.0);
        let c = kernel.wall(p.kind[i], &kin, p.radius[i], p.omega[i], p.mass[i], dt, h, update);
        tally.contact(kernel, i, p.kind[i], &kin, &c, before, h, p.radius[i], [0.0; 3], update);
        for d in 0..3 {
            p.f[i][d] += c.force_i[d];
            p.torque[i][d] += c.torque_i[d];
        }
    }
}

/// A mesh's contacts (post_force_mesh with fix_contact_history_mesh's bookkeeping): triangles
/// in order, their candidate particles in order; a face contact is dropped when a coplanar
/// neighbour triangle already holds this particle's contact this step, and a new face contact
/// inherits the history of a coplanar neighbour's earlier contact (a sphere rolling across a
/// flat mesh keeps its shear spring).
#[allow(clippy::too_many_arguments)]
fn mesh_wall<K: ContactKernel, T: WallTally<K>>(
    kernel: &K,
    mesh: &mut super::mesh::Mesh,
    candidates: &[(u32, u32)],
    contacts: &mut [Vec<MeshContact>],
    stride: usize,
    p: &mut super::particles::Particles,
    groupbit: u32,
    dt: f64,
    update: bool,
    tally: &mut T,
) {
    let _ = groupbit;
    for slots in contacts.iter_mut() {
        for s in slots.iter_mut() {
            s.keep = false;
        }
    }
    for &(t, i) in candidates {
        let (t, i) = (t as usize, i as usize);
        let tc: TriContact = mesh.resolve(t, p.x[i], p.radius[i]);
        if tc.gap > 0.0 {
            continue;
        }
        let slots = &mut contacts[i];
        // haveContact
        let slot = match slots.iter().position(|s| s.tri == t as i32) {
            Some(s) => {
                slots[s].keep = true;
                s
            }
            None => {
                let face = tc.bary_sign == 7;
                if face
                    && slots.iter().any(|s| {
                        s.tri >= 0 && s.tri != t as i32 && s.keep && mesh.coplanar_node_neighbours(s.tri as usize, t)
                    })
                {
                    continue;
                }
                let new = MeshContact { tri: t as i32, keep: true, history: [0.0; MAX_WALL_HISTORY] };
                let s = match slots.iter().position(|s| s.tri < 0) {
                    Some(free) => {
                        slots[free] = new;
                        free
                    }
                    None => {
                        slots.push(new);
                        slots.len() - 1
                    }
                };
                if face {
                    for o in 0..slots.len() {
                        let other = slots[o];
                        if other.tri >= 0 && other.tri != t as i32 && mesh.coplanar_node_neighbours(other.tri as usize, t) {
                            slots[s].history = other.history;
                        }
                    }
                }
                s
            }
        };
        let v_wall = mesh.velocity_at(tc.bary);
        let to_centre = [-tc.delta[0], -tc.delta[1], -tc.delta[2]];
        let kin = eepa_law::contact::wall_kinematics(to_centre, -tc.gap, p.radius[i], p.v[i], v_wall, p.omega[i]);
        let h = &mut contacts[i][slot].history[..stride];
        let before = h.first().copied().unwrap_or(0.0);
        let c = kernel.wall(p.kind[i], &kin, p.radius[i], p.omega[i], p.mass[i], dt, h, update);
        tally.contact(kernel, i, p.kind[i], &kin, &c, before, h, p.radius[i], v_wall, update);
        let f_old = p.f[i];
        for d in 0..3 {
            p.f[i][d] += c.force_i[d];
            p.torque[i][d] += c.torque_i[d];
        }
        let f_pw = [p.f[i][0] - f_old[0], p.f[i][1] - f_old[1], p.f[i][2] - f_old[2]];
        mesh.add_contribution(p.x[i], tc.delta, f_pw);
    }
    // cleanUpContacts
    for slots in contacts.iter_mut() {
        for s in slots.iter_mut() {
            if !s.keep {
                s.tri = -1;
                s.history = [0.0; MAX_WALL_HISTORY];
            }
        }
    }
}

/// Unused view type kept for kernels that read particles without mutating them.
#[allow(dead_code)]
fn view(p: &super::particles::Particles) -> ParticleView<'_> {
    ParticleView { kind: &p.kind, x: &p.x, v: &p.v, omega: &p.omega, radius: &p.radius, mass: &p.mass }
}
