//! The few C library behaviours LAMMPS relies on when it turns numbers into text and back:
//! `printf("%.Ng")`, `atof` and `isspace`. Matching them keeps substituted values byte-identical
//! to what LIGGGHTS writes into a command line.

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
