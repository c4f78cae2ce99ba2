//! The input-script front end of the eepa mini-solver: reads a LIGGGHTS 3.8 / LAMMPS input
//! deck and drives a host engine. It contains no physics.
//!
//! The [`Interpreter`] reads lines (`#` comments, `&` continuation, quoted words), substitutes
//! `$x`, `${name}` and `$(formula)`, runs the control-flow commands itself (`variable`, `next`,
//! `label`, `jump`, `if`, `include`, `print`, `echo`, `log`, `quit`) and hands every other
//! command to a [`Host`]. Formulas reach engine values (thermo keywords, `c_`, `f_`, group
//! functions) through [`EvalContext`].
//!
//! Behaviour follows LIGGGHTS 3.8's `input.cpp` and `variable.cpp`, quirks included, e.g.
//! `2^3^2 = 64` (left-associative `^`), `-2^2 = 4`, `x^0` is an error, `if` conditions accept
//! no arithmetic and no strings, and `next` exhausting a variable makes the following `jump`
//! a no-op. Where the crate is stricter (malformed numbers such as `1.2.3`, NaN results,
//! circular or too-deep references) it reports an error instead of going on.
//!
//! # Modules
//!
//! `line` (physical lines → logical lines → words), `substitute` (`$` substitution),
//! `interpreter` (the command loop and the control-flow commands), `variables` (the variable
//! store: `variable`, `next`, `-var`), `expr` (equal-style formulas), `boolean` (`if`
//! conditions), `context` (what a formula may ask of the engine), `cformat` (C's printf
//! conversions and `atof`, which LAMMPS' output and parsing rely on), `cli` (LIGGGHTS' command
//! line), `error` (the one error type and where a command came from).
//!
//! # Limits
//!
//! So that no deck can hang the parser or overflow the stack: `include` nesting 64, `if`
//! commands run by `if` commands 32, `v_` reference chains 16, operator/parenthesis depth of
//! one formula 100, evaluation depth over all nested formulas 256. An endless `jump` loop is
//! the deck's business; [`Interpreter::set_command_limit`] is an optional safety valve.
//!
//! # Error format
//!
//! Every [`DeckError`] displays as one line:
//!
//! ```text
//! ERROR: <file>:<line>: <command>: <message>
//! ERROR: <file>:<line>: <message>                 (line without a readable command name)
//! ERROR: cannot open input script <path>: <reason>
//! ERROR: command line: <message>
//! ```
//!
//! `<file>` is the path as the deck or command line spelled it, `<line>` the first line of a
//! continued command. Commands run by `if` report the `if` line and their own name; a failing
//! formula adds `in variable formula '<formula>' at column <n>`. Example:
//! `ERROR: in.deck:12: fix: unknown fix style 'foo'`.
//!
//! # Example
//!
//! ```
//! use eepa_deck::{Command, EvalContext, Host, Interpreter, NoEngine, Variables};
//!
//! #[derive(Default)]
//! struct Recorder { commands: Vec<String>, printed: String }
//!
//! impl Host for Recorder {
//!     fn command(&mut self, command: &Command, _variables: &mut Variables) -> Result<(), String> {
//!         self.commands.push(format!("{} {}", command.name, command.args.join(" ")));
//!         Ok(())
//!     }
//!     fn print(&mut self, text: &str) { self.printed.push_str(text); }
//!     fn eval_context(&self) -> &dyn EvalContext { &NoEngine }
//! }
//!
//! let deck = "variable i loop 2\nlabel again\nrun ${i}000\nnext i\njump SELF again\nprint \"done $(2*3)\"\n";
//! let mut host = Recorder::default();
//! Interpreter::new().run_str("in.example", deck, &mut host).unwrap();
//! assert_eq!(host.commands, ["run 1000", "run 2000"]);
//! assert_eq!(host.printed, "done 6\n");
//! ```

#![warn(missing_docs)]

mod atom;
mod boolean;
mod cformat;
mod cli;
mod context;
mod error;
mod expr;
mod interpreter;
mod line;
mod substitute;
mod variables;

pub use boolean::evaluate_boolean;
pub use cformat::{format_e, format_g, format_spec};
pub use cli::{CommandLine, OutputTarget};
pub use context::{EvalContext, NoEngine, RunProgress};
pub use error::{DeckError, Location};
pub use expr::{evaluate, parse, BinaryOp, Expr, ExprError, FormulaKind, MathFunction};
pub use interpreter::{Command, Echo, Finish, Host, Interpreter};
pub use line::{split_words, strip_comment};
pub use substitute::substitute;
pub use variables::{VariableStyle, Variables};
