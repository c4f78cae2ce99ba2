//! `fix ID group print N "text" [file F | append F] [screen yes|no] [title "..."]`
//! (fix_print.cpp): at every step that is a multiple of N, the text is `$`-substituted anew and
//! written to the screen and log (unless `screen no`) and to the file, which is flushed after
//! each line, so an interrupted run leaves it complete up to its last line. The title (default
//! `# Fix print output for fix ID`, none for `title none`) is written verbatim when the file is
//! opened.

use std::any::Any;
use std::fs::File;
use std::io::Write;

use crate::step::fix::{DeckAnswer, DeckRequest, Fix, FixContext};
use crate::scene::parse::{expect_keyword_value, integer};

pub struct FixPrint {
    pub id: String,
    pub every: u64,
    /// The text, substituted each time it is printed.
    pub text: String,
    pub screen: bool,
    file: Option<(String, File)>,
}

impl FixPrint {
    /// Parse the arguments after `print`; opens (truncates or appends to) the file.
    pub fn parse(id: &str, args: &[String]) -> Result<FixPrint, String> {
        if args.len() < 2 {
            return Err("expected 'fix ID group print N \"text\" [file F] [screen yes|no] [title T]'".into());
        }
        let every = integer(&args[0], "fix print interval")?;
        if every <= 0 {
            return Err("fix print interval must be > 0".into());
        }
        let mut f = FixPrint { id: id.to_string(), every: every as u64, text: args[1].clone(), screen: true, file: None };
        let mut path = None;
        let mut title: Option<String> = None;
        let mut i = 2;
        while i < args.len() {
            let value = expect_keyword_value(args, i)?;
            match args[i].as_str() {
                "file" => path = Some((value.to_string(), false)),
                "append" => path = Some((value.to_string(), true)),
                "screen" => {
                    f.screen = match value {
                        "yes" => true,
                        "no" => false,
                        other => return Err(format!("fix print screen '{other}' is not one of yes, no")),
                    }
                }
                "title" => title = Some(value.to_string()),
                other => return Err(format!("fix print keyword '{other}' is not supported (file, append, screen, title)")),
            }
            i += 2;
        }
        if let Some((path, append)) = path {
            let mut file = std::fs::OpenOptions::new()
                .create(true)
                .write(true)
                .append(append)
                .truncate(!append)
                .open(&path)
                .map_err(|e| format!("Cannot open fix print file {path}: {e}"))?;
            let head = match title.as_deref() {
                Some("none") => None,
                Some(t) => Some(t.to_string()),
                None => Some(format!("# Fix print output for fix {id}")),
            };
            if let Some(head) = head {
                writeln!(file, "{head}").and_then(|_| file.flush()).map_err(|e| format!("fix print: cannot write {path}: {e}"))?;
            }
            f.file = Some((path, file));
        }
        Ok(f)
    }
}

impl Fix for FixPrint {
    fn id(&self) -> &str {
        &self.id
    }
    fn style(&self) -> &str {
        "print"
    }
    fn deck_requests(&self, step: u64, setup: bool) -> Vec<DeckRequest> {
        if setup || step % self.every != 0 {
            return Vec::new();
        }
        vec![DeckRequest::Substitute(self.text.clone())]
    }
    fn deck_answers(&mut self, _step: u64, answers: Vec<DeckAnswer>, ctx: &mut FixContext) -> Result<(), String> {
        let Some(DeckAnswer::Text(text)) = answers.into_iter().next() else {
            return Err(format!("fix {}: internal error: no text to print", self.id));
        };
        if self.screen {
            ctx.out.line(&text);
        }
        if let Some((path, file)) = self.file.as_mut() {
            writeln!(file, "{text}").and_then(|_| file.flush()).map_err(|e| format!("fix print: cannot write {path}: {e}"))?;
        }
        Ok(())
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}
