//! The interpreter: reads deck files line by line, runs the control-flow commands itself
//! (`variable`, `next`, `label`, `jump`, `if`, `include`, `print`, `echo`, `log`, `quit`) and
//! passes every other command to the [`Host`]. Mirrors `Input::file`, `Input::one` and the
//! control commands of LIGGGHTS 3.8's input.cpp.

use std::fs;
use std::io::Write;
use std::path::Path;

use crate::boolean::evaluate_boolean;
use crate::context::EvalContext;
use crate::error::{DeckError, Location};
use crate::line::{first_token, split_words, strip_comment, SourceText};
use crate::substitute::{substitute, substitute_reporting};
use crate::variables::Variables;

/// Deepest `include` nesting; a file that includes itself stops here instead of looping.
const MAX_INCLUDE_DEPTH: usize = 64;
/// Deepest nesting of `if` commands run by `if` commands (a string variable can make an `if`
/// run itself).
const MAX_IF_DEPTH: usize = 32;

/// One command of the deck, after substitution and splitting into words.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Command {
    /// The first word, e.g. `fix`.
    pub name: String,
    /// The remaining words, quotes removed.
    pub args: Vec<String>,
    /// Where the command starts; commands run by `if` carry the `if` command's location.
    pub location: Location,
    /// The command's text before comment stripping and substitution (continuations joined).
    pub text: String,
}

/// Where echoed input lines go (the `echo` command and `-echo` flag).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Echo {
    /// Echo to the screen.
    pub screen: bool,
    /// Echo to the log file.
    pub log: bool,
}

impl Echo {
    /// `echo none`.
    pub const NONE: Echo = Echo {
        screen: false,
        log: false,
    };
    /// `echo screen`.
    pub const SCREEN: Echo = Echo {
        screen: true,
        log: false,
    };
    /// `echo log`, LIGGGHTS's default.
    pub const LOG: Echo = Echo {
        screen: false,
        log: true,
    };
    /// `echo both`.
    pub const BOTH: Echo = Echo {
        screen: true,
        log: true,
    };

    /// The setting named `none`, `screen`, `log` or `both`.
    pub fn from_keyword(keyword: &str) -> Option<Echo> {
        match keyword {
            "none" => Some(Echo::NONE),
            "screen" => Some(Echo::SCREEN),
            "log" => Some(Echo::LOG),
            "both" => Some(Echo::BOTH),
            _ => None,
        }
    }

    fn is_on(self) -> bool {
        self.screen || self.log
    }
}

/// How a run of the interpreter ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Finish {
    /// The input ran out.
    EndOfInput,
    /// A `quit` command stopped it.
    Quit,
}

/// The engine the deck drives. Everything that is not control flow reaches [`Host::command`].
pub trait Host {
    /// Runs one engine command (`units`, `region`, `fix`, `run`, `clear`, `shell`, ...).
    /// `clear` arrives here too; the variables survive it, as in LAMMPS. Return
    /// `Err(message)` with a one-line reason to stop the deck; the interpreter adds file, line
    /// and command name. `variables` may be read (e.g. `v_name` arguments) or changed.
    fn command(&mut self, command: &Command, variables: &mut Variables) -> Result<(), String>;

    /// Output of the `print` command for the screen and the log file. `text` ends with `\n`
    /// unless the deck said `newline no`.
    fn print(&mut self, text: &str);

    /// An input line (or a partly substituted one) to echo, with where `echo` says it goes.
    /// Called only when echo is on for screen or log.
    fn echo(&mut self, line: &str, to: Echo) {
        let _ = (line, to);
    }

    /// `log FILE [append]` (`file` is `None` for `log none`): switch the log file.
    fn log(&mut self, file: Option<&str>, append: bool) -> Result<(), String> {
        let _ = (file, append);
        Err("the log command is not supported by this host".into())
    }

    /// What formulas see of the engine right now (thermo keywords, computes, fixes, groups).
    /// Before a simulation box exists this can be [`crate::NoEngine`].
    fn eval_context(&self) -> &dyn EvalContext;
}

/// What the caller of a command must do next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Flow {
    Continue,
    Quit,
}

/// An open deck file.
#[derive(Debug, Clone)]
struct Frame {
    name: String,
    source: SourceText,
}

/// A label being searched for after `jump`, and the jump that asked for it.
#[derive(Debug, Clone)]
struct LabelSearch {
    label: String,
    jump: Location,
}

/// Runs decks against a [`Host`]. State (variables, echo, a pending `next`) persists between
/// runs, as in one LIGGGHTS session.
#[derive(Debug, Clone)]
pub struct Interpreter {
    variables: Variables,
    echo: Echo,
    files: Vec<Frame>,
    label_search: Option<LabelSearch>,
    /// Set when `next` exhausted a variable: the next `jump` is skipped, which ends the loop.
    skip_next_jump: bool,
    if_depth: usize,
    commands_executed: u64,
    command_limit: Option<u64>,
}

impl Default for Interpreter {
    fn default() -> Self {
        Self::new()
    }
}

impl Interpreter {
    /// A fresh interpreter: no variables, echo to the log only (LIGGGHTS's default), no
    /// command limit.
    pub fn new() -> Self {
        Interpreter {
            variables: Variables::new(),
            echo: Echo::LOG,
            files: Vec::new(),
            label_search: None,
            skip_next_jump: false,
            if_depth: 0,
            commands_executed: 0,
            command_limit: None,
        }
    }

    /// The variables (read-only).
    pub fn variables(&self) -> &Variables {
        &self.variables
    }

    /// The variables, e.g. to add `-var` values before running.
    pub fn variables_mut(&mut self) -> &mut Variables {
        &mut self.variables
    }

    /// The current echo setting.
    pub fn echo(&self) -> Echo {
        self.echo
    }

    /// Sets where input lines are echoed (the `-echo` flag).
    pub fn set_echo(&mut self, echo: Echo) {
        self.echo = echo;
    }

    /// Stops the deck with an error once more than `limit` commands have run (`None`, the
    /// default, means no limit). A safety valve for unattended runs of decks that may loop.
    pub fn set_command_limit(&mut self, limit: Option<u64>) {
        self.command_limit = limit;
    }

    /// How many commands have been executed so far (blank lines, comments and commands skipped
    /// while searching for a label do not count).
    pub fn commands_executed(&self) -> u64 {
        self.commands_executed
    }

    /// Runs the deck at `path` (relative paths are taken from the current directory, as LAMMPS
    /// does) to its end or to `quit`.
    pub fn run_file(
        &mut self,
        path: impl AsRef<Path>,
        host: &mut dyn Host,
    ) -> Result<Finish, DeckError> {
        let path = path.as_ref();
        let text = read_deck(path).map_err(|reason| DeckError::Open {
            path: path.display().to_string(),
            reason,
        })?;
        self.run_str(&path.display().to_string(), &text, host)
    }

    /// Runs deck text held in memory; `name` stands for its file in messages. `jump SELF`
    /// rewinds this text.
    pub fn run_str(
        &mut self,
        name: &str,
        text: &str,
        host: &mut dyn Host,
    ) -> Result<Finish, DeckError> {
        self.files.push(Frame {
            name: name.to_string(),
            source: SourceText::new(text),
        });
        self.run_files(host)
    }

    /// Runs one command line, as LAMMPS's `Input::one` (and any file it `include`s).
    pub fn execute(
        &mut self,
        line: &str,
        location: Location,
        host: &mut dyn Host,
    ) -> Result<Finish, DeckError> {
        let result = self.execute_line(line, &location, host);
        match result {
            Ok(Flow::Quit) => {
                self.reset_after_stop();
                Ok(Finish::Quit)
            }
            Ok(Flow::Continue) => self.run_files(host),
            Err(error) => {
                self.reset_after_stop();
                Err(error)
            }
        }
    }

    /// Reads and runs lines from the innermost open file until all files are done.
    fn run_files(&mut self, host: &mut dyn Host) -> Result<Finish, DeckError> {
        let result = self.read_loop(host);
        self.reset_after_stop();
        result
    }

    fn read_loop(&mut self, host: &mut dyn Host) -> Result<Finish, DeckError> {
        while let Some(frame) = self.files.last_mut() {
            let Some((line_number, text)) = frame.source.next_logical_line() else {
                if let Some(search) = &self.label_search {
                    return Err(DeckError::command(
                        &search.jump,
                        "jump",
                        format!("Label wasn't found in input script: '{}'", search.label),
                    ));
                }
                self.files.pop();
                continue;
            };
            let location = Location::new(frame.name.clone(), line_number);
            if self.execute_line(&text, &location, host)? == Flow::Quit {
                return Ok(Finish::Quit);
            }
        }
        Ok(Finish::EndOfInput)
    }

    /// After an error or `quit` nothing of the interrupted files may linger into the next run.
    fn reset_after_stop(&mut self) {
        self.files.clear();
        self.label_search = None;
        self.if_depth = 0;
    }

    /// Echo, strip the comment, substitute, split and run one logical line.
    fn execute_line(
        &mut self,
        text: &str,
        location: &Location,
        host: &mut dyn Host,
    ) -> Result<Flow, DeckError> {
        let searching = self.label_search.is_some();
        if !searching && self.echo.is_on() {
            host.echo(text, self.echo);
        }
        let stripped = strip_comment(text);
        let name_guess = first_token(stripped).filter(|token| !token.starts_with(['"', '\'']));
        let line_error = |message: String| match name_guess {
            Some(name) => DeckError::command(location, name, message),
            None => DeckError::line(location, message),
        };
        // Variables may be undefined before the label is reached, so no substitution while
        // searching for it.
        let line = if searching {
            stripped.to_string()
        } else {
            let mut partial_lines = Vec::new();
            let substituted = substitute_reporting(
                stripped,
                &self.variables,
                host.eval_context(),
                &mut |partial| partial_lines.push(partial.to_string()),
            )
            .map_err(line_error)?;
            if self.echo.is_on() {
                for partial in &partial_lines {
                    host.echo(partial, self.echo);
                }
            }
            substituted
        };
        let mut words = split_words(&line).map_err(line_error)?.into_iter();
        let Some(name) = words.next() else {
            return Ok(Flow::Continue);
        };
        if searching && name != "label" {
            return Ok(Flow::Continue);
        }
        self.count_command(location, &name)?;
        let command = Command {
            name,
            args: words.collect(),
            location: location.clone(),
            text: text.to_string(),
        };
        self.dispatch(&command, host)
    }

    fn count_command(&mut self, location: &Location, name: &str) -> Result<(), DeckError> {
        self.commands_executed += 1;
        match self.command_limit {
            Some(limit) if self.commands_executed > limit => Err(DeckError::command(
                location,
                name,
                format!("command limit of {limit} reached (Interpreter::set_command_limit)"),
            )),
            _ => Ok(()),
        }
    }

    fn dispatch(&mut self, command: &Command, host: &mut dyn Host) -> Result<Flow, DeckError> {
        let error = |message: String| DeckError::command(&command.location, &command.name, message);
        let args = command.args.as_slice();
        match command.name.as_str() {
            "if" => return self.if_command(command, host),
            "quit" => {
                if !args.is_empty() {
                    return Err(error("Illegal quit command: takes no arguments".into()));
                }
                return Ok(Flow::Quit);
            }
            "variable" => self.variables.define(args),
            "next" => self.variables.next(args).map(|exhausted| {
                if exhausted {
                    self.skip_next_jump = true;
                }
            }),
            "jump" => self.jump(command),
            "label" => self.label(args),
            "include" => self.include(args),
            "echo" => self.echo_command(args),
            "print" => self.print(args, host),
            "log" => log_command(args, host),
            _ => host.command(command, &mut self.variables),
        }
        .map_err(error)?;
        Ok(Flow::Continue)
    }

    fn echo_command(&mut self, args: &[String]) -> Result<(), String> {
        match args {
            [keyword] => match Echo::from_keyword(keyword) {
                Some(echo) => {
                    self.echo = echo;
                    Ok(())
                }
                None => Err(format!(
                    "Illegal echo command: expected none, screen, log or both, got '{keyword}'"
                )),
            },
            _ => Err("Illegal echo command: expected one of none, screen, log, both".into()),
        }
    }

    fn label(&mut self, args: &[String]) -> Result<(), String> {
        let [label] = args else {
            return Err("Illegal label command: expected one label name".into());
        };
        if self
            .label_search
            .as_ref()
            .is_some_and(|search| &search.label == label)
        {
            self.label_search = None;
        }
        Ok(())
    }

    /// `jump SELF|FILE [label]`. A pending `next` exhaustion swallows this jump instead.
    fn jump(&mut self, command: &Command) -> Result<(), String> {
        let args = command.args.as_slice();
        if args.is_empty() || args.len() > 2 {
            return Err(
                "Illegal jump command: expected SELF or a file, then an optional label".into(),
            );
        }
        if self.skip_next_jump {
            self.skip_next_jump = false;
            return Ok(());
        }
        if args[0] == "SELF" {
            let Some(frame) = self.files.last_mut() else {
                return Err("jump SELF is only allowed inside an input file".into());
            };
            frame.source.rewind();
        } else {
            let text = read_deck(Path::new(&args[0]))
                .map_err(|reason| format!("Cannot open input script {}: {reason}", args[0]))?;
            let frame = Frame {
                name: args[0].clone(),
                source: SourceText::new(&text),
            };
            // The jumped-to file takes the place of the current one, as in LIGGGHTS.
            match self.files.last_mut() {
                Some(current) => *current = frame,
                None => self.files.push(frame),
            }
        }
        if let Some(label) = args.get(1) {
            self.label_search = Some(LabelSearch {
                label: label.clone(),
                jump: command.location.clone(),
            });
        }
        Ok(())
    }

    fn include(&mut self, args: &[String]) -> Result<(), String> {
        let [path] = args else {
            return Err("Illegal include command: expected one file name".into());
        };
        if self.if_depth > 0 {
            return Err("Cannot use include command within an if command".into());
        }
        if self.files.len() >= MAX_INCLUDE_DEPTH {
            return Err(format!("include files nested deeper than {MAX_INCLUDE_DEPTH} (does a file include itself?)"));
        }
        let text = read_deck(Path::new(path))
            .map_err(|reason| format!("Cannot open input script {path}: {reason}"))?;
        self.files.push(Frame {
            name: path.clone(),
            source: SourceText::new(&text),
        });
        Ok(())
    }

    /// `print "text" [file F] [append F] [screen yes|no] [newline yes|no]`; the text is
    /// substituted now.
    fn print(&mut self, args: &[String], host: &mut dyn Host) -> Result<(), String> {
        let Some((message, options)) = args.split_first() else {
            return Err("Illegal print command: expected the text to print".into());
        };
        let text = substitute(message, &self.variables, host.eval_context())?;
        let options = PrintOptions::parse(options)?;
        let line = if options.newline {
            format!("{text}\n")
        } else {
            text
        };
        if let Some((path, append)) = &options.file {
            write_print_file(path, *append, &line)?;
        }
        if options.screen {
            host.print(&line);
        }
        Ok(())
    }

    /// `if "cond" then "cmd" ... [elif "cond" "cmd" ...] ... [else "cmd" ...]`, with
    /// LIGGGHTS 3.8's argument rules, including its refusal of an `elif` chain whose
    /// conditions are all false when no `else` follows.
    fn if_command(&mut self, command: &Command, host: &mut dyn Host) -> Result<Flow, DeckError> {
        let error = |message: String| DeckError::command(&command.location, "if", message);
        let args = command.args.as_slice();
        if args.len() < 3 {
            return Err(error(
                "Illegal if command: expected \"condition\" then \"command\" ...".into(),
            ));
        }
        let mut condition_holds = self.if_condition(&args[0], host, true).map_err(error)?;
        if args[1] != "then" {
            return Err(error(format!(
                "Illegal if command: expected 'then', got '{}'",
                args[1]
            )));
        }
        let mut first = 2;
        let mut end = branch_end(args, first);
        loop {
            if condition_holds {
                let commands = &args[first..end];
                if commands.is_empty() || commands.iter().any(String::is_empty) {
                    return Err(error(
                        "Illegal if command: a branch has no command or an empty one".into(),
                    ));
                }
                return self.run_branch(commands, &command.location, host);
            }
            if end == args.len() && first == 2 {
                return Ok(Flow::Continue);
            }
            if end == args.len() {
                return Err(error(
                    "Illegal if command: all elif conditions are false and no else follows \
                     (LIGGGHTS 3.8 refuses this too)"
                        .into(),
                ));
            }
            if end + 2 > args.len() {
                return Err(error("Illegal if command: 'elif' or 'else' without the condition or command after it".into()));
            }
            if args[end] == "elif" {
                condition_holds = self
                    .if_condition(&args[end + 1], host, false)
                    .map_err(error)?;
                first = end + 2;
            } else {
                condition_holds = true;
                first = end + 1;
            }
            end = branch_end(args, first);
        }
    }

    /// Substitutes and evaluates one `if`/`elif` condition. Only the `if` condition may use
    /// LIGGGHTS's `property_NAME` test, as in 3.8.
    fn if_condition(
        &self,
        condition: &str,
        host: &dyn Host,
        allow_property: bool,
    ) -> Result<bool, String> {
        let condition = substitute(condition, &self.variables, host.eval_context())?;
        if allow_property {
            if let Some(property) = condition.strip_prefix("property_") {
                if property.len() < 2 {
                    return Err("Illegal if command, length of argument too short".into());
                }
                return host.eval_context().has_global_property(property);
            }
        }
        let value = evaluate_boolean(&condition).map_err(|e| e.to_string())?;
        Ok(value != 0.0)
    }

    /// Runs the commands of the chosen branch through the full interpreter. After a `jump`
    /// among them the rest is skipped like any line before the label, as in LIGGGHTS.
    fn run_branch(
        &mut self,
        commands: &[String],
        location: &Location,
        host: &mut dyn Host,
    ) -> Result<Flow, DeckError> {
        if self.if_depth >= MAX_IF_DEPTH {
            return Err(DeckError::command(
                location,
                "if",
                format!("if commands nested deeper than {MAX_IF_DEPTH}"),
            ));
        }
        self.if_depth += 1;
        let mut flow = Ok(Flow::Continue);
        for line in commands {
            flow = self.execute_line(line, location, host);
            if flow != Ok(Flow::Continue) {
                break;
            }
        }
        self.if_depth -= 1;
        flow
    }
}

/// Index just past the commands of the branch starting at `first`: the next `elif`/`else` word.
fn branch_end(args: &[String], first: usize) -> usize {
    (first..args.len())
        .find(|&index| args[index] == "elif" || args[index] == "else")
        .unwrap_or(args.len())
}

/// `log FILE [append]` / `log none`.
fn log_command(args: &[String], host: &mut dyn Host) -> Result<(), String> {
    let append = match args {
        [_] => false,
        [_, keyword] if keyword == "append" => true,
        _ => return Err("Illegal log command: expected FILE [append] or none".into()),
    };
    let file = (args[0] != "none").then_some(args[0].as_str());
    host.log(file, append)
}

/// Options of `print` after the text.
#[derive(Debug)]
struct PrintOptions {
    /// File to write too, and whether to append to it.
    file: Option<(String, bool)>,
    screen: bool,
    newline: bool,
}

impl PrintOptions {
    fn parse(words: &[String]) -> Result<Self, String> {
        let mut options = PrintOptions {
            file: None,
            screen: true,
            newline: true,
        };
        let mut index = 0;
        while index < words.len() {
            let keyword = words[index].as_str();
            let Some(value) = words.get(index + 1) else {
                return Err(format!("Illegal print command: '{keyword}' needs a value"));
            };
            match keyword {
                "file" | "append" => options.file = Some((value.clone(), keyword == "append")),
                "screen" => options.screen = yes_no(value)?,
                "newline" => options.newline = yes_no(value)?,
                _ => {
                    return Err(format!(
                        "Illegal print command: unknown keyword '{keyword}'"
                    ))
                }
            }
            index += 2;
        }
        Ok(options)
    }
}

fn yes_no(word: &str) -> Result<bool, String> {
    match word {
        "yes" => Ok(true),
        "no" => Ok(false),
        _ => Err(format!(
            "Illegal print command: expected yes or no, got '{word}'"
        )),
    }
}

fn write_print_file(path: &str, append: bool, text: &str) -> Result<(), String> {
    let mut file = fs::OpenOptions::new()
        .write(true)
        .create(true)
        .append(append)
        .truncate(!append)
        .open(path)
        .map_err(|reason| format!("Cannot open print file {path}: {reason}"))?;
    file.write_all(text.as_bytes())
        .map_err(|reason| format!("Cannot write print file {path}: {reason}"))
}

/// A deck's text; bytes that are not UTF-8 become U+FFFD rather than an error.
fn read_deck(path: &Path) -> Result<String, String> {
    fs::read(path)
        .map(|bytes| String::from_utf8_lossy(&bytes).into_owned())
        .map_err(|reason| reason.to_string())
}
