//! The variable store: what `variable`, `next` and `-var` do, as in LIGGGHTS 3.8's
//! `Variable::set`, `Variable::next` and `Variable::retrieve`.

use crate::cformat::format_g;
use crate::context::EvalContext;
use crate::expr::{Evaluator, ExprError, FormulaKind};

/// Styles LIGGGHTS 3.8 (or later LAMMPS) knows that the mini-solver refuses.
const UNSUPPORTED_STYLES: &[&str] = &[
    "atomfile", "file", "getenv", "world", "universe", "uloop", "python", "internal",
    "format", "vector", "timer",
];

/// The style a variable was defined with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VariableStyle {
    /// A list of strings, advanced by `next`.
    Index,
    /// Integers N1..N2 (or 1..N), advanced by `next`.
    Loop,
    /// A formula evaluated each time it is referenced.
    Equal,
    /// One string, redefinable.
    String,
    /// A formula evaluated for every atom (`variable NAME atom FORMULA`).
    Atom,
}

/// A variable's stored value.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Value {
    Index {
        values: Vec<String>,
        current: usize,
    },
    /// `current` is the 0-based counter LAMMPS calls `which`; the value is `current + 1`, and the
    /// loop is exhausted once `current >= last`.
    Loop {
        current: i64,
        last: i64,
        pad: usize,
    },
    Equal {
        formula: String,
    },
    String {
        text: String,
    },
    Atom {
        formula: String,
    },
}

impl Value {
    fn style(&self) -> VariableStyle {
        match self {
            Value::Index { .. } => VariableStyle::Index,
            Value::Loop { .. } => VariableStyle::Loop,
            Value::Equal { .. } => VariableStyle::Equal,
            Value::String { .. } => VariableStyle::String,
            Value::Atom { .. } => VariableStyle::Atom,
        }
    }

    /// The text of a non-equal value (equal-style ones need evaluating, see `Variables::text`).
    pub(crate) fn current_text(&self) -> String {
        match self {
            Value::Index { values, current } => values[*current].clone(),
            Value::Loop { current, pad, .. } => format!("{:0width$}", current + 1, width = *pad),
            Value::Equal { formula } | Value::Atom { formula } => formula.clone(),
            Value::String { text } => text.clone(),
        }
    }

    /// Moves to the next value; false once the list or loop is exhausted.
    fn advance(&mut self) -> bool {
        match self {
            Value::Index { values, current } => {
                *current += 1;
                *current < values.len()
            }
            Value::Loop { current, last, .. } => {
                *current += 1;
                *current < *last
            }
            Value::Equal { .. } | Value::String { .. } | Value::Atom { .. } => true,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Entry {
    name: String,
    value: Value,
}

/// All variables of a deck, in definition order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Variables {
    entries: Vec<Entry>,
}

impl Variables {
    /// An empty store.
    pub fn new() -> Self {
        Self::default()
    }

    /// Runs a `variable` command; `args` are its words after `variable`.
    ///
    /// As in LIGGGHTS: `index` and `loop` leave an existing variable of the same name untouched
    /// (so `-var` values win); `string` and `equal` replace one of the same style and refuse to
    /// replace another style; `delete` removes one if it exists.
    pub fn define(&mut self, args: &[String]) -> Result<(), String> {
        if args.len() < 2 {
            return Err("Illegal variable command: expected NAME STYLE ARGS".into());
        }
        let (name, style, values) = (args[0].as_str(), args[1].as_str(), &args[2..]);
        let value = match style {
            "delete" => {
                if !values.is_empty() {
                    return Err("Illegal variable command: delete takes no arguments".into());
                }
                self.remove(name);
                return Ok(());
            }
            "index" => {
                if values.is_empty() {
                    return Err("Illegal variable command: index needs at least one value".into());
                }
                if self.contains(name) {
                    return Ok(());
                }
                Value::Index {
                    values: values.to_vec(),
                    current: 0,
                }
            }
            "loop" => {
                // LIGGGHTS returns before even checking the arguments when the name exists.
                if self.contains(name) {
                    return Ok(());
                }
                parse_loop(values)?
            }
            "string" | "equal" | "atom" => {
                let [text] = values else {
                    return Err(format!(
                        "Illegal variable command: {style} takes exactly one argument"
                    ));
                };
                let value = match style {
                    "string" => Value::String { text: text.clone() },
                    "equal" => Value::Equal {
                        formula: text.clone(),
                    },
                    _ => Value::Atom {
                        formula: text.clone(),
                    },
                };
                if let Some(existing) = self.value(name) {
                    if existing.style() != value.style() {
                        return Err(format!(
                            "Cannot redefine variable '{name}' as a different style"
                        ));
                    }
                    self.remove(name);
                }
                value
            }
            _ if UNSUPPORTED_STYLES.contains(&style) => {
                return Err(format!(
                    "variable style '{style}' is not supported by the mini-solver"
                ))
            }
            _ => return Err(format!("Illegal variable command: unknown style '{style}'")),
        };
        check_name(name)?;
        self.entries.push(Entry {
            name: name.to_string(),
            value,
        });
        Ok(())
    }

    /// A `-var NAME V1 [V2 ...]` command-line variable: index style, so that the deck's own
    /// `variable NAME index ...` for the same name is ignored.
    pub fn define_from_command_line(
        &mut self,
        name: &str,
        values: &[String],
    ) -> Result<(), String> {
        let mut args = vec![name.to_string(), "index".to_string()];
        args.extend_from_slice(values);
        self.define(&args)
    }

    /// Runs a `next` command. Returns `true` if any of the variables was exhausted (and so
    /// removed); the interpreter then skips the next `jump`.
    pub fn next(&mut self, names: &[String]) -> Result<bool, String> {
        let Some(first) = names.first() else {
            return Err("Illegal next command: expected at least one variable".into());
        };
        let mut style = None;
        for name in names {
            let Some(value) = self.value(name) else {
                return Err(format!("Invalid variable '{name}' in next command"));
            };
            match style {
                None => style = Some(value.style()),
                Some(style) if style != value.style() => {
                    return Err("All variables in next command must be same style".into())
                }
                Some(_) => {}
            }
        }
        if matches!(
            style,
            Some(VariableStyle::Equal | VariableStyle::String | VariableStyle::Atom)
        ) {
            return Err(format!(
                "Invalid variable style with next command (variable '{first}')"
            ));
        }
        let mut exhausted = false;
        for name in names {
            // A name listed twice was removed by its first occurrence; LIGGGHTS would read
            // freed memory there, here it simply counts as exhausted.
            let Some(index) = self.position(name) else {
                exhausted = true;
                continue;
            };
            if !self.entries[index].value.advance() {
                self.entries.remove(index);
                exhausted = true;
            }
        }
        Ok(exhausted)
    }

    /// Whether a variable called `name` exists.
    pub fn contains(&self, name: &str) -> bool {
        self.position(name).is_some()
    }

    /// The style of variable `name`, if it exists.
    pub fn style(&self, name: &str) -> Option<VariableStyle> {
        self.value(name).map(Value::style)
    }

    /// Names of all variables, in definition order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|entry| entry.name.as_str())
    }

    /// The text `${name}` substitutes: the current index value, the loop counter (zero-padded
    /// with `pad`), the string, or an equal-style formula evaluated now and printed `%.15g`.
    /// `Ok(None)` if there is no such variable.
    pub fn text(&self, name: &str, context: &dyn EvalContext) -> Result<Option<String>, ExprError> {
        match self.value(name) {
            None => Ok(None),
            Some(Value::Equal { formula }) => {
                let value = Evaluator::new(self, context).equal_variable(name, formula)?;
                Ok(Some(format_g(value, 15)))
            }
            Some(Value::Atom { .. }) => Err(ExprError {
                message: format!(
                    "Substitution for illegal variable: '{name}' is atom-style (one value per atom)"
                ),
                formula: format!("${{{name}}}"),
                column: None,
                kind: FormulaKind::Equal,
                via: Vec::new(),
            }),
            Some(other) => Ok(Some(other.current_text())),
        }
    }

    /// The full-precision value of equal-style variable `name`, for hosts that use `v_name` in
    /// fix or compute arguments (LIGGGHTS's `compute_equal`).
    pub fn equal(&self, name: &str, context: &dyn EvalContext) -> Result<f64, ExprError> {
        match self.value(name) {
            Some(Value::Equal { formula }) => {
                Evaluator::new(self, context).equal_variable(name, formula)
            }
            Some(_) => Err(ExprError {
                message: format!("Variable '{name}' is not equal-style"),
                formula: format!("v_{name}"),
                column: None,
                kind: FormulaKind::Equal,
                via: Vec::new(),
            }),
            None => Err(ExprError {
                message: format!("Invalid variable name '{name}' (not defined)"),
                formula: format!("v_{name}"),
                column: None,
                kind: FormulaKind::Equal,
                via: Vec::new(),
            }),
        }
    }

    /// The per-atom values of atom-style variable `name` (LIGGGHTS's `compute_atom`), one per
    /// atom in the engine's order.
    pub fn atom(&self, name: &str, context: &dyn EvalContext) -> Result<Vec<f64>, ExprError> {
        let error = |message: String| ExprError {
            message,
            formula: format!("v_{name}"),
            column: None,
            kind: FormulaKind::Equal,
            via: Vec::new(),
        };
        match self.value(name) {
            Some(Value::Atom { formula }) => {
                Evaluator::new(self, context).atom_variable(name, formula)
            }
            Some(_) => Err(error(format!("Variable '{name}' is not atom-style"))),
            None => Err(error(format!("Invalid variable name '{name}' (not defined)"))),
        }
    }

    pub(crate) fn value(&self, name: &str) -> Option<&Value> {
        self.position(name).map(|index| &self.entries[index].value)
    }

    fn position(&self, name: &str) -> Option<usize> {
        self.entries.iter().position(|entry| entry.name == name)
    }

    fn remove(&mut self, name: &str) {
        if let Some(index) = self.position(name) {
            self.entries.remove(index);
        }
    }
}

/// `loop N [pad]` or `loop N1 N2 [pad]`; `pad` zero-pads values to the width of the last one.
fn parse_loop(values: &[String]) -> Result<Value, String> {
    let words: Vec<&str> = values.iter().map(String::as_str).collect();
    let (first, last, padded) = match words.as_slice() {
        [n] => (1, integer(n)?, false),
        [n, "pad"] => (1, integer(n)?, true),
        [n1, n2] => (integer(n1)?, integer(n2)?, false),
        [n1, n2, "pad"] => (integer(n1)?, integer(n2)?, true),
        _ => return Err("Illegal variable command: loop takes N [pad] or N1 N2 [pad]".into()),
    };
    let single_bound = matches!(words.as_slice(), [_] | [_, "pad"]);
    if single_bound && last <= 0 {
        return Err("Illegal variable command: loop N needs N > 0".into());
    }
    if !single_bound && (first > last || last < 0) {
        return Err("Illegal variable command: loop N1 N2 needs N1 <= N2 and N2 >= 0".into());
    }
    let pad = if padded { last.to_string().len() } else { 0 };
    let Some(current) = first.checked_sub(1) else {
        return Err(format!(
            "Illegal variable command: loop start {first} is out of range"
        ));
    };
    Ok(Value::Loop { current, last, pad })
}

/// An integer argument, as LIGGGHTS's `inumeric` accepts it (digits and signs only).
fn integer(text: &str) -> Result<i64, String> {
    let text = text.strip_suffix('\r').unwrap_or(text);
    let well_formed = !text.is_empty()
        && text
            .chars()
            .all(|c| c.is_ascii_digit() || c == '-' || c == '+');
    match text.parse::<i64>() {
        Ok(value) if well_formed => Ok(value),
        _ => Err(format!(
            "Expected integer parameter in input script, got '{text}'"
        )),
    }
}

fn check_name(name: &str) -> Result<(), String> {
    if name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        Ok(())
    } else {
        Err(format!(
            "Variable name '{name}' must be alphanumeric or underscore characters"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::context::NoEngine;

    fn words(text: &str) -> Vec<String> {
        text.split_whitespace().map(String::from).collect()
    }

    fn text_of(variables: &Variables, name: &str) -> Option<String> {
        variables.text(name, &NoEngine).unwrap()
    }

    #[test]
    fn index_variable_steps_through_values_then_is_removed() {
        let mut variables = Variables::new();
        variables.define(&words("a index x y")).unwrap();
        assert_eq!(text_of(&variables, "a").as_deref(), Some("x"));
        assert!(!variables.next(&words("a")).unwrap());
        assert_eq!(text_of(&variables, "a").as_deref(), Some("y"));
        assert!(variables.next(&words("a")).unwrap());
        assert!(!variables.contains("a"));
    }

    #[test]
    fn loop_variable_forms_and_pad() {
        let mut variables = Variables::new();
        variables.define(&words("n loop 3")).unwrap();
        variables.define(&words("m loop 8 12 pad")).unwrap();
        variables.define(&words("p loop 100 pad")).unwrap();
        assert_eq!(text_of(&variables, "n").as_deref(), Some("1"));
        assert_eq!(text_of(&variables, "m").as_deref(), Some("08"));
        assert_eq!(text_of(&variables, "p").as_deref(), Some("001"));
        assert!(!variables.next(&words("n")).unwrap());
        assert!(!variables.next(&words("n")).unwrap());
        assert_eq!(text_of(&variables, "n").as_deref(), Some("3"));
        assert!(variables.next(&words("n")).unwrap());
    }

    #[test]
    fn loop_arguments_are_checked() {
        let mut variables = Variables::new();
        assert!(variables.define(&words("n loop 0")).is_err());
        assert!(variables.define(&words("n loop 5 2")).is_err());
        assert!(variables
            .define(&words("n loop x"))
            .unwrap_err()
            .contains("Expected integer"));
        assert!(variables.define(&words("n loop 1 2 3 4")).is_err());
    }

    #[test]
    fn command_line_index_is_not_overridden_by_deck() {
        let mut variables = Variables::new();
        variables
            .define_from_command_line("T", &words("300"))
            .unwrap();
        variables.define(&words("T index 100")).unwrap();
        assert_eq!(text_of(&variables, "T").as_deref(), Some("300"));
        assert!(variables
            .define(&words("T equal 5"))
            .unwrap_err()
            .contains("different style"));
    }

    #[test]
    fn string_and_equal_can_be_redefined_in_their_own_style() {
        let mut variables = Variables::new();
        variables.define(&words("s string a")).unwrap();
        variables.define(&words("s string b")).unwrap();
        assert_eq!(text_of(&variables, "s").as_deref(), Some("b"));
        variables.define(&words("e equal 1")).unwrap();
        variables.define(&words("e equal 2")).unwrap();
        assert_eq!(text_of(&variables, "e").as_deref(), Some("2"));
        assert!(variables.define(&words("e string x")).is_err());
    }

    #[test]
    fn unsupported_styles_are_named() {
        let mut variables = Variables::new();
        for style in [
            "file", "atomfile", "python", "getenv", "world", "universe", "uloop",
        ] {
            let error = variables
                .define(&words(&format!("v {style} x")))
                .unwrap_err();
            assert!(
                error.contains("not supported by the mini-solver"),
                "{error}"
            );
        }
        assert!(variables
            .define(&words("v bogus x"))
            .unwrap_err()
            .contains("Illegal variable command"));
    }

    #[test]
    fn wrong_argument_counts_are_errors() {
        let mut variables = Variables::new();
        assert!(variables
            .define(&words("a"))
            .unwrap_err()
            .contains("Illegal variable command"));
        assert!(variables.define(&words("a index")).is_err());
        assert!(variables.define(&words("a equal 1 2")).is_err());
        assert!(variables.define(&words("a string")).is_err());
        assert!(variables.define(&words("a delete x")).is_err());
        assert!(variables
            .next(&[])
            .unwrap_err()
            .contains("Illegal next command"));
        assert!(variables
            .next(&words("nope"))
            .unwrap_err()
            .contains("Invalid variable"));
    }

    #[test]
    fn next_refuses_mixed_and_non_advancing_styles() {
        let mut variables = Variables::new();
        variables.define(&words("a index 1 2")).unwrap();
        variables.define(&words("b loop 2")).unwrap();
        variables.define(&words("e equal 1")).unwrap();
        assert!(variables
            .next(&words("a b"))
            .unwrap_err()
            .contains("same style"));
        assert!(variables
            .next(&words("e"))
            .unwrap_err()
            .contains("Invalid variable style"));
    }

    #[test]
    fn names_must_be_alphanumeric() {
        let mut variables = Variables::new();
        assert!(variables
            .define(&words("a-b index 1"))
            .unwrap_err()
            .contains("alphanumeric"));
        variables.define(&words("a_1 index 1")).unwrap();
    }

    #[test]
    fn delete_removes_and_ignores_missing() {
        let mut variables = Variables::new();
        variables.define(&words("a index 1")).unwrap();
        variables.define(&words("a delete")).unwrap();
        variables.define(&words("a delete")).unwrap();
        assert!(!variables.contains("a"));
    }
}
