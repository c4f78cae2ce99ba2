//! `fix mesh/surface[/stress]` (the mesh itself lives in `scene.meshes`) and `fix move/mesh`.

use std::any::Any;

use eepa_law::Vec3;

use crate::scene::mesh::Mesh;
use crate::scene::Scene;
use crate::codec::{Reader, Writer};
use crate::step::fix::{Fix, FixContext};

/// `fix ID all mesh/surface[/stress] file F.stl type N ...`: the mesh lives in `scene.meshes`.
pub struct MeshSurface {
    pub id: String,
    pub stress: bool,
    /// The mesh moved more than half the skin: rebuild at the next step (LIGGGHTS sets
    /// next_reneighbor = step + 1 in pre_force).
    pub rebuild_pending: bool,
}

impl MeshSurface {
    fn mesh<'s>(&self, scene: &'s Scene) -> Option<&'s Mesh> {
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
        let mut w = Writer::default();
        self.mesh(scene)?.save_state(&mut w);
        Some(w.bytes)
    }
    fn load_state(&mut self, data: &[u8], scene: &mut Scene) -> Result<(), String> {
        let k = scene.mesh_index(&self.id).ok_or_else(|| format!("fix {}: mesh is gone", self.id))?;
        let mut r = Reader::new(data, "the restart state of a mesh");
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
