//! `fix ID group ave/time Nevery Nrepeat Nfreq value1 value2 ... [keyword value ...]`
//! (fix_ave_time.cpp): the values are sampled every Nevery steps, Nrepeat times, ending on
//! multiples of Nfreq; each window's mean is combined over windows by
//! `ave one|running|window M`. Until the first window is complete the fix reads 0. A run's
//! set-up samples too, if it falls on a sampling step (FixAveTime::setup).
//!
//! - `mode scalar` (the default): the values are numbers (`c_ID`, `c_ID[i]`, `f_ID`, `f_ID[i]`,
//!   `v_NAME`); the fix's global scalar (one value) or vector (several).
//! - `mode vector`: the values are whole global vectors of one length (`c_ID`, `f_ID`), averaged
//!   element by element; the fix's global vector (one value: with `ave running|window` the
//!   total undivided, as LIGGGHTS gives it) or array `f_ID[row][value]` (several), and a file
//!   block per output, `step rows` then `row v1 v2 ...`.

use std::any::Any;
use std::fs::File;
use std::io::Write;

use crate::step::fix::{DeckAnswer, DeckRequest, Fix, FixContext};
use crate::scene::parse::{expect_keyword_value, integer};
use crate::scene::Scene;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Ave {
    One,
    Running,
    Window(usize),
}

pub struct FixAveTime {
    pub id: String,
    /// `mode vector`: rows per value; 0 in mode scalar.
    nrows: usize,
    nevery: u64,
    nrepeat: u64,
    nfreq: u64,
    /// The inputs as written (`v_stress`, `c_ke[2]`...).
    pub values: Vec<String>,
    ave: Ave,
    startstep: u64,
    /// Next sampling step.
    nvalid: u64,
    irepeat: u64,
    /// Sum over the current window; in mode vector row by row (`[row * nvalues + value]`).
    sum: Vec<f64>,
    /// Sum over the combined windows, and how many (LIGGGHTS' vector_total, norm).
    total: Vec<f64>,
    norm: usize,
    /// `ave window`: the last windows' means.
    window: Vec<Vec<f64>>,
    iwindow: usize,
    window_full: bool,
    file: Option<(String, File)>,
}

impl FixAveTime {
    /// Parse the arguments after `ave/time` at step `step`; `check` tells whether an input
    /// exists and has the right kind (an error message otherwise).
    /// `length` gives the global vector length of a `c_`/`f_` value (mode vector).
    pub fn parse(id: &str, args: &[String], step: u64, check: &dyn Fn(&str) -> Result<(), String>, length: &dyn Fn(&str) -> Result<usize, String>) -> Result<FixAveTime, String> {
        if args.len() < 4 {
            return Err("expected 'fix ID group ave/time Nevery Nrepeat Nfreq value ...'".into());
        }
        let n = |k: usize, what: &str| -> Result<u64, String> {
            let v = integer(&args[k], what)?;
            if v <= 0 {
                return Err(format!("fix ave/time: {what} must be > 0"));
            }
            Ok(v as u64)
        };
        let (nevery, nrepeat, nfreq) = (n(0, "Nevery")?, n(1, "Nrepeat")?, n(2, "Nfreq")?);
        if nfreq % nevery != 0 || (nrepeat - 1) * nevery >= nfreq {
            return Err(format!("fix ave/time: Nfreq ({nfreq}) must be a multiple of Nevery ({nevery}) and (Nrepeat-1)*Nevery < Nfreq"));
        }
        let mut i = 3;
        let mut values = Vec::new();
        while i < args.len() && ["c_", "f_", "v_"].iter().any(|p| args[i].starts_with(p)) {
            let v = &args[i];
            if let Some((_, rest)) = v.split_once('[') {
                if !rest.ends_with(']') || rest[..rest.len() - 1].parse::<usize>().map_or(true, |k| k == 0) {
                    return Err(format!("fix ave/time: malformed value '{v}'"));
                }
            }
            check(v)?;
            values.push(v.clone());
            i += 1;
        }
        if values.is_empty() {
            return Err("fix ave/time needs at least one c_, f_ or v_ value".into());
        }
        let mut ave = Ave::One;
        let mut vector_mode = false;
        let mut startstep = 0;
        let mut path = None;
        let (mut title1, mut title2, mut title3) = (None, None, None);
        while i < args.len() {
            let value = expect_keyword_value(args, i)?;
            match args[i].as_str() {
                "ave" => {
                    ave = match value {
                        "one" => Ave::One,
                        "running" => Ave::Running,
                        "window" => {
                            let m = integer(expect_keyword_value(args, i + 1)?, "ave window M")?;
                            if m <= 0 {
                                return Err("fix ave/time: ave window M must be > 0".into());
                            }
                            i += 1;
                            Ave::Window(m as usize)
                        }
                        other => return Err(format!("fix ave/time ave '{other}' is not one of one, running, window")),
                    };
                }
                "start" => {
                    let s = integer(value, "start")?;
                    startstep = s.max(0) as u64;
                }
                "file" => path = Some(value.to_string()),
                "mode" => {
                    vector_mode = match value {
                        "scalar" => false,
                        "vector" => true,
                        other => return Err(format!("fix ave/time mode '{other}' is not one of scalar, vector")),
                    };
                }
                "title1" => title1 = Some(value.to_string()),
                "title2" => title2 = Some(value.to_string()),
                "title3" => title3 = Some(value.to_string()),
                other => return Err(format!("fix ave/time keyword '{other}' is not supported (ave, start, file, mode, title1, title2, title3)")),
            }
            i += 2;
        }
        let mut nrows = 0;
        if vector_mode {
            for v in &values {
                if v.starts_with("v_") {
                    return Err(format!("fix ave/time mode vector: '{v}' is a variable; mode vector takes c_ID and f_ID of global vectors"));
                }
                if v.contains('[') {
                    return Err(format!("fix ave/time mode vector: '{v}' is a column of a global array, which no compute or fix here has; give c_ID or f_ID"));
                }
                let n = length(v)?;
                if n == 0 {
                    return Err(format!("Fix ave/time {} {} does not calculate a vector", if v.starts_with("c_") { "compute" } else { "fix" }, &v[2..]));
                }
                if nrows != 0 && n != nrows {
                    return Err(format!("Fix ave/time columns are inconsistent lengths ({v} has {n} values, the first {nrows})"));
                }
                nrows = n;
            }
        }
        let file = match path {
            Some(path) => {
                let mut f = File::create(&path).map_err(|e| format!("Cannot open fix ave/time file {path}: {e}"))?;
                let mut head = format!(
                    "{}\n{}\n",
                    title1.unwrap_or_else(|| format!("# Time-averaged data for fix {id}")),
                    title2.unwrap_or_else(|| if vector_mode { "# TimeStep Number-of-rows".to_string() } else { format!("# TimeStep {}", values.join(" ")) })
                );
                if vector_mode {
                    head.push_str(&format!("{}\n", title3.unwrap_or_else(|| format!("# Row {}", values.join(" ")))));
                }
                f.write_all(head.as_bytes()).and_then(|_| f.flush()).map_err(|e| format!("fix ave/time: cannot write {path}: {e}"))?;
                Some((path, f))
            }
            None => None,
        };
        let nv = values.len() * nrows.max(1);
        let mut f = FixAveTime {
            id: id.to_string(),
            nrows,
            nevery,
            nrepeat,
            nfreq,
            values,
            ave,
            startstep,
            nvalid: 0,
            irepeat: 0,
            sum: vec![0.0; nv],
            total: vec![0.0; nv],
            norm: 0,
            window: Vec::new(),
            iwindow: 0,
            window_full: false,
            file,
        };
        f.nvalid = f.next_valid(step);
        Ok(f)
    }

    /// The next sampling step (FixAveTime::nextvalid).
    fn next_valid(&self, step: u64) -> u64 {
        let mut nvalid = (step / self.nfreq) * self.nfreq + self.nfreq;
        while nvalid < self.startstep {
            nvalid += self.nfreq;
        }
        if nvalid - self.nfreq == step && self.nrepeat == 1 {
            nvalid = step;
        } else {
            nvalid -= (self.nrepeat - 1) * self.nevery;
        }
        if nvalid < step {
            nvalid += self.nfreq;
        }
        nvalid
    }

    fn value(&self, k: usize) -> f64 {
        if self.norm > 0 {
            self.total[k] / self.norm as f64
        } else {
            0.0
        }
    }
}

impl Fix for FixAveTime {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "ave/time"
    }
    fn init(&mut self, ctx: &mut FixContext) -> Result<(), String> {
        if self.nvalid < ctx.step {
            self.irepeat = 0;
            self.nvalid = self.next_valid(ctx.step);
        }
        Ok(())
    }
    /// FixAveTime::reset_timestep.
    fn reset_timestep(&mut self, new: u64, _old: u64, _scene: &Scene) -> Result<(), String> {
        if new > self.nvalid {
            return Err(format!("Fix ave/time missed timestep (fix {}: its next sample is step {}, the new step {new})", self.id, self.nvalid));
        }
        Ok(())
    }
    fn deck_requests(&self, step: u64, _setup: bool) -> Vec<DeckRequest> {
        if step != self.nvalid {
            return Vec::new();
        }
        self.values.iter().map(|v| if self.nrows > 0 { DeckRequest::Vector(v.clone()) } else { DeckRequest::Value(v.clone()) }).collect()
    }
    fn deck_answers(&mut self, step: u64, answers: Vec<DeckAnswer>, _ctx: &mut FixContext) -> Result<(), String> {
        if self.irepeat == 0 {
            self.sum.iter_mut().for_each(|s| *s = 0.0);
        }
        let nvalues = self.values.len();
        for (j, a) in answers.into_iter().enumerate() {
            match a {
                DeckAnswer::Number(x) if self.nrows == 0 => self.sum[j] += x,
                DeckAnswer::Vector(column) if column.len() == self.nrows => {
                    for (i, x) in column.into_iter().enumerate() {
                        self.sum[i * nvalues + j] += x;
                    }
                }
                DeckAnswer::Vector(column) => {
                    return Err(format!("fix {}: {} now has {} values, not the {} rows it had (Fix ave/time columns are inconsistent lengths)", self.id, self.values[j], column.len(), self.nrows))
                }
                _ => return Err(format!("fix {}: internal error: a value is not a number", self.id)),
            }
        }
        self.irepeat += 1;
        if self.irepeat < self.nrepeat {
            self.nvalid += self.nevery;
            return Ok(());
        }
        self.irepeat = 0;
        self.nvalid = step + self.nfreq - (self.nrepeat - 1) * self.nevery;
        let repeat = self.nrepeat as f64;
        let mean: Vec<f64> = self.sum.iter().map(|s| s / repeat).collect();
        match self.ave {
            Ave::One => {
                self.total.clone_from(&mean);
                self.norm = 1;
            }
            Ave::Running => {
                for (t, m) in self.total.iter_mut().zip(&mean) {
                    *t += m;
                }
                self.norm += 1;
            }
            Ave::Window(nwindow) => {
                if self.window.len() < nwindow {
                    self.window.resize(nwindow, vec![0.0; mean.len()]);
                }
                for k in 0..mean.len() {
                    self.total[k] += mean[k];
                    if self.window_full {
                        self.total[k] -= self.window[self.iwindow][k];
                    }
                    self.window[self.iwindow][k] = mean[k];
                }
                self.iwindow += 1;
                if self.iwindow == nwindow {
                    self.iwindow = 0;
                    self.window_full = true;
                }
                self.norm = if self.window_full { nwindow } else { self.iwindow };
            }
        }
        if let Some((path, file)) = self.file.as_mut() {
            let norm = self.norm as f64;
            let g = |v: f64| eepa_deck::format_g(if self.norm > 0 { v / norm } else { 0.0 }, 6);
            let mut line = step.to_string();
            if self.nrows == 0 {
                for k in 0..self.total.len() {
                    line.push(' ');
                    line.push_str(&g(self.total[k]));
                }
            } else {
                line.push_str(&format!(" {}", self.nrows));
                for i in 0..self.nrows {
                    line.push_str(&format!("\n{}", i + 1));
                    for j in 0..nvalues {
                        line.push(' ');
                        line.push_str(&g(self.total[i * nvalues + j]));
                    }
                }
            }
            line.push('\n');
            file.write_all(line.as_bytes()).and_then(|_| file.flush()).map_err(|e| format!("fix ave/time: cannot write {path}: {e}"))?;
        }
        Ok(())
    }
    fn vector_len(&self, _scene: &Scene) -> usize {
        match (self.nrows, self.values.len()) {
            (0, 1) => 0,
            (0, n) => n,
            (rows, 1) => rows,
            _ => 0,
        }
    }
    fn array(&self, row: usize, column: usize, _scene: &Scene) -> Result<f64, String> {
        let nvalues = self.values.len();
        if self.nrows == 0 || nvalues == 1 {
            return Err(format!("fix {} has no global array (mode vector with several values has)", self.id));
        }
        if row == 0 || row > self.nrows || column == 0 || column > nvalues {
            return Err(format!("fix {} has a global array of {} rows and {nvalues} columns, [{row}][{column}] is out of range", self.id, self.nrows));
        }
        Ok(self.value((row - 1) * nvalues + column - 1))
    }
    fn scalar(&self, _scene: &Scene) -> Result<f64, String> {
        if self.nrows > 0 {
            return Err(format!("fix {} (mode vector) has no global scalar", self.id));
        }
        if self.values.len() != 1 {
            return Err(format!("fix {} averages {} values: it has a global vector (f_{}[i]), no scalar", self.id, self.values.len(), self.id));
        }
        Ok(self.value(0))
    }
    fn vector(&self, index: usize, _scene: &Scene) -> Result<f64, String> {
        if self.nrows > 0 {
            if self.values.len() > 1 {
                return Err(format!("fix {} (mode vector) averages {} vectors: it has a global array, f_{}[row][value]", self.id, self.values.len(), self.id));
            }
            if index == 0 || index > self.nrows {
                return Err(format!("fix {} has a global vector of {} values, index {index} is out of range", self.id, self.nrows));
            }
            // LIGGGHTS' FixAveTime::compute_vector returns this vector's running or window
            // total undivided (array_total[i][0]), unlike its file and its array.
            return Ok(if self.norm > 0 { self.total[index - 1] } else { 0.0 });
        }
        if self.values.len() == 1 {
            return Err(format!("fix {} averages one value: it has a global scalar (f_{}), no vector", self.id, self.id));
        }
        if index == 0 || index > self.values.len() {
            return Err(format!("fix {} has a global vector of {} values, index {index} is out of range", self.id, self.values.len()));
        }
        Ok(self.value(index - 1))
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}
