//! `dump ID all custom N FILE columns...` and `dump_modify ID format "..."`: LAMMPS' text dump
//! of per-particle columns, written every N steps (and at a run's set-up when the step is a
//! multiple of N). The minimal core other output styles build on.

use std::fs::File;
use std::io::{BufWriter, Write};

use super::cformat::format_spec;
use crate::scene::{Boundary, Scene};

/// Per-particle quantities a dump can write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Column {
    Id,
    Type,
    X(usize),
    V(usize),
    F(usize),
    Omega(usize),
    Torque(usize),
    Radius,
    Diameter,
    Mass,
    Density,
}

impl Column {
    pub fn parse(name: &str) -> Result<Column, String> {
        Ok(match name {
            "id" => Column::Id,
            "type" => Column::Type,
            "x" => Column::X(0),
            "y" => Column::X(1),
            "z" => Column::X(2),
            "vx" => Column::V(0),
            "vy" => Column::V(1),
            "vz" => Column::V(2),
            "fx" => Column::F(0),
            "fy" => Column::F(1),
            "fz" => Column::F(2),
            "omegax" => Column::Omega(0),
            "omegay" => Column::Omega(1),
            "omegaz" => Column::Omega(2),
            "tqx" => Column::Torque(0),
            "tqy" => Column::Torque(1),
            "tqz" => Column::Torque(2),
            "radius" => Column::Radius,
            "diameter" => Column::Diameter,
            "mass" => Column::Mass,
            "density" => Column::Density,
            other => return Err(format!("dump custom column '{other}' is not supported")),
        })
    }

    fn is_int(self) -> bool {
        matches!(self, Column::Id | Column::Type)
    }

    fn value(self, scene: &Scene, i: usize) -> f64 {
        let p = &scene.particles;
        match self {
            Column::Id => p.id[i] as f64,
            Column::Type => p.kind[i] as f64,
            Column::X(d) => p.x[i][d],
            Column::V(d) => p.v[i][d],
            Column::F(d) => p.f[i][d],
            Column::Omega(d) => p.omega[i][d],
            Column::Torque(d) => p.torque[i][d],
            Column::Radius => p.radius[i],
            Column::Diameter => 2.0 * p.radius[i],
            Column::Mass => p.mass[i],
            Column::Density => p.density[i],
        }
    }
}

pub struct DumpCustom {
    pub id: String,
    pub every: u64,
    pub path: String,
    pub names: Vec<String>,
    pub columns: Vec<Column>,
    /// `dump_modify ID format "..."`: one conversion per column.
    pub formats: Option<Vec<String>>,
    file: BufWriter<File>,
    last_step: Option<u64>,
}

impl DumpCustom {
    /// `dump ID group custom N FILE columns...` (arguments after `dump`).
    pub fn parse(args: &[String]) -> Result<DumpCustom, String> {
        if args.len() < 6 {
            return Err("expected 'dump ID group custom N file column...'".into());
        }
        if args[2] != "custom" {
            return Err(format!("dump style '{}' is not supported by the solver core (custom)", args[2]));
        }
        let every = crate::scene::parse::positive(&args[3], "dump interval")? as u64;
        let path = args[4].clone();
        let columns = args[5..].iter().map(|c| Column::parse(c)).collect::<Result<Vec<_>, _>>()?;
        let file = File::create(&path).map_err(|e| format!("cannot open dump file '{path}': {e}"))?;
        Ok(DumpCustom {
            id: args[0].clone(),
            every,
            path,
            names: args[5..].to_vec(),
            columns,
            formats: None,
            file: BufWriter::new(file),
            last_step: None,
        })
    }

    /// `dump_modify ID format "fmt..."`.
    pub fn modify(&mut self, args: &[String]) -> Result<(), String> {
        match args.first().map(|s| s.as_str()) {
            Some("format") => {
                let text = args.get(1).ok_or("dump_modify format needs a format string")?;
                let formats: Vec<String> = text.split_whitespace().map(String::from).collect();
                if formats.len() != self.columns.len() {
                    return Err(format!(
                        "dump_modify format has {} conversions for {} columns",
                        formats.len(),
                        self.columns.len()
                    ));
                }
                self.formats = Some(formats);
                Ok(())
            }
            Some(other) => Err(format!("dump_modify keyword '{other}' is not supported (format)")),
            None => Err("dump_modify needs a keyword".into()),
        }
    }

    /// Write the snapshot of `step` if it is due (or `force`).
    pub fn write(&mut self, scene: &Scene, step: u64, force: bool) -> Result<(), String> {
        if self.last_step == Some(step) || !(force || step % self.every == 0) {
            return Ok(());
        }
        self.last_step = Some(step);
        let err = |e: std::io::Error| format!("dump {}: cannot write '{}': {e}", self.id, self.path);
        let mut text = String::new();
        text.push_str(&format!("ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{}\n", scene.particles.len()));
        let (lo, hi, b) = match &scene.domain {
            Some(d) => (d.lo, d.hi, d.boundary),
            None => ([0.0; 3], [0.0; 3], [[Boundary::Fixed; 2]; 3]),
        };
        let letter = |b: Boundary| match b {
            Boundary::Fixed => 'f',
            Boundary::Shrink => 's',
            Boundary::ShrinkMin => 'm',
        };
        text.push_str("ITEM: BOX BOUNDS");
        for side in b {
            text.push_str(&format!(" {}{}", letter(side[0]), letter(side[1])));
        }
        text.push('\n');
        for d in 0..3 {
            text.push_str(&format!("{} {}\n", super::cformat::format_g(lo[d], 6), super::cformat::format_g(hi[d], 6)));
        }
        text.push_str("ITEM: ATOMS ");
        for n in &self.names {
            text.push_str(n);
            text.push(' ');
        }
        text.push('\n');
        for i in 0..scene.particles.len() {
            for (k, c) in self.columns.iter().enumerate() {
                let fmt = match &self.formats {
                    Some(f) => f[k].as_str(),
                    None if c.is_int() => "%d",
                    None => "%g",
                };
                text.push_str(&format_spec(fmt, c.value(scene, i))?);
                text.push(' ');
            }
            text.push('\n');
        }
        self.file.write_all(text.as_bytes()).map_err(err)?;
        self.file.flush().map_err(err)
    }
}
