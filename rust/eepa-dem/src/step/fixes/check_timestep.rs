//! `fix ID GROUP check/timestep/gran N FR FH [warn yes|no] [error yes|no] [vmax V]`
//! (fix_check_timestep_gran.cpp): every N steps, at the end of the step, the time step as a
//! fraction of the smallest Rayleigh time and of the smallest Hertz time of the group's
//! spheres, and the largest relative travel per step as a fraction of the skin; a warning
//! (or with `error yes` an error) when a fraction passes its limit. The global vector is those
//! three fractions (0 before the first check).
//!
//! As LIGGGHTS: the Rayleigh time is π R √(ρ/G) / (0.1631 ν + 0.8766) with G = Y / (2(1 + ν));
//! the Hertz time of a sphere hitting its twin is 2.87 (m*² / (R* Y*² v))^0.2 with m* its
//! mass, R* half its radius, Y* its type's effective modulus and v the largest relative
//! speed, max(2 v_max, v_max + the meshes' node speed), or `vmax` if larger. LIGGGHTS takes
//! the node speed of the moving meshes of its last mesh wall; eepa-dem of every moving mesh.

use std::any::Any;
use std::f64::consts::PI;

use eepa_law::native::effective_youngs_modulus;

use crate::scene::parse::{expect_keyword_value, integer, number, yes_no};
use crate::scene::Scene;
use crate::step::fix::{Fix, FixContext};

/// LIGGGHTS' starting value of the Rayleigh-time minimum (no sphere in the group).
const BIG: f64 = 1e20;

pub struct CheckTimestep {
    pub id: String,
    groupbit: u32,
    every: u64,
    limit_rayleigh: f64,
    limit_hertz: f64,
    warn: bool,
    error: bool,
    vmax_user: f64,
    /// Young's modulus and Poisson's ratio by type (index type − 1), from the set-up.
    youngs: Vec<f64>,
    poisson: Vec<f64>,
    /// dt / Rayleigh time, dt / Hertz time, relative travel per step / skin.
    fractions: [f64; 3],
}

impl CheckTimestep {
    pub fn parse(id: &str, groupbit: u32, args: &[String]) -> Result<CheckTimestep, String> {
        let mut i = if args.first().map(|s| s.as_str()) == Some("check_every_time") { 1 } else { 0 };
        if args.len() < i + 3 {
            return Err("Illegal fix check/timestep/gran command, not enough arguments: 'fix ID group check/timestep/gran N fraction_rayleigh fraction_hertz'".into());
        }
        let every = integer(&args[i], "check/timestep/gran interval")?;
        if every <= 0 {
            return Err("fix check/timestep/gran: the interval must be > 0".into());
        }
        let mut f = CheckTimestep {
            id: id.to_string(),
            groupbit,
            every: every as u64,
            limit_rayleigh: number(&args[i + 1], "fraction of the Rayleigh time")?,
            limit_hertz: number(&args[i + 2], "fraction of the Hertz time")?,
            warn: true,
            error: false,
            vmax_user: 0.0,
            youngs: Vec::new(),
            poisson: Vec::new(),
            fractions: [0.0; 3],
        };
        i += 3;
        while i < args.len() {
            match args[i].as_str() {
                "warn" => f.warn = yes_no(args, i)?,
                "error" => f.error = yes_no(args, i)?,
                "vmax" => f.vmax_user = number(expect_keyword_value(args, i)?, "vmax")?,
                other => return Err(format!("fix check/timestep/gran: unknown keyword '{other}' (warn, error, vmax)")),
            }
            i += 2;
        }
        Ok(f)
    }

    /// FixCheckTimestepGran::calc_rayleigh_hertz_estims: the Rayleigh time, the Hertz time,
    /// the largest relative speed and the smallest radius.
    fn estimates(&self, scene: &Scene) -> (f64, f64, f64, f64) {
        let p = &scene.particles;
        let mut rayleigh = BIG;
        let mut r_min = BIG;
        let mut vmax_sq = 0.0f64;
        for i in 0..p.len() {
            if p.mask[i] & self.groupbit == 0 {
                continue;
            }
            let t = p.kind[i] as usize - 1;
            let (y, nu) = (self.youngs[t], self.poisson[t]);
            let shear = y / (2.0 * (nu + 1.0));
            let rayleigh_i = PI * p.radius[i] * (p.density[i] / shear).sqrt() / (0.1631 * nu + 0.8766);
            if rayleigh_i < rayleigh {
                rayleigh = rayleigh_i;
            }
            let v = p.v[i];
            vmax_sq = vmax_sq.max(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            if p.radius[i] < r_min {
                r_min = p.radius[i];
            }
        }
        if self.vmax_user * self.vmax_user > vmax_sq {
            vmax_sq = self.vmax_user * self.vmax_user;
        }
        let mesh_sq = scene
            .meshes
            .iter()
            .filter(|m| m.moving)
            .map(|m| m.max_node_speed_sq())
            .fold(0.0, f64::max);
        let v_rel = (2.0 * vmax_sq.sqrt()).max(vmax_sq.sqrt() + mesh_sq.sqrt());
        let mut hertz = 1000000.0;
        if !(v_rel < 1e-13 && v_rel > -1e-13) {
            let ntypes = self.youngs.len();
            for ti in 1..=ntypes {
                let y_eff = effective_youngs_modulus(self.youngs[ti - 1], self.poisson[ti - 1], self.youngs[ti - 1], self.poisson[ti - 1]);
                for i in 0..p.len() {
                    if p.mask[i] & self.groupbit == 0 || p.kind[i] as usize != ti {
                        continue;
                    }
                    let r = p.radius[i];
                    let m_eff = 4.0 * r * r * r * PI / 3.0 * p.density[i];
                    let r_eff = r / 2.0;
                    let hertz_i = 2.87 * (m_eff * m_eff / (r_eff * y_eff * y_eff * v_rel)).powf(0.2);
                    if hertz_i < hertz {
                        hertz = hertz_i;
                    }
                }
            }
        }
        (rayleigh, hertz, v_rel, r_min)
    }
}

impl Fix for CheckTimestep {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "check/timestep/gran"
    }
    fn init(&mut self, ctx: &mut FixContext) -> Result<(), String> {
        if ctx.scene.pair_style.is_none() {
            return Err("Fix check/timestep/gran can only be used together with: gran".into());
        }
        let ntypes = ctx.scene.domain()?.ntypes;
        let caller = "fix check/timestep/gran";
        let props = &ctx.scene.properties;
        if !props.contains("youngsModulus") || !props.contains("poissonsRatio") {
            return Err("Fix check/timestep/gran only works with a pair style that defines youngsModulus and poissonsRatio".into());
        }
        self.youngs = props.per_type("youngsModulus", ntypes, caller)?;
        self.poisson = props.per_type("poissonsRatio", ntypes, caller)?;
        Ok(())
    }
    fn end_of_step(&mut self, ctx: &mut FixContext) -> Result<(), String> {
        if ctx.step % self.every != 0 {
            return Ok(());
        }
        let (rayleigh, hertz, v_rel, r_min) = self.estimates(ctx.scene);
        let dt = ctx.dt;
        self.fractions = [dt / rayleigh, dt / hertz, v_rel * dt / ctx.skin];
        if !(self.error || self.warn) {
            return Ok(());
        }
        let mut problems = Vec::new();
        if self.fractions[0] > self.limit_rayleigh {
            problems.push(format!("time-step is {:.6} % of rayleigh time", self.fractions[0] * 100.0));
        }
        if self.fractions[1] > self.limit_hertz {
            problems.push(format!("time-step is {:.6} % of hertz time", self.fractions[1] * 100.0));
        }
        if self.fractions[2] > 1.0 {
            problems.push(format!(
                "time step too large or skin too small - particles may relatively travel a distance of {:.6} per time-step, but skin is {:.6}",
                v_rel * dt,
                ctx.skin
            ));
        }
        if v_rel * dt > r_min {
            problems.push("time step way too large - particles relativley move further than the minimum radius in one step".to_string());
        }
        for p in problems {
            if self.error {
                return Err(format!("fix {} (check/timestep/gran) at step {}: {p}", self.id, ctx.step));
            }
            ctx.out.warning(&p);
        }
        Ok(())
    }
    fn vector_len(&self, _scene: &Scene) -> usize {
        3
    }
    fn vector(&self, index: usize, _scene: &Scene) -> Result<f64, String> {
        match index {
            1..=3 => Ok(self.fractions[index - 1]),
            _ => Err(format!(
                "fix {} has a global vector of 3 values (time step / Rayleigh time, / Hertz time, travel / skin), index {index} is out of range",
                self.id
            )),
        }
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}
