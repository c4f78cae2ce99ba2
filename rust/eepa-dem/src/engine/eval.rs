//! What thermo output and equal-style formulas read of the engine: thermo keywords, `c_`
//! and `f_` references, group functions, atom values.

use super::{Engine, VariableReader};
use crate::output::compute::{kinetic_energy, ComputeView};
use crate::output::thermo::ThermoValue;
use crate::scene::parse::positive;

impl Engine {
    /// The value of a thermo keyword now.
    pub fn thermo_value(&self, keyword: &str, vars: Option<VariableReader>) -> Result<ThermoValue, String> {
        let natoms = self.scene.particles.len();
        let norm = |v: f64| if self.thermo.norm && natoms > 0 { v / natoms as f64 } else { v };
        Ok(match keyword {
            "step" => ThermoValue::Int(self.step as i64),
            // Without `run ... start/stop` LIGGGHTS' beginstep is the run's first step.
            "elapsed" | "elaplong" => ThermoValue::Int(self.step as i64 - self.run_first as i64),
            // Thermo's own compute erotate: 0 + erotate/sphere of every sphere.
            "erotate" => ThermoValue::Float(norm(0.0 + crate::output::compute::rotational_energy(&self.scene, 1))),
            "density" => {
                let d = self.scene.domain().map_err(|e| format!("thermo keyword 'density': {e}"))?;
                let mass: f64 = self.scene.particles.mass.iter().fold(0.0, |a, m| a + m);
                ThermoValue::Float(1.0 * mass / ((d.hi[0] - d.lo[0]) * (d.hi[1] - d.lo[1]) * (d.hi[2] - d.lo[2])))
            }
            "fmax" => ThermoValue::Float(self.scene.particles.f.iter().fold(0.0, |m: f64, f| m.max(f[0].abs()).max(f[1].abs()).max(f[2].abs()))),
            "fnorm" => ThermoValue::Float(self.scene.particles.f.iter().fold(0.0, |s, f| s + (f[0] * f[0] + f[1] * f[1] + f[2] * f[2])).sqrt()),
            // Orthogonal boxes only: no tilt; one partition.
            "xy" | "xz" | "yz" => ThermoValue::Float(0.0),
            "part" => ThermoValue::Int(0),
            "atoms" => ThermoValue::Int(natoms as i64),
            "ke" => ThermoValue::Float(norm(kinetic_energy(&self.scene, 1))),
            "time" => ThermoValue::Float(self.time()),
            "dt" => ThermoValue::Float(self.settings.dt),
            "cpu" => ThermoValue::Float(self.state.run_started.map_or(0.0, |t| t.elapsed().as_secs_f64())),
            // The box as it is now (shrink-wrapped bounds follow the particles at each build).
            "vol" | "lx" | "ly" | "lz" | "xlo" | "xhi" | "ylo" | "yhi" | "zlo" | "zhi" => {
                let d = self.scene.domain().map_err(|e| format!("thermo keyword '{keyword}': {e}"))?;
                let length = |k: usize| d.hi[k] - d.lo[k];
                ThermoValue::Float(match keyword {
                    "vol" => length(0) * length(1) * length(2),
                    "lx" => length(0),
                    "ly" => length(1),
                    "lz" => length(2),
                    "xlo" => d.lo[0],
                    "xhi" => d.hi[0],
                    "ylo" => d.lo[1],
                    "yhi" => d.hi[1],
                    "zlo" => d.lo[2],
                    _ => d.hi[2],
                })
            }
            k if k.starts_with("c_") => ThermoValue::Float(self.reference_value(k, 'c')?),
            k if k.starts_with("f_") => ThermoValue::Float(self.reference_value(k, 'f')?),
            k if k.starts_with("v_") => match vars {
                Some(read) => ThermoValue::Float(read.equal(self, &k[2..])?),
                None => return Err(format!("thermo keyword '{k}': equal-style variables are not available")),
            },
            other => return Err(format!("thermo keyword '{other}' is not supported")),
        })
    }

    /// The whole global vector of `c_ID` or `f_ID` (fix ave/time mode vector).
    pub fn vector_values(&self, reference: &str) -> Result<Vec<f64>, String> {
        let (kind, id) = reference.split_at(2);
        if id.contains('[') {
            return Err(format!("'{reference}': a column of a global array is not supported in fix ave/time mode vector; give c_ID or f_ID of a global vector"));
        }
        match kind {
            "c_" => {
                let c = self.computes.iter().find(|c| c.id() == id).ok_or_else(|| format!("compute '{id}' does not exist"))?;
                let view = ComputeView { scene: &self.scene, computes: &self.computes };
                (1..=c.vector_len()).map(|k| c.vector(k, &view)).collect()
            }
            "f_" => {
                let f = self.fixes.iter().find(|f| f.id() == id).ok_or_else(|| format!("fix '{id}' does not exist"))?;
                (1..=f.vector_len(&self.scene)).map(|k| f.vector(k, &self.scene)).collect()
            }
            _ => Err(format!("'{reference}' is not a c_ or f_ reference")),
        }
    }

    /// The length of the global vector of `c_ID` or `f_ID` (0 if it has none), or why it
    /// cannot be told.
    pub fn vector_length(&self, reference: &str) -> Result<usize, String> {
        let (kind, id) = reference.split_at(2);
        match kind {
            "c_" => self.computes.iter().find(|c| c.id() == id).map(|c| c.vector_len()).ok_or_else(|| format!("Compute ID '{id}' for fix ave/time does not exist")),
            _ => self.fixes.iter().find(|f| f.id() == id).map(|f| f.vector_len(&self.scene)).ok_or_else(|| format!("Fix ID '{id}' for fix ave/time does not exist")),
        }
    }

    /// `c_ID`, `c_ID[i]`, `f_ID`, `f_ID[i]`, `f_ID[i][j]`: through the same lookups as
    /// formulas (`EvalContext::compute_value`, `fix_value`).
    pub fn reference_value(&self, reference: &str, kind: char) -> Result<f64, String> {
        let body = &reference[2..];
        let (id, indices) = match body.split_once('[') {
            Some((id, rest)) => {
                let inner = rest.strip_suffix(']').ok_or_else(|| format!("malformed reference '{reference}'"))?;
                let indices = inner.split("][").map(|k| positive(k, "index")).collect::<Result<Vec<_>, _>>()?;
                if indices.len() > 2 {
                    return Err(format!("malformed reference '{reference}': at most two indices"));
                }
                (id, indices)
            }
            None => (body, Vec::new()),
        };
        use eepa_deck::EvalContext;
        match kind {
            'c' => self.compute_value(id, &indices),
            _ => self.fix_value(id, &indices),
        }
    }
}

/// What equal-style formulas see of the engine (eepa-deck's [`eepa_deck::EvalContext`]).
impl eepa_deck::EvalContext for Engine {
    fn thermo_keyword(&self, name: &str) -> Result<f64, String> {
        if self.scene.domain.is_none() {
            return Err("Variable evaluation before simulation box is defined".into());
        }
        match self.thermo_value(name, None)? {
            ThermoValue::Int(n) => Ok(n as f64),
            ThermoValue::Float(x) => Ok(x),
        }
    }

    fn compute_value(&self, id: &str, indices: &[usize]) -> Result<f64, String> {
        let c = self.computes.iter().find(|c| c.id() == id).ok_or_else(|| format!("compute '{id}' does not exist"))?;
        let view = ComputeView { scene: &self.scene, computes: &self.computes };
        match indices {
            [] => c.scalar(&view),
            [i] => c.vector(*i, &view),
            _ => Err(format!("compute '{id}': array references are not supported")),
        }
    }

    fn fix_value(&self, id: &str, indices: &[usize]) -> Result<f64, String> {
        let f = self.fixes.iter().find(|f| f.id() == id).ok_or_else(|| format!("fix '{id}' does not exist"))?;
        match indices {
            [] => f.scalar(&self.scene),
            [i] => f.vector(*i, &self.scene),
            [i, j] => f.array(*i, *j, &self.scene),
            _ => Err(format!("fix '{id}': more than two indices")),
        }
    }

    fn group_function(&self, name: &str, args: &[String]) -> Result<f64, String> {
        let group = args.first().ok_or_else(|| format!("group function {name}() needs a group"))?;
        let bit = self.groupbit(group)?;
        let p = &self.scene.particles;
        let members: Vec<usize> = (0..p.len()).filter(|&i| p.mask[i] & bit != 0).collect();
        let dim = |k: usize| -> Result<usize, String> {
            match args.get(k).map(|s| s.as_str()) {
                Some("x") => Ok(0),
                Some("y") => Ok(1),
                Some("z") => Ok(2),
                other => Err(format!("{name}(): expected x, y or z, got {other:?}")),
            }
        };
        let mass: f64 = members.iter().map(|&i| p.mass[i]).sum();
        match name {
            "count" => Ok(members.len() as f64),
            "mass" => Ok(mass),
            "xcm" | "vcm" => {
                let d = dim(1)?;
                if mass == 0.0 {
                    return Ok(0.0);
                }
                let q = if name == "xcm" { &p.x } else { &p.v };
                Ok(members.iter().map(|&i| p.mass[i] * q[i][d]).sum::<f64>() / mass)
            }
            "bound" => {
                let which = args.get(1).map(|s| s.as_str()).unwrap_or("");
                let (d, max) = match which {
                    "xmin" => (0, false),
                    "xmax" => (0, true),
                    "ymin" => (1, false),
                    "ymax" => (1, true),
                    "zmin" => (2, false),
                    "zmax" => (2, true),
                    other => return Err(format!("bound(): '{other}' is not one of xmin ... zmax")),
                };
                let values = members.iter().map(|&i| p.x[i][d]);
                Ok(if max { values.fold(f64::NEG_INFINITY, f64::max) } else { values.fold(f64::INFINITY, f64::min) })
            }
            "ke" => {
                let ke: f64 = members
                    .iter()
                    .map(|&i| p.mass[i] * (p.v[i][0] * p.v[i][0] + p.v[i][1] * p.v[i][1] + p.v[i][2] * p.v[i][2]))
                    .sum();
                Ok(0.5 * ke)
            }
            other => Err(format!("group function '{other}()' is not supported (count, mass, xcm, vcm, bound, ke)")),
        }
    }

    fn atom_value(&self, name: &str, atom_id: usize) -> Result<f64, String> {
        let p = &self.scene.particles;
        let i = p.index_of(atom_id as u32).ok_or_else(|| format!("atom {atom_id} does not exist"))?;
        Ok(match name {
            "x" => p.x[i][0],
            "y" => p.x[i][1],
            "z" => p.x[i][2],
            "vx" => p.v[i][0],
            "vy" => p.v[i][1],
            "vz" => p.v[i][2],
            "fx" => p.f[i][0],
            "fy" => p.f[i][1],
            "fz" => p.f[i][2],
            "mass" => p.mass[i],
            "radius" => p.radius[i],
            other => return Err(format!("atom value '{other}[...]' is not supported")),
        })
    }

    fn atom_count(&self) -> Result<usize, String> {
        Ok(self.scene.particles.len())
    }

    fn atom_vector(&self, name: &str) -> Result<Vec<f64>, String> {
        let p = &self.scene.particles;
        let axis = |v: &[[f64; 3]], k: usize| v.iter().map(|a| a[k]).collect();
        Ok(match name {
            "id" => p.id.iter().map(|&i| i as f64).collect(),
            "type" => p.kind.iter().map(|&t| t as f64).collect(),
            "mass" => p.mass.clone(),
            "r" => p.radius.clone(),
            "density" => p.density.clone(),
            "x" | "y" | "z" => axis(&p.x, (name.as_bytes()[0] - b'x') as usize),
            "vx" | "vy" | "vz" => axis(&p.v, (name.as_bytes()[1] - b'x') as usize),
            "fx" | "fy" | "fz" => axis(&p.f, (name.as_bytes()[1] - b'x') as usize),
            "omegax" | "omegay" | "omegaz" => axis(&p.omega, (name.as_bytes()[5] - b'x') as usize),
            "tqx" | "tqy" | "tqz" => axis(&p.torque, (name.as_bytes()[2] - b'x') as usize),
            other => return Err(format!("atom vector '{other}' is not supported")),
        })
    }

    /// As LIGGGHTS' Variable::evaluate: `c_ID` is the per-atom vector of a one-column
    /// per-atom compute, `c_ID[k]` column k of a several-column one; other computes give
    /// global values (no compute here has both).
    fn compute_atom(&self, id: &str, indices: &[usize]) -> Result<Option<Vec<f64>>, String> {
        let c = self.computes.iter().find(|c| c.id() == id).ok_or_else(|| format!("compute '{id}' does not exist"))?;
        let view = ComputeView { scene: &self.scene, computes: &self.computes };
        match (indices, c.peratom_columns()) {
            ([], Some(0)) => c.peratom(&view, None).map(Some),
            ([k], Some(n)) if n > 0 => {
                if *k > n {
                    return Err(format!("compute '{id}' has {n} per-atom columns, not {k}"));
                }
                c.peratom(&view, Some(*k)).map(Some)
            }
            ([_, _], _) => Err(format!("compute '{id}': array references are not supported")),
            _ => Ok(None),
        }
    }

    fn run_progress(&self) -> Result<eepa_deck::RunProgress, String> {
        let (begin, end) = self.run_range.ok_or("this function can only be used during a run (LIGGGHTS: 'Cannot use ramp in variable between runs')")?;
        Ok(eepa_deck::RunProgress { step: self.step as i64, begin_step: begin as i64, end_step: end as i64, dt: self.settings.dt })
    }

    fn has_global_property(&self, name: &str) -> Result<bool, String> {
        Ok(self.scene.properties.contains(name))
    }
}
