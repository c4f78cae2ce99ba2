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
    /// Every run's set-up recalculates the surface properties from the nodes
    /// (FixMesh::setup_pre_force → pbcExchangeBorders(1)); `wear finnie` reads `k_finnie`
    /// (peratomtypepair) of the mesh's type with every type.
    fn init(&mut self, ctx: &mut FixContext) -> Result<(), String> {
        let Some(k) = ctx.scene.mesh_index(&self.id) else { return Ok(()) };
        ctx.scene.meshes[k].refresh_surface();
        if ctx.scene.meshes[k].wear.is_none() {
            return Ok(());
        }
        let n = ctx.scene.domain()?.ntypes;
        let table = ctx.scene.properties.per_type_pair("k_finnie", n, &format!("fix {} mesh/surface/stress wear finnie", self.id))?;
        let mesh = &mut ctx.scene.meshes[k];
        let row = mesh.wall_type as usize - 1;
        if let Some(w) = mesh.wear.as_mut() {
            w.k_finnie = table[row * n..(row + 1) * n].to_vec();
        }
        Ok(())
    }
    fn wants_rebuild(&self, _ctx: &FixContext) -> bool {
        self.rebuild_pending
    }
    fn post_rebuild(&mut self, ctx: &mut FixContext) {
        if let Some(k) = ctx.scene.mesh_index(&self.id) {
            let mesh = &mut ctx.scene.meshes[k];
            // At a rebuild a moving mesh's surface properties, and every mesh's in a changing
            // box, are recalculated from the nodes (FixMesh::pre_force → pbcExchangeBorders(0)
            // → refreshOwned).
            if mesh.moving || ctx.scene.domain.as_ref().is_some_and(|d| d.shrink_wrapped()) {
                mesh.refresh_surface();
            }
            mesh.store_nodes();
        }
        self.rebuild_pending = false;
    }
    fn pre_force(&mut self, ctx: &mut FixContext) {
        if let Some(k) = ctx.scene.mesh_index(&self.id) {
            let mesh = &mut ctx.scene.meshes[k];
            if mesh.moved_too_far(ctx.skin) {
                self.rebuild_pending = true;
            }
            mesh.begin_forces(ctx.update);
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

/// `fix ID all move/mesh mesh MESH_ID linear VX VY VZ | rotate origin X Y Z axis X Y Z period T`.
pub struct MoveMesh {
    pub id: String,
    pub mesh_id: String,
    pub motion: Motion,
}

/// How a `move/mesh` moves its mesh (LIGGGHTS' mesh movers).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion {
    /// MeshMoverLinear: every node at this velocity, m/s.
    Linear(Vec3),
    /// MeshMoverRotate: about the axis (unit, as vectorNormalize3D makes it) through the
    /// origin at ω = 2π / period, rad/s (one move/mesh per mesh, so the origin stays).
    Rotate { origin: Vec3, axis: Vec3, omega: f64 },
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
        ctx.scene.meshes[k].node_velocity = None;
        Ok(())
    }
    fn initial_integrate(&mut self, ctx: &mut FixContext) {
        let Some(k) = ctx.scene.mesh_index(&self.mesh_id) else { return };
        let mesh = &mut ctx.scene.meshes[k];
        match self.motion {
            Motion::Linear(v) => {
                let dx = [v[0] * ctx.dt, v[1] * ctx.dt, v[2] * ctx.dt];
                mesh.velocity = Some(v);
                mesh.translate(dx);
                // The reference point is a global property of frame 'general': it moves too.
                let p = mesh.reference_point;
                mesh.reference_point = [p[0] + dx[0], p[1] + dx[1], p[2] + dx[2]];
            }
            Motion::Rotate { origin, axis, omega } => {
                let q = crate::scene::mesh::rotation(axis, omega * ctx.dt);
                mesh.rotate_nodes(q, origin);
                mesh.rotate_properties(q);
                let r = mesh.reference_point;
                let arm = [r[0] - origin[0], r[1] - origin[1], r[2] - origin[2]];
                let turned = crate::scene::mesh::quat_rotate(q, arm);
                mesh.reference_point = [turned[0] + origin[0], turned[1] + origin[1], turned[2] + origin[2]];
                // v = 0 + ω × (node − origin), at the nodes' new positions (LIGGGHTS zeroes the
                // node velocities and adds each mover's; the 0 + turns −0 into +0 as it does).
                let w = [axis[0] * omega, axis[1] * omega, axis[2] * omega];
                let o = origin;
                mesh.node_velocity = Some(
                    mesh.tris
                        .iter()
                        .map(|t| {
                            t.node.map(|n| {
                                let r = [n[0] - o[0], n[1] - o[1], n[2] - o[2]];
                                let v = [w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2], w[0] * r[1] - w[1] * r[0]];
                                [0.0 + v[0], 0.0 + v[1], 0.0 + v[2]]
                            })
                        })
                        .collect(),
                );
            }
        }
    }
    fn remove(&mut self, scene: &mut Scene) {
        if let Some(k) = scene.mesh_index(&self.mesh_id) {
            scene.meshes[k].velocity = None;
            scene.meshes[k].node_velocity = None;
            scene.meshes[k].moving = false;
        }
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}
