//! The seed paper's numbers (Tables 2 and 3, and the initial bulk density of section 4), read at
//! run time from `../shared/reference/` beside the project root, or from the copies committed in
//! `validation/` when that folder is not there.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context, Result};

use crate::curves::LEVELS_KPA;

/// The paper's DEM and experimental results at 20, 40, 60, 80 kPa.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperResults {
    /// DEM sigma_c, kPa (Table 2).
    pub dem_sigma_c_kpa: [f64; 4],
    /// Experimental sigma_c mean, kPa, and its coefficient of variation (Table 2).
    pub test_sigma_c_kpa: [f64; 4],
    pub test_sigma_c_cov: [f64; 4],
    /// DEM consolidated bulk density, kg/m^3 (Table 3).
    pub dem_density_kgm3: [f64; 4],
    /// Experimental bulk density mean, kg/m^3, and its coefficient of variation (Table 3).
    pub test_density_kgm3: [f64; 4],
    pub test_density_cov: [f64; 4],
    /// DEM initial bulk density, kg/m^3 (section 4; None if the parameters file lacks it).
    pub dem_initial_density_kgm3: Option<f64>,
    /// The files read.
    pub sources: Vec<PathBuf>,
}

fn parse_tables(text: &str) -> Result<Vec<(String, [f64; 4])>> {
    let mut rows = Vec::new();
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .comment(Some(b'#'))
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    for (i, record) in reader.records().enumerate() {
        let record = record.with_context(|| format!("record {}", i + 1))?;
        if record.len() != 3 + LEVELS_KPA.len() {
            bail!(
                "record {}: {} fields, expected table,quantity,unit and 4 levels",
                i + 1,
                record.len()
            );
        }
        let mut values = [0.0; 4];
        for (k, v) in values.iter_mut().enumerate() {
            let field = &record[3 + k];
            *v = field.parse().with_context(|| {
                format!(
                    "record {}: {} = {field:?} is not a number",
                    i + 1,
                    &record[1]
                )
            })?;
        }
        rows.push((record[1].to_owned(), values));
    }
    Ok(rows)
}

fn parse_initial_density(text: &str) -> Option<f64> {
    text.lines().filter(|l| !l.starts_with('#')).find_map(|l| {
        let mut f = l.split(',');
        (f.next()? == "initial_bulk_density_dem").then(|| f.next()?.trim().parse().ok())?
    })
}

impl PaperResults {
    pub fn parse(tables: &str, parameters: Option<&str>) -> Result<PaperResults> {
        let rows = parse_tables(tables)?;
        let get = |name: &str| -> Result<[f64; 4]> {
            rows.iter()
                .find(|(q, _)| q == name)
                .map(|(_, v)| *v)
                .ok_or_else(|| anyhow!("the paper's tables have no row {name}"))
        };
        Ok(PaperResults {
            dem_sigma_c_kpa: get("dem_unconfined_yield_strength")?,
            test_sigma_c_kpa: get("test_unconfined_yield_strength_mean")?,
            test_sigma_c_cov: get("test_unconfined_yield_strength_cov")?,
            dem_density_kgm3: get("dem_consolidated_bulk_density")?,
            test_density_kgm3: get("test_consolidated_bulk_density_mean")?,
            test_density_cov: get("test_consolidated_bulk_density_cov")?,
            dem_initial_density_kgm3: parameters.and_then(parse_initial_density),
            sources: Vec::new(),
        })
    }

    /// Reads `paper-tables.csv` and `paper-parameters.csv` from the first folder of `folders`
    /// that has the tables.
    pub fn load(folders: &[PathBuf]) -> Result<PaperResults> {
        for folder in folders {
            let tables = folder.join("paper-tables.csv");
            if !tables.is_file() {
                continue;
            }
            let text = std::fs::read_to_string(&tables)
                .with_context(|| format!("reading {}", tables.display()))?;
            let parameters_path = folder.join("paper-parameters.csv");
            let parameters = std::fs::read_to_string(&parameters_path).ok();
            let mut paper = PaperResults::parse(&text, parameters.as_deref())
                .with_context(|| format!("{}", tables.display()))?;
            paper.sources.push(tables);
            if parameters.is_some() {
                paper.sources.push(parameters_path);
            }
            return Ok(paper);
        }
        bail!(
            "no paper-tables.csv in {}",
            folders
                .iter()
                .map(|f| f.display().to_string())
                .collect::<Vec<_>>()
                .join(" or ")
        )
    }

    /// Where to look, in order: `<repo>/../shared/reference` (the steering folder beside the
    /// project, also there in CI), then the committed copy in `<repo>/validation`.
    pub fn search_folders(repo: &Path) -> Vec<PathBuf> {
        let mut folders = Vec::new();
        if let Some(parent) = repo.parent() {
            folders.push(parent.join("shared").join("reference"));
        }
        folders.push(repo.join("validation"));
        folders
    }

    pub fn level_index(level_kpa: u32) -> Option<usize> {
        LEVELS_KPA.iter().position(|&l| l == level_kpa)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_parse_with_comments() {
        let tables = "# comment\n# table,quantity,unit,c20kPa,c40kPa,c60kPa,c80kPa\n\
            table2,test_unconfined_yield_strength_mean,kPa,2.90,5.63,7.64,9.83\n\
            table2,test_unconfined_yield_strength_cov,-,0.093,0.051,0.035,0.096\n\
            table2,dem_unconfined_yield_strength,kPa,2.1,4.4,6.9,9.6\n\
            table3,test_consolidated_bulk_density_mean,kg/m3,2250.62,2322.54,2400.85,2422.27\n\
            table3,test_consolidated_bulk_density_cov,-,0.028,0.008,0.010,0.064\n\
            table3,dem_consolidated_bulk_density,kg/m3,2085.02,2237.25,2357.11,2447.89\n";
        let params =
            "parameter,value,unit,note\ninitial_bulk_density_dem,1880,kg/m3,test: 1830 at 3 kPa\n";
        let p = PaperResults::parse(tables, Some(params)).unwrap();
        assert_eq!(p.dem_sigma_c_kpa, [2.1, 4.4, 6.9, 9.6]);
        assert_eq!(p.test_density_kgm3[3], 2422.27);
        assert_eq!(p.dem_initial_density_kgm3, Some(1880.0));
        let e =
            PaperResults::parse("t,dem_unconfined_yield_strength,kPa,1,2,3\n", None).unwrap_err();
        assert!(e.to_string().contains("6 fields, expected"), "{e}");
    }

    #[test]
    fn falls_back_to_the_committed_copy_when_the_steering_folder_is_absent() {
        let root = tempfile::tempdir().unwrap();
        let repo = root.path().join("project");
        std::fs::create_dir_all(repo.join("validation")).unwrap();
        let committed = crate::compiled_repo().join("validation");
        for f in ["paper-tables.csv", "paper-parameters.csv"] {
            std::fs::copy(committed.join(f), repo.join("validation").join(f)).unwrap();
        }
        let folders = PaperResults::search_folders(&repo);
        assert_eq!(folders[0], root.path().join("shared/reference"));
        let p = PaperResults::load(&folders).unwrap();
        assert_eq!(p.sources[0], repo.join("validation/paper-tables.csv"));
        assert_eq!(p.dem_sigma_c_kpa, [2.1, 4.4, 6.9, 9.6]);
        assert_eq!(p.dem_initial_density_kgm3, Some(1880.0));
        std::fs::remove_file(repo.join("validation/paper-tables.csv")).unwrap();
        assert!(PaperResults::load(&folders)
            .unwrap_err()
            .to_string()
            .contains("no paper-tables.csv"));
    }

    #[test]
    fn committed_copy_holds_the_steering_folders_numbers() {
        let repo = crate::compiled_repo();
        let shared = repo.parent().unwrap().join("shared/reference");
        if !shared.join("paper-tables.csv").is_file() {
            return; // nothing to compare with here
        }
        let a = PaperResults::load(&[shared]).unwrap();
        let b = PaperResults::load(&[repo.join("validation")]).unwrap();
        assert_eq!(
            PaperResults {
                sources: vec![],
                ..a
            },
            PaperResults {
                sources: vec![],
                ..b
            }
        );
    }
}
