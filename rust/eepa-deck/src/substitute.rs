//! `$` substitution, as LIGGGHTS 3.8's `Input::substitute` does it.
//!
//! - `$x` substitutes the variable with the one-character name `x`;
//! - `${name}` substitutes variable `name`;
//! - `$(formula)` evaluates an equal-style formula now and substitutes it printed `%.20g`
//!   (3.8 has `$()` but no `$(formula:format)`);
//! - nothing is substituted between quotes. Single and double quotes are tracked separately and
//!   each toggles on every occurrence, so an apostrophe inside `"..."` stops substitution until
//!   the next apostrophe, exactly as in LIGGGHTS;
//! - substituted text is not scanned again.

use crate::cformat::format_g;
use crate::context::EvalContext;
use crate::expr::evaluate;
use crate::variables::Variables;

/// Substitutes `$x`, `${name}` and `$(formula)` outside quotes in `text`. Hosts call this for
/// strings they substitute at run time (e.g. `fix print`); errors are one-line messages.
pub fn substitute(
    text: &str,
    variables: &Variables,
    context: &dyn EvalContext,
) -> Result<String, String> {
    substitute_reporting(text, variables, context, &mut |_| {})
}

/// [`substitute`], calling `progress` with the whole line after each substitution (LIGGGHTS
/// echoes these partial lines).
pub(crate) fn substitute_reporting(
    text: &str,
    variables: &Variables,
    context: &dyn EvalContext,
    progress: &mut dyn FnMut(&str),
) -> Result<String, String> {
    let mut result = String::with_capacity(text.len());
    let mut in_double_quote = false;
    let mut in_single_quote = false;
    let mut index = 0;
    while let Some(c) = text[index..].chars().next() {
        if c == '$' && !in_double_quote && !in_single_quote {
            let (value, beyond) = expand_at(text, index, variables, context)?;
            result.push_str(&value);
            index = beyond;
            progress(&format!("{result}{}", &text[index..]));
            continue;
        }
        if c == '"' {
            in_double_quote = !in_double_quote;
        } else if c == '\'' {
            in_single_quote = !in_single_quote;
        }
        result.push(c);
        index += c.len_utf8();
    }
    Ok(result)
}

/// The value of the `$` reference starting at byte `dollar` and the index just past it.
fn expand_at(
    text: &str,
    dollar: usize,
    variables: &Variables,
    context: &dyn EvalContext,
) -> Result<(String, usize), String> {
    let after = &text[dollar + 1..];
    if let Some(braced) = after.strip_prefix('{') {
        let Some(close) = braced.find('}') else {
            return Err(format!(
                "Invalid variable name: no closing '}}' in '${}'",
                after
            ));
        };
        let name = &braced[..close];
        let beyond = dollar + 2 + close + 1;
        return Ok((retrieve(name, variables, context)?, beyond));
    }
    if let Some(inner) = after.strip_prefix('(') {
        let Some(close) = matching_paren(inner) else {
            return Err(format!(
                "Invalid immediate variable: no closing ')' in '${after}'"
            ));
        };
        let formula = &inner[..close];
        let value = evaluate(formula, variables, context).map_err(|error| error.to_string())?;
        return Ok((format_g(value, 20), dollar + 2 + close + 1));
    }
    let name_length = after.chars().next().map_or(0, char::len_utf8);
    let name = &after[..name_length];
    Ok((
        retrieve(name, variables, context)?,
        dollar + 1 + name_length,
    ))
}

/// Index of the `)` closing a `(` just before `text`, allowing nested pairs.
fn matching_paren(text: &str) -> Option<usize> {
    let mut level = 0usize;
    for (index, c) in text.char_indices() {
        match c {
            '(' => level += 1,
            ')' if level == 0 => return Some(index),
            ')' => level -= 1,
            _ => {}
        }
    }
    None
}

fn retrieve(
    name: &str,
    variables: &Variables,
    context: &dyn EvalContext,
) -> Result<String, String> {
    match variables.text(name, context) {
        Ok(Some(value)) => Ok(value),
        Ok(None) => Err(format!("Substitution for illegal variable '{name}'")),
        Err(error) => Err(error.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::context::NoEngine;

    fn store(definitions: &[&str]) -> Variables {
        let mut variables = Variables::new();
        for definition in definitions {
            let args: Vec<String> = definition.split_whitespace().map(String::from).collect();
            variables.define(&args).unwrap();
        }
        variables
    }

    fn run(text: &str, variables: &Variables) -> Result<String, String> {
        substitute(text, variables, &NoEngine)
    }

    #[test]
    fn single_char_braced_and_immediate_forms() {
        let variables = store(&["a index 7", "name string hello", "r equal 1/3"]);
        assert_eq!(run("x $a y", &variables).unwrap(), "x 7 y");
        assert_eq!(
            run("$ab", &variables).unwrap(),
            "7b",
            "$x takes one character"
        );
        assert_eq!(run("${name}!", &variables).unwrap(), "hello!");
        assert_eq!(run("${r}", &variables).unwrap(), "0.333333333333333");
        assert_eq!(run("$(1/3)", &variables).unwrap(), "0.33333333333333331483");
        assert_eq!(run("$((1+2)*2)", &variables).unwrap(), "6");
        assert_eq!(run("$(v_a*2)", &variables).unwrap(), "14");
    }

    #[test]
    fn quotes_prevent_substitution() {
        let variables = store(&["a index 7"]);
        assert_eq!(
            run("print \"$a\" '${a}' $a", &variables).unwrap(),
            "print \"$a\" '${a}' 7"
        );
    }

    #[test]
    fn apostrophe_inside_double_quotes_keeps_substitution_off() {
        // LIGGGHTS toggles each quote kind on its own, so after "it's" the single-quote state
        // is still open and $a stays literal.
        let variables = store(&["a index 7"]);
        assert_eq!(run("\"it's\" $a", &variables).unwrap(), "\"it's\" $a");
    }

    #[test]
    fn substituted_text_is_not_rescanned() {
        let variables = store(&["a string $b", "b index 1"]);
        assert_eq!(run("${a}", &variables).unwrap(), "$b");
    }

    #[test]
    fn bad_references_are_errors() {
        let variables = store(&[]);
        assert!(run("${nope}", &variables)
            .unwrap_err()
            .contains("Substitution for illegal variable 'nope'"));
        assert!(run("$q", &variables)
            .unwrap_err()
            .contains("illegal variable 'q'"));
        assert!(run("ends with $", &variables)
            .unwrap_err()
            .contains("illegal variable ''"));
        assert!(run("${open", &variables)
            .unwrap_err()
            .contains("Invalid variable name"));
        assert!(run("$(1+(2)", &variables)
            .unwrap_err()
            .contains("Invalid immediate variable"));
        assert!(run("$(1/0)", &variables)
            .unwrap_err()
            .contains("Divide by 0"));
    }
}
