//! Equal-style formulas: parsing into an [`Expr`] tree and evaluating it.
//!
//! The grammar and numbers follow `Variable::evaluate` of LIGGGHTS 3.8:
//! - precedence, low to high: `||`; `&&`; `==` `!=`; `<` `<=` `>` `>=`; `+` `-`; `*` `/` `%`;
//!   `^`; unary `-` and `!`;
//! - every binary operator is left-associative, `^` included: `2^3^2` is `(2^3)^2 = 64`;
//! - unary minus binds tighter than `^`: `-2^2` is `(-2)^2 = 4`;
//! - there is no unary `+`; comparisons and logic give 1 or 0; both sides are always evaluated.
//!
//! Errors LIGGGHTS raises are errors here too (divide by 0, modulo 0, and 3.8's "power by 0"
//! for `x^0`); any other operation that would give NaN is an error as well, so a formula never
//! yields NaN.

use std::f64::consts::PI;
use std::fmt;

use crate::cformat::{atof, format_g, is_c_space};
use crate::context::EvalContext;
use crate::variables::{Value, Variables};

/// Deepest operator tree accepted; real formulas are a few levels deep, and the limit keeps
/// evaluation (and dropping the tree) far from the stack's end.
const MAX_TREE_DEPTH: usize = 100;
/// Deepest chain of `v_` references (`v_a` uses `v_b` uses ...).
pub(crate) const MAX_VARIABLE_NESTING: usize = 16;
/// Deepest evaluation recursion over all nested `v_` formulas together.
const MAX_EVAL_DEPTH: usize = 256;

/// Binary operators of equal-style formulas.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinaryOp {
    /// `||`
    Or,
    /// `&&`
    And,
    /// `==`
    Eq,
    /// `!=`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `%` (C `fmod`: the result has the sign of the dividend)
    Mod,
    /// `^`
    Pow,
}

impl BinaryOp {
    /// LAMMPS's precedence levels (higher binds tighter; unary operators are 8).
    pub fn precedence(self) -> u8 {
        match self {
            BinaryOp::Or => 1,
            BinaryOp::And => 2,
            BinaryOp::Eq | BinaryOp::Ne => 3,
            BinaryOp::Lt | BinaryOp::Le | BinaryOp::Gt | BinaryOp::Ge => 4,
            BinaryOp::Add | BinaryOp::Sub => 5,
            BinaryOp::Mul | BinaryOp::Div | BinaryOp::Mod => 6,
            BinaryOp::Pow => 7,
        }
    }

    /// Comparison and logic operators (the only ones an `if` condition may use).
    pub fn is_boolean(self) -> bool {
        self.precedence() <= 4
    }

    /// The operator at the start of `text` and its length in bytes.
    fn read(text: &[u8]) -> Option<(BinaryOp, usize)> {
        let second = text.get(1).copied();
        let op = match (text.first()?, second) {
            (b'|', Some(b'|')) => (BinaryOp::Or, 2),
            (b'&', Some(b'&')) => (BinaryOp::And, 2),
            (b'=', Some(b'=')) => (BinaryOp::Eq, 2),
            (b'!', Some(b'=')) => (BinaryOp::Ne, 2),
            (b'<', Some(b'=')) => (BinaryOp::Le, 2),
            (b'>', Some(b'=')) => (BinaryOp::Ge, 2),
            (b'<', _) => (BinaryOp::Lt, 1),
            (b'>', _) => (BinaryOp::Gt, 1),
            (b'+', _) => (BinaryOp::Add, 1),
            (b'-', _) => (BinaryOp::Sub, 1),
            (b'*', _) => (BinaryOp::Mul, 1),
            (b'/', _) => (BinaryOp::Div, 1),
            (b'%', _) => (BinaryOp::Mod, 1),
            (b'^', _) => (BinaryOp::Pow, 1),
            _ => return None,
        };
        Some(op)
    }
}

/// Math functions of LIGGGHTS 3.8 that the mini-solver evaluates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MathFunction {
    /// `sqrt(x)`, error for x < 0
    Sqrt,
    /// `exp(x)`
    Exp,
    /// `ln(x)`, natural log, error for x <= 0
    Ln,
    /// `log(x)`, base 10, error for x <= 0
    Log,
    /// `abs(x)`
    Abs,
    /// `sin(x)`, radians
    Sin,
    /// `cos(x)`, radians
    Cos,
    /// `tan(x)`, radians
    Tan,
    /// `asin(x)`, error outside [-1, 1]
    Asin,
    /// `acos(x)`, error outside [-1, 1]
    Acos,
    /// `atan(x)`
    Atan,
    /// `atan2(y,x)`
    Atan2,
    /// `ceil(x)`
    Ceil,
    /// `floor(x)`
    Floor,
    /// `round(x)`: halves round up (towards +inf), as LAMMPS's MYROUND
    Round,
    /// `ramp(x,y)`: x at the start of the run to y at its end
    Ramp,
    /// `stagger(x,y)`: next step in the sequence n*x, n*x+y
    Stagger,
    /// `logfreq(x,y,z)`: next step in a logarithmic output sequence
    Logfreq,
    /// `stride(x,y,z)`: next step in x, x+z, ... up to y
    Stride,
    /// `vdisplace(x,y)`: x + y * elapsed run time
    Vdisplace,
    /// `swiggle(x,y,z)`: x + y sin(2 pi t / z), t = elapsed run time
    Swiggle,
    /// `cwiggle(x,y,z)`: x + y (1 - cos(2 pi t / z)), t = elapsed run time
    Cwiggle,
}

impl MathFunction {
    /// The function called `name`, if the mini-solver evaluates it.
    pub fn from_name(name: &str) -> Option<Self> {
        use MathFunction::*;
        Some(match name {
            "sqrt" => Sqrt,
            "exp" => Exp,
            "ln" => Ln,
            "log" => Log,
            "abs" => Abs,
            "sin" => Sin,
            "cos" => Cos,
            "tan" => Tan,
            "asin" => Asin,
            "acos" => Acos,
            "atan" => Atan,
            "atan2" => Atan2,
            "ceil" => Ceil,
            "floor" => Floor,
            "round" => Round,
            "ramp" => Ramp,
            "stagger" => Stagger,
            "logfreq" => Logfreq,
            "stride" => Stride,
            "vdisplace" => Vdisplace,
            "swiggle" => Swiggle,
            "cwiggle" => Cwiggle,
            _ => return None,
        })
    }

    /// How many arguments the function takes.
    pub fn arity(self) -> usize {
        use MathFunction::*;
        match self {
            Atan2 | Ramp | Stagger | Vdisplace => 2,
            Logfreq | Stride | Swiggle | Cwiggle => 3,
            _ => 1,
        }
    }
}

/// Group functions of LIGGGHTS 3.8; their arguments are IDs, not formulas.
const GROUP_FUNCTIONS: &[&str] = &[
    "count", "countMS", "mass", "charge", "xcm", "vcm", "fcm", "bound", "gyration", "ke", "angmom",
    "torque", "inertia", "omega",
];

/// Functions LIGGGHTS 3.8 knows that the mini-solver does not evaluate (random numbers whose
/// stream would differ, and the special functions over time series and per-atom data).
const UNSUPPORTED_FUNCTIONS: &[&str] = &[
    "random", "normal", "sum", "min", "max", "ave", "trap", "gmask", "rmask", "grmask", "next",
];

/// Per-atom vectors LIGGGHTS 3.8 recognises by name; used bare in an equal-style formula they
/// are an error, with `[ID]` they name one atom's value.
pub(crate) const ATOM_VECTORS: &[&str] = &[
    "id", "mass", "type", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "omegax", "omegay",
    "omegaz", "tqx", "tqy", "tqz", "r", "density",
];

/// A parsed equal-style formula. `column` fields are 1-based byte positions in the formula,
/// kept for error messages.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A literal number or the constant `PI`.
    Number(f64),
    /// Unary `-x`.
    Neg(Box<Expr>),
    /// Unary `!x`: 1 if x is 0, else 0.
    Not(Box<Expr>),
    /// `left op right`.
    Binary {
        /// The operator.
        op: BinaryOp,
        /// Left operand.
        left: Box<Expr>,
        /// Right operand.
        right: Box<Expr>,
        /// Where the operator is.
        column: usize,
    },
    /// `v_name`.
    Variable {
        /// Variable name without `v_`.
        name: String,
        /// Where the reference starts.
        column: usize,
    },
    /// `c_ID`, `c_ID[i]`, `c_ID[i][j]`.
    Compute {
        /// Compute ID without `c_`.
        id: String,
        /// 1-based indices, zero to two.
        indices: Vec<usize>,
        /// Where the reference starts.
        column: usize,
    },
    /// `f_ID`, `f_ID[i]`, `f_ID[i][j]`.
    Fix {
        /// Fix ID without `f_`.
        id: String,
        /// 1-based indices, zero to two.
        indices: Vec<usize>,
        /// Where the reference starts.
        column: usize,
    },
    /// A bare per-atom vector (`x`, `vz`, `mass`, `r`, ...): only in an atom-style formula.
    AtomVector {
        /// The vector's name.
        name: String,
        /// Where it starts.
        column: usize,
    },
    /// A bare word that is no function or constant: a thermo keyword (`step`, `dt`, `ke`, ...).
    Thermo {
        /// The keyword.
        name: String,
        /// Where it starts.
        column: usize,
    },
    /// `name[ID]`: a per-atom value of one atom, e.g. `x[12]`.
    AtomValue {
        /// Per-atom quantity, e.g. `x`, `vz`.
        name: String,
        /// Global atom ID (1-based).
        atom_id: usize,
        /// Where it starts.
        column: usize,
    },
    /// A math function with formula arguments.
    Math {
        /// Which function.
        function: MathFunction,
        /// Its arguments, `function.arity()` of them.
        args: Vec<Expr>,
        /// Where the function name starts.
        column: usize,
    },
    /// A group function, e.g. `xcm(all,z)`.
    Group {
        /// Function name.
        name: String,
        /// Raw comma-separated arguments, trimmed (group ID first).
        args: Vec<String>,
        /// Where the function name starts.
        column: usize,
    },
}

/// Which grammar a formula was read with; decides the wording of errors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FormulaKind {
    /// An equal-style formula (`variable ... equal`, `v_`, `$()`).
    Equal,
    /// The Boolean condition of an `if` command.
    Boolean,
}

/// A formula that failed to parse or evaluate.
///
/// Displays as `<message> in variable formula '<formula>'[ at column N][ (via v_a, v_b)]`, or
/// `... in if command '<condition>' ...` for `if` conditions.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExprError {
    /// What went wrong, e.g. `Divide by 0`, `Invalid syntax: expected a value`.
    pub message: String,
    /// The formula text being parsed or evaluated (the innermost one if variables nest).
    pub formula: String,
    /// 1-based byte position of the offending part, when known.
    pub column: Option<usize>,
    /// Which grammar was used.
    pub kind: FormulaKind,
    /// The `v_` references through which the failing formula was reached, outermost first.
    pub via: Vec<String>,
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let place = match self.kind {
            FormulaKind::Equal => "variable formula",
            FormulaKind::Boolean => "if command",
        };
        write!(f, "{} in {place} '{}'", self.message, self.formula)?;
        if let Some(column) = self.column {
            write!(f, " at column {column}")?;
        }
        if !self.via.is_empty() {
            write!(f, " (via v_{})", self.via.join(", v_"))?;
        }
        Ok(())
    }
}

impl std::error::Error for ExprError {}

impl ExprError {
    fn new(
        kind: FormulaKind,
        formula: &str,
        column: Option<usize>,
        message: impl Into<String>,
    ) -> Self {
        ExprError {
            message: message.into(),
            formula: formula.to_string(),
            column,
            kind,
            via: Vec::new(),
        }
    }
}

/// Parses an equal-style formula.
pub fn parse(formula: &str) -> Result<Expr, ExprError> {
    parse_as(formula, false)
}

/// Parses an equal-style formula, or with `atom` an atom-style one, where bare per-atom
/// vectors (`x`, `mass`, `r`, ...) are values rather than errors.
pub(crate) fn parse_as(formula: &str, atom: bool) -> Result<Expr, ExprError> {
    let mut parser = Parser {
        text: formula,
        bytes: formula.as_bytes(),
        pos: 0,
        nesting: 0,
        atom,
    };
    let parsed = parser.expression(1)?;
    parser.skip_space();
    if parser.pos < parser.bytes.len() {
        return Err(parser.error_here("Invalid syntax: unexpected text after the formula"));
    }
    Ok(parsed.expr)
}

/// Parses and evaluates an equal-style formula, e.g. the text of `$(...)`.
pub fn evaluate(
    formula: &str,
    variables: &Variables,
    context: &dyn EvalContext,
) -> Result<f64, ExprError> {
    Evaluator::new(variables, context).formula(formula)
}

/// A parsed sub-tree and the depth of its deepest operator chain.
struct Parsed {
    expr: Expr,
    depth: usize,
}

impl Parsed {
    fn leaf(expr: Expr) -> Self {
        Parsed { expr, depth: 1 }
    }
}

struct Parser<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
    /// Current recursion depth (parentheses, unary operators, function arguments).
    nesting: usize,
    /// An atom-style formula: bare per-atom vectors are allowed.
    atom: bool,
}

impl Parser<'_> {
    fn column(&self) -> usize {
        self.pos + 1
    }

    fn error_at(&self, column: usize, message: impl Into<String>) -> ExprError {
        ExprError::new(FormulaKind::Equal, self.text, Some(column), message)
    }

    fn error_here(&self, message: impl Into<String>) -> ExprError {
        self.error_at(self.column(), message)
    }

    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    fn skip_space(&mut self) {
        while self.peek().is_some_and(|b| is_c_space(b as char)) {
            self.pos += 1;
        }
    }

    fn enter(&mut self) -> Result<(), ExprError> {
        self.nesting += 1;
        if self.nesting > MAX_TREE_DEPTH {
            return Err(self.error_here("formula nested too deeply"));
        }
        Ok(())
    }

    fn combine(&self, depth: usize, column: usize) -> Result<usize, ExprError> {
        if depth > MAX_TREE_DEPTH {
            return Err(self.error_at(column, "formula nested too deeply"));
        }
        Ok(depth)
    }

    /// Binary operators of precedence `min_precedence` and above, left-associative.
    fn expression(&mut self, min_precedence: u8) -> Result<Parsed, ExprError> {
        self.enter()?;
        let mut left = self.unary()?;
        loop {
            self.skip_space();
            let Some((op, length)) = BinaryOp::read(&self.bytes[self.pos..]) else {
                break;
            };
            if op.precedence() < min_precedence {
                break;
            }
            let column = self.column();
            self.pos += length;
            let right = self.expression(op.precedence() + 1)?;
            let depth = self.combine(left.depth.max(right.depth) + 1, column)?;
            left = Parsed {
                expr: Expr::Binary {
                    op,
                    left: Box::new(left.expr),
                    right: Box::new(right.expr),
                    column,
                },
                depth,
            };
        }
        self.nesting -= 1;
        Ok(left)
    }

    /// Unary `-` and `!` apply to the operand right after them, before any binary operator.
    fn unary(&mut self) -> Result<Parsed, ExprError> {
        self.skip_space();
        let column = self.column();
        let negate = match (self.peek(), self.bytes.get(self.pos + 1)) {
            (Some(b'-'), _) => true,
            (Some(b'!'), next) if next != Some(&b'=') => false,
            _ => return self.primary(),
        };
        self.pos += 1;
        self.enter()?;
        let operand = self.unary()?;
        self.nesting -= 1;
        let depth = self.combine(operand.depth + 1, column)?;
        let boxed = Box::new(operand.expr);
        Ok(Parsed {
            expr: if negate {
                Expr::Neg(boxed)
            } else {
                Expr::Not(boxed)
            },
            depth,
        })
    }

    fn primary(&mut self) -> Result<Parsed, ExprError> {
        self.skip_space();
        match self.peek() {
            Some(b'(') => {
                self.pos += 1;
                let inner = self.expression(1)?;
                self.skip_space();
                if self.peek() != Some(b')') {
                    return Err(self.error_here("Invalid syntax: expected ')'"));
                }
                self.pos += 1;
                Ok(inner)
            }
            Some(b) if b.is_ascii_digit() || b == b'.' => self.number(),
            Some(b) if b.is_ascii_alphabetic() => self.word(),
            Some(_) => Err(self.error_here(format!(
                "Invalid syntax: expected a value, found '{}'",
                self.text[self.pos..].chars().next().unwrap_or('?')
            ))),
            None => Err(self.error_here("Invalid syntax: expected a value, found the end")),
        }
    }

    /// Digits and dots, then an optional exponent, as LAMMPS scans a number.
    fn number(&mut self) -> Result<Parsed, ExprError> {
        let start = self.pos;
        while self.peek().is_some_and(|b| b.is_ascii_digit() || b == b'.') {
            self.pos += 1;
        }
        if matches!(self.peek(), Some(b'e' | b'E')) {
            self.pos += 1;
            if matches!(self.peek(), Some(b'+' | b'-')) {
                self.pos += 1;
            }
            while self.peek().is_some_and(|b| b.is_ascii_digit()) {
                self.pos += 1;
            }
        }
        let literal = &self.text[start..self.pos];
        match literal.parse::<f64>() {
            Ok(value) => Ok(Parsed::leaf(Expr::Number(value))),
            Err(_) => Err(self.error_at(start + 1, format!("Invalid number '{literal}'"))),
        }
    }

    fn word(&mut self) -> Result<Parsed, ExprError> {
        let start = self.pos;
        let column = start + 1;
        while self
            .peek()
            .is_some_and(|b| b.is_ascii_alphanumeric() || b == b'_')
        {
            self.pos += 1;
        }
        let word = &self.text[start..self.pos];
        if let Some(id) = word.strip_prefix("c_") {
            let indices = self.brackets(2)?;
            return Ok(Parsed::leaf(Expr::Compute {
                id: id.into(),
                indices,
                column,
            }));
        }
        if let Some(id) = word.strip_prefix("f_") {
            let indices = self.brackets(2)?;
            return Ok(Parsed::leaf(Expr::Fix {
                id: id.into(),
                indices,
                column,
            }));
        }
        if let Some(name) = word.strip_prefix("v_") {
            if self.peek() == Some(b'[') {
                return Err(self.error_here(
                    "v_name[i] (one atom's value of an atom-style variable) is not supported by the mini-solver",
                ));
            }
            return Ok(Parsed::leaf(Expr::Variable {
                name: name.into(),
                column,
            }));
        }
        match self.peek() {
            Some(b'(') => self.function(word, column),
            Some(b'[') => {
                let atom_id = self.brackets(1)?[0];
                Ok(Parsed::leaf(Expr::AtomValue {
                    name: word.into(),
                    atom_id,
                    column,
                }))
            }
            _ if ATOM_VECTORS.contains(&word) && self.atom => Ok(Parsed::leaf(Expr::AtomVector {
                name: word.into(),
                column,
            })),
            _ if ATOM_VECTORS.contains(&word) => Err(self.error_at(
                column,
                format!("Atom vector '{word}' in equal-style variable formula"),
            )),
            _ if word == "PI" => Ok(Parsed::leaf(Expr::Number(PI))),
            _ => Ok(Parsed::leaf(Expr::Thermo {
                name: word.into(),
                column,
            })),
        }
    }

    /// Up to `max` `[N]` suffixes right after a reference; N is a positive integer.
    fn brackets(&mut self, max: usize) -> Result<Vec<usize>, ExprError> {
        let mut indices = Vec::new();
        while indices.len() < max && self.peek() == Some(b'[') {
            let open = self.pos;
            self.pos += 1;
            let digits_start = self.pos;
            while let Some(b) = self.peek().filter(|&b| b != b']') {
                if !b.is_ascii_digit() {
                    return Err(self.error_here("Non digit character between brackets in variable"));
                }
                self.pos += 1;
            }
            if self.peek() != Some(b']') {
                return Err(self.error_at(open + 1, "Mismatched brackets in variable"));
            }
            let digits = &self.text[digits_start..self.pos];
            self.pos += 1;
            if digits.is_empty() {
                return Err(self.error_at(open + 1, "Empty brackets in variable"));
            }
            match digits.parse::<usize>() {
                Ok(0) => {
                    return Err(
                        self.error_at(open + 1, "Index between variable brackets must be positive")
                    )
                }
                Ok(index) => indices.push(index),
                Err(_) => {
                    return Err(
                        self.error_at(open + 1, "Index between variable brackets is too large")
                    )
                }
            }
        }
        Ok(indices)
    }

    /// `name(...)` with the parser on the `(`.
    fn function(&mut self, name: &str, column: usize) -> Result<Parsed, ExprError> {
        if let Some(function) = MathFunction::from_name(name) {
            self.pos += 1;
            let mut args = Vec::new();
            let mut depth = 1;
            loop {
                let arg = self.expression(1)?;
                depth = depth.max(arg.depth + 1);
                args.push(arg.expr);
                self.skip_space();
                match self.peek() {
                    Some(b',') => self.pos += 1,
                    Some(b')') => break,
                    _ => return Err(self.error_here("Invalid syntax: expected ',' or ')'")),
                }
            }
            self.pos += 1;
            if args.len() != function.arity() {
                return Err(self.error_at(
                    column,
                    format!(
                        "Invalid math function '{name}': takes {} argument(s), got {}",
                        function.arity(),
                        args.len()
                    ),
                ));
            }
            let depth = self.combine(depth, column)?;
            return Ok(Parsed {
                expr: Expr::Math {
                    function,
                    args,
                    column,
                },
                depth,
            });
        }
        if GROUP_FUNCTIONS.contains(&name) {
            let args = self.raw_arguments()?;
            return Ok(Parsed::leaf(Expr::Group {
                name: name.into(),
                args,
                column,
            }));
        }
        if UNSUPPORTED_FUNCTIONS.contains(&name) {
            return Err(self.error_at(
                column,
                format!("function '{name}()' is not supported by the mini-solver"),
            ));
        }
        Err(self.error_at(
            column,
            format!("Invalid math/group/special function '{name}()'"),
        ))
    }

    /// The texts between `(` and its matching `)`, split at commas outside nested parentheses.
    fn raw_arguments(&mut self) -> Result<Vec<String>, ExprError> {
        let open = self.pos;
        let mut level = 0usize;
        let mut args = Vec::new();
        let mut arg_start = open + 1;
        let mut index = open + 1;
        loop {
            match self.bytes.get(index) {
                None => return Err(self.error_at(open + 1, "Invalid syntax: unmatched '('")),
                Some(b'(') => level += 1,
                Some(b')') if level > 0 => level -= 1,
                Some(b')') => break,
                Some(b',') if level == 0 => {
                    args.push(
                        self.text[arg_start..index]
                            .trim_matches(is_c_space)
                            .to_string(),
                    );
                    arg_start = index + 1;
                }
                Some(_) => {}
            }
            index += 1;
        }
        args.push(
            self.text[arg_start..index]
                .trim_matches(is_c_space)
                .to_string(),
        );
        self.pos = index + 1;
        Ok(args)
    }
}

/// Evaluates formulas against the variables and the engine, tracking which equal-style
/// variables are being evaluated so that a cycle is an error rather than endless recursion.
pub(crate) struct Evaluator<'a> {
    pub(crate) variables: &'a Variables,
    pub(crate) context: &'a dyn EvalContext,
    pub(crate) in_progress: Vec<String>,
    /// Evaluation recursion depth summed over all nested variables, bounded by
    /// `MAX_EVAL_DEPTH` so that chains of deep formulas cannot exhaust the stack.
    pub(crate) depth: usize,
}

/// A failure inside one formula, before it is tied to the formula's text.
pub(crate) struct Failure {
    pub(crate) message: String,
    pub(crate) column: Option<usize>,
}

/// A failure raised while evaluating another variable's formula; passed up unchanged.
pub(crate) enum EvalFailure {
    Here(Failure),
    Nested(ExprError),
}

pub(crate) type EvalResult = Result<f64, EvalFailure>;

pub(crate) fn fail(column: usize, message: impl Into<String>) -> EvalFailure {
    EvalFailure::Here(Failure {
        message: message.into(),
        column: Some(column),
    })
}

impl<'a> Evaluator<'a> {
    pub(crate) fn new(variables: &'a Variables, context: &'a dyn EvalContext) -> Self {
        Evaluator {
            variables,
            context,
            in_progress: Vec::new(),
            depth: 0,
        }
    }

    /// Parses and evaluates `formula`.
    pub(crate) fn formula(&mut self, formula: &str) -> Result<f64, ExprError> {
        let expr = parse(formula)?;
        self.eval(&expr).map_err(|failure| match failure {
            EvalFailure::Here(Failure { message, column }) => {
                ExprError::new(FormulaKind::Equal, formula, column, message)
            }
            EvalFailure::Nested(error) => error,
        })
    }

    /// The value of equal-style variable `name` with formula `formula`, guarding against cycles.
    pub(crate) fn equal_variable(&mut self, name: &str, formula: &str) -> Result<f64, ExprError> {
        if self.in_progress.iter().any(|active| active == name) {
            let mut chain = self.in_progress.clone();
            chain.push(name.to_string());
            return Err(ExprError::new(
                FormulaKind::Equal,
                formula,
                None,
                format!(
                    "Variable has circular dependency (v_{})",
                    chain.join(" -> v_")
                ),
            ));
        }
        if self.in_progress.len() >= MAX_VARIABLE_NESTING {
            return Err(ExprError::new(
                FormulaKind::Equal,
                formula,
                None,
                format!("variable references nested deeper than {MAX_VARIABLE_NESTING}"),
            ));
        }
        self.in_progress.push(name.to_string());
        let result = self.formula(formula);
        self.in_progress.pop();
        result.map_err(|mut error| {
            error.via.insert(0, name.to_string());
            error
        })
    }

    pub(crate) fn eval(&mut self, expr: &Expr) -> EvalResult {
        if self.depth >= MAX_EVAL_DEPTH {
            return Err(EvalFailure::Here(Failure {
                message:
                    "formula evaluation nested too deeply (variables referencing deep formulas)"
                        .into(),
                column: None,
            }));
        }
        self.depth += 1;
        let result = self.eval_node(expr);
        self.depth -= 1;
        result
    }

    fn eval_node(&mut self, expr: &Expr) -> EvalResult {
        match expr {
            Expr::Number(value) => Ok(*value),
            Expr::Neg(operand) => Ok(-self.eval(operand)?),
            Expr::Not(operand) => Ok(truth(self.eval(operand)? == 0.0)),
            Expr::Binary {
                op,
                left,
                right,
                column,
            } => {
                let left = self.eval(left)?;
                let right = self.eval(right)?;
                let value = binary(*op, left, right).map_err(|message| fail(*column, message))?;
                finite_or_inf(value, *column)
            }
            Expr::Variable { name, column } => self.variable_reference(name, *column),
            Expr::Compute {
                id,
                indices,
                column,
            } => engine(self.context.compute_value(id, indices), *column),
            Expr::Fix {
                id,
                indices,
                column,
            } => engine(self.context.fix_value(id, indices), *column),
            Expr::Thermo { name, column } => engine(self.context.thermo_keyword(name), *column),
            Expr::AtomVector { name, column } => Err(fail(
                *column,
                format!("Atom vector '{name}' in equal-style variable formula"),
            )),
            Expr::AtomValue {
                name,
                atom_id,
                column,
            } => engine(self.context.atom_value(name, *atom_id), *column),
            Expr::Group { name, args, column } => {
                engine(self.context.group_function(name, args), *column)
            }
            Expr::Math {
                function,
                args,
                column,
            } => {
                let mut values = [0.0; 3];
                for (slot, arg) in values.iter_mut().zip(args) {
                    *slot = self.eval(arg)?;
                }
                let value = self.math(*function, values, *column)?;
                finite_or_inf(value, *column)
            }
        }
    }

    /// `v_name`: index, loop and string values are read with C `atof`; an equal-style value is
    /// rounded through `%.15g` text, because LIGGGHTS retrieves it as text before reading it.
    fn variable_reference(&mut self, name: &str, column: usize) -> EvalResult {
        let Some(value) = self.variables.value(name) else {
            return Err(fail(
                column,
                format!("Invalid variable name '{name}' (not defined)"),
            ));
        };
        match value {
            Value::Equal { formula } => {
                let formula = formula.clone();
                let exact = self
                    .equal_variable(name, &formula)
                    .map_err(EvalFailure::Nested)?;
                Ok(atof(&format_g(exact, 15)))
            }
            Value::Atom { .. } => Err(fail(
                column,
                format!("Atom-style variable '{name}' in equal-style variable formula"),
            )),
            other => {
                let number = atof(&other.current_text());
                finite_or_inf(number, column)
            }
        }
    }

    pub(crate) fn math(&self, function: MathFunction, [a, b, c]: [f64; 3], column: usize) -> EvalResult {
        use MathFunction::*;
        let value = match function {
            Sqrt if a < 0.0 => return Err(fail(column, "Sqrt of negative value")),
            Sqrt => a.sqrt(),
            Exp => a.exp(),
            Ln | Log if a <= 0.0 => return Err(fail(column, "Log of zero/negative value")),
            Ln => a.ln(),
            Log => a.log10(),
            Abs => a.abs(),
            Sin => a.sin(),
            Cos => a.cos(),
            Tan => a.tan(),
            Asin if !(-1.0..=1.0).contains(&a) => {
                return Err(fail(column, "Arcsin of invalid value"))
            }
            Asin => a.asin(),
            Acos if !(-1.0..=1.0).contains(&a) => {
                return Err(fail(column, "Arccos of invalid value"))
            }
            Acos => a.acos(),
            Atan => a.atan(),
            Atan2 => a.atan2(b),
            Ceil => a.ceil(),
            Floor => a.floor(),
            // LAMMPS's MYROUND: fractional part >= 0.5 rounds up, so round(-2.5) = -2.
            Round if a - a.floor() >= 0.5 => a.ceil(),
            Round => a.floor(),
            Ramp => {
                let run = self.run_progress(column)?;
                let mut fraction = elapsed_steps(&run);
                if fraction != 0.0 {
                    fraction /= run.end_step as f64 - run.begin_step as f64;
                }
                a + fraction * (b - a)
            }
            Vdisplace => {
                let run = self.run_progress(column)?;
                a + b * elapsed_steps(&run) * run.dt
            }
            Swiggle | Cwiggle => {
                if c == 0.0 {
                    return Err(fail(column, "Invalid math function: period must not be 0"));
                }
                let run = self.run_progress(column)?;
                let phase = 2.0 * PI / c * elapsed_steps(&run) * run.dt;
                if function == Swiggle {
                    a + b * phase.sin()
                } else {
                    a + b * (1.0 - phase.cos())
                }
            }
            Stagger => self.stagger(a, b, column)?,
            Logfreq => self.logfreq(a, b, c, column)?,
            Stride => self.stride(a, b, c, column)?,
        };
        Ok(value)
    }

    fn run_progress(&self, column: usize) -> Result<crate::context::RunProgress, EvalFailure> {
        self.context
            .run_progress()
            .map_err(|message| fail(column, message))
    }

    fn step(&self, column: usize) -> Result<i64, EvalFailure> {
        Ok(engine(self.context.thermo_keyword("step"), column)? as i64)
    }

    /// Next step of the sequence `n*x`, `n*x + y` after the current one.
    fn stagger(&self, x: f64, y: f64, column: usize) -> EvalResult {
        let (interval, offset) = (x as i64, y as i64);
        if interval <= 0 || offset <= 0 || interval <= offset {
            return Err(fail(
                column,
                "Invalid math function: stagger(x,y) needs x > y > 0",
            ));
        }
        let step = self.step(column)?;
        let lower = step / interval * interval;
        Ok(if step - lower < offset {
            lower.saturating_add(offset)
        } else {
            lower.saturating_add(interval)
        } as f64)
    }

    /// Next step of the sequence x, 2x, ... y*x, then the same times z, ...
    fn logfreq(&self, x: f64, y: f64, z: f64, column: usize) -> EvalResult {
        let (first, count, factor) = (x as i64, y as i64, z as i64);
        if first <= 0 || count <= 0 || factor <= 0 || count >= factor {
            return Err(fail(
                column,
                "Invalid math function: logfreq(x,y,z) needs x > 0 and 0 < y < z",
            ));
        }
        let step = self.step(column)?;
        if step < first {
            return Ok(first as f64);
        }
        let mut lower = first;
        // factor >= 2 here, so the loop ends; checked_mul stops it before i64 overflow too.
        while let Some(next) = lower.checked_mul(factor).filter(|&next| step >= next) {
            lower = next;
        }
        let multiple = step / lower;
        Ok(if multiple < count {
            (multiple + 1).saturating_mul(lower)
        } else {
            lower.saturating_mul(factor)
        } as f64)
    }

    /// Next step of x, x+z, x+2z, ... up to y; 9e18 ("never") after y.
    fn stride(&self, x: f64, y: f64, z: f64, column: usize) -> EvalResult {
        let (first, last, every) = (x as i64, y as i64, z as i64);
        if first < 0 || last < 0 || every <= 0 || first > last {
            return Err(fail(
                column,
                "Invalid math function: stride(x,y,z) needs 0 <= x <= y and z > 0",
            ));
        }
        const NEVER: f64 = 9.0e18;
        let step = self.step(column)?;
        if step < first {
            return Ok(first as f64);
        }
        if step >= last {
            return Ok(NEVER);
        }
        let next = first + (step - first) / every * every;
        let next = next.saturating_add(every);
        Ok(if next > last { NEVER } else { next as f64 })
    }
}

/// Steps since the run began, in f64 so that no host value can overflow it.
fn elapsed_steps(run: &crate::context::RunProgress) -> f64 {
    run.step as f64 - run.begin_step as f64
}

fn truth(condition: bool) -> f64 {
    if condition {
        1.0
    } else {
        0.0
    }
}

/// One binary operation with LIGGGHTS 3.8's checks.
pub(crate) fn binary(op: BinaryOp, left: f64, right: f64) -> Result<f64, String> {
    Ok(match op {
        BinaryOp::Add => left + right,
        BinaryOp::Sub => left - right,
        BinaryOp::Mul => left * right,
        BinaryOp::Div if right == 0.0 => return Err("Divide by 0".into()),
        BinaryOp::Div => left / right,
        BinaryOp::Mod if right == 0.0 => return Err("Modulo 0".into()),
        BinaryOp::Mod => left % right,
        // LIGGGHTS 3.8 refuses any zero exponent, even 2^0.
        BinaryOp::Pow if right == 0.0 => return Err("Power by 0".into()),
        BinaryOp::Pow => left.powf(right),
        BinaryOp::Eq => truth(left == right),
        BinaryOp::Ne => truth(left != right),
        BinaryOp::Lt => truth(left < right),
        BinaryOp::Le => truth(left <= right),
        BinaryOp::Gt => truth(left > right),
        BinaryOp::Ge => truth(left >= right),
        BinaryOp::And => truth(left != 0.0 && right != 0.0),
        BinaryOp::Or => truth(left != 0.0 || right != 0.0),
    })
}

/// NaN is never a result: it is reported where it first appears. Infinity passes, as in C.
pub(crate) fn finite_or_inf(value: f64, column: usize) -> EvalResult {
    if value.is_nan() {
        Err(fail(column, "result is not a number (NaN)"))
    } else {
        Ok(value)
    }
}

/// An engine answer, with its error placed at the reference.
pub(crate) fn engine(answer: Result<f64, String>, column: usize) -> EvalResult {
    match answer {
        Ok(value) => finite_or_inf(value, column),
        Err(message) => Err(fail(column, message)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::context::NoEngine;
    use std::cell::Cell;

    fn eval(formula: &str) -> Result<f64, ExprError> {
        evaluate(formula, &Variables::new(), &NoEngine)
    }

    fn store(definitions: &[&str]) -> Variables {
        let mut variables = Variables::new();
        for definition in definitions {
            let args: Vec<String> = definition.split_whitespace().map(String::from).collect();
            variables.define(&args).unwrap();
        }
        variables
    }

    /// An engine whose `step` can be changed between evaluations.
    struct FakeEngine {
        step: Cell<f64>,
    }

    impl EvalContext for FakeEngine {
        fn thermo_keyword(&self, name: &str) -> Result<f64, String> {
            match name {
                "step" => Ok(self.step.get()),
                "dt" => Ok(1e-5),
                "nanny" => Ok(f64::NAN),
                _ => Err(format!("unknown thermo keyword '{name}'")),
            }
        }
        fn compute_value(&self, id: &str, indices: &[usize]) -> Result<f64, String> {
            match (id, indices) {
                ("ke", []) => Ok(2.5),
                ("press", [2]) => Ok(7.0),
                ("tab", [2, 3]) => Ok(23.0),
                _ => Err(format!("Invalid compute ID '{id}'")),
            }
        }
        fn fix_value(&self, id: &str, indices: &[usize]) -> Result<f64, String> {
            match (id, indices) {
                ("wall", [1]) => Ok(-4.0),
                _ => Err(format!("Invalid fix ID '{id}'")),
            }
        }
        fn group_function(&self, name: &str, args: &[String]) -> Result<f64, String> {
            match (
                name,
                args.iter()
                    .map(String::as_str)
                    .collect::<Vec<_>>()
                    .as_slice(),
            ) {
                ("count", ["all"]) => Ok(100.0),
                ("xcm", ["all", "z"]) => Ok(0.25),
                ("bound", ["all", "zmax"]) => Ok(1.5),
                _ => Err(format!("bad group function {name}({})", args.join(","))),
            }
        }
        fn atom_value(&self, name: &str, atom_id: usize) -> Result<f64, String> {
            Ok(if name == "z" {
                atom_id as f64 * 10.0
            } else {
                0.0
            })
        }
        fn run_progress(&self) -> Result<crate::context::RunProgress, String> {
            Ok(crate::context::RunProgress {
                step: self.step.get() as i64,
                begin_step: 0,
                end_step: 100,
                dt: 0.5,
            })
        }
    }

    fn engine_at(step: f64) -> FakeEngine {
        FakeEngine {
            step: Cell::new(step),
        }
    }

    #[test]
    fn power_is_left_associative() {
        assert_eq!(eval("2^3^2").unwrap(), 64.0);
    }

    #[test]
    fn unary_minus_binds_tighter_than_power() {
        assert_eq!(eval("-2^2").unwrap(), 4.0);
        assert_eq!(eval("2^-1").unwrap(), 0.5);
        assert_eq!(eval("2*-3^2").unwrap(), 18.0);
        assert_eq!(eval("--3").unwrap(), 3.0);
    }

    #[test]
    fn subtraction_and_division_are_left_associative() {
        assert_eq!(eval("1-2-3").unwrap(), -4.0);
        assert_eq!(eval("8/4/2").unwrap(), 1.0);
    }

    #[test]
    fn modulo_is_fmod() {
        assert_eq!(eval("7%3").unwrap(), 1.0);
        assert_eq!(eval("-7%3").unwrap(), -1.0);
        assert_eq!(eval("7.5%2").unwrap(), 1.5);
    }

    #[test]
    fn precedence_levels() {
        assert_eq!(eval("1+2*3").unwrap(), 7.0);
        assert_eq!(eval("(1+2)*3").unwrap(), 9.0);
        assert_eq!(eval("2*3^2").unwrap(), 18.0);
        assert_eq!(eval("1+1 == 2").unwrap(), 1.0);
        assert_eq!(eval("1 < 2 == 1").unwrap(), 1.0);
        assert_eq!(eval("1 || 0 && 0").unwrap(), 1.0);
        assert_eq!(eval("!0 + 1").unwrap(), 2.0);
    }

    #[test]
    fn numbers_and_pi() {
        assert_eq!(eval("1e-6").unwrap(), 1e-6);
        assert_eq!(eval("2.5E+3").unwrap(), 2500.0);
        assert_eq!(eval(".5").unwrap(), 0.5);
        assert_eq!(eval("PI").unwrap(), PI);
    }

    #[test]
    fn comparisons_and_logic_yield_one_or_zero() {
        let cases = [
            ("3 > 2", 1.0),
            ("3 < 2", 0.0),
            ("2 >= 2", 1.0),
            ("2 <= 1", 0.0),
            ("2 == 2", 1.0),
            ("2 != 2", 0.0),
            ("5 && 3", 1.0),
            ("5 && 0", 0.0),
            ("0 || 0", 0.0),
            ("0 || -2", 1.0),
            ("!5", 0.0),
            ("!0", 1.0),
        ];
        for (formula, expected) in cases {
            assert_eq!(eval(formula).unwrap(), expected, "{formula}");
        }
    }

    #[test]
    fn math_functions() {
        let cases = [
            ("sqrt(16)", 4.0),
            ("exp(0)", 1.0),
            ("ln(1)", 0.0),
            ("log(1000)", 3.0),
            ("abs(-2)", 2.0),
            ("sin(0)", 0.0),
            ("cos(0)", 1.0),
            ("tan(0)", 0.0),
            ("asin(1)", PI / 2.0),
            ("acos(1)", 0.0),
            ("atan(0)", 0.0),
            ("atan2(1,1)", PI / 4.0),
            ("ceil(1.2)", 2.0),
            ("floor(-1.2)", -2.0),
            ("round(2.5)", 3.0),
            ("round(-2.5)", -2.0),
            ("round(-2.6)", -3.0),
            ("sqrt(abs(-4)) + atan2(0, 1)", 2.0),
        ];
        for (formula, expected) in cases {
            assert!(
                (eval(formula).unwrap() - expected).abs() < 1e-15,
                "{formula}"
            );
        }
    }

    #[test]
    fn math_function_domain_errors() {
        assert!(eval("sqrt(-1)")
            .unwrap_err()
            .message
            .contains("Sqrt of negative"));
        assert!(eval("ln(0)").unwrap_err().message.contains("Log of zero"));
        assert!(eval("log(-1)").unwrap_err().message.contains("Log of zero"));
        assert!(eval("asin(2)").unwrap_err().message.contains("Arcsin"));
        assert!(eval("acos(-2)").unwrap_err().message.contains("Arccos"));
    }

    #[test]
    fn wrong_function_argument_count() {
        let error = eval("atan2(1)").unwrap_err();
        assert!(
            error.message.contains("takes 2 argument(s), got 1"),
            "{error}"
        );
        assert!(eval("sqrt(1,2)").is_err());
    }

    #[test]
    fn division_by_zero_is_an_error() {
        let error = eval("1/(2-2)").unwrap_err();
        assert_eq!(error.message, "Divide by 0");
        assert_eq!(error.column, Some(2));
        assert_eq!(
            error.to_string(),
            "Divide by 0 in variable formula '1/(2-2)' at column 2"
        );
        assert_eq!(eval("1%0").unwrap_err().message, "Modulo 0");
    }

    #[test]
    fn zero_exponent_is_an_error_as_in_liggghts_3_8() {
        assert_eq!(eval("2^0").unwrap_err().message, "Power by 0");
    }

    #[test]
    fn nan_is_never_a_result() {
        assert!(eval("(-8)^0.5").unwrap_err().message.contains("NaN"));
        let engine = engine_at(0.0);
        let error = evaluate("nanny + 1", &Variables::new(), &engine).unwrap_err();
        assert!(error.message.contains("NaN"), "{error}");
        assert_eq!(
            evaluate("exp(1000)", &Variables::new(), &engine).unwrap(),
            f64::INFINITY
        );
    }

    #[test]
    fn unknown_and_unsupported_functions() {
        let error = eval("foo(1)").unwrap_err();
        assert_eq!(error.message, "Invalid math/group/special function 'foo()'");
        assert_eq!(error.column, Some(1));
        for formula in ["random(1,2,3)", "normal(0,1,5)", "sum(c_x)", "next(f_x)"] {
            assert!(
                eval(formula)
                    .unwrap_err()
                    .message
                    .contains("not supported by the mini-solver"),
                "{formula}"
            );
        }
    }

    #[test]
    fn malformed_formulas_report_position() {
        let cases = [
            ("1 +* 2", 4),
            ("(1+2", 5),
            ("1 2", 3),
            ("", 1),
            ("1.2.3", 1),
            ("2 = 2", 3),
            ("3 & 1", 3),
            ("+1", 1),
            ("c_x[", 4),
            ("c_x[a]", 5),
            ("c_x[]", 4),
            ("x[0]", 2),
            ("1 $", 3),
        ];
        for (formula, column) in cases {
            let error = eval(formula).unwrap_err();
            assert_eq!(error.column, Some(column), "{formula}: {error}");
            assert!(
                error
                    .to_string()
                    .contains(&format!("'{formula}' at column {column}")),
                "{error}"
            );
        }
    }

    #[test]
    fn undefined_variable_is_an_error() {
        let error = eval("v_missing + 1").unwrap_err();
        assert_eq!(
            error.message,
            "Invalid variable name 'missing' (not defined)"
        );
        assert_eq!(error.column, Some(1));
    }

    #[test]
    fn variable_references_read_text_like_atof_and_round_equal_values() {
        let variables = store(&[
            "i index 3.5mm",
            "s string abc",
            "n loop 4",
            "third equal 1/3",
        ]);
        assert_eq!(evaluate("v_i*2", &variables, &NoEngine).unwrap(), 7.0);
        assert_eq!(evaluate("v_s", &variables, &NoEngine).unwrap(), 0.0);
        assert_eq!(evaluate("v_n", &variables, &NoEngine).unwrap(), 1.0);
        // %.15g rounding of the referenced equal-style value, as LIGGGHTS's retrieve() does.
        assert_eq!(
            evaluate("v_third", &variables, &NoEngine).unwrap(),
            0.333333333333333
        );
        assert_eq!(variables.equal("third", &NoEngine).unwrap(), 1.0 / 3.0);
    }

    #[test]
    fn circular_variables_are_detected() {
        let variables = store(&["a equal v_b+1", "b equal 2*v_a", "self equal v_self"]);
        let error = variables.equal("a", &NoEngine).unwrap_err();
        assert!(
            error
                .message
                .contains("circular dependency (v_a -> v_b -> v_a)"),
            "{error}"
        );
        assert!(variables
            .equal("self", &NoEngine)
            .unwrap_err()
            .message
            .contains("circular"));
    }

    #[test]
    fn deep_variable_chains_are_refused() {
        let mut definitions = Vec::new();
        for index in 0..40 {
            definitions.push(format!("v{index} equal v_v{}+1", index + 1));
        }
        definitions.push("v40 equal 0".into());
        let variables = store(&definitions.iter().map(String::as_str).collect::<Vec<_>>());
        let error = variables.equal("v0", &NoEngine).unwrap_err();
        assert!(error.message.contains("nested deeper"), "{error}");
    }

    #[test]
    fn deeply_nested_formulas_are_refused_without_overflow() {
        let nested = format!("{}1{}", "(".repeat(10_000), ")".repeat(10_000));
        assert!(eval(&nested)
            .unwrap_err()
            .message
            .contains("nested too deeply"));
        let long_sum = vec!["1"; 10_000].join("+");
        assert!(eval(&long_sum)
            .unwrap_err()
            .message
            .contains("nested too deeply"));
        assert!(eval(&"-".repeat(10_000)).is_err());
        assert_eq!(eval(&vec!["1"; 100].join("+")).unwrap(), 100.0);
    }

    #[test]
    fn engine_references_go_through_the_context() {
        let engine = engine_at(1000.0);
        let variables = Variables::new();
        let value = |formula: &str| evaluate(formula, &variables, &engine);
        assert_eq!(value("step*dt").unwrap(), 1000.0 * 1e-5);
        assert_eq!(value("c_ke + c_press[2] + c_tab[2][3]").unwrap(), 32.5);
        assert_eq!(value("f_wall[1]").unwrap(), -4.0);
        assert_eq!(
            value("count(all) + xcm(all,z) + bound( all , zmax )").unwrap(),
            101.75
        );
        assert_eq!(value("z[3]").unwrap(), 30.0);
        let error = value("bogus + 1").unwrap_err();
        assert_eq!(
            error.to_string(),
            "unknown thermo keyword 'bogus' in variable formula 'bogus + 1' at column 1"
        );
        assert!(value("x + 1")
            .unwrap_err()
            .message
            .contains("Atom vector 'x'"));
    }

    #[test]
    fn no_engine_refuses_engine_references() {
        for formula in ["step", "c_ke", "f_x[1]", "count(all)", "x[1]"] {
            let error = eval(formula).unwrap_err();
            assert!(
                error.message.contains("before simulation box is defined"),
                "{formula}: {error}"
            );
        }
    }

    #[test]
    fn step_sequence_functions() {
        let variables = Variables::new();
        let at =
            |step: f64, formula: &str| evaluate(formula, &variables, &engine_at(step)).unwrap();
        assert_eq!(at(0.0, "stagger(1000,100)"), 100.0);
        assert_eq!(at(100.0, "stagger(1000,100)"), 1000.0);
        assert_eq!(at(1050.0, "stagger(1000,100)"), 1100.0);
        assert_eq!(at(0.0, "logfreq(10,2,10)"), 10.0);
        assert_eq!(at(10.0, "logfreq(10,2,10)"), 20.0);
        assert_eq!(at(20.0, "logfreq(10,2,10)"), 100.0);
        assert_eq!(at(100.0, "logfreq(10,2,10)"), 200.0);
        assert_eq!(at(0.0, "stride(100,300,50)"), 100.0);
        assert_eq!(at(120.0, "stride(100,300,50)"), 150.0);
        assert_eq!(at(300.0, "stride(100,300,50)"), 9.0e18);
        assert_eq!(at(50.0, "ramp(0,10)"), 5.0);
        assert_eq!(at(10.0, "vdisplace(1,2)"), 11.0);
        assert!((at(10.0, "swiggle(0,1,20)") - (2.0 * PI / 20.0 * 5.0).sin()).abs() < 1e-15);
        assert!(
            (at(10.0, "cwiggle(0,1,20)") - (1.0 - (2.0 * PI / 20.0 * 5.0).cos())).abs() < 1e-15
        );
        assert!(evaluate("stagger(10,20)", &variables, &engine_at(0.0)).is_err());
        assert!(eval("ramp(0,1)").is_err(), "ramp needs a run");
    }

    #[test]
    fn parse_builds_the_expected_tree() {
        let tree = parse("1-2-3").unwrap();
        let Expr::Binary {
            op: BinaryOp::Sub,
            left,
            right,
            ..
        } = tree
        else {
            panic!("{tree:?}")
        };
        assert_eq!(*right, Expr::Number(3.0));
        assert!(matches!(
            *left,
            Expr::Binary {
                op: BinaryOp::Sub,
                ..
            }
        ));
    }
}
