//! `fix ID group adapt N atom diameter v_NAME [reset yes|no] [scale yes|no]` (fix_adapt.cpp):
//! at the run's set-up and before the forces of every step that is a multiple of N (N = 0:
//! at set-up only), each sphere of the group gets the diameter the variable gives (an
//! atom-style variable per sphere, an equal-style one for all); with `scale yes` the value
//! multiplies the current diameter. The density is kept: m = 4π/3 R³ ρ with ρ from the old
//! mass and radius, in LIGGGHTS' order of operations.
//!
//! Growing spheres change the neighbour search as in LIGGGHTS: the rebuild trigger watches
//! radii (see `neighbour::RebuildTrigger`) and the cutoff stays the one of the run's set-up
//! (`neighbour::Stencil`).

use std::any::Any;
use std::f64::consts::PI;

use crate::scene::parse::{integer, yes_no};
use crate::step::fix::{DeckAnswer, DeckRequest, Fix, FixContext};

pub struct FixAdapt {
    pub id: String,
    pub groupbit: u32,
    /// Steps between changes; 0: only at set-up.
    pub every: u64,
    /// The variable's name, without `v_`.
    pub variable: String,
    /// `scale yes`: the value multiplies the current diameter.
    pub scale: bool,
    /// New radii by particle index (NaN: not in the group), from the last answer.
    pending: Option<Vec<f64>>,
}

const USAGE: &str = "expected 'fix ID group adapt N atom diameter v_NAME [reset yes|no] [scale yes|no]'";

impl FixAdapt {
    pub fn parse(id: &str, groupbit: u32, args: &[String]) -> Result<FixAdapt, String> {
        let every = integer(args.first().ok_or(USAGE)?, "fix adapt N")?;
        if every < 0 {
            return Err(format!("fix adapt N must be >= 0, got {every}"));
        }
        let mut variable = None;
        let mut scale = false;
        let mut i = 1;
        while i < args.len() {
            match args[i].as_str() {
                "atom" => {
                    let (what, value) = match (args.get(i + 1), args.get(i + 2)) {
                        (Some(w), Some(v)) => (w.as_str(), v.as_str()),
                        _ => return Err(format!("fix adapt atom needs an attribute and a variable: {USAGE}")),
                    };
                    match what {
                        "diameter" => {}
                        "charge" => return Err("fix adapt atom charge: granular atoms have no charge; the mini-solver adapts 'atom diameter' only".into()),
                        other => return Err(format!("fix adapt atom '{other}' is not an attribute LIGGGHTS adapts (diameter, charge)")),
                    }
                    let name = value.strip_prefix("v_").filter(|n| !n.is_empty()).ok_or_else(|| format!("fix adapt atom diameter needs a variable 'v_NAME', got '{value}'"))?;
                    if variable.is_some() {
                        return Err("fix adapt: 'atom diameter' given twice".into());
                    }
                    variable = Some(name.to_string());
                    i += 3;
                }
                "pair" | "kspace" => return Err(format!("fix adapt {}: the mini-solver adapts 'atom diameter' only", args[i])),
                "reset" | "scale" => {
                    // reset restores pair and kspace settings only: a no-op for diameters.
                    let flag = yes_no(args, i)?;
                    if args[i] == "scale" {
                        scale = flag;
                    }
                    i += 2;
                }
                other => return Err(format!("fix adapt keyword '{other}' is not supported ({USAGE})")),
            }
        }
        let variable = variable.ok_or_else(|| USAGE.to_string())?;
        Ok(FixAdapt { id: id.to_string(), groupbit, every: every as u64, variable, scale, pending: None })
    }
}

impl Fix for FixAdapt {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "adapt"
    }
    fn varies_radii(&self) -> bool {
        true
    }
    fn pre_force_requests(&self, step: u64, setup: bool) -> Vec<DeckRequest> {
        if setup || (self.every > 0 && step % self.every == 0) {
            vec![DeckRequest::PerAtom(self.variable.clone())]
        } else {
            Vec::new()
        }
    }
    /// The new radii, checked here (where an error can stop the run) and set in `pre_force`.
    fn deck_answers(&mut self, step: u64, answers: Vec<DeckAnswer>, ctx: &mut FixContext) -> Result<(), String> {
        let p = &ctx.scene.particles;
        let value = |i: usize| match answers.first() {
            Some(DeckAnswer::PerAtom(v)) => v.get(i).copied().unwrap_or(f64::NAN),
            Some(DeckAnswer::Number(x)) => *x,
            _ => f64::NAN,
        };
        let mut radii = vec![f64::NAN; p.len()];
        for (i, r) in radii.iter_mut().enumerate() {
            if p.mask[i] & self.groupbit == 0 {
                continue;
            }
            let mut diameter = value(i);
            if self.scale {
                diameter *= p.radius[i] * 2.0;
            }
            if !(diameter > 0.0 && diameter.is_finite()) {
                return Err(format!(
                    "fix {} adapt: variable {} gives atom {} the diameter {diameter} at step {step}; a diameter must be positive and finite",
                    self.id, self.variable, p.id[i]
                ));
            }
            *r = 0.5 * diameter;
        }
        self.pending = Some(radii);
        Ok(())
    }
    fn pre_force(&mut self, ctx: &mut FixContext) {
        let Some(radii) = self.pending.take() else { return };
        let p = &mut ctx.scene.particles;
        p.resized += 1;
        for (i, &r) in radii.iter().enumerate() {
            if r.is_nan() {
                continue;
            }
            let old = p.radius[i];
            let density = p.mass[i] / (4.0 * PI / 3.0 * old * old * old);
            p.radius[i] = r;
            p.mass[i] = 4.0 * PI / 3.0 * r * r * r * density;
        }
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn parses_the_packing_tutorial_line_and_its_options() {
        let f = FixAdapt::parse("grow", 1, &words("40 atom diameter v_dgrown")).unwrap();
        assert_eq!((f.every, f.variable.as_str(), f.scale), (40, "dgrown", false));
        assert_eq!(f.pre_force_requests(80, false), vec![DeckRequest::PerAtom("dgrown".into())]);
        assert!(f.pre_force_requests(81, false).is_empty());
        assert_eq!(f.pre_force_requests(81, true).len(), 1);
        let f = FixAdapt::parse("g", 1, &words("0 atom diameter v_d reset yes scale yes")).unwrap();
        assert!(f.scale && f.pre_force_requests(100, false).is_empty());
    }

    #[test]
    fn refuses_what_it_does_not_adapt() {
        for (args, needle) in [
            ("", "expected 'fix ID group adapt"),
            ("-1 atom diameter v_d", "must be >= 0"),
            ("x atom diameter v_d", "fix adapt N"),
            ("10", "expected 'fix ID group adapt"),
            ("10 atom diameter", "needs an attribute and a variable"),
            ("10 atom diameter 0.01", "needs a variable 'v_NAME'"),
            ("10 atom charge v_q", "no charge"),
            ("10 atom mass v_m", "not an attribute"),
            ("10 pair gran cutoff * * v_c", "'atom diameter' only"),
            ("10 atom diameter v_d scale maybe", "scale"),
            ("10 atom diameter v_d every 5", "keyword 'every'"),
            ("10 atom diameter v_d atom diameter v_e", "given twice"),
        ] {
            let error = FixAdapt::parse("a", 1, &words(args)).err().unwrap_or_default();
            assert!(error.contains(needle), "{args}: {error}");
        }
    }
}
