//! Where a command came from and the one error type the interpreter returns.

use std::fmt;
use thiserror::Error;

/// Where a command came from: the deck file as it was named, and the line it starts on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file name as the deck or command line spelled it (not canonicalised).
    pub file: String,
    /// 1-based number of the first physical line of the command (continued lines count from
    /// where the command begins).
    pub line: usize,
}

impl Location {
    /// A location in `file` at 1-based `line`.
    pub fn new(file: impl Into<String>, line: usize) -> Self {
        Location {
            file: file.into(),
            line,
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.file, self.line)
    }
}

/// Everything that can stop a deck. Each variant displays as one line starting with `ERROR: `.
///
/// Format: `ERROR: <file>:<line>: <command>: <message>`, or `ERROR: <file>:<line>: <message>`
/// when the line has no readable command name.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum DeckError {
    /// A command failed: its syntax was wrong, or the host or an expression rejected it.
    #[error("ERROR: {location}: {command}: {message}")]
    Command {
        /// Where the failing command starts.
        location: Location,
        /// The command's name (first word), e.g. `fix`, `variable`, `if`.
        command: String,
        /// What went wrong, one line.
        message: String,
    },
    /// A line that could not be split into words, so it has no command name (e.g. `"abc`).
    #[error("ERROR: {location}: {message}")]
    Line {
        /// Where the line starts.
        location: Location,
        /// What went wrong, one line.
        message: String,
    },
    /// The top-level deck could not be read.
    #[error("ERROR: cannot open input script {path}: {reason}")]
    Open {
        /// The path as given.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The LIGGGHTS-style command line was malformed.
    #[error("ERROR: command line: {0}")]
    CommandLine(String),
}

impl DeckError {
    /// A failed command at `location`.
    pub fn command(location: &Location, command: &str, message: impl Into<String>) -> Self {
        DeckError::Command {
            location: location.clone(),
            command: command.to_string(),
            message: one_line(message.into()),
        }
    }

    /// A line that failed before its command name could be read.
    pub fn line(location: &Location, message: impl Into<String>) -> Self {
        DeckError::Line {
            location: location.clone(),
            message: one_line(message.into()),
        }
    }

    /// The location of the failing command, if the error has one.
    pub fn location(&self) -> Option<&Location> {
        match self {
            DeckError::Command { location, .. } | DeckError::Line { location, .. } => {
                Some(location)
            }
            DeckError::Open { .. } | DeckError::CommandLine(_) => None,
        }
    }
}

/// Host messages may contain newlines; the error format promises one line.
fn one_line(message: String) -> String {
    if message.contains(['\n', '\r']) {
        message
            .split(['\n', '\r'])
            .filter(|part| !part.is_empty())
            .collect::<Vec<_>>()
            .join(" ")
    } else {
        message
    }
}
