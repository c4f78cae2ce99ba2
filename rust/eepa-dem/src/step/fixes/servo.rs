//! The servo wall of `fix mesh/surface/stress/servo` (mesh_module_stress_servo.cpp): a mesh
//! that moves along `axis` until the total force on it reaches `target_val`, its velocity set
//! by a PID controller on that force, at most `vel_max`.
//!
//! At each step's `initial_integrate` the centre of mass `com` moves by v dt and every node
//! is put at its position of the run's set-up plus the centre's displacement since then (not
//! incremented: LIGGGHTS' MultiNodeMesh::move(total)); the stress reference point follows the
//! centre. At `final_integrate`, once the mesh's total force of the step is summed,
//! e = s − F·axis (s = −target), ∫e += e dt, dF/dt = −(F·axis − F_old·axis) / dt, and
//! v = axis · (−vel_max (kp e + ki ∫e + kd dF/dt) / |s|), scaled down to vel_max when faster
//! (then, with ki > 0, ∫e is reset so that the controller gives the limit: anti-wind-up).
//! Every node moves at v. The fix's vector is the stress module's nine values, then the
//! centre (10–12).

use eepa_law::vector::{dot, norm};
use eepa_law::Vec3;

use crate::codec::{Reader, Writer};
use crate::scene::mesh::Mesh;
use crate::scene::parse::number;

/// The target force: a number, or an equal-style variable evaluated at every
/// `final_integrate`.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    Constant(f64),
    Variable(String),
}

#[derive(Clone, Debug)]
pub struct Servo {
    /// Centre of mass, m (the `com` given, then moved).
    pub xcm: Vec3,
    /// Its velocity, m/s: the controller's output.
    pub vcm: Vec3,
    /// Unit direction of the motion.
    pub axis: Vec3,
    pub target: Target,
    pub vel_max: f64,
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    /// Set point s = −target (the force on the mesh opposes the push) and 1 / |s|.
    sp_mag: f64,
    sp_mag_inv: f64,
    sum_err: f64,
    old_pv_mag: f64,
    /// The centre and the nodes at the run's set-up.
    xcm_orig: Vec3,
    nodes_orig: Vec<[Vec3; 3]>,
}

/// The servo keywords of LIGGGHTS 3.8 and what the mini-solver does with them.
pub const KEYWORDS: &[&str] = &["com", "ctrlPV", "vel_max", "target_val", "axis", "kp", "ki", "kd", "mode", "ratio"];

impl Servo {
    /// Parses the servo keywords from `args[*i]` on, as long as they come (LIGGGHTS' module
    /// loop); `vars_equal(name)` says whether an equal-style variable exists.
    pub fn parse(args: &[String], i: &mut usize, vars_equal: &dyn Fn(&str) -> Option<bool>) -> Result<Servo, String> {
        let mut com = None;
        let mut ctrl_force = None;
        let mut vel_max = 0.0;
        let mut target = None;
        let mut axis = [0.0; 3];
        let (mut kp, mut ki, mut kd) = (0.01, 0.0, 0.0);
        let value = |k: usize, what: &str| -> Result<&str, String> {
            args.get(k).map(|s| s.as_str()).ok_or_else(|| format!("not enough arguments for '{what}'"))
        };
        while *i < args.len() {
            let k = *i;
            match args[k].as_str() {
                "com" => {
                    com = Some(crate::scene::parse::vec3(args, k + 1, "com")?);
                    *i += 4;
                }
                "ctrlPV" => {
                    ctrl_force = Some(match value(k + 1, "ctrlPV")? {
                        "force" => true,
                        "torque" => return Err("ctrlPV torque (a servo that turns the mesh) is not supported by the mini-solver; ctrlPV force is".into()),
                        _ => return Err("only 'force', 'torque' are valid arguments for ctrlPV".into()),
                    });
                    *i += 2;
                }
                "vel_max" => {
                    vel_max = number(value(k + 1, "vel_max")?, "vel_max")?;
                    if !(vel_max > 0.) {
                        return Err("vel_max > 0 required".into());
                    }
                    *i += 2;
                }
                "target_val" => {
                    let v = value(k + 1, "target_val")?;
                    target = Some(match v.strip_prefix("v_") {
                        Some(name) => match vars_equal(name) {
                            None => return Err(format!("target_val: variable '{name}' does not exist")),
                            Some(false) => return Err(format!("target_val: variable '{name}' is not equal-style")),
                            Some(true) => Target::Variable(name.to_string()),
                        },
                        None => {
                            let t = number(v, "target_val")?;
                            if t == 0. {
                                return Err("'target_val' (desired force/torque) has to be != 0.0".into());
                            }
                            Target::Constant(t)
                        }
                    });
                    *i += 2;
                }
                "axis" => {
                    let a = crate::scene::parse::vec3(args, k + 1, "axis")?;
                    let n = norm(a);
                    if !(n > 0.0) {
                        return Err("the servo 'axis' must not be zero".into());
                    }
                    // vectorNormalize3D: a multiplication by 1/|a|.
                    let inv = 1. / n;
                    axis = [a[0] * inv, a[1] * inv, a[2] * inv];
                    *i += 4;
                }
                "kp" | "ki" | "kd" => {
                    let g = number(value(k + 1, &args[k])?, &args[k])?;
                    match args[k].as_str() {
                        "kp" => kp = g,
                        "ki" => ki = g,
                        _ => kd = g,
                    }
                    *i += 2;
                }
                "mode" | "ratio" => return Err(format!("servo '{}' (mode auto, the gain-scheduled controller) is not supported by the mini-solver; the PID controller (kp, ki, kd) is", args[k])),
                _ => break,
            }
        }
        // MeshModuleStressServo::error_checks, at creation rather than at the run's set-up.
        if ctrl_force.is_none() {
            return Err("please define 'ctrlPV' for the mesh".into());
        }
        let xcm = com.ok_or("please define 'com' for the mesh")?;
        let target = target.ok_or("please define 'target_val' for the mesh")?;
        if vel_max == 0. {
            return Err("please define 'vel_max' for the mesh".into());
        }
        if kp < 0. || ki < 0. || kd < 0. {
            return Err("kp, ki, and kd >= 0 required.".into());
        }
        if kp == 0. && ki == 0. && kd == 0. {
            return Err("kp, ki, and kd are zero. Please set a valid configuration".into());
        }
        if axis == [0.0; 3] {
            return Err("please define a non-zero 'axis' for the servo".into());
        }
        let mut servo = Servo {
            xcm,
            vcm: [0.0; 3],
            axis,
            target,
            vel_max,
            kp,
            ki,
            kd,
            sp_mag: 0.,
            sp_mag_inv: 0.,
            sum_err: 0.,
            old_pv_mag: 0.,
            xcm_orig: xcm,
            nodes_orig: Vec::new(),
        };
        if let Target::Constant(t) = servo.target {
            servo.set_target(t);
        }
        Ok(servo)
    }

    fn set_target(&mut self, target: f64) {
        self.sp_mag = -target;
        self.sp_mag_inv = 1. / self.sp_mag.abs();
    }

    /// A run's set-up (MeshModuleStressServo::init and setup_pre_force): the reference point
    /// is the centre, the set-up positions are kept, and vel_max must stay below half the
    /// skin per step.
    pub fn setup(&mut self, mesh: &mut Mesh, dt: f64, skin: f64) -> Result<(), String> {
        if self.vel_max >= skin / (2. * dt) {
            return Err(format!("vel_max < skin/(2.*dt) required: vel_max {} against skin/(2 dt) = {}", self.vel_max, skin / (2. * dt)));
        }
        mesh.reference_point = self.xcm;
        mesh.moving = true;
        self.xcm_orig = self.xcm;
        self.nodes_orig = mesh.tris.iter().map(|t| t.node).collect();
        Ok(())
    }

    /// The move of `initial_integrate`.
    pub fn step(&mut self, mesh: &mut Mesh, dt: f64) {
        let dx = [dt * self.vcm[0], dt * self.vcm[1], dt * self.vcm[2]];
        self.xcm = [self.xcm[0] + dx[0], self.xcm[1] + dx[1], self.xcm[2] + dx[2]];
        let total = [self.xcm[0] - self.xcm_orig[0], self.xcm[1] - self.xcm_orig[1], self.xcm[2] - self.xcm_orig[2]];
        mesh.place(&self.nodes_orig, total);
        mesh.reference_point = self.xcm;
    }

    /// The controller of `final_integrate`, on the mesh's total force of the step; `target`
    /// is the variable's value when the target is a variable. The nodes then move at `vcm`.
    pub fn control(&mut self, force: Vec3, dt: f64, target: Option<f64>) {
        if let Some(t) = target {
            self.set_target(t);
        }
        let pv_mag = dot(force, self.axis);
        let err = self.sp_mag - pv_mag;
        self.sum_err += err * dt;
        let dfdt = -(pv_mag - self.old_pv_mag) / dt;
        let ctrl_op_mag = -self.vel_max * (err * self.kp + self.sum_err * self.ki + dfdt * self.kd) * self.sp_mag_inv;
        self.vcm = [self.axis[0] * ctrl_op_mag, self.axis[1] * ctrl_op_mag, self.axis[2] * ctrl_op_mag];
        self.old_pv_mag = pv_mag;
        // limit_vel: saturation, with anti-wind-up of the integral part.
        let vmag = norm(self.vcm);
        if vmag > self.vel_max && vmag != 0. {
            let factor = self.vel_max / vmag;
            self.vcm = [self.vcm[0] * factor, self.vcm[1] * factor, self.vcm[2] * factor];
            if self.ki > 0. {
                let out = dot(self.vcm, self.axis);
                let sgn = ((0. < out) as i32 - (out < 0.) as i32) as f64;
                self.sum_err = (-sgn * self.sp_mag - err * self.kp) / self.ki;
            }
        }
    }

    /// The fix's vector beyond the stress module's nine: the centre, 1-based 1–3.
    pub fn vector(&self, index: usize) -> Option<f64> {
        (1..=3).contains(&index).then(|| self.xcm[index - 1])
    }

    /// What restart files keep (LIGGGHTS' global properties xcm and vcm; the controller's
    /// sums start anew).
    pub fn save_state(&self, w: &mut Writer) {
        w.f64s(&self.xcm);
        w.f64s(&self.vcm);
    }

    pub fn load_state(&mut self, r: &mut Reader) -> Result<(), String> {
        let (x, v) = (r.f64s()?, r.f64s()?);
        if x.len() != 3 || v.len() != 3 {
            return Err("servo state: expected a centre and a velocity".into());
        }
        self.xcm = [x[0], x[1], x[2]];
        self.vcm = [v[0], v[1], v[2]];
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    fn parse(s: &str) -> Result<Servo, String> {
        let args = words(s);
        let mut i = 0;
        Servo::parse(&args, &mut i, &|n| (n == "load").then_some(true))
    }

    #[test]
    fn parses_the_documented_example_and_stops_at_other_keywords() {
        let args = words("com 0. 0. 0. ctrlPV force axis 0. 0. 2. target_val 10 vel_max 1. kp 5. wear off");
        let mut i = 0;
        let s = Servo::parse(&args, &mut i, &|_| None).unwrap();
        assert_eq!((s.axis, s.vel_max, s.kp, s.ki, s.target.clone()), ([0., 0., 1.], 1., 5., 0., Target::Constant(10.)));
        assert_eq!((s.sp_mag, s.sp_mag_inv), (-10., 0.1));
        assert_eq!(args[i], "wear");
        assert_eq!(parse("com 0 0 0 ctrlPV force axis 0 0 1 target_val v_load vel_max 1").unwrap().target, Target::Variable("load".into()));
    }

    #[test]
    fn refuses_what_liggghts_refuses_and_what_it_does_not_support() {
        for (args, needle) in [
            ("com 0 0 0 axis 0 0 1 target_val 10 vel_max 1", "define 'ctrlPV'"),
            ("ctrlPV force axis 0 0 1 target_val 10 vel_max 1", "define 'com'"),
            ("com 0 0 0 ctrlPV force axis 0 0 1 vel_max 1", "define 'target_val'"),
            ("com 0 0 0 ctrlPV force axis 0 0 1 target_val 10", "define 'vel_max'"),
            ("com 0 0 0 ctrlPV force axis 0 0 1 target_val 0 vel_max 1", "has to be != 0.0"),
            ("com 0 0 0 ctrlPV force axis 0 0 1 target_val 10 vel_max -1", "vel_max > 0"),
            ("com 0 0 0 ctrlPV force axis 0 0 0 target_val 10 vel_max 1", "must not be zero"),
            ("com 0 0 0 ctrlPV force target_val 10 vel_max 1", "non-zero 'axis'"),
            ("com 0 0 0 ctrlPV force axis 0 0 1 target_val 10 vel_max 1 kp 0", "are zero"),
            ("com 0 0 0 ctrlPV force axis 0 0 1 target_val 10 vel_max 1 ki -1", ">= 0 required"),
            ("com 0 0 0 ctrlPV speed", "valid arguments for ctrlPV"),
            ("com 0 0 0 ctrlPV torque", "not supported"),
            ("com 0 0 0 ctrlPV force axis 0 0 1 target_val 10 vel_max 1 mode auto", "not supported"),
            ("com 0 0 0 ctrlPV force axis 0 0 1 target_val v_nope vel_max 1", "'nope' does not exist"),
            ("com 0 0", "com"),
        ] {
            let e = parse(args).err().unwrap_or_default();
            assert!(e.contains(needle), "{args}: {e}");
        }
    }

    #[test]
    fn the_controller_saturates_and_unwinds_its_integral() {
        let mut s = parse("com 0 0 0 ctrlPV force axis 0 0 1 target_val 10 vel_max 0.5 kp 1 ki 2").unwrap();
        // No contact force: e = s = −10, and the output 0.5 · 10.02 / 10 = 0.501 m/s is above vel_max.
        s.control([0.; 3], 1e-3, None);
        assert_eq!(s.vcm, [0., 0., 0.5]);
        // Anti-wind-up: ∫e makes kp e + ki ∫e give exactly the limit, (−sgn(v) s − kp e) / ki.
        assert_eq!(s.sum_err, (-1. * -10. - -10. * 1.) / 2.);
        // A force beyond the target pushes back.
        s.control([0., 0., -30.], 1e-3, None);
        assert!(s.vcm[2] < 0.5, "{:?}", s.vcm);
    }
}
