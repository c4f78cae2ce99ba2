//! The fixes eepa-dem knows, one file per family; the small core ones (property/global,
//! nve/sphere, gravity) are here.

pub mod adapt;
pub mod ave_time;
pub mod check_timestep;
pub mod insert;
pub mod insert_stream;
pub mod mesh;
pub mod print;
pub mod servo;
pub mod wall_gran;

use std::any::Any;

use eepa_law::Vec3;

use crate::scene::parse::{number, vec3};
use crate::step::fix::{Fix, FixContext};
use crate::step::integrate;
use crate::scene::Scene;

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
    pub cache: integrate::Cache,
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
        let spin = ctx.energy.as_deref_mut().map(|l| &mut l.spin);
        integrate::initial_integrate(&mut ctx.scene.particles, self.groupbit, ctx.dt, &mut self.cache, spin);
    }
    fn final_integrate(&mut self, ctx: &mut FixContext) {
        let spin = ctx.energy.as_deref_mut().map(|l| &mut l.spin);
        integrate::final_integrate(&mut ctx.scene.particles, self.groupbit, ctx.dt, &mut self.cache, spin);
    }
    fn integrates(&self) -> bool {
        true
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// `fix ID all eepa/rolling/implicit`: the per-sphere pass of the implicit rolling friction,
/// named. LIGGGHTS + eepa needs it in a deck whose only implicit contacts are at walls (a wall
/// cannot create a fix in LIGGGHTS); a pair style with `rolling_friction edem/implicit`
/// creates it there by itself. Here the pass is part of nve/sphere's spin update, so the
/// fix only marks it as present.
pub struct RollingPass {
    pub id: String,
}

impl Fix for RollingPass {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "eepa/rolling/implicit"
    }
    fn rolling_implicit(&self) -> crate::step::fix::RollingPart {
        crate::step::fix::RollingPart::Pass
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
        if args.len() < 2 {
            return Err("expected 'gravity MAGNITUDE vector X Y Z'".into());
        }
        let magnitude = number(&args[0], "gravity magnitude")?;
        let dir = match args[1].as_str() {
            "vector" => {
                if args.len() != 5 {
                    return Err("'gravity M vector X Y Z' takes exactly 3 direction components".into());
                }
                vec3(args, 2, "gravity direction")?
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


/// The gravity fixes among `fixes`, as (group bit, acceleration).
pub fn gravity_of(fixes: &[Box<dyn Fix>]) -> Vec<(u32, Vec3)> {
    fixes.iter().filter_map(|f| f.as_any().downcast_ref::<Gravity>()).map(|g| (g.groupbit, g.acceleration)).collect()
}
