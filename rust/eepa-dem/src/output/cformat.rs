//! C printf conversions LIGGGHTS' output uses (`%g`, `%.Ng`, `%e`, `%f`, `%d`), so numbers
//! print as LIGGGHTS prints them.

/// `%.{precision}g` (precision 0 counts as 1).
pub fn format_g(value: f64, precision: usize) -> String {
    if value.is_nan() {
        return if value.is_sign_negative() { "-nan".into() } else { "nan".into() };
    }
    if value.is_infinite() {
        return if value < 0.0 { "-inf".into() } else { "inf".into() };
    }
    let p = precision.max(1);
    if value == 0.0 {
        return if value.is_sign_negative() { "-0".into() } else { "0".into() };
    }
    // Exponent after rounding to p significant digits.
    let sci = format!("{:.*e}", p - 1, value);
    let (mantissa, exp) = sci.split_once('e').expect("exponent");
    let exp: i32 = exp.parse().expect("exponent digits");
    if exp < -4 || exp >= p as i32 {
        let mantissa = strip_zeros(mantissa);
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{mantissa}e{sign}{:02}", exp.abs())
    } else {
        let decimals = (p as i32 - 1 - exp).max(0) as usize;
        strip_zeros(&format!("{value:.decimals$}")).to_string()
    }
}

fn strip_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// `%.{precision}e`.
pub fn format_e(value: f64, precision: usize) -> String {
    if !value.is_finite() {
        return format_g(value, 6);
    }
    let sci = format!("{:.*e}", precision, value);
    let (mantissa, exp) = sci.split_once('e').expect("exponent");
    let exp: i32 = exp.parse().expect("exponent digits");
    let sign = if exp < 0 { '-' } else { '+' };
    format!("{mantissa}e{sign}{:02}", exp.abs())
}

/// Apply one printf conversion spec such as `%14.8g`, `%.17g`, `%8d`, `%g`, `%e`, `%f` to a
/// value. Integers (`d`, `i`, `ld`) take the value's integer part.
pub fn format_spec(spec: &str, value: f64) -> Result<String, String> {
    let body = spec.strip_prefix('%').ok_or_else(|| format!("format '{spec}' does not start with %"))?;
    let conv = body.chars().last().ok_or_else(|| format!("format '{spec}' is empty"))?;
    let mut flags = &body[..body.len() - conv.len_utf8()];
    flags = flags.trim_end_matches('l');
    let left = flags.starts_with('-');
    let flags = flags.trim_start_matches(['-', '+', ' ', '0']);
    let (width, precision) = match flags.split_once('.') {
        Some((w, p)) => (w, Some(p.parse::<usize>().map_err(|_| format!("bad precision in '{spec}'"))?)),
        None => (flags, None),
    };
    let width: usize = if width.is_empty() { 0 } else { width.parse().map_err(|_| format!("bad width in '{spec}'"))? };
    let text = match conv {
        'g' | 'G' => format_g(value, precision.unwrap_or(6)),
        'e' | 'E' => format_e(value, precision.unwrap_or(6)),
        'f' | 'F' => format!("{:.*}", precision.unwrap_or(6), value),
        'd' | 'i' | 'u' => format!("{}", value as i64),
        other => return Err(format!("format conversion '%{other}' is not supported")),
    };
    Ok(if left { format!("{text:<width$}") } else { format!("{text:>width$}") })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g_matches_c() {
        assert_eq!(format_g(5.6941367e-09, 8), "5.6941367e-09");
        assert_eq!(format_g(0.05, 17), "0.050000000000000003");
        assert_eq!(format_g(100.0, 6), "100");
        assert_eq!(format_g(1e6, 6), "1e+06");
        assert_eq!(format_g(123456.0, 6), "123456");
        assert_eq!(format_g(0.0001, 6), "0.0001");
        assert_eq!(format_g(0.00001234, 3), "1.23e-05");
        assert_eq!(format_g(-2.5, 8), "-2.5");
        assert_eq!(format_g(0.0, 8), "0");
        assert_eq!(format_g(9.9999999e-5, 3), "0.0001");
    }

    #[test]
    fn specs() {
        assert_eq!(format_spec("%14.8g", 4.203297e-11).unwrap(), "  4.203297e-11");
        assert_eq!(format_spec("%8d", 1000.0).unwrap(), "    1000");
        assert_eq!(format_spec("%.17g", 0.1).unwrap(), "0.10000000000000001");
    }
}
