//! LIGGGHTS-style command-line arguments (`lmp -in in.deck -var T 300 -echo screen`).

use std::path::PathBuf;

use crate::error::DeckError;
use crate::interpreter::{Echo, Interpreter};

/// Where the screen or log output goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum OutputTarget {
    /// Write to this file.
    File(PathBuf),
    /// `none`: discard.
    Disabled,
}

/// The parsed command line. Flags not given are `None`; the binary applies its defaults
/// (stdin, `log.liggghts`, the terminal).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CommandLine {
    /// `-in FILE` / `-i FILE`: the deck (LAMMPS reads stdin without it).
    pub input: Option<PathBuf>,
    /// `-var NAME V1 [V2 ...]` / `-v`, in order.
    pub variables: Vec<(String, Vec<String>)>,
    /// `-log FILE|none` / `-l`.
    pub log: Option<OutputTarget>,
    /// `-screen FILE|none` / `-sc`.
    pub screen: Option<OutputTarget>,
    /// `-echo none|screen|log|both` / `-e`.
    pub echo: Option<Echo>,
    /// `-nocite` / `-nc` (accepted for compatibility; nothing to cite).
    pub nocite: bool,
    /// `-help` / `-h`.
    pub help: bool,
}

impl CommandLine {
    /// Parses the arguments after the program name.
    ///
    /// As in LAMMPS, `-var` takes its name and first value unconditionally (so `-var x -1`
    /// works) and further values up to the next word starting with `-`.
    pub fn parse<I, S>(arguments: I) -> Result<CommandLine, DeckError>
    where
        I: IntoIterator<Item = S>,
        S: AsRef<str>,
    {
        let words: Vec<String> = arguments
            .into_iter()
            .map(|word| word.as_ref().to_string())
            .collect();
        let mut parsed = CommandLine::default();
        let mut index = 0;
        while index < words.len() {
            let flag = words[index].as_str();
            let value = |offset: usize| {
                words
                    .get(index + offset)
                    .cloned()
                    .ok_or_else(|| DeckError::CommandLine(format!("'{flag}' needs a value")))
            };
            match flag {
                "-in" | "-i" => {
                    parsed.input = Some(PathBuf::from(value(1)?));
                    index += 2;
                }
                "-var" | "-v" => {
                    let name = value(1)?;
                    let mut values = vec![value(2)?];
                    index += 3;
                    while let Some(extra) = words.get(index).filter(|word| !word.starts_with('-')) {
                        values.push(extra.clone());
                        index += 1;
                    }
                    parsed.variables.push((name, values));
                }
                "-log" | "-l" => {
                    parsed.log = Some(output_target(&value(1)?));
                    index += 2;
                }
                "-screen" | "-sc" => {
                    parsed.screen = Some(output_target(&value(1)?));
                    index += 2;
                }
                "-echo" | "-e" => {
                    let keyword = value(1)?;
                    let echo = Echo::from_keyword(&keyword).ok_or_else(|| {
                        DeckError::CommandLine(format!("-echo expects none, screen, log or both, got '{keyword}'"))
                    })?;
                    parsed.echo = Some(echo);
                    index += 2;
                }
                "-nocite" | "-nc" => {
                    parsed.nocite = true;
                    index += 1;
                }
                "-help" | "-h" => {
                    parsed.help = true;
                    index += 1;
                }
                _ if flag.starts_with('-') => {
                    return Err(DeckError::CommandLine(format!(
                        "unknown or unsupported flag '{flag}' (the mini-solver accepts -in, -var, -log, -screen, -echo, -nocite, -help)"
                    )))
                }
                _ => {
                    return Err(DeckError::CommandLine(format!(
                        "unexpected argument '{flag}' (the deck is given with -in FILE)"
                    )))
                }
            }
        }
        Ok(parsed)
    }

    /// Gives the interpreter the `-var` variables and the `-echo` setting.
    pub fn configure(&self, interpreter: &mut Interpreter) -> Result<(), DeckError> {
        for (name, values) in &self.variables {
            interpreter
                .variables_mut()
                .define_from_command_line(name, values)
                .map_err(|message| DeckError::CommandLine(format!("-var {name}: {message}")))?;
        }
        if let Some(echo) = self.echo {
            interpreter.set_echo(echo);
        }
        Ok(())
    }
}

fn output_target(word: &str) -> OutputTarget {
    if word == "none" {
        OutputTarget::Disabled
    } else {
        OutputTarget::File(PathBuf::from(word))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_and_short_flags() {
        let line = CommandLine::parse([
            "-in",
            "in.deck",
            "-v",
            "T",
            "300",
            "-var",
            "seeds",
            "1",
            "2",
            "3",
            "-log",
            "none",
            "-sc",
            "screen.txt",
            "-e",
            "both",
        ])
        .unwrap();
        assert_eq!(line.input, Some(PathBuf::from("in.deck")));
        assert_eq!(
            line.variables,
            vec![
                ("T".to_string(), vec!["300".to_string()]),
                (
                    "seeds".to_string(),
                    vec!["1".into(), "2".into(), "3".into()]
                ),
            ]
        );
        assert_eq!(line.log, Some(OutputTarget::Disabled));
        assert_eq!(line.screen, Some(OutputTarget::File("screen.txt".into())));
        assert_eq!(line.echo, Some(Echo::BOTH));
        let short = CommandLine::parse(["-i", "a", "-l", "log.txt"]).unwrap();
        assert_eq!(short.input, Some(PathBuf::from("a")));
        assert_eq!(short.log, Some(OutputTarget::File("log.txt".into())));
    }

    #[test]
    fn var_first_value_may_start_with_dash() {
        let line = CommandLine::parse(["-var", "x", "-1", "-in", "d"]).unwrap();
        assert_eq!(
            line.variables,
            vec![("x".to_string(), vec!["-1".to_string()])]
        );
        assert_eq!(line.input, Some(PathBuf::from("d")));
    }

    #[test]
    fn unknown_flags_and_missing_values_are_errors() {
        let error = CommandLine::parse(["-partition", "2x1"])
            .unwrap_err()
            .to_string();
        assert!(
            error.starts_with("ERROR: command line: unknown or unsupported flag '-partition'"),
            "{error}"
        );
        assert!(CommandLine::parse(["-in"])
            .unwrap_err()
            .to_string()
            .contains("'-in' needs a value"));
        assert!(CommandLine::parse(["-var", "x"]).is_err());
        assert!(CommandLine::parse(["-echo", "loud"]).is_err());
        assert!(CommandLine::parse(["in.deck"]).is_err());
    }

    #[test]
    fn configure_defines_index_variables_and_echo() {
        let line = CommandLine::parse(["-var", "T", "300", "-echo", "none"]).unwrap();
        let mut interpreter = Interpreter::new();
        line.configure(&mut interpreter).unwrap();
        assert_eq!(interpreter.echo(), Echo::NONE);
        assert_eq!(
            interpreter.variables().style("T"),
            Some(crate::variables::VariableStyle::Index)
        );
    }
}
