//! Reading what the decks write: `fix print` tables, the lines the decks print into their logs,
//! the `.platen` include files and the engines' banners.

use std::path::{Path, PathBuf};

/// A parse failure, naming the file and the line.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}:{line}: {message}")]
    Parse {
        path: PathBuf,
        line: usize,
        message: String,
    },
}

/// The text of a log (or any file an engine writes), or nothing when it cannot be read (a
/// stage that never started). Bytes that are not UTF-8 are replaced, not fatal: Debian's
/// LIGGGHTS 3.8 follows one `ERROR:` line in ten (seeded by the clock) with a "Tip of the
/// day" printed from freed memory, and the error line before it must still be found.
pub fn read_log(path: &Path) -> String {
    String::from_utf8_lossy(&std::fs::read(path).unwrap_or_default()).into_owned()
}

fn read_text(path: &Path) -> Result<String, RecordError> {
    std::fs::read_to_string(path).map_err(|source| RecordError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// A `fix print ... title "# a b c"` file: named columns of numbers, one record a line.
#[derive(Debug, Clone, PartialEq)]
pub struct PrintTable {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl PrintTable {
    /// Parses the text of a `fix print` file; the first line must be the `#` title naming the
    /// columns. Blank lines are skipped; a line with the wrong number of fields or a field that is
    /// not a number is an error. A half-written last line (a run still going or killed) is
    /// dropped rather than reported.
    pub fn parse(path: &Path, text: &str) -> Result<PrintTable, RecordError> {
        let err = |line: usize, message: String| RecordError::Parse {
            path: path.to_path_buf(),
            line,
            message,
        };
        let mut lines = text.lines().enumerate();
        let (_, title) = lines
            .next()
            .ok_or_else(|| err(1, "empty file (expected a '# column ...' title)".into()))?;
        let columns: Vec<String> = title
            .strip_prefix('#')
            .ok_or_else(|| {
                err(
                    1,
                    format!("expected a '# column ...' title, found {title:?}"),
                )
            })?
            .split_whitespace()
            .map(str::to_owned)
            .collect();
        if columns.is_empty() {
            return Err(err(1, "the title names no columns".into()));
        }
        let complete = text.ends_with('\n');
        let all: Vec<(usize, &str)> = lines.collect();
        let mut rows = Vec::with_capacity(all.len());
        for (k, &(index, line)) in all.iter().enumerate() {
            let line_no = index + 1;
            let trimmed = line.trim();
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            let is_last = k + 1 == all.len();
            let fields: Result<Vec<f64>, _> =
                trimmed.split_whitespace().map(str::parse::<f64>).collect();
            match fields {
                Ok(values) if values.len() == columns.len() => rows.push(values),
                _ if is_last && !complete => break,
                Ok(values) => {
                    return Err(err(
                        line_no,
                        format!(
                            "{} fields, the title names {} columns",
                            values.len(),
                            columns.len()
                        ),
                    ))
                }
                Err(e) => return Err(err(line_no, format!("not a number: {e}"))),
            }
        }
        Ok(PrintTable { columns, rows })
    }

    pub fn read(path: &Path) -> Result<PrintTable, RecordError> {
        PrintTable::parse(path, &read_text(path)?)
    }

    /// Checks that the columns are exactly `expected`, in order.
    fn expect_columns(&self, path: &Path, expected: &[&str]) -> Result<(), RecordError> {
        if self
            .columns
            .iter()
            .map(String::as_str)
            .eq(expected.iter().copied())
        {
            Ok(())
        } else {
            Err(RecordError::Parse {
                path: path.to_path_buf(),
                line: 1,
                message: format!("columns {:?}, expected {:?}", self.columns, expected),
            })
        }
    }
}

/// One line of `consolidation.txt` (in.consolidate).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsolidationRecord {
    pub time_s: f64,
    /// Platen height above the base = sample height, m.
    pub platen_z_m: f64,
    /// Force of the particles on the platen along +z, N (compression pushes it up: positive).
    pub platen_force_z_n: f64,
    /// Platen force / (pi R^2), Pa.
    pub stress_pa: f64,
    /// Particle mass / (pi R^2 h), kg/m^3.
    pub bulk_density_kgm3: f64,
}

/// One line of `unconfined_L.txt` (in.unconfined).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnconfinedRecord {
    pub time_s: f64,
    pub platen_z_m: f64,
    pub platen_force_z_n: f64,
    pub stress_pa: f64,
}

pub const CONSOLIDATION_COLUMNS: [&str; 5] = [
    "time_s",
    "platen_z_m",
    "platen_force_z_N",
    "stress_Pa",
    "bulk_density_kgm3",
];
pub const UNCONFINED_COLUMNS: [&str; 4] = ["time_s", "platen_z_m", "platen_force_z_N", "stress_Pa"];

pub fn read_consolidation(path: &Path) -> Result<Vec<ConsolidationRecord>, RecordError> {
    let table = PrintTable::read(path)?;
    table.expect_columns(path, &CONSOLIDATION_COLUMNS)?;
    Ok(table
        .rows
        .iter()
        .map(|r| ConsolidationRecord {
            time_s: r[0],
            platen_z_m: r[1],
            platen_force_z_n: r[2],
            stress_pa: r[3],
            bulk_density_kgm3: r[4],
        })
        .collect())
}

pub fn read_unconfined(path: &Path) -> Result<Vec<UnconfinedRecord>, RecordError> {
    let table = PrintTable::read(path)?;
    table.expect_columns(path, &UNCONFINED_COLUMNS)?;
    Ok(table
        .rows
        .iter()
        .map(|r| UnconfinedRecord {
            time_s: r[0],
            platen_z_m: r[1],
            platen_force_z_n: r[2],
            stress_pa: r[3],
        })
        .collect())
}

/// `consolidation: 40 kPa reached at t = T s, height H m, bulk density D kg/m3`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevelReached {
    pub level_kpa: u32,
    pub time_s: f64,
    pub height_m: f64,
    pub bulk_density_kgm3: f64,
}

/// `unconfined 40 kPa: peak stress S Pa (chunk mean) at strain E, stopped at strain F`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnconfinedPeak {
    pub level_kpa: u32,
    pub peak_stress_pa: f64,
    pub strain_at_peak: f64,
    pub stopped_at_strain: f64,
}

/// `fill: settled at t = ...` or `fill: settling stopped by the time cap at t = ...`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FillEnd {
    pub by_time_cap: bool,
    pub time_s: f64,
    pub kinetic_energy_j: f64,
}

/// The numbers of a printed line, in order (words that parse as f64).
fn numbers(line: &str) -> Vec<f64> {
    line.split(|c: char| c.is_whitespace() || c == ',')
        .filter_map(|w| w.parse::<f64>().ok())
        .collect()
}

/// The `consolidation: ...` lines of an in.consolidate log (the echoed `print` commands, which
/// start with `print`, are not matched).
pub fn parse_levels_reached(log: &str) -> Vec<LevelReached> {
    log.lines()
        .filter(|l| l.starts_with("consolidation: ") && l.contains("kPa reached"))
        .filter_map(|l| match numbers(l).as_slice() {
            [level, t, h, d, ..] => Some(LevelReached {
                level_kpa: *level as u32,
                time_s: *t,
                height_m: *h,
                bulk_density_kgm3: *d,
            }),
            _ => None,
        })
        .collect()
}

/// The `unconfined L kPa: peak stress ...` line of an in.unconfined log.
pub fn parse_unconfined_peak(log: &str) -> Option<UnconfinedPeak> {
    log.lines()
        .rev()
        .filter(|l| l.starts_with("unconfined ") && l.contains("peak stress"))
        .filter_map(|l| match numbers(l).as_slice() {
            [level, s, e, f, ..] => Some(UnconfinedPeak {
                level_kpa: *level as u32,
                peak_stress_pa: *s,
                strain_at_peak: *e,
                stopped_at_strain: *f,
            }),
            _ => None,
        })
        .next()
}

/// How the settling of in.fill ended.
pub fn parse_fill_end(log: &str) -> Option<FillEnd> {
    log.lines()
        .rev()
        .filter(|l| l.starts_with("fill: "))
        .filter_map(|l| {
            let by_time_cap = l.contains("time cap");
            match numbers(l).as_slice() {
                [t, ke, ..] => Some(FillEnd {
                    by_time_cap,
                    time_s: *t,
                    kinetic_energy_j: *ke,
                }),
                _ => None,
            }
        })
        .next()
}

/// `variable zplaten index H` from a `level_L.platen` include file.
pub fn parse_platen_file(path: &Path) -> Result<f64, RecordError> {
    let text = read_text(path)?;
    for (i, line) in text.lines().enumerate() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if let ["variable", "zplaten", "index", value] = words.as_slice() {
            return value.parse().map_err(|e| RecordError::Parse {
                path: path.to_path_buf(),
                line: i + 1,
                message: format!("platen height {value:?}: {e}"),
            });
        }
    }
    Err(RecordError::Parse {
        path: path.to_path_buf(),
        line: 1,
        message: "no 'variable zplaten index H' line".into(),
    })
}

/// The engine banners found in a log: LIGGGHTS' `LIGGGHTS (Version ...)` first line, and any
/// line naming eepa with a version number (the shim's or the mini-solver's banner). Deck lines
/// echoed into the log (commands such as `pair_style gran model eepa`) have no version number
/// and are not taken.
pub fn engine_banners(log: &str) -> Vec<String> {
    let mut banners = Vec::new();
    for line in log.lines().take(400) {
        let line = line.trim();
        if let Some(rest) = line.strip_prefix("LIGGGHTS (Version ") {
            banners.push(format!("LIGGGHTS {}", rest.trim_end_matches(')')));
        } else if line.to_ascii_lowercase().contains("eepa")
            && has_version_number(line)
            && !line.starts_with('#')
        {
            let first = line.split_whitespace().next().unwrap_or("");
            let is_command = ["fix", "pair_style", "variable", "include", "print"].contains(&first);
            if !is_command && !banners.iter().any(|b| b == line) {
                banners.push(line.to_owned());
            }
        }
    }
    banners
}

/// Whether `text` contains a dotted version number of three parts such as `0.1.0` (two-part
/// numbers would match every decimal such as `0.2857`).
fn has_version_number(text: &str) -> bool {
    text.split(|c: char| c.is_whitespace() || "(),;:=".contains(c))
        .any(|token| {
            let token = token.trim_start_matches('v');
            let parts: Vec<&str> = token.split('.').collect();
            parts.len() >= 3
                && parts
                    .iter()
                    .all(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()))
        })
}

/// (step, atoms) of every thermo line of a LIGGGHTS-style log (`Step Atoms ...` headers, then
/// rows of numbers).
pub fn thermo_atoms(log: &str) -> Vec<(f64, f64)> {
    let mut rows = Vec::new();
    let mut columns: Option<(usize, usize, usize)> = None;
    for line in log.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.first() == Some(&"Step") {
            columns = words
                .iter()
                .position(|w| *w == "Atoms")
                .map(|c| (0, c, words.len()));
            continue;
        }
        let Some((step, atoms, n)) = columns else { continue };
        let values: Option<Vec<f64>> = words.iter().map(|w| w.parse::<f64>().ok()).collect();
        match values {
            Some(v) if v.len() == n => rows.push((v[step], v[atoms])),
            // Any other line ends the thermo block.
            _ => columns = None,
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_log_with_bytes_that_are_not_utf8_keeps_its_error_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("log.fill");
        let mut bytes = b"run 5000\nERROR: Lost atoms (verlet.cpp:42)\n ".to_vec();
        bytes.extend_from_slice(&[0xa8, 0x2f, 0x17, 0x5d, 0x05, 0xff]);
        bytes.extend_from_slice(b" (verlet.cpp:42)\n");
        std::fs::write(&path, bytes).unwrap();
        let text = read_log(&path);
        assert_eq!(crate::study::first_error_line(&text).as_deref(), Some("ERROR: Lost atoms (verlet.cpp:42)"));
        assert_eq!(read_log(&dir.path().join("absent")), "");
    }

    #[test]
    fn print_table_drops_a_half_written_last_line() {
        let t = PrintTable::parse(Path::new("x"), "# a b\n1 2\n3 4\n5").unwrap();
        assert_eq!(t.rows, vec![vec![1.0, 2.0], vec![3.0, 4.0]]);
    }

    #[test]
    fn print_table_reports_file_and_line() {
        let e = PrintTable::parse(Path::new("f.txt"), "# a b\n1 2\n3 x\n5 6\n").unwrap_err();
        assert!(e.to_string().starts_with("f.txt:3: not a number"), "{e}");
        let e = PrintTable::parse(Path::new("f.txt"), "1 2\n").unwrap_err();
        assert!(
            e.to_string()
                .contains("f.txt:1: expected a '# column ...' title"),
            "{e}"
        );
    }

    #[test]
    fn log_lines_are_parsed_and_echoed_commands_ignored() {
        let log = "print \"consolidation: ${level} kPa reached at t = ${tsim} s\"\n\
                   consolidation: 20 kPa reached at t = 0.126004 s, height 0.0145984456145875 m, bulk density 2207.23651496324 kg/m3\n";
        let levels = parse_levels_reached(log);
        assert_eq!(levels.len(), 1);
        assert_eq!(levels[0].level_kpa, 20);
        assert_eq!(levels[0].bulk_density_kgm3, 2207.23651496324);
        let log = "unconfined 40 kPa: unloaded at t = 0.17801 s, height 0.0137584056145925 m\n\
                   unconfined 40 kPa: peak stress 3919.27847848522 Pa (chunk mean) at strain 0.0290745898328063, stopped at strain 0.0516062703692025\n";
        let peak = parse_unconfined_peak(log).unwrap();
        assert_eq!(
            (peak.level_kpa, peak.peak_stress_pa),
            (40, 3919.27847848522)
        );
        assert_eq!(peak.stopped_at_strain, 0.0516062703692025);
        let fill = parse_fill_end(
            "fill: settling stopped by the time cap at t = 0.4 s, kinetic energy 1.2e-08 J\n",
        )
        .unwrap();
        assert!(fill.by_time_cap);
        assert_eq!(fill.kinetic_energy_j, 1.2e-8);
    }

    #[test]
    fn banners_take_liggghts_and_eepa_versions_not_deck_lines() {
        let log = "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd, git commit unknown)\n\
                   eepa 0.1.0 (law eepa-law 0.1.0)\n\
                   pair_style gran model eepa tangential history rolling_friction edem\n\
                   fix m7 all property/global eepaUnloadingStiffness peratomtypepair 3 2.5e4\n";
        let b = engine_banners(log);
        assert_eq!(
            b,
            vec![
                "LIGGGHTS LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd, git commit unknown".to_string(),
                "eepa 0.1.0 (law eepa-law 0.1.0)".to_string()
            ]
        );
    }
}
