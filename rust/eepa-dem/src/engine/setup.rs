//! Set-up commands: atom style and sorting, boundaries, units, regions, the box, neighbour
//! settings, the time step, the pair style.

use super::{arg, g, Engine};
use crate::scene::materials::GranSpec;
use crate::scene::parse::{expect_keyword_value, integer, number, on_off, positive};
use crate::scene::region::Region;
use crate::scene::{Boundary, Domain};

impl Engine {
    pub(super) fn atom_style(&mut self, args: &[String]) -> Result<(), String> {
        match args.first().map(|s| s.as_str()) {
            Some("granular") | Some("sphere") if args.len() == 1 => {
                self.settings.atom_style = true;
                Ok(())
            }
            Some(_) => Err(format!("atom_style '{}' is not supported (granular)", args.join(" "))),
            None => Err("atom_style needs a style".into()),
        }
    }

    pub(super) fn atom_modify(&mut self, args: &[String]) -> Result<(), String> {
        let mut i = 0;
        while i < args.len() {
            match args[i].as_str() {
                "map" => {
                    match expect_keyword_value(args, i)? {
                        "array" | "hash" => {}
                        other => return Err(format!("atom_modify map '{other}' is not one of array, hash")),
                    }
                    i += 2;
                }
                "sort" => {
                    if args.len() < i + 3 {
                        return Err("atom_modify sort needs a frequency and a bin size".into());
                    }
                    let every = integer(&args[i + 1], "sort frequency")?;
                    let binsize = number(&args[i + 2], "sort bin size")?;
                    if every < 0 || binsize < 0.0 {
                        return Err("Illegal atom_modify command: sort frequency and bin size must be >= 0".into());
                    }
                    self.settings.sort_every = every as u64;
                    self.settings.sort_binsize = binsize;
                    i += 3;
                }
                other => return Err(format!("atom_modify keyword '{other}' is not supported (map, sort)")),
            }
        }
        Ok(())
    }

    pub(super) fn boundary(&mut self, args: &[String]) -> Result<(), String> {
        if self.scene.domain.is_some() {
            return Err("boundary must come before create_box".into());
        }
        self.scene.boundary = Some(Boundary::parse_all(args)?);
        Ok(())
    }

    pub(super) fn units(&mut self, args: &[String]) -> Result<(), String> {
        match args {
            [u] if u == "si" => {
                self.settings.units = true;
                Ok(())
            }
            [u] => Err(format!("units '{u}' are not supported (only si)")),
            _ => Err("expected 'units si'".into()),
        }
    }

    pub(super) fn region(&mut self, args: &[String]) -> Result<(), String> {
        let r = Region::parse(args)?;
        if self.scene.regions.iter().any(|o| o.id == r.id) {
            return Err(format!("region '{}' already exists", r.id));
        }
        self.scene.regions.push(r);
        Ok(())
    }

    pub(super) fn create_box(&mut self, args: &[String]) -> Result<(), String> {
        if self.scene.domain.is_some() {
            return Err("the box exists already".into());
        }
        if !self.settings.atom_style {
            return Err("create_box needs 'atom_style granular' first".into());
        }
        if args.len() != 2 {
            return Err("expected 'create_box N REGION'".into());
        }
        let ntypes = positive(&args[0], "number of atom types")?;
        let region = self.scene.region(&args[1])?;
        let (lo, hi) = region.bounds().ok_or("create_box needs a region with 'side in'")?;
        let boundary = self.scene.boundary.unwrap_or([[Boundary::Fixed; 2]; 3]);
        self.scene.domain = Some(Domain { lo, hi, lo_initial: lo, hi_initial: hi, boundary, ntypes });
        self.out.line(&format!("Created orthogonal box = ({} {} {}) to ({} {} {})", g(lo[0]), g(lo[1]), g(lo[2]), g(hi[0]), g(hi[1]), g(hi[2])));
        Ok(())
    }

    pub(super) fn neighbor(&mut self, args: &[String]) -> Result<(), String> {
        if args.len() != 2 {
            return Err("expected 'neighbor SKIN bin'".into());
        }
        let skin = number(&args[0], "neighbor skin")?;
        if skin < 0.0 {
            return Err("neighbor skin must be >= 0".into());
        }
        match args[1].as_str() {
            "bin" => {}
            other => return Err(format!("neighbor style '{other}' is not supported (bin)")),
        }
        self.settings.skin = skin;
        self.state.force_rebuild = true;
        Ok(())
    }

    pub(super) fn neigh_modify(&mut self, args: &[String]) -> Result<(), String> {
        let mut i = 0;
        while i < args.len() {
            let value = expect_keyword_value(args, i)?;
            match args[i].as_str() {
                "delay" => self.settings.neigh_delay = integer(value, "neigh_modify delay")?.max(0) as u64,
                "every" => self.settings.neigh_every = positive(value, "neigh_modify every")? as u64,
                "check" => self.settings.neigh_check = on_off(value, "neigh_modify check")?,
                "one" | "page" => {
                    positive(value, "neigh_modify one/page")?;
                }
                "contact_distance_factor" => {
                    if number(value, "contact_distance_factor")? != 1.0 {
                        return Err("neigh_modify contact_distance_factor other than 1 is not supported".into());
                    }
                }
                other => return Err(format!("neigh_modify keyword '{other}' is not supported (delay, every, check, one, page)")),
            }
            i += 2;
        }
        Ok(())
    }

    pub(super) fn timestep(&mut self, args: &[String]) -> Result<(), String> {
        let dt = number(arg(args, 0, "timestep DT")?, "timestep")?;
        if !(dt > 0.0) {
            return Err("timestep must be > 0".into());
        }
        if args.len() > 1 {
            return Err("expected 'timestep DT'".into());
        }
        self.time_origin = self.time();
        self.time_origin_step = self.step;
        self.settings.dt = dt;
        Ok(())
    }

    /// `reset_timestep N` (Update::reset_timestep): the step number becomes N; the time is
    /// re-based as LIGGGHTS does (atime += (N − atimestep) dt with atimestep the current
    /// step, not below 0), and every fix is
    /// told (insertion keeps its schedule's distance, fix ave/time refuses a step past its
    /// next sample).
    pub(super) fn reset_timestep(&mut self, args: &[String]) -> Result<(), String> {
        let [n] = args else {
            return Err("expected 'reset_timestep N'".into());
        };
        let new = integer(n, "reset_timestep step")?;
        if new < 0 {
            return Err("Timestep must be >= 0".into());
        }
        let (new, old) = (new as u64, self.step);
        for f in self.fixes.iter_mut() {
            f.reset_timestep(new, old, &self.scene)?;
        }
        // LIGGGHTS' atime is the time at atimestep = the current step (a run ends with
        // Update::update_time), then moves by the steps the numbering moved.
        let now = self.time();
        self.time_origin = (now + (new as i64 - old as i64) as f64 * self.settings.dt).max(0.0);
        self.time_origin_step = new;
        self.step = new;
        Ok(())
    }

    pub(super) fn pair_style(&mut self, args: &[String]) -> Result<(), String> {
        match args.first().map(|s| s.as_str()) {
            Some("gran") => {}
            Some(other) => return Err(format!("pair_style '{other}' is not supported (gran)")),
            None => return Err("pair_style needs a style".into()),
        }
        let (mut spec, used) = GranSpec::parse_models(&args[1..])?;
        spec.parse_settings(&args[1 + used..])?;
        self.scene.pair_style = Some(spec);
        self.scene.pair_coeff = false;
        self.state.law = None;
        Ok(())
    }

    pub(super) fn pair_coeff(&mut self, args: &[String]) -> Result<(), String> {
        if self.scene.pair_style.is_none() {
            return Err("pair_coeff before pair_style".into());
        }
        match args {
            [a, b] if a == "*" && b == "*" => {
                self.scene.pair_coeff = true;
                Ok(())
            }
            _ => Err("only 'pair_coeff * *' is supported (coefficients come from fix property/global)".into()),
        }
    }
}
