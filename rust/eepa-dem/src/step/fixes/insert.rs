//! Particle insertion, as LIGGGHTS 3.8 does it:
//!
//! - `fix ID all particletemplate/sphere SEED atom_type T density constant RHO radius constant R`
//!   (fix_template_sphere.cpp): one kind of sphere; mass = ρ·(R³·4π/3);
//! - `fix ID all particledistribution/discrete SEED N T1 W1 ...`
//!   (fix_particledistribution_discrete.cpp): a mix of templates by mass fraction, inserted from
//!   large to small;
//! - `fix ID all insert/rate/region seed S distributiontemplate D nparticles N particlerate RATE
//!   insert_every K ... region R` and `fix ID all insert/pack seed S distributiontemplate D
//!   insert_every K|once volumefraction_region F | particles_in_region N | mass_in_region M
//!   ... region R` (fix_insert.cpp, fix_insert_pack.cpp, fix_insert_rate_region.cpp).
//!
//! Timing: the first insertion is at the step after the fix is defined (or `start`), then every
//! `insert_every` steps, at LIGGGHTS' `pre_exchange` of a forced neighbour rebuild (after
//! `initial_integrate`, so a new sphere's first update is the step's `final_integrate`). Per
//! insertion, insert/rate/region inserts int(rate·K·dt + u) spheres, insert/pack what the
//! region lacks of its target. Positions are uniform in the region (rejection sampling in its
//! bounding box), rejected when they overlap an existing or just inserted sphere, with at most
//! `maxattempt` tries per sphere, exactly in LIGGGHTS' order of random draws. The random numbers
//! are LIGGGHTS' own (Park–Miller, the fix's seed; the region's stream seeded with seed + 12).

use std::any::Any;
use std::collections::HashMap;
use std::f64::consts::PI;

use eepa_law::Vec3;

use crate::scene::parse::{expect_keyword_value, integer, number, positive, yes_no};
use crate::scene::random::{check_seed, RanPark};
use crate::scene::region::Region;
use crate::scene::{Boundary, Domain, Scene};
use crate::codec::{Reader, Writer};
use crate::step::fix::{Fix, FixContext};
use crate::step::fixes::insert_stream::{in_subdomain, Stream};

/// LIGGGHTS' SEED_OFFSET: the region's random stream is seeded with the fix's seed + 12.
const SEED_OFFSET: i32 = 12;

/// `fix ID all particletemplate/sphere SEED atom_type T density constant RHO radius constant R`.
#[derive(Clone, Debug)]
pub struct ParticleTemplate {
    pub id: String,
    pub seed: i32,
    pub atom_type: u32,
    /// kg/m³.
    pub density: f64,
    /// m.
    pub radius: f64,
}

impl ParticleTemplate {
    pub fn parse(id: &str, args: &[String], ntypes: usize) -> Result<ParticleTemplate, String> {
        let seed = check_seed(args.first().ok_or("fix particletemplate/sphere needs a seed")?, "fix particletemplate/sphere")?;
        let (mut atom_type, mut density, mut radius) = (1u32, None, None);
        let mut i = 1;
        while i < args.len() {
            match args[i].as_str() {
                "atom_type" => {
                    let t = positive(expect_keyword_value(args, i)?, "atom_type")?;
                    if t > ntypes {
                        return Err(format!("atom_type {t} is larger than the number of atom types ({ntypes})"));
                    }
                    atom_type = t as u32;
                    i += 2;
                }
                key @ ("density" | "radius") => {
                    match args.get(i + 1).map(|s| s.as_str()) {
                        Some("constant") => {}
                        Some(other) => {
                            return Err(format!("{key} '{other}' is not supported (constant)"));
                        }
                        None => return Err(format!("keyword '{key}' needs 'constant VALUE'")),
                    }
                    let v = number(args.get(i + 2).ok_or_else(|| format!("'{key} constant' needs a value"))?, key)?;
                    if !(v > 0.0) {
                        return Err(format!("{key} must be > 0"));
                    }
                    if key == "density" {
                        density = Some(v);
                    } else {
                        radius = Some(v);
                    }
                    i += 3;
                }
                other => return Err(format!("fix particletemplate/sphere keyword '{other}' is not supported (atom_type, density, radius)")),
            }
        }
        Ok(ParticleTemplate {
            id: id.to_string(),
            seed,
            atom_type,
            density: density.ok_or("fix particletemplate/sphere: have to define 'density'")?,
            radius: radius.ok_or("fix particletemplate/sphere: have to define 'radius'")?,
        })
    }

    /// Volume of one sphere, m³, in LIGGGHTS' order of operations.
    pub fn volume(&self) -> f64 {
        self.radius * self.radius * self.radius * 4.0 * PI / 3.0
    }

    /// Mass of one sphere, kg (pti->mass_ins = density·volume).
    pub fn mass(&self) -> f64 {
        self.density * self.volume()
    }
}

impl Fix for ParticleTemplate {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "particletemplate/sphere"
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// `fix ID all particledistribution/discrete SEED N T1 W1 ... TN WN`: weights are mass
/// fractions, converted to number fractions.
#[derive(Clone, Debug)]
pub struct ParticleDistribution {
    pub id: String,
    pub seed: i32,
    pub templates: Vec<ParticleTemplate>,
    /// Number fractions, summing to 1.
    pub weights: Vec<f64>,
    /// Template indices by decreasing expected volume (LIGGGHTS' distorder).
    pub order: Vec<usize>,
    /// Expected volume (m³) and mass (kg) of one sphere.
    pub vol_expect: f64,
    pub mass_expect: f64,
    /// Largest radius, m.
    pub max_radius: f64,
    pub rng: RanPark,
}

impl ParticleDistribution {
    /// `templates` looks up a template fix by ID.
    pub fn parse(
        id: &str,
        args: &[String],
        template: impl Fn(&str) -> Option<ParticleTemplate>,
        warn: &mut dyn FnMut(&str),
    ) -> Result<ParticleDistribution, String> {
        let seed = check_seed(args.first().ok_or("fix particledistribution/discrete needs a seed")?, "fix particledistribution/discrete")?;
        let n = positive(args.get(1).ok_or("fix particledistribution/discrete needs the number of templates")?, "number of templates")?;
        if args.len() != 2 + 2 * n {
            return Err(format!("# of templates ({n}) does not match # of arguments (expected {} template/weight words, got {})", 2 * n, args.len() - 2));
        }
        let mut templates = Vec::new();
        let mut weights = Vec::new();
        for k in 0..n {
            let tid = &args[2 + 2 * k];
            let t = template(tid).ok_or_else(|| format!("invalid ID for fix particletemplate provided: '{tid}'"))?;
            if templates.iter().any(|o: &ParticleTemplate| o.id == t.id) {
                return Err("cannot use the same template twice".into());
            }
            let w = number(&args[3 + 2 * k], "weight")?;
            if w < 0.0 {
                return Err("invalid weight (< 0)".into());
            }
            templates.push(t);
            weights.push(w);
        }
        let sum: f64 = weights.iter().sum();
        if !(sum > 0.0) {
            return Err("the weights sum to 0".into());
        }
        if (sum - 1.0).abs() > 0.00001 {
            warn("particledistribution/discrete: sum of distribution weights != 1, normalizing distribution");
        }
        for w in weights.iter_mut() {
            *w /= sum;
        }
        // Mass fractions → number fractions.
        for (w, t) in weights.iter_mut().zip(&templates) {
            *w /= t.mass();
        }
        let sum: f64 = weights.iter().sum();
        for w in weights.iter_mut() {
            *w /= sum;
        }
        let mut vol_expect = 0.0;
        let mut mass_expect = 0.0;
        for (w, t) in weights.iter().zip(&templates) {
            vol_expect += t.volume() * w;
            mass_expect += t.mass() * w;
        }
        // Bubble sort by descending expected volume, as LIGGGHTS (stable for equal volumes).
        let mut order: Vec<usize> = (0..n).collect();
        loop {
            let mut swapped = false;
            for i in 0..n.saturating_sub(1) {
                if templates[order[i]].volume() < templates[order[i + 1]].volume() {
                    order.swap(i, i + 1);
                    swapped = true;
                }
            }
            if !swapped {
                break;
            }
        }
        let max_radius = templates.iter().map(|t| t.radius).fold(0.0, f64::max);
        Ok(ParticleDistribution { id: id.to_string(), seed, templates, weights, order, vol_expect, mass_expect, max_radius, rng: RanPark::new(seed) })
    }

    /// The templates of `ntotal` spheres, large to small (randomize_list, exact_number = 1).
    fn randomize_list(&mut self, ntotal: usize) -> Vec<usize> {
        let n = self.templates.len();
        let mut count = vec![0usize; n];
        let mut remainder = vec![0.0; n];
        let mut truncated = 0;
        for i in 0..n {
            let exact = ntotal as f64 * self.weights[i];
            count[i] = exact as usize;
            truncated += count[i];
            remainder[i] = exact - count[i] as f64;
        }
        let gap = ntotal - truncated;
        for _ in 0..gap {
            let r = self.rng.uniform() * gap as f64;
            let mut j = 0;
            let mut rsum = remainder[0];
            while rsum < r && j < n - 1 {
                j += 1;
                rsum += remainder[j];
            }
            count[j] += 1;
        }
        let mut list = Vec::with_capacity(ntotal);
        for &t in &self.order {
            list.extend(std::iter::repeat(t).take(count[t]));
        }
        list
    }
}

impl Fix for ParticleDistribution {
    fn id(&self) -> &str {
        &self.id
    }
    fn insertion_radius(&self) -> f64 {
        self.max_radius
    }
    fn style(&self) -> &str {
        "particledistribution/discrete"
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// How inserted spheres move.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Velocity {
    Constant,
    /// Uniform in ±fluctuation about the mean, per component.
    Uniform(Vec3),
    /// Gaussian with this standard deviation, per component.
    Gaussian(Vec3),
}

/// What `insert/pack` fills its region to.
#[derive(Clone, Copy, Debug, PartialEq)]
enum PackTarget {
    VolumeFraction(f64),
    Particles(usize),
    Mass(f64),
}

/// `fix insert/rate/region` or `fix insert/pack`.
pub struct Insert {
    pub id: String,
    style: &'static str,
    groupbit: u32,
    seed: i32,
    rng: RanPark,
    /// The region's own random stream (Region::random, reset to seed + 12 at set-up).
    region_rng: RanPark,
    dist: ParticleDistribution,
    region_id: String,
    /// A total number to insert exists (insert/rate/region without `nparticles INF`).
    ninsert_exists: bool,
    ninsert: usize,
    massinsert: f64,
    nflowrate: f64,
    massflowrate: f64,
    /// Steps between insertions; 0 = once (insert/pack only); None = not given.
    insert_every: Option<u64>,
    ninsert_per: f64,
    first_ins_step: u64,
    /// Step of the next insertion (LIGGGHTS' next_reneighbor; 0 = no more).
    next_step: u64,
    most_recent: Option<u64>,
    ninserted: usize,
    massinserted: f64,
    maxattempt: usize,
    overlap_check: bool,
    all_in: bool,
    check_border: bool,
    velocity: Vec3,
    velocity_random: Velocity,
    omega: Vec3,
    verbose: bool,
    ntry_mc: usize,
    warn_region: bool,
    pack: Option<PackTarget>,
    region_volume: f64,
    insertion_ratio: f64,
    /// calc_insertion_properties has run (LIGGGHTS' setup_flag).
    set_up: bool,
    /// `insert/stream`: its insertion face and frozen spheres (the style has no region).
    stream: Option<Stream>,
}

impl Insert {
    /// Parse the arguments after the style, in LIGGGHTS' keyword order: the insertion
    /// keywords of fix insert first, then those of insert/pack or insert/stream. `dt` is the
    /// time step now.
    #[allow(clippy::too_many_arguments)]
    pub fn parse(
        id: &str,
        style: &str,
        groupbit: u32,
        args: &[String],
        step: u64,
        dt: f64,
        distribution: impl Fn(&str) -> Option<ParticleDistribution>,
        region_exists: impl Fn(&str) -> bool,
        mesh_exists: impl Fn(&str) -> bool,
    ) -> Result<Insert, String> {
        let style: &'static str = match style {
            "insert/rate/region" => "insert/rate/region",
            "insert/pack" => "insert/pack",
            "insert/stream" => "insert/stream",
            other => return Err(format!("fix style '{other}' is not an insertion style")),
        };
        if args.len() < 4 {
            return Err(format!("fix {style}: not enough arguments"));
        }
        if args[0] != "seed" {
            return Err(format!("fix {style}: expecting keyword 'seed'"));
        }
        let seed = check_seed(&args[1], &format!("fix {style}"))?;
        let mut f = Insert {
            id: id.to_string(),
            style,
            groupbit,
            seed,
            rng: RanPark::new(seed),
            region_rng: RanPark::new(seed + SEED_OFFSET),
            dist: ParticleDistribution {
                id: String::new(),
                seed: 0,
                templates: Vec::new(),
                weights: Vec::new(),
                order: Vec::new(),
                vol_expect: 0.0,
                mass_expect: 0.0,
                max_radius: 0.0,
                rng: RanPark::new(1),
            },
            region_id: String::new(),
            ninsert_exists: true,
            ninsert: 0,
            massinsert: 0.0,
            nflowrate: 0.0,
            massflowrate: 0.0,
            insert_every: None,
            ninsert_per: 0.0,
            first_ins_step: step + 1,
            next_step: 0,
            most_recent: None,
            ninserted: 0,
            massinserted: 0.0,
            maxattempt: 50,
            overlap_check: true,
            all_in: false,
            check_border: true,
            velocity: [0.0; 3],
            velocity_random: Velocity::Constant,
            omega: [0.0; 3],
            verbose: true,
            ntry_mc: 100000,
            warn_region: true,
            pack: None,
            region_volume: 0.0,
            insertion_ratio: 0.0,
            set_up: false,
            stream: (style == "insert/stream").then(Stream::new),
        };
        let mut have_dist = false;
        let mut i = 2;
        // fix_insert.cpp's keywords.
        while i < args.len() {
            match args[i].as_str() {
                "distributiontemplate" => {
                    let d = expect_keyword_value(args, i)?;
                    f.dist = distribution(d).ok_or_else(|| {
                        format!("fix {style} requires a valid ID for a fix of style particledistribution/discrete, '{d}' is none")
                    })?;
                    have_dist = true;
                    i += 2;
                }
                "maxattempt" => {
                    f.maxattempt = positive(expect_keyword_value(args, i)?, "maxattempt")?;
                    i += 2;
                }
                "nparticles" => {
                    match expect_keyword_value(args, i)? {
                        "INF" => f.ninsert_exists = false,
                        v => f.ninsert = number(v, "nparticles")? as usize,
                    }
                    i += 2;
                }
                "mass" => {
                    match expect_keyword_value(args, i)? {
                        "INF" => f.ninsert_exists = false,
                        v => f.massinsert = number(v, "mass")?,
                    }
                    i += 2;
                }
                "massrate" => {
                    f.massflowrate = number(expect_keyword_value(args, i)?, "massrate")?;
                    i += 2;
                }
                "particlerate" => {
                    f.nflowrate = number(expect_keyword_value(args, i)?, "particlerate")?;
                    i += 2;
                }
                "insert_every" | "every" => {
                    f.insert_every = Some(match expect_keyword_value(args, i)? {
                        "once" => 0,
                        v => {
                            let n = integer(v, "insert_every")?;
                            if n < 0 {
                                return Err("insert_every must be >= 0".into());
                            }
                            n as u64
                        }
                    });
                    i += 2;
                }
                "start" => {
                    let s = integer(expect_keyword_value(args, i)?, "start")?;
                    if s < step as i64 + 1 {
                        return Err("'start' step can not be before current step".into());
                    }
                    f.first_ins_step = s as u64;
                    i += 2;
                }
                "overlapcheck" => {
                    f.overlap_check = yes_no(args, i)?;
                    i += 2;
                }
                "all_in" => {
                    f.all_in = yes_no(args, i)?;
                    i += 2;
                }
                "random_distribute" => {
                    match expect_keyword_value(args, i)? {
                        "exact" => {}
                        "uncorrelated" => return Err("random_distribute uncorrelated is not supported (exact)".into()),
                        other => return Err(format!("random_distribute '{other}' is not one of exact, uncorrelated")),
                    }
                    i += 2;
                }
                "verbose" => {
                    f.verbose = yes_no(args, i)?;
                    i += 2;
                }
                "compress_tags" => {
                    if yes_no(args, i)? {
                        return Err("compress_tags yes is not supported".into());
                    }
                    i += 2;
                }
                "vel" => {
                    let mode = expect_keyword_value(args, i)?;
                    let num = |k: usize| -> Result<f64, String> {
                        number(args.get(i + k).ok_or_else(|| format!("not enough values for 'vel {mode}'"))?, "velocity")
                    };
                    f.velocity = [num(2)?, num(3)?, num(4)?];
                    match mode {
                        "constant" => i += 5,
                        "uniform" | "gaussian" => {
                            let fl = [num(5)?, num(6)?, num(7)?];
                            f.velocity_random = if mode == "uniform" { Velocity::Uniform(fl) } else { Velocity::Gaussian(fl) };
                            i += 8;
                        }
                        other => return Err(format!("expecting keyword 'constant' or 'uniform' or 'gaussian' after keyword 'vel', got '{other}'")),
                    }
                }
                "omega" => {
                    if expect_keyword_value(args, i)? != "constant" {
                        return Err("expecting keyword 'constant' after keyword 'omega'".into());
                    }
                    f.omega = crate::scene::parse::vec3(args, i + 2, "omega")?;
                    i += 5;
                }
                "set_property" | "orientation" => {
                    return Err(format!("fix {style} keyword '{}' is not supported", args[i]));
                }
                _ => break,
            }
        }
        if let Some(stream) = f.stream.as_mut() {
            stream.parse(args, i, &mesh_exists, dt)?;
            i = args.len();
        }
        // fix_insert_pack.cpp's keywords.
        let mut region = None;
        let (mut vf, mut ntotal, mut mtotal) = (0.0, 0usize, 0.0);
        while i < args.len() {
            match args[i].as_str() {
                "region" => {
                    let r = expect_keyword_value(args, i)?;
                    if !region_exists(r) {
                        return Err(format!("fix {style}: region ID '{r}' does not exist"));
                    }
                    region = Some(r.to_string());
                    i += 2;
                }
                "volumefraction_region" => {
                    vf = number(expect_keyword_value(args, i)?, "volumefraction_region")?;
                    if !(0.0..=1.0).contains(&vf) {
                        return Err("invalid volumefraction (0 to 1)".into());
                    }
                    i += 2;
                }
                "particles_in_region" => {
                    ntotal = positive(expect_keyword_value(args, i)?, "particles_in_region")?;
                    i += 2;
                }
                "mass_in_region" => {
                    mtotal = number(expect_keyword_value(args, i)?, "mass_in_region")?;
                    if !(mtotal > 0.0) {
                        return Err("'mass_in_region' > 0 required".into());
                    }
                    i += 2;
                }
                "ntry_mc" => {
                    let n = positive(expect_keyword_value(args, i)?, "ntry_mc")?;
                    if n < 1000 {
                        return Err("ntry_mc must be > 1000".into());
                    }
                    f.ntry_mc = n;
                    i += 2;
                }
                "warn_region" => {
                    f.warn_region = yes_no(args, i)?;
                    i += 2;
                }
                "check_dist_from_subdomain_border" => {
                    f.check_border = yes_no(args, i)?;
                    i += 2;
                }
                other => return Err(format!("fix {style}: unknown keyword or wrong keyword order: '{other}'")),
            }
        }
        if !have_dist {
            return Err(format!("fix {style}: have to define a 'distributiontemplate'"));
        }
        if f.stream.is_none() {
            f.region_id = region.ok_or_else(|| format!("fix {style}: must define an insertion region"))?;
        }
        if f.ninsert > 0 && f.massinsert > 0.0 {
            return Err(format!("fix {style}: must not define both 'nparticles' and 'mass'"));
        }
        if f.nflowrate > 0.0 && f.massflowrate > 0.0 {
            return Err(format!("fix {style}: must not define both 'particlerate' and 'massrate'"));
        }
        if f.insert_every == Some(0) && (f.massflowrate > 0.0 || f.nflowrate > 0.0) {
            return Err(format!("fix {style}: must not define 'particlerate' or 'massrate' for 'insert_every' = once"));
        }
        // Seeds must differ (FixInsert::sanity_check).
        let mut seeds = vec![f.seed, f.dist.seed];
        seeds.extend(f.dist.templates.iter().map(|t| t.seed));
        let mut sorted = seeds.clone();
        sorted.sort_unstable();
        sorted.dedup();
        if sorted.len() != seeds.len() {
            return Err(format!(
                "fix {style}: the seeds of this fix ({}), of fix {} ({}) and of its templates must all be different",
                f.seed, f.dist.id, f.dist.seed
            ));
        }
        if style == "insert/pack" {
            f.ninsert_exists = false;
            let n = (vf > 0.0) as usize + (ntotal > 0) as usize + (mtotal > 0.0) as usize;
            if n != 1 {
                return Err("fix insert/pack: must define exactly one keyword out of 'volumefraction_region', 'particles_in_region', and 'mass_in_region'".into());
            }
            f.pack = Some(if vf > 0.0 {
                PackTarget::VolumeFraction(vf)
            } else if ntotal > 0 {
                PackTarget::Particles(ntotal)
            } else {
                PackTarget::Mass(mtotal)
            });
        } else if f.stream.is_none() && (vf > 0.0 || ntotal > 0 || mtotal > 0.0) {
            return Err("fix insert/rate/region: volumefraction_region, particles_in_region and mass_in_region belong to insert/pack".into());
        }
        f.next_step = f.first_ins_step;
        Ok(f)
    }

    fn region(&self, scene: &Scene) -> Result<Region, String> {
        scene
            .region(&self.region_id)
            .cloned()
            .map_err(|_| format!("fix {} {}: regions used by this command must not be deleted", self.id, self.style))
    }

    /// Region::volume_mc: the region's volume inside the box, by Monte Carlo.
    fn volume_mc(&mut self, region: &Region, domain: &Domain) -> Result<f64, String> {
        let (lo, hi) = region.bounds().ok_or("Unable to calculate region volume. Region needs to have existing bounding box")?;
        let mut n_in = 0usize;
        for _ in 0..self.ntry_mc {
            let pos = [0, 1, 2].map(|d| lo[d] + self.region_rng.uniform() * (hi[d] - lo[d]));
            if !(0..3).all(|d| pos[d] >= domain.lo[d] && pos[d] <= domain.hi[d]) {
                continue;
            }
            if region.contains(pos) {
                n_in += 1;
            }
        }
        if n_in == 0 {
            return Err(format!("fix {}: unable to calculate the region volume (region too small or outside the box)", self.id));
        }
        let vol_bbox = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
        Ok(n_in as f64 / self.ntry_mc as f64 * vol_bbox)
    }

    /// calc_insertion_properties (once, at the first set-up), and the start statistics.
    fn set_up(&mut self, ctx: &mut FixContext) -> Result<(), String> {
        let style = self.style;
        if let Some(stream) = self.stream.as_mut() {
            let k = ctx.scene.mesh_index(&stream.face_id).ok_or_else(|| format!("fix {}: the insertion face's mesh fix '{}' is gone", self.id, stream.face_id))?;
            let r = self.dist.max_radius;
            let every = stream.set_up(&ctx.scene.meshes[k], self.velocity, self.insert_every, self.overlap_check, self.all_in, r, r, ctx.dt)?;
            self.insert_every = Some(every);
        } else {
            let region = self.region(ctx.scene)?;
            let domain = ctx.scene.domain()?.clone();
            self.region_rng = RanPark::new(self.seed + SEED_OFFSET);
            self.region_volume = self.volume_mc(&region, &domain)?;
        }
        let every = self.insert_every.ok_or_else(|| format!("fix {style}: must define 'insert_every'"))?;
        if self.pack.is_some() {
            if self.ninsert > 0 || self.massinsert > 0.0 {
                return Err("fix insert/pack: specifying 'nparticles' or 'mass' not allowed".into());
            }
            if self.nflowrate > 0.0 || self.massflowrate > 0.0 {
                return Err("fix insert/pack: specifying 'particlerate' or 'massrate' not allowed".into());
            }
        } else {
            if every == 0 {
                return Err("fix insert/rate/region: 'insert_every' = once not allowed".into());
            }
            if self.ninsert == 0 && self.ninsert_exists {
                if self.massinsert > 0.0 {
                    // insert/stream adds 1e-14 against round-off; insert/rate/region does not.
                    let tiny = if self.stream.is_some() { 1e-14 } else { 0.0 };
                    if self.massinsert / self.dist.mass_expect > 2e9 {
                        return Err(format!("fix {style}: you are attempting to insert more than 2e9 particles. Reduce the mass to be inserted or increase the particle diameter"));
                    }
                    self.ninsert = ((self.massinsert + tiny) / self.dist.mass_expect) as usize;
                } else {
                    return Err(format!("fix {style}: must define either 'nparticles' or 'mass'"));
                }
            }
            if self.nflowrate == 0.0 {
                if self.massflowrate == 0.0 {
                    return Err(format!("fix {style}: must define either 'massrate' or 'particlerate'"));
                }
                self.nflowrate = self.massflowrate / self.dist.mass_expect;
            } else {
                self.massflowrate = self.nflowrate * self.dist.mass_expect;
            }
            self.ninsert_per = self.nflowrate * (every as f64 * ctx.dt);
            if self.ninsert_exists {
                self.massinsert = self.ninsert as f64 * self.dist.mass_expect;
            }
        }
        let id = &self.id;
        if self.ninsert_exists {
            let final_step = if self.ninsert as f64 <= self.ninsert_per {
                self.first_ins_step
            } else {
                self.first_ins_step + (self.ninsert as f64 / self.ninsert_per) as u64 * every
            };
            ctx.out.line(&format!(
                "INFO: Particle insertion {id}: {:.6} particles every {every} steps - particle rate {:.6}  (mass rate {})\n      {} particles (mass {}) within {} steps",
                self.ninsert_per,
                self.nflowrate,
                eepa_deck::format_e(self.massflowrate, 6),
                self.ninsert,
                eepa_deck::format_e(self.massinsert, 6),
                final_step - self.first_ins_step
            ));
        } else {
            ctx.out.line(&format!("INFO: Particle insertion {id}: inserting every {every} steps"));
        }
        self.set_up = true;
        Ok(())
    }

    /// How many spheres this insertion should add (calc_ninsert_this of each style).
    fn ninsert_this(&mut self, scene: &Scene, region: &Region, domain: &Domain) -> Result<usize, String> {
        if (self.warn_region || self.pack.is_none()) && extends_outside(region, domain) && has_fixed_side(domain) {
            return Err(format!(
                "fix {} {}: Insertion region extends outside simulation box and a fixed boundary is used. Please use non-fixed boundaries in this case only",
                self.id, self.style
            ));
        }
        let Some(target) = self.pack else {
            return self.ninsert_per_interval();
        };
        let p = &scene.particles;
        let (mut np, mut vol, mut mass) = (0usize, 0.0, 0.0);
        let four_pi_3 = 4.0 * PI / 3.0;
        for i in 0..p.len() {
            if region.contains(p.x[i]) {
                np += 1;
                vol += four_pi_3 * p.radius[i] * p.radius[i] * p.radius[i];
                mass += p.mass[i];
            }
        }
        let n: i64 = match target {
            PackTarget::VolumeFraction(vf) => {
                self.insertion_ratio = vol / (vf * self.region_volume);
                ((vf * self.region_volume - vol) / self.dist.vol_expect + self.rng.uniform()) as i64
            }
            PackTarget::Particles(total) => {
                self.insertion_ratio = np as f64 / total as f64;
                total as i64 - np as i64
            }
            PackTarget::Mass(total) => {
                self.insertion_ratio = mass / total;
                ((total - mass) / self.dist.mass_expect + self.rng.uniform()) as i64
            }
        };
        self.insertion_ratio = self.insertion_ratio.clamp(0.0, 1.0);
        Ok(n.max(0) as usize)
    }

    /// FixInsert::calc_ninsert_this (insert/rate/region, insert/stream): int(ninsert_per + u),
    /// at most what is left to insert.
    fn ninsert_per_interval(&mut self) -> Result<usize, String> {
        if self.ninsert_per == 0.0 {
            return Err(format!("fix {} {}: ninsert_per == 0", self.id, self.style));
        }
        let mut n = (self.ninsert_per + self.rng.uniform()) as usize;
        if self.ninsert_exists && self.ninserted + n > self.ninsert {
            n = self.ninsert - self.ninserted;
        }
        Ok(n)
    }

    /// An insertion with nothing to insert: a warning where a flow rate asks for spheres, and
    /// the next insertion's step.
    fn insert_none(&mut self, ctx: &mut FixContext) -> Result<usize, String> {
        if self.nflowrate > 0.0 || self.massflowrate > 0.0 {
            ctx.out.warning("Particle insertion: Inserting no particle - check particle insertion settings");
        }
        self.schedule();
        Ok(0)
    }

    fn maxtry(&self, n: usize) -> usize {
        match self.pack {
            Some(_) if self.insertion_ratio < 1.0 => ((n * self.maxattempt) as f64 / (1.0 - self.insertion_ratio)) as usize,
            _ => n * self.maxattempt,
        }
    }

    fn random_velocity(&mut self) -> Vec3 {
        let mut v = self.velocity;
        match self.velocity_random {
            Velocity::Constant => {}
            Velocity::Uniform(fl) => {
                for d in 0..3 {
                    v[d] += fl[d] * 2.0 * (self.rng.uniform() - 0.50);
                }
            }
            Velocity::Gaussian(fl) => {
                for d in 0..3 {
                    v[d] += fl[d] * self.rng.gaussian();
                }
            }
        }
        v
    }

    /// One insertion (FixInsert::pre_exchange): returns the number of spheres added.
    fn insert(&mut self, ctx: &mut FixContext) -> Result<usize, String> {
        if self.stream.is_some() {
            return self.insert_stream(ctx);
        }
        let region = self.region(ctx.scene)?;
        let domain = ctx.scene.domain()?.clone();
        let mut n = self.ninsert_this(ctx.scene, &region, &domain)?;
        if self.ninsert_exists && self.ninserted + n >= self.ninsert {
            n = self.ninsert.saturating_sub(self.ninserted);
        }
        // FixInsertPack::insertion_fraction: LIGGGHTS counts a shrink-wrapped box as changing
        // (Domain::init sets box_change_size for `s`/`m` sides), so it measures the region's
        // volume again before every insertion, drawing from the region's random stream that
        // the positions then take.
        if self.pack.is_some() && domain.shrink_wrapped() {
            self.region_volume = self.volume_mc(&region, &domain)?;
        }
        let list = self.dist.randomize_list(n);
        if n == 0 {
            return self.insert_none(ctx);
        }
        let templates = self.dist.templates.clone();
        let max_r = self.dist.max_radius.max(ctx.scene.particles.max_radius());
        let mut near = NearList::new(2.0 * max_r);
        if self.overlap_check {
            let p = &ctx.scene.particles;
            for i in 0..p.len() {
                near.insert(p.x[i], p.radius[i]);
            }
            for (x, r) in periodic_images(ctx.scene) {
                near.insert(x, r);
            }
        }
        // Random positions in the region, within the box (rand_bounds).
        let (rlo, rhi) = region.bounds().ok_or("Impossible to generate random points on region with incomputable bounding box")?;
        let lo = [0, 1, 2].map(|d| rlo[d].max(domain.lo[d]));
        let hi = [0, 1, 2].map(|d| rhi[d].min(domain.hi[d]));
        if (0..3).any(|d| lo[d] >= hi[d]) {
            return Err(format!("fix {}: Impossible to generate random points on wrong sub-domain", self.id));
        }
        let all_in = self.all_in;
        let draw = |rng: &mut RanPark, cut: f64| -> Result<Vec3, String> {
            if all_in && (0..3).any(|d| rhi[d] - rlo[d] < 2.0 * cut) {
                return Err("Impossible to generate random points within region - region too small (smaller than twice the particle cutoff)".into());
            }
            loop {
                let pos = [0, 1, 2].map(|d| lo[d] + rng.uniform() * (hi[d] - lo[d]));
                if region.contains(pos) && !(all_in && region.near_surface_inside(pos, cut)) {
                    return Ok(pos);
                }
            }
        };
        let mut placed: Vec<(usize, Vec3, Vec3)> = Vec::with_capacity(n);
        if !self.overlap_check {
            for &t in &list {
                let pos = draw(&mut self.region_rng, templates[t].radius)?;
                let v = self.random_velocity();
                placed.push((t, pos, v));
            }
        } else {
            let maxtry = self.maxtry(n);
            let mut ntry = 0;
            while ntry < maxtry && placed.len() < n {
                let t = list[placed.len()];
                let rbound = templates[t].radius;
                let mut ok = false;
                while !ok && ntry < maxtry {
                    let mut pos;
                    loop {
                        pos = draw(&mut self.region_rng, rbound)?;
                        ntry += 1;
                        if !(self.check_border && ntry < maxtry && subbox_border_distance(&domain, pos) < rbound) {
                            break;
                        }
                    }
                    if ntry == maxtry {
                        break;
                    }
                    let v = self.random_velocity();
                    if !near.overlaps(pos, rbound) {
                        near.insert(pos, rbound);
                        placed.push((t, pos, v));
                        ok = true;
                    }
                }
            }
        }
        self.add_spheres(ctx, &placed, self.omega);
        self.finish(ctx, placed.len(), n);
        Ok(placed.len())
    }

    /// One insertion of insert/stream (FixInsert::pre_exchange with FixInsertStream's
    /// pre_insert, insertion_fraction, is_nearby, x_v_omega and finalize_insertion), in
    /// LIGGGHTS' order of random draws.
    fn insert_stream(&mut self, ctx: &mut FixContext) -> Result<usize, String> {
        let mut stream = self.stream.take().expect("an insert/stream fix");
        let result = self.insert_stream_with(ctx, &mut stream);
        self.stream = Some(stream);
        result
    }

    fn insert_stream_with(&mut self, ctx: &mut FixContext, stream: &mut Stream) -> Result<usize, String> {
        let domain = ctx.scene.domain()?.clone();
        let k = ctx.scene.mesh_index(&stream.face_id).ok_or_else(|| format!("fix {}: the insertion face's mesh fix '{}' is gone", self.id, stream.face_id))?;
        if !stream.volume_in_box(&domain) {
            ctx.out.warning("Fix insert/stream: Extruded insertion face extends outside domain, may not insert all particles correctly");
        }
        let n = self.ninsert_per_interval()?;
        // distribute_ninsert_this: on one process, with exact numbers, the fraction only
        // has to be measured (and be about 1).
        stream.check_fraction(&mut ctx.scene.meshes[k], &mut self.rng, &domain)?;
        let list = self.dist.randomize_list(n);
        if n == 0 {
            return self.insert_none(ctx);
        }
        let max_r = self.dist.max_radius.max(ctx.scene.particles.max_radius());
        let mut near = NearList::new(2.0 * max_r);
        if self.overlap_check {
            if let Some(nearby) = stream.near_filter(&ctx.scene.meshes[k], &domain, self.dist.max_radius) {
                let p = &ctx.scene.particles;
                for i in 0..p.len() {
                    if nearby(p.x[i]) {
                        near.insert(p.x[i], p.radius[i]);
                    }
                }
                for (x, r) in periodic_images(ctx.scene) {
                    if nearby(x) {
                        near.insert(x, r);
                    }
                }
            }
        }
        let face = &mut ctx.scene.meshes[k];
        let v = stream.v_normal;
        let maxtry = n * self.maxattempt;
        let mut ntry = 0;
        let mut placed: Vec<(usize, Vec3, Vec3)> = Vec::with_capacity(n);
        if !self.overlap_check {
            for &t in &list {
                let r = self.dist.templates[t].radius;
                let mut pos;
                loop {
                    pos = stream.random_position(face, &mut self.rng, r, false);
                    ntry += 1;
                    if !(ntry < maxtry && !in_subdomain(&domain, pos)) {
                        break;
                    }
                }
                if ntry < maxtry {
                    placed.push((t, pos, v));
                }
            }
        } else {
            while ntry < maxtry && placed.len() < n {
                let t = list[placed.len()];
                let r = self.dist.templates[t].radius;
                let mut ok = false;
                while !ok && ntry < maxtry {
                    let mut pos;
                    loop {
                        pos = stream.random_position(face, &mut self.rng, r, true);
                        ntry += 1;
                        if !(ntry < maxtry && (!in_subdomain(&domain, pos) || subbox_border_distance(&domain, pos) < r)) {
                            break;
                        }
                    }
                    if ntry < maxtry && !near.overlaps(pos, r) {
                        near.insert(pos, r);
                        placed.push((t, pos, v));
                        ok = true;
                    }
                }
            }
        }
        let first = self.add_spheres(ctx, &placed, [0.0; 3]);
        for (j, &(_, pos, _)) in placed.iter().enumerate() {
            let v = self.random_velocity();
            stream.freeze(first + j, pos, ctx.step, ctx.dt, v, self.omega);
        }
        self.finish(ctx, placed.len(), n);
        Ok(placed.len())
    }

    /// Add the spheres (template, position, velocity) with spin `omega`, IDs beyond all
    /// previous (atom->tag_extend). Returns the index of the first.
    fn add_spheres(&mut self, ctx: &mut FixContext, placed: &[(usize, Vec3, Vec3)], omega: Vec3) -> usize {
        let p = &mut ctx.scene.particles;
        let first = p.len();
        let first_id = p.max_id() + 1;
        for (n_new, &(t, pos, v)) in placed.iter().enumerate() {
            let tp = &self.dist.templates[t];
            let k = p.push(first_id + n_new as u32, tp.atom_type, pos, tp.radius, tp.density, tp.mass());
            p.mask[k] = 1 | self.groupbit;
            p.v[k] = v;
            p.omega[k] = omega;
        }
        first
    }

    /// The tally and statistics of an insertion of `inserted` of `n` spheres (the last
    /// `inserted` particles), and the next insertion's step.
    fn finish(&mut self, ctx: &mut FixContext, inserted: usize, n: usize) {
        let p = &ctx.scene.particles;
        let mut mass_this = 0.0;
        for k in p.len() - inserted..p.len() {
            mass_this += p.mass[k];
        }
        self.ninserted += inserted;
        self.massinserted += mass_this;
        if self.verbose {
            ctx.out.line(&format!(
                "INFO: Particle insertion {}: inserted {} particle templates (mass {}) at step {}\n - a total of {} particle templates (mass {}) inserted so far.",
                self.id,
                inserted,
                eepa_deck::format_e(mass_this, 6),
                ctx.step,
                self.ninserted,
                eepa_deck::format_e(self.massinserted, 6)
            ));
        }
        if inserted < n {
            ctx.out.warning("Particle insertion: Less insertions than requested");
        }
        self.schedule();
    }

    /// The next insertion's step (0: no more).
    fn schedule(&mut self) {
        let every = self.insert_every.unwrap_or(0);
        if every > 0 && (!self.ninsert_exists || self.ninserted < self.ninsert) {
            self.next_step += every;
        } else {
            self.next_step = 0;
        }
    }
}

impl Fix for Insert {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        self.style
    }
    fn init(&mut self, ctx: &mut FixContext) -> Result<(), String> {
        if let Some(stream) = self.stream.as_mut() {
            let k = ctx.scene.mesh_index(&stream.face_id).ok_or_else(|| format!("fix {}: the insertion face's mesh fix '{}' is gone", self.id, stream.face_id))?;
            if ctx.scene.meshes[k].moving {
                return Err(format!("fix {}: cannot translate, rotate, scale mesh which is used for particle insertion", self.id));
            }
        } else {
            self.region(ctx.scene)?;
        }
        if self.next_step > 0 && self.next_step < ctx.step {
            return Err(format!("fix {}: 'start' step can not be before current step", self.id));
        }
        if !self.set_up {
            self.set_up(ctx)?;
        } else if let Some(stream) = self.stream.as_mut().filter(|s| !s.ready()) {
            // A fix re-created after a restart works out its face's geometry again, as
            // LIGGGHTS' new fix does at its first set-up.
            let k = ctx.scene.mesh_index(&stream.face_id).ok_or_else(|| format!("fix {}: the insertion face's mesh fix '{}' is gone", self.id, stream.face_id))?;
            let r = self.dist.max_radius;
            let every = stream.set_up(&ctx.scene.meshes[k], self.velocity, self.insert_every, self.overlap_check, self.all_in, r, r, ctx.dt)?;
            // The interval too (insert_every from extrude_length is not in the restart file).
            self.insert_every = Some(every);
        }
        Ok(())
    }
    fn insertion_radius(&self) -> f64 {
        self.dist.max_radius
    }
    /// FixInsert::reset_timestep: the next insertion keeps its distance in steps (0, no
    /// further insertion, stays 0).
    fn reset_timestep(&mut self, new: u64, old: u64, scene: &Scene) -> Result<(), String> {
        if self.next_step > 0 {
            self.next_step = (self.next_step as i64 + (new as i64 - old as i64)).max(0) as u64;
        }
        if let Some(stream) = self.stream.as_mut() {
            stream.reset_timestep(new, old, &scene.particles.x);
        }
        Ok(())
    }
    fn after_restart(&mut self, scene: &Scene, step: u64, dt: f64) {
        if let Some(stream) = self.stream.as_mut() {
            stream.recalc_release(&scene.particles.x, step, dt);
        }
    }
    fn end_of_step(&mut self, ctx: &mut FixContext) -> Result<(), String> {
        if let Some(stream) = self.stream.as_mut() {
            stream.end_of_step(&mut ctx.scene.particles, self.groupbit, ctx.step, ctx.dt);
        }
        Ok(())
    }
    fn particles_removed(&mut self, kept: &[usize]) {
        if let Some(stream) = self.stream.as_mut() {
            stream.particles_removed(kept);
        }
    }
    fn wants_rebuild(&self, ctx: &FixContext) -> bool {
        self.next_step == ctx.step && self.most_recent != Some(ctx.step)
    }
    fn pre_exchange(&mut self, ctx: &mut FixContext) -> Result<bool, String> {
        if self.next_step != ctx.step || self.most_recent == Some(ctx.step) {
            return Ok(false);
        }
        self.most_recent = Some(ctx.step);
        Ok(self.insert(ctx)? > 0)
    }
    fn vector(&self, index: usize, _scene: &Scene) -> Result<f64, String> {
        match index {
            1 => Ok(self.ninserted as f64),
            2 => Ok(self.massinserted),
            _ => Err(format!("fix {} has a global vector of 2 values (number and mass inserted), index {index} is out of range", self.id)),
        }
    }
    fn save_state(&self, scene: &Scene) -> Option<Vec<u8>> {
        let mut w = Writer::default();
        w.i32(self.rng.seed);
        w.bool(self.rng.saved.is_some());
        w.f64(self.rng.saved.unwrap_or(0.0));
        w.i32(self.region_rng.seed);
        w.i32(self.dist.rng.seed);
        w.u64(self.ninserted as u64);
        w.f64(self.massinserted);
        w.u64(self.first_ins_step);
        w.u64(self.next_step);
        w.u64(self.most_recent.map_or(u64::MAX, |s| s));
        w.bool(self.set_up);
        w.u64(self.ninsert as u64);
        w.f64(self.massinsert);
        w.f64(self.nflowrate);
        w.f64(self.massflowrate);
        w.f64(self.ninsert_per);
        w.f64(self.region_volume);
        w.f64(self.insertion_ratio);
        if let Some(stream) = &self.stream {
            stream.save(&mut w, &scene.particles.id);
        }
        Some(w.bytes)
    }
    fn load_state(&mut self, data: &[u8], scene: &mut Scene) -> Result<(), String> {
        let mut r = Reader::new(data, "the restart state of an insertion fix");
        self.rng.seed = r.i32()?;
        let has_saved = r.bool()?;
        let saved = r.f64()?;
        self.rng.saved = has_saved.then_some(saved);
        self.region_rng.seed = r.i32()?;
        self.dist.rng.seed = r.i32()?;
        self.ninserted = r.u64()? as usize;
        self.massinserted = r.f64()?;
        self.first_ins_step = r.u64()?;
        let next = r.u64()?;
        // As LIGGGHTS: a finished insertion (next step 0) keeps this fix's new schedule, so a
        // deck can continue pouring with a larger number.
        if next != 0 {
            self.next_step = next;
        }
        let recent = r.u64()?;
        self.most_recent = (recent != u64::MAX).then_some(recent);
        self.set_up = r.bool()?;
        self.ninsert = r.u64()? as usize;
        self.massinsert = r.f64()?;
        self.nflowrate = r.f64()?;
        self.massflowrate = r.f64()?;
        self.ninsert_per = r.f64()?;
        self.region_volume = r.f64()?;
        self.insertion_ratio = r.f64()?;
        if let Some(stream) = self.stream.as_mut() {
            stream.load(&mut r, &scene.particles.id)?;
        }
        Ok(())
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// Domain::dist_subbox_borders on one process: the distance to the nearest side of the box.
fn subbox_border_distance(domain: &Domain, pos: Vec3) -> f64 {
    let dlo = (0..3).map(|d| (domain.lo[d] - pos[d]).abs()).fold(f64::INFINITY, f64::min);
    let dhi = (0..3).map(|d| (domain.hi[d] - pos[d]).abs()).fold(f64::INFINITY, f64::min);
    if dlo < dhi {
        dlo
    } else {
        dhi
    }
}

/// Region::bbox_extends_outside_box.
fn extends_outside(region: &Region, domain: &Domain) -> bool {
    const SMALL: f64 = 1e-4;
    let Some((lo, hi)) = region.bounds() else { return false };
    let inside = |p: Vec3| (0..3).all(|d| p[d] >= domain.lo[d] && p[d] <= domain.hi[d]);
    !inside([lo[0] + SMALL, lo[1] + SMALL, lo[2] + SMALL]) || !inside([hi[0] - SMALL, hi[1] - SMALL, hi[2] - SMALL])
}

/// The periodic images of the last neighbour build, where the last force evaluation left
/// them: FixInsert::load_xnear checks new spheres against ghost atoms too.
fn periodic_images(scene: &crate::scene::Scene) -> impl Iterator<Item = (Vec3, f64)> + '_ {
    scene.images.iter().flat_map(|im| (im.nlocal..im.len()).map(move |k| (im.x[k], im.radius[k])))
}

fn has_fixed_side(domain: &Domain) -> bool {
    domain.boundary.iter().flatten().any(|&b| b == Boundary::Fixed)
}

/// Spheres to test new positions against (LIGGGHTS' RegionNeighborList): binned by a cell
/// of at least the largest diameter, so a test looks at 27 cells.
struct NearList {
    cell: f64,
    bins: HashMap<[i64; 3], Vec<(Vec3, f64)>>,
}

impl NearList {
    fn new(cell: f64) -> NearList {
        NearList { cell: if cell > 0.0 { cell } else { 1.0 }, bins: HashMap::new() }
    }
    fn key(&self, x: Vec3) -> [i64; 3] {
        x.map(|c| (c / self.cell).floor() as i64)
    }
    fn insert(&mut self, x: Vec3, r: f64) {
        let k = self.key(x);
        self.bins.entry(k).or_default().push((x, r));
    }
    /// Whether a sphere at `x` of radius `r` touches any listed sphere (rsq ≤ (r1 + r2)²).
    fn overlaps(&self, x: Vec3, r: f64) -> bool {
        let k = self.key(x);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    if let Some(list) = self.bins.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) {
                        for &(y, ry) in list {
                            let d = [x[0] - y[0], x[1] - y[1], x[2] - y[2]];
                            let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                            let radsum = r + ry;
                            if rsq <= radsum * radsum {
                                return true;
                            }
                        }
                    }
                }
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn mass_fractions_become_number_fractions() {
        let a = ParticleTemplate::parse("a", &words("15485863 atom_type 1 density constant 1000 radius constant 0.001"), 1).unwrap();
        let b = ParticleTemplate::parse("b", &words("15485867 atom_type 1 density constant 1000 radius constant 0.002"), 1).unwrap();
        let find = |id: &str| [&a, &b].into_iter().find(|t| t.id == id).cloned();
        let d = ParticleDistribution::parse("d", &words("32452843 2 a 0.5 b 0.5"), find, &mut |_| {}).unwrap();
        // Equal masses in total: 8 small spheres for every large one.
        assert!((d.weights[0] / d.weights[1] - 8.0).abs() < 1e-12);
        // Large ones first.
        assert_eq!(d.order, vec![1, 0]);
    }

    #[test]
    fn near_list_counts_touching_as_overlap() {
        let mut n = NearList::new(0.002);
        n.insert([0.0; 3], 0.001);
        assert!(n.overlaps([0.002, 0.0, 0.0], 0.001));
        assert!(!n.overlaps([0.002 + 1e-12, 0.0, 0.0], 0.001));
    }
}
