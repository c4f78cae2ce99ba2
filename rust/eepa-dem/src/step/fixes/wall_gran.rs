//! `fix wall/gran`: a primitive wall or meshes, with per-particle contact history; the contact
//! loops themselves are `step::walls`.

use std::any::Any;

use crate::scene::materials::{GranSpec, MaterialContext, ResolvedGran};
use crate::step::neighbour::CellGrid;
use crate::scene::walls::Primitive;
use crate::scene::Scene;
use crate::codec::{Reader, Writer};
use crate::step::energy::{Layout, LedgerTally};
use crate::step::fix::{Fix, FixContext};
use crate::step::walls::{mesh_wall, primitive_wall, MeshContact, MAX_WALL_HISTORY};
use crate::with_kernel;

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
    /// Whether the wall is made of meshes (not a primitive).
    pub fn is_mesh(&self) -> bool {
        matches!(self.target, WallTarget::Mesh { .. })
    }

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
    fn rolling_implicit(&self) -> crate::step::fix::RollingPart {
        if self.spec.rolling.is_implicit() {
            crate::step::fix::RollingPart::Contacts
        } else {
            crate::step::fix::RollingPart::None
        }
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
                    let grid = CellGrid::build(&p.x, 2.0 * rmax + ctx.skin);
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
        let WallGran { laws, target, .. } = self;
        match target {
            WallTarget::Primitive { shape, candidates, history } => {
                let law = &laws[0];
                let p = &mut ctx.scene.particles;
                history.resize(p.len() * stride, 0.0);
                // The energy ledger's tally, chosen once per call: `()` when it is off.
                match ctx.energy.as_deref_mut() {
                    Some(ledger) => {
                        let mut tally = LedgerTally { ledger, layout: Layout::of(law) };
                        with_kernel!(law, k => primitive_wall(&k, *shape, candidates, history, stride, p, ctx.dt, ctx.update, &mut tally))
                    }
                    None => with_kernel!(law, k => primitive_wall(&k, *shape, candidates, history, stride, p, ctx.dt, ctx.update, &mut ())),
                }
            }
            WallTarget::Mesh { mesh_ids, contacts, candidates } => {
                for (m, mid) in mesh_ids.iter().enumerate() {
                    let Some(mk) = ctx.scene.mesh_index(mid) else { continue };
                    let law = &laws[m];
                    let Scene { particles, meshes, .. } = &mut *ctx.scene;
                    contacts[m].resize(particles.len(), Vec::new());
                    let mesh = &mut meshes[mk];
                    match ctx.energy.as_deref_mut() {
                        Some(ledger) => {
                            let mut tally = LedgerTally { ledger, layout: Layout::of(law) };
                            with_kernel!(law, k => mesh_wall(&k, mesh, &candidates[m], &mut contacts[m], stride, particles, ctx.dt, ctx.update, &mut tally))
                        }
                        None => with_kernel!(law, k => mesh_wall(&k, mesh, &candidates[m], &mut contacts[m], stride, particles, ctx.dt, ctx.update, &mut ())),
                    }
                }
            }
        }
    }

    fn save_state(&self, scene: &Scene) -> Option<Vec<u8>> {
        let mut w = Writer::default();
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
        let mut r = Reader::new(data, "the restart state of a wall/gran fix");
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
