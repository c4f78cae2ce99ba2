//! Recursion limits: hostile formulas and decks end in an error, never in a stack overflow.
//! These run on the 2 MB stack of a test thread in a debug build, the tightest place a
//! caller is likely to use the crate.

use eepa_deck::{evaluate_boolean, NoEngine, Variables};

/// A chain of `levels` equal-style variables, each adding `terms` ones to the next, ending in
/// a formula with `parens` nested parentheses around `unary` minus signs and a 1.
fn chain_value(levels: usize, terms: usize, parens: usize, unary: usize) -> Result<f64, String> {
    let mut variables = Variables::new();
    for index in 0..levels {
        let formula = format!("v_v{}{}", index + 1, "+1".repeat(terms));
        variables
            .define(&[format!("v{index}"), "equal".into(), formula])
            .unwrap();
    }
    let innermost = format!(
        "{}{}1{}",
        "(".repeat(parens),
        "-".repeat(unary),
        ")".repeat(parens)
    );
    variables
        .define(&[format!("v{levels}"), "equal".into(), innermost])
        .unwrap();
    variables
        .equal("v0", &NoEngine)
        .map_err(|error| error.message)
}

#[test]
fn deepest_accepted_variable_chain_evaluates_within_a_test_thread_stack() {
    // 15 levels of 17-deep trees plus 99 nested parentheses: just inside every limit.
    assert_eq!(chain_value(15, 16, 99, 0), Ok(241.0));
}

#[test]
fn chains_past_the_evaluation_budget_are_errors() {
    let error = chain_value(15, 16, 0, 98).unwrap_err();
    assert!(error.contains("nested too deeply"), "{error}");
    let error = chain_value(1, 250, 0, 0).unwrap_err();
    assert!(error.contains("nested too deeply"), "{error}");
    let error = chain_value(30, 1, 0, 0).unwrap_err();
    assert!(error.contains("nested deeper than 16"), "{error}");
}

#[test]
fn deeply_nested_if_condition_is_an_error() {
    let condition = format!("{}1{}", "(".repeat(10_000), ")".repeat(10_000));
    assert!(evaluate_boolean(&condition).is_err());
    assert!(evaluate_boolean(&"!".repeat(10_000)).is_err());
    let ok = format!("{}1 > 0{}", "(".repeat(50), ")".repeat(50));
    assert_eq!(evaluate_boolean(&ok).unwrap(), 1.0);
}
