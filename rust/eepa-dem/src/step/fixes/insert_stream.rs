//! What `fix ID GROUP insert/stream ... insertion_face MESH [extrude_length L | insert_every K
//! [duration D]]` adds to the insertion of [`super::insert`], as LIGGGHTS 3.8 does it
//! (fix_insert_stream.cpp):
//!
//! - the insertion volume is the face (a planar `fix mesh/surface`) extruded against its
//!   normal, which is turned to point along the insertion velocity; `extrude_length` sets the
//!   interval, insert_every = int((L + 1e-14) / (dt |v_n|)), or `insert_every` sets the
//!   length, L = duration·dt·|v_n|, where v_n is the velocity's part along the normal;
//! - a random position is a random point of the face (the mesh's own stream: a triangle by
//!   area, then barycentric coordinates) moved back along the normal by a random length (the
//!   fix's stream);
//! - spheres are checked for overlap against the spheres near the extruded face only
//!   (`is_nearby`: not beyond one radius in front, not beyond L + 3 radii behind, and
//!   projecting onto the face), within LIGGGHTS' bounding box of that volume;
//! - an inserted sphere is frozen: until it has crossed the face (its release step, from its
//!   distance to the face's first node), every end of step puts it at its insertion position
//!   plus v_n times the time since insertion, with velocity v_n and no spin, force or torque;
//!   at the release step it takes the deck's velocity (drawn at insertion) and spin.

use eepa_law::vector::{dot, norm, scale, sub};
use eepa_law::Vec3;

use crate::codec::{Reader, Writer};
use crate::scene::mesh::Mesh;
use crate::scene::parse::{expect_keyword_value, integer, number, positive, yes_no};
use crate::scene::random::RanPark;
use crate::scene::Domain;

/// FIX_INSERT_STREAM_TINY.
const TINY: f64 = 1e-14;
/// SMALL_DMBRDR: Domain::is_in_subdomain widens a subdomain side on the box's side by this.
const SMALL_BORDER: f64 = 1e-8;

fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// Domain::is_in_subdomain on one process, where the subdomain is the box: lo ≤ p < hi, with
/// both sides widened by 1e-8 because they are the box's sides.
pub(super) fn in_subdomain(domain: &Domain, p: Vec3) -> bool {
    (0..3).all(|d| p[d] >= domain.lo[d] - SMALL_BORDER && p[d] < domain.hi[d] + SMALL_BORDER)
}

/// How long an insertion lasts when `insert_every` is given.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Duration {
    /// = insert_every.
    Default,
    /// `duration D`, or `duration_time T` converted with the time step at the fix's definition.
    Steps(u64),
}

/// One frozen sphere's release data (LIGGGHTS' `release_fix_insert_stream` per-atom vector).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Release {
    /// Position at insertion, m.
    x0: Vec3,
    /// Steps as LIGGGHTS keeps them: `reset_timestep` may take them below zero.
    insert_step: i64,
    release_step: i64,
    /// The velocity it moves with until released, m/s.
    v_integrate: Vec3,
    /// Velocity and spin it takes at its release.
    v: Vec3,
    omega: Vec3,
}

/// The insert/stream part of an insertion fix.
#[derive(Clone, Debug)]
pub struct Stream {
    pub face_id: String,
    extrude_length: f64,
    duration: Duration,
    parallel: bool,
    pub ntry_mc: usize,
    /// Face normal, turned so that it points along the insertion velocity.
    normal: Vec3,
    /// The insertion velocity projected on the normal, m/s.
    pub v_normal: Vec3,
    /// The face's first node, m.
    p_ref: Vec3,
    extrude_min: f64,
    extrude_max: f64,
    /// Bounding box of the extruded face, m.
    volume_lo: Vec3,
    volume_hi: Vec3,
    /// The insertion fraction is still to be measured (LIGGGHTS' do_ins_fraction_calc).
    fraction_due: bool,
    /// Largest radius the fix inserts (FixInsert::maxrad), m.
    maxrad: f64,
    /// Per particle index, the release data of the spheres this fix inserted.
    release: Vec<Option<Release>>,
}

impl Stream {
    pub(super) fn new() -> Stream {
        Stream {
            face_id: String::new(),
            extrude_length: 0.0,
            duration: Duration::Default,
            parallel: false,
            ntry_mc: 100000,
            normal: [0.0; 3],
            v_normal: [0.0; 3],
            p_ref: [0.0; 3],
            extrude_min: 0.0,
            extrude_max: 0.0,
            volume_lo: [0.0; 3],
            volume_hi: [0.0; 3],
            fraction_due: true,
            maxrad: 0.0,
            release: Vec::new(),
        }
    }

    /// Parse fix_insert_stream.cpp's keywords from `args[i..]`; `mesh_exists` says whether a
    /// mesh fix of that ID exists; `dt` is the time step now.
    pub(super) fn parse(&mut self, args: &[String], mut i: usize, mesh_exists: &dyn Fn(&str) -> bool, dt: f64) -> Result<(), String> {
        while i < args.len() {
            match args[i].as_str() {
                "insertion_face" => {
                    let m = expect_keyword_value(args, i)?;
                    if !mesh_exists(m) {
                        return Err(format!("fix insert/stream: could not find fix mesh/surface id you provided ('{m}')"));
                    }
                    self.face_id = m.to_string();
                    i += 2;
                }
                "extrude_length" => {
                    self.extrude_length = number(expect_keyword_value(args, i)?, "extrude_length")?;
                    if self.extrude_length < 0.0 {
                        return Err("fix insert/stream: invalid extrude_length (< 0)".into());
                    }
                    i += 2;
                }
                "duration" => {
                    let d = integer(expect_keyword_value(args, i)?, "duration")?;
                    if d < 1 {
                        return Err("fix insert/stream: 'duration' can not be < 1".into());
                    }
                    self.duration = Duration::Steps(d as u64);
                    i += 2;
                }
                "duration_time" => {
                    let t = number(expect_keyword_value(args, i)?, "duration_time")?;
                    let d = (t / dt) as i64;
                    if d < 1 {
                        return Err("fix insert/stream: 'duration' can not be < 1".into());
                    }
                    self.duration = Duration::Steps(d as u64);
                    i += 2;
                }
                "parallel" => {
                    self.parallel = yes_no(args, i)?;
                    i += 2;
                }
                "ntry_mc" => {
                    let n = positive(expect_keyword_value(args, i)?, "ntry_mc")?;
                    if n < 1000 {
                        return Err("fix insert/stream: ntry_mc must be > 1000".into());
                    }
                    self.ntry_mc = n;
                    i += 2;
                }
                "save_template" => {
                    if yes_no(args, i)? {
                        return Err("fix insert/stream: save_template yes is not supported".into());
                    }
                    i += 2;
                }
                other => return Err(format!("fix insert/stream: unknown keyword or wrong keyword order: '{other}'")),
            }
        }
        if self.face_id.is_empty() {
            return Err("fix insert/stream: must define an insertion face ('insertion_face MESH_ID')".into());
        }
        Ok(())
    }

    /// FixInsertStream::calc_insertion_properties, the geometric part: the normal, v_n and the
    /// interval or extrusion length. Returns insert_every.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn set_up(
        &mut self,
        face: &Mesh,
        v_insert: Vec3,
        insert_every: Option<u64>,
        check_overlap: bool,
        all_in: bool,
        max_r_bound: f64,
        maxrad: f64,
        dt: f64,
    ) -> Result<u64, String> {
        const WHAT: &str = "fix insert/stream";
        if self.face_id.is_empty() {
            return Err(format!("{WHAT}: must define an insertion face ('insertion_face MESH_ID')"));
        }
        if !face.is_planar() {
            return Err(format!("{WHAT}: command requires a planar face for insertion (mesh '{}' is not planar)", self.face_id));
        }
        if all_in {
            return Err(format!("{WHAT}: using all_in yes requires you to use a fix mesh/surface/planar, which eepa-dem does not support"));
        }
        let mut normal = face.tris[0].normal;
        if dot(v_insert, normal) < 0.0 {
            normal = scale(normal, -1.0);
        }
        let along = dot(v_insert, normal);
        self.v_normal = scale(normal, along);
        self.normal = normal;
        if norm(self.v_normal) < 1e-3 {
            return Err(format!("{WHAT}: insertion velocity projected on face normal is < 1e-3"));
        }
        self.p_ref = face.tris[0].node[0];
        if norm(v_insert) < 1e-5 {
            return Err(format!("{WHAT}: insertion velocity too low"));
        }
        if insert_every.is_none() && self.extrude_length == 0.0 {
            return Err(format!("{WHAT}: must define either 'insert_every' or 'extrude_length'"));
        }
        if insert_every.is_some() && self.extrude_length > 0.0 {
            return Err(format!("{WHAT}: must not provide both 'insert_every' and 'extrude_length'"));
        }
        if self.extrude_length > 0.0 && self.duration != Duration::Default {
            return Err(format!("{WHAT}: must not provide both 'extrude_length' and 'duration'"));
        }
        let every = match insert_every {
            None => {
                if self.extrude_length < 3.0 * max_r_bound && (all_in || check_overlap) {
                    return Err(format!("{WHAT}: 'extrude_length' is too small (it must be at least 3 times the largest radius, {})", 3.0 * max_r_bound));
                }
                let every = ((self.extrude_length + TINY) / (dt * norm(self.v_normal))) as u64;
                if every == 0 {
                    return Err(format!("{WHAT}: insertion velocity too high or extrude_length too low"));
                }
                every
            }
            Some(every) => {
                if every < 1 {
                    return Err(format!("{WHAT}: 'insert_every' must be > 0"));
                }
                let duration = match self.duration {
                    Duration::Default => every,
                    Duration::Steps(d) => d,
                };
                if duration > every {
                    return Err(format!("{WHAT}: 'duration' > 'insert_every' not allowed"));
                }
                self.extrude_length = duration as f64 * dt * norm(self.v_normal);
                if self.extrude_length < 2.0 * max_r_bound {
                    return Err(format!("{WHAT}: 'insert_every' or 'vel' is too small, or (bounding) radius of inserted particles too large"));
                }
                every
            }
        };
        let (lo, hi) = face.bounds();
        let ext = scale(normal, -self.extrude_length);
        let (t1, t2) = (add(lo, ext), add(hi, ext));
        self.volume_lo = [0, 1, 2].map(|d| lo[d].min(t1[d]));
        self.volume_hi = [0, 1, 2].map(|d| hi[d].max(t2[d]));
        self.extrude_min = 0.0;
        self.extrude_max = self.extrude_length;
        self.maxrad = maxrad;
        Ok(every)
    }

    /// The face's geometry has been worked out ([`Stream::set_up`]).
    pub(super) fn ready(&self) -> bool {
        self.v_normal != [0.0; 3]
    }

    /// FixInsertStream::pre_insert: whether the extruded face's bounding box is in the box.
    pub(super) fn volume_in_box(&self, domain: &Domain) -> bool {
        let inside = |p: Vec3| (0..3).all(|d| p[d] >= domain.lo[d] && p[d] <= domain.hi[d]);
        inside(self.volume_lo) && inside(self.volume_hi)
    }

    /// FixInsertStream::insertion_fraction: measured at the first insertion and again before
    /// every insertion while the box changes (shrink-wrapped sides); it draws `ntry_mc` random
    /// points from the face's stream and the fix's.
    pub(super) fn check_fraction(&mut self, face: &mut Mesh, rng: &mut RanPark, domain: &Domain) -> Result<(), String> {
        if !(domain.shrink_wrapped() || self.fraction_due) {
            return Ok(());
        }
        self.fraction_due = false;
        let mut n_in = 0usize;
        for _ in 0..self.ntry_mc {
            let p = face.random_point();
            let r = -(rng.uniform() * self.extrude_length);
            let p = add(p, scale(self.normal, r));
            if in_subdomain(domain, p) {
                n_in += 1;
            }
        }
        if self.parallel {
            // The extrusion lengths that reach into this process's box.
            self.extrude_min = self.extrude_length;
            self.extrude_max = 0.0;
            for corner in 0..8 {
                let c = [0, 1, 2].map(|d| if corner >> d & 1 == 0 { domain.lo[d] } else { domain.hi[d] });
                let along = -dot(sub(c, self.p_ref), self.normal);
                if along > 0.0 && along < self.extrude_length {
                    self.extrude_max = self.extrude_max.max(along);
                    self.extrude_min = self.extrude_min.min(along);
                } else if along < 0.0 {
                    self.extrude_min = 0.0;
                } else if along >= self.extrude_length {
                    self.extrude_max = self.extrude_length;
                }
            }
            if self.extrude_min == self.extrude_length {
                self.extrude_min = 0.0;
            }
            if self.extrude_max == 0.0 {
                self.extrude_max = self.extrude_length;
            }
        }
        let fraction = n_in as f64 / self.ntry_mc as f64;
        if !(0.9..=1.1).contains(&fraction) {
            return Err(format!(
                "fix insert/stream: insertion volume could not be distributed properly ({:.1} % of the extruded face lies in the box): the extrusion is too small or outside the box",
                100.0 * fraction
            ));
        }
        Ok(())
    }

    /// FixInsertStream::generate_random: a point of the face moved back by a random length.
    pub(super) fn random_position(&self, face: &mut Mesh, rng: &mut RanPark, radius: f64, check_overlap: bool) -> Vec3 {
        let p = face.random_point();
        let r = if check_overlap {
            -(rng.uniform() * self.extrude_max + radius + self.extrude_min)
        } else {
            -(rng.uniform() * (self.extrude_max - 2.0 * radius) + radius + self.extrude_min)
        };
        add(p, scale(self.normal, r))
    }

    /// FixInsertStream::is_nearby with the bounding box of getBoundingBox: whether an
    /// existing sphere at `x` is one the overlap check looks at. `None`: LIGGGHTS' box is
    /// empty and the check looks at no sphere.
    pub(super) fn near_filter<'a>(&'a self, face: &'a Mesh, domain: &Domain, max_r_bound: f64) -> Option<impl Fn(Vec3) -> bool + 'a> {
        let (mut lo, mut hi) = face.bounds();
        let cut = 3.0 * self.maxrad;
        let delta = -(self.extrude_length + 2.0 * cut);
        // BoundingBox::extrude moves each side by its own component.
        for d in 0..3 {
            lo[d] = lo[d].min(lo[d] + delta * self.normal[d]);
            hi[d] = hi[d].max(hi[d] + delta * self.normal[d]);
            lo[d] = lo[d].max(domain.lo[d]);
            hi[d] = hi[d].min(domain.hi[d]);
            let extend = 3.0 * self.maxrad + 2.0 * max_r_bound;
            lo[d] -= extend;
            hi[d] += extend;
        }
        if (0..3).any(|d| hi[d] - lo[d] <= 0.0) {
            return None;
        }
        Some(move |x: Vec3| {
            let along = dot(sub(x, self.p_ref), self.normal);
            if along > self.maxrad || along < -(self.extrude_length + 3.0 * self.maxrad) {
                return false;
            }
            let projected = add(x, scale(self.normal, along));
            face.is_on_surface(projected) && (0..3).all(|d| x[d] >= lo[d] && x[d] <= hi[d])
        })
    }

    /// FixInsertStream::finalize_insertion for one new sphere at index `k`, inserted at
    /// `step` at `x`: when it is released, and the velocity and spin it then takes.
    pub(super) fn freeze(&mut self, k: usize, x: Vec3, step: u64, dt: f64, v: Vec3, omega: Vec3) {
        let along = dot(sub(self.p_ref, x), self.normal);
        let n_steps = ((along + TINY) / (norm(self.v_normal) * dt)) as i64;
        if self.release.len() <= k {
            self.release.resize(k + 1, None);
        }
        self.release[k] = Some(Release {
            x0: x,
            insert_step: step as i64,
            release_step: step as i64 + n_steps,
            v_integrate: self.v_normal,
            v,
            omega,
        });
    }

    /// FixInsertStream::end_of_step: move the frozen spheres of `mask & groupbit` and release
    /// those whose step has come.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn end_of_step(&mut self, p: &mut crate::scene::particles::Particles, groupbit: u32, step: u64, dt: f64) {
        let n = p.len().min(self.release.len());
        for i in 0..n {
            let Some(r) = self.release[i] else { continue };
            let step = step as i64;
            if p.mask[i] & groupbit == 0 || r.insert_step == 0 || step > r.release_step {
                continue;
            }
            let elapsed = (step - r.insert_step) as f64 * dt;
            p.x[i] = add(r.x0, scale(r.v_integrate, elapsed));
            p.f[i] = [0.0; 3];
            p.torque[i] = [0.0; 3];
            if step == r.release_step {
                p.v[i] = r.v;
                p.omega[i] = r.omega;
            } else {
                p.v[i] = r.v_integrate;
                p.omega[i] = [0.0; 3];
            }
        }
    }

    /// FixInsertStream::reset_releasedata: the steps move with the step number, every frozen
    /// sphere moves on from where it is now, as far from its insertion step as before, and
    /// with v_n. Before the fix's first set-up (a fix re-created after a restart) LIGGGHTS
    /// reads its v_n uninitialised, in practice a denormal next to 0: the frozen spheres stay
    /// where they are until released. eepa-dem takes 0.
    pub(super) fn reset_timestep(&mut self, new: u64, old: u64, x: &[Vec3]) {
        let shift = |s: i64| s - (old as i64 - new as i64);
        for (k, r) in self.release.iter_mut().enumerate() {
            if let (Some(r), Some(&xk)) = (r.as_mut(), x.get(k)) {
                r.x0 = xk;
                r.insert_step = shift(r.insert_step);
                r.release_step = shift(r.release_step);
                r.v_integrate = self.v_normal;
            }
        }
    }

    /// Particles were removed or reordered: `kept[new] = old`.
    pub(super) fn particles_removed(&mut self, kept: &[usize]) {
        let old = std::mem::take(&mut self.release);
        self.release = kept.iter().map(|&k| old.get(k).copied().flatten()).collect();
    }

    /// Release data for the restart file, keyed by particle ID.
    pub(super) fn save(&self, w: &mut Writer, ids: &[u32]) {
        let frozen: Vec<(u32, &Release)> = self.release.iter().enumerate().filter_map(|(k, r)| Some((*ids.get(k)?, r.as_ref()?))).collect();
        w.u64(frozen.len() as u64);
        for (id, r) in frozen {
            w.u64(id as u64);
            for v in [r.x0, r.v_integrate, r.v, r.omega] {
                for c in v {
                    w.f64(c);
                }
            }
            w.i64(r.insert_step);
            w.i64(r.release_step);
        }
    }

    pub(super) fn load(&mut self, r: &mut Reader, ids: &[u32]) -> Result<(), String> {
        let n = r.u64()?;
        self.release = vec![None; ids.len()];
        for _ in 0..n {
            let id = r.u64()? as u32;
            let mut v = [[0.0; 3]; 4];
            for vec in v.iter_mut() {
                for c in vec.iter_mut() {
                    *c = r.f64()?;
                }
            }
            let insert_step = r.i64()?;
            let release_step = r.i64()?;
            if let Some(k) = ids.iter().position(|&t| t == id) {
                self.release[k] = Some(Release { x0: v[0], v_integrate: v[1], v: v[2], omega: v[3], insert_step, release_step });
            }
        }
        Ok(())
    }

    /// FixInsertStream::recalc_release_restart, when the fix is re-created after a restart: LIGGGHTS
    /// works out the time step the frozen spheres moved with from how far they moved, and
    /// scales their remaining steps by its ratio to the current one (truncating, so a sphere
    /// may be released a step earlier than it would have been).
    pub(super) fn recalc_release(&mut self, x: &[Vec3], step: u64, dt: f64) {
        let step = step as i64;
        for (k, r) in self.release.iter_mut().enumerate() {
            let (Some(r), Some(&xk)) = (r.as_mut(), x.get(k)) else { continue };
            if r.release_step > step && step != r.insert_step {
                let dt_old = norm(sub(xk, r.x0)) / (norm(r.v_integrate) * (step - r.insert_step) as f64);
                let ratio = dt_old / dt;
                r.release_step = step + (ratio * (r.release_step - step) as f64) as i64;
            }
        }
    }
}
