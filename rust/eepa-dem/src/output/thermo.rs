//! Thermo output (`thermo N`, `thermo_style custom ...`, `thermo_modify ...`), formatted as
//! LIGGGHTS 3.8 formats it: a header of right-aligned names, then one line per output step,
//! integers `%8d`, floats `%14.8g`, each followed by a space.

use eepa_deck::format_spec;

/// A thermo value: integer keywords print as integers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ThermoValue {
    Int(i64),
    Float(f64),
}

#[derive(Clone, Debug)]
pub struct Thermo {
    /// Print every N steps (0: first and last step of each run only).
    pub every: u64,
    /// The keywords of `thermo_style custom`.
    pub keywords: Vec<String>,
    /// `thermo_modify norm yes`: extensive values divided by the number of atoms.
    pub norm: bool,
    /// `thermo_modify lost ignore`.
    pub lost_ignore: bool,
    /// `thermo_modify format float|int FMT` and per-column `format N FMT`.
    pub format_float: Option<String>,
    pub format_int: Option<String>,
    pub format_column: Vec<(usize, String)>,
    /// A `thermo_modify` changed the settings since the last `thermo_style`.
    pub modified: bool,
}

impl Default for Thermo {
    fn default() -> Self {
        Thermo {
            every: 0,
            keywords: ["step", "atoms", "ke"].map(String::from).to_vec(),
            norm: false,
            lost_ignore: false,
            format_float: None,
            format_int: None,
            format_column: Vec::new(),
            modified: false,
        }
    }
}

/// LIGGGHTS 3.8's thermo keywords that eepa-dem gives (Thermo::parse_fields), besides c_,
/// f_ and v_ references.
pub const KEYWORDS: &[&str] = &[
    "step", "elapsed", "elaplong", "dt", "time", "cpu", "part", "atoms", "ke", "erotate", "vol", "density", "lx", "ly", "lz", "xlo",
    "xhi", "ylo", "yhi", "zlo", "zhi", "xy", "xz", "yz", "fmax", "fnorm",
];

/// LAMMPS keywords LIGGGHTS 3.8 refuses ("Invalid keyword in thermo_style custom command").
const NOT_IN_LIGGGHTS: &[&str] = &["pe", "press", "temp", "etotal", "evdwl", "ecoul", "epair", "ebond", "emol", "enthalpy", "pxx", "pyy", "pzz"];

fn known_keyword(k: &str) -> bool {
    KEYWORDS.contains(&k) || ["c_", "f_", "v_"].iter().any(|p| k.len() > 2 && k.starts_with(p))
}

/// Keywords that are integers.
pub fn is_int_keyword(k: &str) -> bool {
    matches!(k, "step" | "atoms" | "elapsed" | "elaplong" | "part")
}

impl Thermo {
    /// `thermo_style custom k1 k2 ...` or `one`. As in LIGGGHTS (Output::create_thermo makes
    /// a new Thermo), the `thermo_modify` settings go back to their defaults; `Ok(true)` when
    /// some had been set, which LIGGGHTS warns about. `thermo N` stays, and so does `lost
    /// ignore`: LIGGGHTS' new Thermo ignores lost atoms by default, where eepa-dem's stops.
    pub fn set_style(&mut self, args: &[String]) -> Result<bool, String> {
        let mut fresh = Thermo { every: self.every, lost_ignore: self.lost_ignore, ..Thermo::default() };
        fresh.set_keywords(args)?;
        let modified = self.modified;
        *self = fresh;
        Ok(modified)
    }

    fn set_keywords(&mut self, args: &[String]) -> Result<(), String> {
        match args.first().map(|s| s.as_str()) {
            Some("custom") if args.len() > 1 => {
                if let Some(k) = args[1..].iter().find(|k| !known_keyword(k)) {
                    return Err(if NOT_IN_LIGGGHTS.contains(&k.as_str()) {
                        format!("Invalid keyword in thermo_style custom command: '{k}' (LIGGGHTS 3.8 has no {}: its granular pair styles tally no energy or virial)", NOT_IN_LIGGGHTS.join(", "))
                    } else {
                        format!("Invalid keyword in thermo_style custom command: '{k}' (eepa-dem knows {}, c_ID, f_ID and v_NAME)", KEYWORDS.join(", "))
                    });
                }
                self.keywords = args[1..].to_vec();
                Ok(())
            }
            Some("custom") => Err("thermo_style custom needs at least one keyword".into()),
            Some("one") => {
                self.keywords = ["step", "atoms", "ke", "cpu"].map(String::from).to_vec();
                Ok(())
            }
            Some(other) => Err(format!("thermo_style '{other}' is not supported (custom, one)")),
            None => Err("thermo_style needs a style".into()),
        }
    }

    /// `thermo_modify key value ...`.
    pub fn modify(&mut self, args: &[String]) -> Result<(), String> {
        self.modified = true;
        let mut i = 0;
        while i < args.len() {
            let value = |k: usize| args.get(i + k).map(|s| s.as_str()).ok_or_else(|| format!("thermo_modify {} needs a value", args[i]));
            match args[i].as_str() {
                "lost" => {
                    self.lost_ignore = match value(1)? {
                        "ignore" => true,
                        "error" => false,
                        "warn" => return Err("thermo_modify lost warn is not supported (ignore, error)".into()),
                        other => return Err(format!("thermo_modify lost '{other}' is not one of ignore, error")),
                    };
                    i += 2;
                }
                "norm" => {
                    self.norm = crate::scene::parse::on_off(value(1)?, "thermo_modify norm")?;
                    i += 2;
                }
                "flush" => {
                    crate::scene::parse::on_off(value(1)?, "thermo_modify flush")?;
                    i += 2;
                }
                "format" => {
                    let what = value(1)?;
                    let fmt = value(2)?.to_string();
                    match what {
                        "float" => self.format_float = Some(fmt),
                        "int" => self.format_int = Some(fmt),
                        n => {
                            let col = crate::scene::parse::positive(n, "thermo_modify format column")?;
                            self.format_column.push((col, fmt));
                        }
                    }
                    i += 3;
                }
                other => return Err(format!("thermo_modify keyword '{other}' is not supported (lost, norm, flush, format)")),
            }
        }
        Ok(())
    }

    /// The header line.
    pub fn header(&self) -> String {
        let mut line = String::new();
        for k in &self.keywords {
            let name = column_name(k);
            if is_int_keyword(k) {
                line.push_str(&format!("{name:>8} "));
            } else {
                line.push_str(&format!("{name:>14} "));
            }
        }
        line
    }

    /// One output line from the values of the keywords, in order.
    pub fn line(&self, values: &[ThermoValue]) -> Result<String, String> {
        let mut line = String::new();
        for (col, v) in values.iter().enumerate() {
            let custom = self.format_column.iter().rev().find(|(c, _)| *c == col + 1).map(|(_, f)| f.as_str());
            let text = match v {
                ThermoValue::Int(n) => format_spec(custom.or(self.format_int.as_deref()).unwrap_or("%8d"), *n as f64)?,
                ThermoValue::Float(x) => format_spec(custom.or(self.format_float.as_deref()).unwrap_or("%14.8g"), *x)?,
            };
            line.push_str(&text);
            line.push(' ');
        }
        Ok(line)
    }
}

/// LIGGGHTS' column names: KinEng for ke, the ID for c_/f_/v_ references.
fn column_name(k: &str) -> String {
    match k {
        "step" => "Step".into(),
        "atoms" => "Atoms".into(),
        "ke" => "KinEng".into(),
        "time" => "Time".into(),
        "dt" => "Dt".into(),
        "cpu" => "CPU".into(),
        "vol" => "Volume".into(),
        "erotate" => "RotEng".into(),
        "lx" | "ly" | "lz" | "xlo" | "xhi" | "ylo" | "yhi" | "zlo" | "zhi" | "xy" | "xz" | "yz" | "elapsed" | "elaplong" | "density" | "fmax" | "fnorm" | "part" => {
            let mut c = k.chars();
            c.next().map(|f| f.to_ascii_uppercase().to_string() + c.as_str()).unwrap_or_default()
        }
        other => other.strip_prefix("c_").or_else(|| other.strip_prefix("f_")).or_else(|| other.strip_prefix("v_")).unwrap_or(other).to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_line_like_liggghts() {
        let mut t = Thermo::default();
        t.set_style(&["custom", "step", "atoms", "ke", "c_rke"].map(String::from)).unwrap();
        assert_eq!(t.header(), "    Step    Atoms         KinEng            rke ");
        let line = t
            .line(&[ThermoValue::Int(100), ThermoValue::Int(2), ThermoValue::Float(8.2970598e-11), ThermoValue::Float(1.5869866e-11)])
            .unwrap();
        assert_eq!(line, "     100        2  8.2970598e-11  1.5869866e-11 ");
    }
}
