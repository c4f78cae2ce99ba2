//! Small argument parsers shared by the commands, each returning a one-line reason on failure.

/// A floating-point argument, as LAMMPS' `force->numeric` accepts it: digits, sign, '.', 'e'.
pub fn number(text: &str, what: &str) -> Result<f64, String> {
    let ok_chars = !text.is_empty() && text.chars().all(|c| c.is_ascii_digit() || "+-.eE".contains(c));
    match text.parse::<f64>() {
        Ok(v) if ok_chars && v.is_finite() => Ok(v),
        _ => Err(format!("expected a number for {what}, got '{text}'")),
    }
}

/// An integer argument.
pub fn integer(text: &str, what: &str) -> Result<i64, String> {
    text.parse::<i64>().map_err(|_| format!("expected an integer for {what}, got '{text}'"))
}

/// A positive integer argument (≥ 1).
pub fn positive(text: &str, what: &str) -> Result<usize, String> {
    match integer(text, what)? {
        n if n >= 1 => Ok(n as usize),
        n => Err(format!("{what} must be >= 1, got {n}")),
    }
}

/// The value after keyword `args[i]`.
pub fn expect_keyword_value(args: &[String], i: usize) -> Result<&str, String> {
    args.get(i + 1).map(|s| s.as_str()).ok_or_else(|| format!("keyword '{}' needs a value", args[i]))
}

/// `on`/`off` (also `yes`/`no`).
pub fn on_off(text: &str, what: &str) -> Result<bool, String> {
    match text {
        "on" | "yes" => Ok(true),
        "off" | "no" => Ok(false),
        _ => Err(format!("expected 'on' or 'off' for {what}, got '{text}'")),
    }
}

/// `yes`/`no` after keyword `args[i]`.
pub fn yes_no(args: &[String], i: usize) -> Result<bool, String> {
    match expect_keyword_value(args, i)? {
        "yes" => Ok(true),
        "no" => Ok(false),
        other => Err(format!("expecting 'yes' or 'no' after '{}', got '{other}'", args[i])),
    }
}

/// Three numbers starting at `args[i]`.
pub fn vec3(args: &[String], i: usize, what: &str) -> Result<[f64; 3], String> {
    if args.len() < i + 3 {
        return Err(format!("{what} needs 3 numbers"));
    }
    Ok([number(&args[i], what)?, number(&args[i + 1], what)?, number(&args[i + 2], what)?])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_follow_lammps_rules() {
        assert_eq!(number("1e-6", "dt").unwrap(), 1e-6);
        assert!(number("1e-6x", "dt").is_err());
        assert!(number("nan", "dt").is_err());
        assert!(number("", "dt").unwrap_err().contains("dt"));
    }
}
