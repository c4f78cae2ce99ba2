//! `if` conditions, read as LIGGGHTS 3.8's `Variable::evaluate_boolean` reads them.
//!
//! Only numbers (a leading `-` belongs to the number), parentheses, `!`, comparisons
//! (`< <= > >= == !=`) and logic (`&& ||`) are allowed, with the precedence and left
//! associativity of equal-style formulas. 3.8 has no string comparison and no arithmetic here:
//! `"${a} == yes"` and `"1+1 > 1"` are "Invalid Boolean syntax in if command". A condition that
//! needs arithmetic uses `$(...)` or an equal-style variable substituted into it.

use crate::cformat::is_c_space;
use crate::expr::{BinaryOp, ExprError, FormulaKind};

/// Deepest parenthesis / `!` nesting accepted.
const MAX_NESTING: usize = 100;

/// Evaluates an `if` condition (already substituted) to 1 or 0, or to the number itself when
/// the condition is a bare number (LIGGGHTS tests it against 0).
pub fn evaluate_boolean(condition: &str) -> Result<f64, ExprError> {
    let mut reader = BooleanReader {
        text: condition,
        bytes: condition.as_bytes(),
        pos: 0,
        nesting: 0,
    };
    let value = reader.expression(1)?;
    reader.skip_space();
    if reader.pos < reader.bytes.len() {
        return Err(reader.error("Invalid Boolean syntax"));
    }
    Ok(value)
}

struct BooleanReader<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
    nesting: usize,
}

impl BooleanReader<'_> {
    fn error(&self, message: &str) -> ExprError {
        ExprError {
            message: message.to_string(),
            formula: self.text.to_string(),
            column: Some(self.pos + 1),
            kind: FormulaKind::Boolean,
            via: Vec::new(),
        }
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
        if self.nesting > MAX_NESTING {
            return Err(self.error("condition nested too deeply"));
        }
        Ok(())
    }

    fn expression(&mut self, min_precedence: u8) -> Result<f64, ExprError> {
        self.enter()?;
        let mut left = self.operand()?;
        loop {
            self.skip_space();
            let Some((op, length)) = read_boolean_op(&self.bytes[self.pos..]) else {
                break;
            };
            if op.precedence() < min_precedence {
                break;
            }
            self.pos += length;
            let right = self.expression(op.precedence() + 1)?;
            left = apply(op, left, right);
        }
        self.nesting -= 1;
        Ok(left)
    }

    fn operand(&mut self) -> Result<f64, ExprError> {
        self.skip_space();
        match self.peek() {
            Some(b'!') if self.bytes.get(self.pos + 1) != Some(&b'=') => {
                self.pos += 1;
                self.enter()?;
                let value = self.operand()?;
                self.nesting -= 1;
                Ok(if value == 0.0 { 1.0 } else { 0.0 })
            }
            Some(b'(') => {
                self.pos += 1;
                let value = self.expression(1)?;
                self.skip_space();
                if self.peek() != Some(b')') {
                    return Err(self.error("Invalid Boolean syntax"));
                }
                self.pos += 1;
                Ok(value)
            }
            Some(b) if b.is_ascii_digit() || b == b'.' || b == b'-' => self.number(),
            _ => Err(self.error("Invalid Boolean syntax")),
        }
    }

    /// An optional `-`, digits and dots, then an optional exponent.
    fn number(&mut self) -> Result<f64, ExprError> {
        let start = self.pos;
        self.pos += 1;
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
        self.text[start..self.pos].parse::<f64>().map_err(|_| {
            let mut error = self.error("Invalid Boolean syntax: malformed number");
            error.column = Some(start + 1);
            error
        })
    }
}

/// Comparison and logic operators only; arithmetic operators are not operators here.
fn read_boolean_op(text: &[u8]) -> Option<(BinaryOp, usize)> {
    let op = match (text.first()?, text.get(1)) {
        (b'|', Some(b'|')) => (BinaryOp::Or, 2),
        (b'&', Some(b'&')) => (BinaryOp::And, 2),
        (b'=', Some(b'=')) => (BinaryOp::Eq, 2),
        (b'!', Some(b'=')) => (BinaryOp::Ne, 2),
        (b'<', Some(b'=')) => (BinaryOp::Le, 2),
        (b'>', Some(b'=')) => (BinaryOp::Ge, 2),
        (b'<', _) => (BinaryOp::Lt, 1),
        (b'>', _) => (BinaryOp::Gt, 1),
        _ => return None,
    };
    Some(op)
}

fn apply(op: BinaryOp, left: f64, right: f64) -> f64 {
    let result = match op {
        BinaryOp::Or => left != 0.0 || right != 0.0,
        BinaryOp::And => left != 0.0 && right != 0.0,
        BinaryOp::Eq => left == right,
        BinaryOp::Ne => left != right,
        BinaryOp::Lt => left < right,
        BinaryOp::Le => left <= right,
        BinaryOp::Gt => left > right,
        BinaryOp::Ge => left >= right,
        _ => unreachable!("read_boolean_op yields comparison and logic operators only"),
    };
    if result {
        1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comparisons_and_logic_give_one_or_zero() {
        assert_eq!(evaluate_boolean("3 > 2").unwrap(), 1.0);
        assert_eq!(evaluate_boolean("3 <= 2").unwrap(), 0.0);
        assert_eq!(evaluate_boolean("1 == 1 && 2 != 2").unwrap(), 0.0);
        assert_eq!(evaluate_boolean("1 == 1 || 2 != 2").unwrap(), 1.0);
        assert_eq!(evaluate_boolean("!(1 > 2)").unwrap(), 1.0);
        assert_eq!(evaluate_boolean("-1.5e-3 < 0").unwrap(), 1.0);
        assert_eq!(evaluate_boolean("5").unwrap(), 5.0);
    }

    #[test]
    fn precedence_puts_comparison_below_logic() {
        // `0 < 1 == 1` is `(0 < 1) == 1` because `<` binds tighter than `==`.
        assert_eq!(evaluate_boolean("0 < 1 == 1").unwrap(), 1.0);
        assert_eq!(evaluate_boolean("1 || 0 && 0").unwrap(), 1.0);
    }

    #[test]
    fn boolean_with_arithmetic_is_invalid_syntax() {
        for condition in [
            "1+1 > 1",
            "2*3 == 6",
            "3 - 2",
            "v_a > 1",
            "abc == abc",
            "1 = 1",
            "()",
        ] {
            let error = evaluate_boolean(condition).unwrap_err();
            assert!(
                error.to_string().starts_with("Invalid Boolean syntax"),
                "{condition}: {error}"
            );
            assert!(error.to_string().contains("in if command"), "{error}");
        }
    }
}
