//! The few C library behaviours LAMMPS relies on when it turns numbers into text and back:
//! the `printf` conversions (`%g`, `%.Ng`, `%e`, `%f`, `%d`), `atof` and `isspace`. Matching
//! them keeps substituted values byte-identical to what LIGGGHTS writes into a command line,
//! and the mini-solver's thermo lines, dumps and data files byte-identical to LIGGGHTS' own
//! (eepa-dem prints through these functions, so there is one implementation of each).

/// C `isspace` in the "C" locale: space, \t, \n, \v, \f, \r.
pub fn is_c_space(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\n' | '\x0b' | '\x0c' | '\r')
}

/// `value` formatted as C's `%.{precision}g` (glibc output, e.g. `1e-06`, `0.5`, `3`, `inf`).
pub fn format_g(value: f64, precision: usize) -> String {
    if value.is_nan() {
        return if value.is_sign_negative() {
            "-nan".into()
        } else {
            "nan".into()
        };
    }
    if value.is_infinite() {
        return if value < 0.0 {
            "-inf".into()
        } else {
            "inf".into()
        };
    }
    // %g with precision 0 behaves as precision 1.
    let significant = precision.max(1);
    // The decimal exponent after rounding to `significant` digits decides the style (C99 7.19.6.1).
    let scientific = format!("{:.*e}", significant - 1, value);
    let (mantissa, exponent) = scientific
        .split_once('e')
        .expect("`{:e}` output always has an exponent");
    let exponent: i32 = exponent.parse().expect("`{:e}` exponent is an integer");
    if exponent < -4 || exponent >= significant as i32 {
        let sign = if exponent < 0 { '-' } else { '+' };
        format!(
            "{}e{}{:02}",
            trim_fraction_zeros(mantissa),
            sign,
            exponent.unsigned_abs()
        )
    } else {
        let decimals = (significant as i32 - 1 - exponent) as usize;
        trim_fraction_zeros(&format!("{value:.decimals$}")).to_string()
    }
}

/// `%g` drops trailing zeros of the fraction and a trailing decimal point.
fn trim_fraction_zeros(number: &str) -> &str {
    if number.contains('.') {
        number.trim_end_matches('0').trim_end_matches('.')
    } else {
        number
    }
}

/// `value` formatted as C's `%.{precision}e` (glibc output: at least two exponent digits,
/// `1.500000e-05`; `inf`/`nan` as `%g` writes them).
pub fn format_e(value: f64, precision: usize) -> String {
    if !value.is_finite() {
        return format_g(value, 6);
    }
    let scientific = format!("{:.*e}", precision, value);
    let (mantissa, exponent) = scientific
        .split_once('e')
        .expect("`{:e}` output always has an exponent");
    let exponent: i32 = exponent.parse().expect("`{:e}` exponent is an integer");
    let sign = if exponent < 0 { '-' } else { '+' };
    format!("{mantissa}e{sign}{:02}", exponent.unsigned_abs())
}

/// One printf conversion spec such as `%14.8g`, `%.17g`, `%-8d`, `%g`, `%e`, `%f` applied to
/// `value` (the conversions LIGGGHTS' `thermo_modify format` and `dump_modify format` decks
/// use). Integers (`d`, `i`, `u`, with or without `l`) take the value's integer part; the `+`,
/// space and `0` flags are accepted and ignored.
pub fn format_spec(spec: &str, value: f64) -> Result<String, String> {
    let body = spec
        .strip_prefix('%')
        .ok_or_else(|| format!("format '{spec}' does not start with %"))?;
    let conversion = body
        .chars()
        .last()
        .ok_or_else(|| format!("format '{spec}' is empty"))?;
    let flags = body[..body.len() - conversion.len_utf8()].trim_end_matches('l');
    let left = flags.starts_with('-');
    let flags = flags.trim_start_matches(['-', '+', ' ', '0']);
    let (width, precision) = match flags.split_once('.') {
        Some((w, p)) => (
            w,
            Some(
                p.parse::<usize>()
                    .map_err(|_| format!("bad precision in '{spec}'"))?,
            ),
        ),
        None => (flags, None),
    };
    let width: usize = if width.is_empty() {
        0
    } else {
        width
            .parse()
            .map_err(|_| format!("bad width in '{spec}'"))?
    };
    let text = match conversion {
        'g' | 'G' => format_g(value, precision.unwrap_or(6)),
        'e' | 'E' => format_e(value, precision.unwrap_or(6)),
        'f' | 'F' => format!("{:.*}", precision.unwrap_or(6), value),
        'd' | 'i' | 'u' => format!("{}", value as i64),
        other => return Err(format!("format conversion '%{other}' is not supported")),
    };
    Ok(if left {
        format!("{text:<width$}")
    } else {
        format!("{text:>width$}")
    })
}

/// C `atof`: the longest leading decimal number in `text` (after leading whitespace), 0 if none.
///
/// LAMMPS reads index, loop and string variables referenced as `v_name` this way, so
/// `v_name` of a variable holding `abc` is 0 and of `3.5mm` is 3.5.
pub fn atof(text: &str) -> f64 {
    let text = text.trim_start_matches(is_c_space);
    let bytes = text.as_bytes();
    let mut end = 0;
    if matches!(bytes.first(), Some(b'+' | b'-')) {
        end = 1;
    }
    let rest = &text[end..];
    for word in ["infinity", "inf", "nan"] {
        if rest.len() >= word.len() && rest[..word.len()].eq_ignore_ascii_case(word) {
            let magnitude = if word == "nan" {
                f64::NAN
            } else {
                f64::INFINITY
            };
            return if bytes[0] == b'-' {
                -magnitude
            } else {
                magnitude
            };
        }
    }
    let digits_from = |start: usize| {
        bytes[start..]
            .iter()
            .take_while(|b| b.is_ascii_digit())
            .count()
    };
    let integer_digits = digits_from(end);
    end += integer_digits;
    let mut fraction_digits = 0;
    if bytes.get(end) == Some(&b'.') {
        fraction_digits = digits_from(end + 1);
        end += 1 + fraction_digits;
    }
    if integer_digits + fraction_digits == 0 {
        return 0.0;
    }
    if matches!(bytes.get(end), Some(b'e' | b'E')) {
        let mut exponent_end = end + 1;
        if matches!(bytes.get(exponent_end), Some(b'+' | b'-')) {
            exponent_end += 1;
        }
        let exponent_digits = digits_from(exponent_end);
        if exponent_digits > 0 {
            end = exponent_end + exponent_digits;
        }
    }
    text[..end].parse().unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_g_matches_glibc_for_typical_values() {
        assert_eq!(format_g(3.0, 15), "3");
        assert_eq!(format_g(0.5, 15), "0.5");
        assert_eq!(format_g(1e-6, 15), "1e-06");
        assert_eq!(format_g(1.5e-5, 15), "1.5e-05");
        assert_eq!(format_g(0.0001, 15), "0.0001");
        assert_eq!(format_g(1e15, 15), "1e+15");
        assert_eq!(format_g(123456789012345.0, 15), "123456789012345");
        assert_eq!(format_g(0.1 + 0.2, 15), "0.3");
        assert_eq!(format_g(0.1, 20), "0.10000000000000000555");
        assert_eq!(format_g(-2.5, 15), "-2.5");
        assert_eq!(format_g(-0.0, 15), "-0");
        assert_eq!(format_g(1e100, 20), "1.0000000000000000159e+100");
        assert_eq!(format_g(f64::INFINITY, 15), "inf");
        // Rounding that carries into a new digit changes the exponent: 9.99..e-5 -> 0.0001.
        assert_eq!(
            format_g(f64::from_bits(0.0001f64.to_bits() - 1), 15),
            "0.0001"
        );
    }

    #[test]
    fn format_g_matches_glibc_at_output_precisions() {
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
    fn format_e_writes_two_exponent_digits_like_glibc() {
        assert_eq!(format_e(1.5e-5, 6), "1.500000e-05");
        assert_eq!(format_e(123.0, 3), "1.230e+02");
        assert_eq!(format_e(0.0, 2), "0.00e+00");
        assert_eq!(format_e(1e100, 1), "1.0e+100");
        assert_eq!(format_e(f64::NEG_INFINITY, 6), "-inf");
    }

    #[test]
    fn format_spec_pads_and_converts_like_printf() {
        assert_eq!(
            format_spec("%14.8g", 4.203297e-11).unwrap(),
            "  4.203297e-11"
        );
        assert_eq!(format_spec("%8d", 1000.0).unwrap(), "    1000");
        assert_eq!(format_spec("%-6ld", 42.9).unwrap(), "42    ");
        assert_eq!(format_spec("%.17g", 0.1).unwrap(), "0.10000000000000001");
        assert_eq!(format_spec("%.3f", 2.0).unwrap(), "2.000");
        assert_eq!(
            format_spec("%s", 1.0).unwrap_err(),
            "format conversion '%s' is not supported"
        );
        assert_eq!(
            format_spec("8d", 1.0).unwrap_err(),
            "format '8d' does not start with %"
        );
    }

    #[test]
    fn atof_reads_leading_number_like_c() {
        assert_eq!(atof("3.5mm"), 3.5);
        assert_eq!(atof("  -2e3x"), -2000.0);
        assert_eq!(atof("1e"), 1.0);
        assert_eq!(atof("abc"), 0.0);
        assert_eq!(atof(".5"), 0.5);
        assert_eq!(atof("5."), 5.0);
        assert_eq!(atof("-"), 0.0);
        assert_eq!(atof("inf"), f64::INFINITY);
    }
}
