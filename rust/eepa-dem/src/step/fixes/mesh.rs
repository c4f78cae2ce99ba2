//! `fix mesh/surface[/stress[/servo]]` (the mesh itself lives in `scene.meshes`; the servo
//! wall's controller in `servo.rs`) and `fix move/mesh`.

use std::any::Any;

use eepa_law::Vec3;

use crate::scene::mesh::Mesh;
use crate::scene::Scene;
use crate::codec::{Reader, Writer};
use crate::step::fix::{DeckAnswer, DeckRequest, Fix, FixContext};

/// `fix ID all mesh/surface[/stress[/servo]] file F.stl type N ...`: the mesh lives in
/// `scene.meshes`.
pub struct MeshSurface {
    pub id: String,
    pub stress: bool,
    /// The mesh moved more than half the skin: rebuild at the next step (LIGGGHTS sets
    /// next_reneighbor = step + 1 in pre_force).
    pub rebuild_pending: bool,
    /// `mesh/surface/stress/servo`: the servo wall.
    pub servo: Option<super::servo::Servo>,
    /// The servo's target variable, evaluated for this step's `final_integrate`.
    pub servo_target: Option<f64>,
    /// `surface_vel` or `surface_ang_vel`, when a variable sets it anew at every step.
    pub surface: Option<SurfaceMotion>,
}

/// A conveyor's surface velocity or a roller's surface rotation (the nodes stay), with the
/// variables that set it before every step's forces (FixMeshSurface::pre_force: setVel,
/// setAngVel). Until the first step the variables' parts are 0, as LIGGGHTS evaluates them
/// only from then on.
#[derive(Clone, Debug, PartialEq)]
pub enum SurfaceMotion {
    Vel { value: Vec3, vars: [Option<String>; 3] },
    Spin { origin: Vec3, axis: Vec3, omega: f64, var: Option<String> },
}

impl SurfaceMotion {
    pub fn has_variables(&self) -> bool {
        !self.variables().is_empty()
    }

    fn variables(&self) -> Vec<&String> {
        match self {
            SurfaceMotion::Vel { vars, .. } => vars.iter().flatten().collect(),
            SurfaceMotion::Spin { var, .. } => var.iter().collect(),
        }
    }

    /// Set the mesh's node velocities from the current values.
    pub fn apply(&self, mesh: &mut Mesh) {
        match self {
            SurfaceMotion::Vel { value, .. } => mesh.set_surface_velocity(*value),
            SurfaceMotion::Spin { origin, axis, omega, .. } => mesh.set_surface_spin(*origin, *axis, *omega),
        }
    }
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
        match (self.stress, self.servo.is_some()) {
            (_, true) => "mesh/surface/stress/servo",
            (true, false) => "mesh/surface/stress",
            _ => "mesh/surface",
        }
    }
    /// Every run's set-up recalculates the surface properties from the nodes
    /// (FixMesh::setup_pre_force → pbcExchangeBorders(1)); `wear finnie` reads `k_finnie`
    /// (peratomtypepair) of the mesh's type with every type.
    fn init(&mut self, ctx: &mut FixContext) -> Result<(), String> {
        let Some(k) = ctx.scene.mesh_index(&self.id) else { return Ok(()) };
        ctx.scene.meshes[k].refresh_surface();
        // SurfaceMesh::qualityCheck, at the first run's set-up.
        if let Some((line, cos)) = ctx.scene.meshes[k].sharp_corner().filter(|_| !ctx.scene.meshes[k].checked) {
            let mesh = &mut ctx.scene.meshes[k];
            let message = format!(
                "Mesh {}: The minimum angle of the mesh element at line {line} ({:.3}°) is lower than the specified curvature ({:.6}°). Increase mesh quality or decrease curvature",
                self.id,
                cos.acos().to_degrees(),
                mesh.curvature.acos() * 180. / std::f64::consts::PI
            );
            if !mesh.curvature_tolerant {
                return Err(format!("{message}; or set 'curvature_tolerant yes' (LIGGGHTS: Fix mesh: Bad mesh, cannot continue)"));
            }
            ctx.out.warning(&message);
        }
        ctx.scene.meshes[k].checked = true;
        if let Some(servo) = self.servo.as_mut() {
            servo.setup(&mut ctx.scene.meshes[k], ctx.dt, ctx.skin).map_err(|e| format!("fix {} mesh/surface/stress/servo: {e}", self.id))?;
        }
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
    fn initial_integrate(&mut self, ctx: &mut FixContext) {
        if let (Some(servo), Some(k)) = (self.servo.as_mut(), ctx.scene.mesh_index(&self.id)) {
            servo.step(&mut ctx.scene.meshes[k], ctx.dt);
        }
    }
    fn pre_force_requests(&self, _step: u64, setup: bool) -> Vec<DeckRequest> {
        match &self.surface {
            Some(s) if !setup => s.variables().into_iter().map(|n| DeckRequest::Value(format!("v_{n}"))).collect(),
            _ => Vec::new(),
        }
    }
    fn final_integrate_requests(&self, _step: u64) -> Vec<DeckRequest> {
        match self.servo.as_ref().map(|s| &s.target) {
            Some(super::servo::Target::Variable(name)) => vec![DeckRequest::Value(format!("v_{name}"))],
            _ => Vec::new(),
        }
    }
    fn deck_answers(&mut self, _step: u64, answers: Vec<DeckAnswer>, ctx: &mut FixContext) -> Result<(), String> {
        // A mesh has either a servo (final_integrate's target) or a surface motion
        // (pre_force's variables), never both.
        if let Some(surface) = self.surface.as_mut() {
            let mut values = answers.iter().filter_map(|a| if let DeckAnswer::Number(v) = a { Some(*v) } else { None });
            match surface {
                SurfaceMotion::Vel { value, vars } => {
                    for (slot, var) in value.iter_mut().zip(vars.iter()) {
                        if var.is_some() {
                            *slot = values.next().unwrap_or(*slot);
                        }
                    }
                }
                SurfaceMotion::Spin { omega, .. } => *omega = values.next().unwrap_or(*omega),
            }
            if let Some(k) = ctx.scene.mesh_index(&self.id) {
                surface.apply(&mut ctx.scene.meshes[k]);
            }
            return Ok(());
        }
        if let Some(DeckAnswer::Number(t)) = answers.first() {
            if *t == 0. {
                return Err(format!("fix {}: Set point (desired force/torque/shear) has to be != 0.0: the target_val variable is 0", self.id));
            }
            self.servo_target = Some(*t);
        }
        Ok(())
    }
    /// The stress totals of the step, then the servo's controller on them (the stress
    /// module precedes the servo module in LIGGGHTS' module order).
    fn final_integrate(&mut self, ctx: &mut FixContext) {
        if let Some(k) = ctx.scene.mesh_index(&self.id) {
            let mesh = &mut ctx.scene.meshes[k];
            mesh.finish_forces();
            if let Some(servo) = self.servo.as_mut() {
                servo.control(mesh.force, ctx.dt, self.servo_target.take());
                mesh.velocity = Some(servo.vcm);
            }
        }
    }
    fn vector_len(&self, _scene: &Scene) -> usize {
        match (self.stress, self.servo.is_some()) {
            (false, _) => 0,
            (true, false) => 9,
            (true, true) => 12,
        }
    }
    fn vector(&self, index: usize, scene: &Scene) -> Result<f64, String> {
        if !self.stress {
            return Err(format!("fix {} (mesh/surface) has no global vector; use mesh/surface/stress", self.id));
        }
        if let Some(servo) = self.servo.as_ref().filter(|_| index > 9) {
            return servo.vector(index - 9).ok_or_else(|| format!("fix {} has 12 global values; index {index} is out of range", self.id));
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
        if let Some(servo) = &self.servo {
            servo.save_state(&mut w);
        }
        Some(w.bytes)
    }
    fn load_state(&mut self, data: &[u8], scene: &mut Scene) -> Result<(), String> {
        let k = scene.mesh_index(&self.id).ok_or_else(|| format!("fix {}: mesh is gone", self.id))?;
        let mut r = Reader::new(data, "the restart state of a mesh");
        scene.meshes[k].load_state(&mut r)?;
        if let Some(servo) = self.servo.as_mut() {
            servo.load_state(&mut r)?;
        }
        Ok(())
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// `fix ID all move/mesh mesh MESH_ID STYLE ARGS`, STYLE one of `linear VX VY VZ`,
/// `linear/variable v_X v_Y v_Z`, `wiggle amplitude AX AY AZ period T`,
/// `rotate origin X Y Z axis X Y Z period T`,
/// `riggle origin X Y Z axis X Y Z period T amplitude DEGREES`.
pub struct MoveMesh {
    pub id: String,
    pub mesh_id: String,
    pub motion: Motion,
    /// Time since the fix was made, s (FixMoveMesh::time_, kept in restart files): the phase
    /// of `wiggle` and `riggle`.
    pub time: f64,
    /// The velocity `linear/variable` evaluated for this step, m/s.
    pub variable_velocity: Vec3,
}

/// How a `move/mesh` moves its mesh (LIGGGHTS' mesh movers).
#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    /// MeshMoverLinear: every node at this velocity, m/s.
    Linear(Vec3),
    /// MeshMoverLinearVariable: at the velocity of three equal-style variables (names
    /// without `v_`), evaluated at each step's `initial_integrate`.
    LinearVariable([String; 3]),
    /// MeshMoverWiggle: velocity A ω cos(ω t), ω = 2π / period.
    Wiggle { amplitude: Vec3, omega: f64 },
    /// MeshMoverRotate: about the axis (unit, as vectorNormalize3D makes it) through the
    /// origin at ω = 2π / period, rad/s (one move/mesh per mesh, so the origin stays).
    Rotate { origin: Vec3, axis: Vec3, omega: f64 },
    /// MeshMoverRiggle: about the axis through the origin at the angular velocity
    /// ω φ cos(ω t), φ the amplitude in radians (π · degrees / 180), ω = 2π / period.
    Riggle { origin: Vec3, axis: Vec3, omega: f64, amplitude: f64 },
}

impl MoveMesh {
    pub fn new(id: &str, mesh_id: String, motion: Motion) -> MoveMesh {
        MoveMesh { id: id.into(), mesh_id, motion, time: 0.0, variable_velocity: [0.0; 3] }
    }
}

/// Translate `mesh` by v dt with node velocity v; the reference point (a global property of
/// frame 'general') moves too.
fn translate(mesh: &mut Mesh, v: Vec3, dt: f64) {
    let dx = [v[0] * dt, v[1] * dt, v[2] * dt];
    mesh.velocity = Some(v);
    mesh.translate(dx);
    let p = mesh.reference_point;
    mesh.reference_point = [p[0] + dx[0], p[1] + dx[1], p[2] + dx[2]];
}

/// Turn `mesh` by `omega dt` about `axis` through `origin`, node velocities ω × r.
fn turn(mesh: &mut Mesh, origin: Vec3, axis: Vec3, omega: f64, dt: f64) {
    let q = crate::scene::mesh::rotation(axis, omega * dt);
    mesh.rotate_nodes(q, origin);
    mesh.rotate_properties(q);
    let r = mesh.reference_point;
    let arm = [r[0] - origin[0], r[1] - origin[1], r[2] - origin[2]];
    let turned = crate::scene::mesh::quat_rotate(q, arm);
    mesh.reference_point = [turned[0] + origin[0], turned[1] + origin[1], turned[2] + origin[2]];
    // v = 0 + ω × (node − origin), at the nodes' new positions (LIGGGHTS zeroes the node
    // velocities and adds each mover's; the 0 + turns −0 into +0 as it does).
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
    /// linear/variable evaluates its variables in its own `initial_integrate`: the engine
    /// answers just before it.
    fn initial_integrate_requests(&self, _step: u64) -> Vec<DeckRequest> {
        match &self.motion {
            Motion::LinearVariable(names) => names.iter().map(|n| DeckRequest::Value(format!("v_{n}"))).collect(),
            _ => Vec::new(),
        }
    }
    fn deck_answers(&mut self, _step: u64, answers: Vec<DeckAnswer>, _ctx: &mut FixContext) -> Result<(), String> {
        for (slot, answer) in self.variable_velocity.iter_mut().zip(answers) {
            if let DeckAnswer::Number(v) = answer {
                *slot = v;
            }
        }
        Ok(())
    }
    fn initial_integrate(&mut self, ctx: &mut FixContext) {
        let Some(k) = ctx.scene.mesh_index(&self.mesh_id) else { return };
        let mesh = &mut ctx.scene.meshes[k];
        self.time += ctx.dt;
        let t = self.time;
        match self.motion {
            Motion::Linear(v) => translate(mesh, v, ctx.dt),
            Motion::LinearVariable(_) => translate(mesh, self.variable_velocity, ctx.dt),
            Motion::Wiggle { amplitude: a, omega } => {
                let s = omega * (omega * t).cos();
                translate(mesh, [a[0] * s, a[1] * s, a[2] * s], ctx.dt)
            }
            Motion::Rotate { origin, axis, omega } => turn(mesh, origin, axis, omega, ctx.dt),
            Motion::Riggle { origin, axis, omega, amplitude } => turn(mesh, origin, axis, omega * amplitude * (omega * t).cos(), ctx.dt),
        }
    }
    fn save_state(&self, _scene: &Scene) -> Option<Vec<u8>> {
        let mut w = Writer::default();
        w.f64(self.time);
        Some(w.bytes)
    }
    fn load_state(&mut self, data: &[u8], _scene: &mut Scene) -> Result<(), String> {
        let mut r = Reader::new(data, "the restart state of a move/mesh");
        self.time = r.f64()?;
        Ok(())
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
