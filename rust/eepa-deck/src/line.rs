//! Turning deck text into commands: physical lines → logical lines (`&` continuation) →
//! comment-free text → words. Mirrors `Input::file`, `Input::parse` and `Input::nextword`
//! of LIGGGHTS 3.8, including their quote quirks (see [`strip_comment`]).

use crate::cformat::is_c_space;

/// One line as read from a file, with whether a newline ended it.
#[derive(Debug, Clone)]
struct PhysicalLine {
    text: String,
    ended_by_newline: bool,
}

/// A deck file held in memory, read one logical line at a time; `jump SELF` rewinds it.
#[derive(Debug, Clone)]
pub struct SourceText {
    lines: Vec<PhysicalLine>,
    next_line: usize,
}

impl SourceText {
    /// Splits `text` at `\n`; a `\r` before it is trailing whitespace and goes with it.
    pub fn new(text: &str) -> Self {
        let mut lines: Vec<PhysicalLine> = text
            .split_inclusive('\n')
            .map(|raw| match raw.strip_suffix('\n') {
                Some(body) => PhysicalLine {
                    text: body.to_string(),
                    ended_by_newline: true,
                },
                None => PhysicalLine {
                    text: raw.to_string(),
                    ended_by_newline: false,
                },
            })
            .collect();
        lines.retain(|line| line.ended_by_newline || !line.text.is_empty());
        SourceText {
            lines,
            next_line: 0,
        }
    }

    /// Starts reading from the first line again.
    pub fn rewind(&mut self) {
        self.next_line = 0;
    }

    /// The next logical line and the 1-based number of its first physical line, or `None` at
    /// end of file.
    ///
    /// As in LIGGGHTS, trailing whitespace is dropped, and a line whose last non-blank character
    /// is `&` continues on the next line: the `&` goes, the next line's text (with its leading
    /// blanks) is appended. This happens before comments are stripped, so a comment ending in `&`
    /// swallows the next line. A last line without a newline is taken verbatim.
    pub fn next_logical_line(&mut self) -> Option<(usize, String)> {
        let first_line = self.next_line + 1;
        let mut logical = String::new();
        let mut continued = false;
        loop {
            let Some(physical) = self.lines.get(self.next_line) else {
                if !continued {
                    return None;
                }
                // LIGGGHTS keeps its buffer when EOF follows a continuation, so the `&` stays.
                logical.push('&');
                return Some((first_line, logical));
            };
            self.next_line += 1;
            if !physical.ended_by_newline {
                logical.push_str(&physical.text);
                return Some((first_line, logical));
            }
            let trimmed = physical.text.trim_end_matches(is_c_space);
            match trimmed.strip_suffix('&') {
                Some(before_ampersand) => {
                    logical.push_str(before_ampersand);
                    continued = true;
                }
                None => {
                    logical.push_str(trimmed);
                    return Some((first_line, logical));
                }
            }
        }
    }
}

/// `line` without its `#` comment. A `#` inside quotes is kept.
///
/// LIGGGHTS 3.8 tracks one "current quote" and lets any quote character replace it, so inside
/// `"it's"` the apostrophe becomes the current quote and the closing `"` opens a new one. This
/// function reproduces that, so the same lines lose the same comments as in LIGGGHTS.
pub fn strip_comment(line: &str) -> &str {
    let mut quote: Option<char> = None;
    for (index, c) in line.char_indices() {
        if c == '#' && quote.is_none() {
            return &line[..index];
        }
        if Some(c) == quote {
            quote = None;
        } else if c == '"' || c == '\'' {
            quote = Some(c);
        }
    }
    line
}

/// Splits a comment-free, substituted line into words. A word that starts with `"` or `'` runs
/// to the next same quote, which must be followed by whitespace or the end of the line; the
/// quotes are removed. Quotes inside a word are ordinary characters. No triple quotes: LIGGGHTS
/// 3.8 reads `"""a"""` as an empty word followed by garbage and refuses it.
pub fn split_words(line: &str) -> Result<Vec<String>, String> {
    let mut words = Vec::new();
    let mut rest = line;
    loop {
        rest = rest.trim_start_matches(is_c_space);
        let Some(first) = rest.chars().next() else {
            return Ok(words);
        };
        if first == '"' || first == '\'' {
            let body = &rest[1..];
            let Some(close) = body.find(first) else {
                return Err("Unbalanced quotes in input line".into());
            };
            let after = &body[close + 1..];
            if after.chars().next().is_some_and(|c| !is_c_space(c)) {
                return Err("Input line quote not followed by whitespace".into());
            }
            words.push(body[..close].to_string());
            rest = after;
        } else {
            let end = rest.find(is_c_space).unwrap_or(rest.len());
            words.push(rest[..end].to_string());
            rest = &rest[end..];
        }
    }
}

/// The first whitespace-separated token, used to name a command whose line failed to parse.
pub fn first_token(line: &str) -> Option<&str> {
    line.split(is_c_space).find(|token| !token.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn logical_lines(text: &str) -> Vec<(usize, String)> {
        let mut source = SourceText::new(text);
        std::iter::from_fn(|| source.next_logical_line()).collect()
    }

    #[test]
    fn continuation_joins_lines_and_keeps_first_line_number() {
        let lines = logical_lines("a\nfix 1 all &\n   nve \nb\n");
        assert_eq!(
            lines,
            vec![
                (1, "a".into()),
                (2, "fix 1 all    nve".into()),
                (4, "b".into())
            ]
        );
    }

    #[test]
    fn continuation_over_several_lines_and_crlf() {
        let lines = logical_lines("x &\r\ny &\r\nz\r\n");
        assert_eq!(lines, vec![(1, "x y z".into())]);
    }

    #[test]
    fn comment_ending_in_ampersand_swallows_next_line() {
        let lines = logical_lines("# note &\nprint hi\nrun 1\n");
        assert_eq!(
            lines,
            vec![(1, "# note print hi".into()), (3, "run 1".into())]
        );
    }

    #[test]
    fn last_line_without_newline_is_verbatim() {
        assert_eq!(logical_lines("run 1 &"), vec![(1, "run 1 &".into())]);
        assert_eq!(logical_lines("run 1 &\n"), vec![(1, "run 1 &".into())]);
    }

    #[test]
    fn blank_lines_are_logical_lines() {
        assert_eq!(
            logical_lines("\n\nx\n"),
            vec![(1, "".into()), (2, "".into()), (3, "x".into())]
        );
    }

    #[test]
    fn comments_are_stripped_outside_quotes_only() {
        assert_eq!(strip_comment("run 10 # ten steps"), "run 10 ");
        assert_eq!(strip_comment("print \"a # b\" # c"), "print \"a # b\" ");
        assert_eq!(strip_comment("print 'a # b'"), "print 'a # b'");
        assert_eq!(strip_comment("# all comment"), "");
    }

    #[test]
    fn apostrophe_inside_double_quotes_follows_liggghts_quirk() {
        // The apostrophe takes over as the current quote, the closing `"` opens a new one and
        // the `#` is therefore "quoted": LIGGGHTS keeps it too.
        assert_eq!(strip_comment("print \"it's\" # c"), "print \"it's\" # c");
    }

    #[test]
    fn quoted_words_become_single_arguments() {
        assert_eq!(
            split_words("print \"hello  world\" 'x y' z").unwrap(),
            vec!["print", "hello  world", "x y", "z"]
        );
        assert_eq!(
            split_words("if \"${a} > 1\" then \"print 'yes'\"").unwrap()[3],
            "print 'yes'"
        );
        assert_eq!(split_words("a\"b\"c").unwrap(), vec!["a\"b\"c"]);
        assert_eq!(split_words("  \t ").unwrap(), Vec::<String>::new());
        assert_eq!(split_words("x \"\"").unwrap(), vec!["x", ""]);
    }

    #[test]
    fn bad_quotes_are_errors() {
        assert_eq!(
            split_words("print \"abc").unwrap_err(),
            "Unbalanced quotes in input line"
        );
        assert_eq!(
            split_words("print \"abc\"def").unwrap_err(),
            "Input line quote not followed by whitespace"
        );
        assert!(
            split_words("print \"\"\"abc\"\"\"").is_err(),
            "3.8 has no triple quotes"
        );
    }
}
