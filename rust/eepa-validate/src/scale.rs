//! The numbers of a `scale-<name>.in` deck that the analysis needs (mould radius, recording
//! interval, ...), read from the deck itself so that the harness never disagrees with it.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{anyhow, Context, Result};

/// `scale-ci.in` or `scale-paper.in`: the `variable NAME index VALUE` lines.
#[derive(Debug, Clone, PartialEq)]
pub struct Scale {
    pub name: String,
    pub variables: BTreeMap<String, String>,
}

impl Scale {
    pub fn parse(name: &str, text: &str) -> Scale {
        let mut variables = BTreeMap::new();
        for line in text.lines() {
            let code = line.split('#').next().unwrap_or("");
            if let ["variable", var, "index", value, ..] =
                code.split_whitespace().collect::<Vec<_>>().as_slice()
            {
                variables.insert((*var).to_owned(), (*value).to_owned());
            }
        }
        Scale {
            name: name.to_owned(),
            variables,
        }
    }

    pub fn read(decks: &Path, name: &str) -> Result<Scale> {
        let path = decks.join(format!("scale-{name}.in"));
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        Ok(Scale::parse(name, &text))
    }

    pub fn number(&self, var: &str) -> Result<f64> {
        let value = self
            .variables
            .get(var)
            .ok_or_else(|| anyhow!("scale-{}.in defines no variable {var}", self.name))?;
        value.parse().map_err(|e| {
            anyhow!(
                "scale-{}.in: {var} = {value:?} is not a number: {e}",
                self.name
            )
        })
    }

    /// Mould radius, m.
    pub fn mould_radius_m(&self) -> Result<f64> {
        self.number("rmould")
    }

    /// Mould cross-section pi R^2, m^2: the area the decks divide the platen force by.
    pub fn mould_area_m2(&self) -> Result<f64> {
        Ok(std::f64::consts::PI * self.mould_radius_m()?.powi(2))
    }

    /// Steps between two checks of the stopping criteria (the deck's `chunk`).
    pub fn chunk_steps(&self) -> Result<f64> {
        self.number("chunk")
    }

    /// Steps between two recorded curve points (the deck's `recevery`).
    pub fn record_steps(&self) -> Result<f64> {
        self.number("recevery")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_variables_ignore_comments() {
        let s = Scale::parse("ci", "# title\nvariable rmould      index 0.003     # mould radius, m\nvariable chunk index 500\n");
        assert_eq!(s.mould_radius_m().unwrap(), 0.003);
        assert_eq!(s.chunk_steps().unwrap(), 500.0);
        assert!(s
            .number("dt")
            .unwrap_err()
            .to_string()
            .contains("no variable dt"));
    }
}
