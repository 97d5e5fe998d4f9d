//! Field values as Nastran writes them: integers, reals with the Nastran exponent forms
//! (`1.5+6`, `8.7172-6`, `.83+5`, `1.-3`, `1.5D+3`), and names.

use crate::card::Field;

/// Parse one field's text (already trimmed). `Err` says what is wrong.
pub fn parse_field(text: &str) -> Result<Field, String> {
    let t = text.trim();
    if t.is_empty() {
        return Ok(Field::Blank);
    }
    let first = t.as_bytes()[0];
    let unsigned = t.trim_start_matches(['+', '-']);
    if ["NAN", "INF", "INFINITY", "NAN.0", "INF.", "INF.0"]
        .iter()
        .any(|w| unsigned.eq_ignore_ascii_case(w))
    {
        return Err(format!(
            "'{t}' is not a finite number (NaN and infinity are not allowed)"
        ));
    }
    if first.is_ascii_alphabetic() {
        if t.chars().all(|c| c.is_ascii_alphanumeric() || "_-.+*()/=".contains(c)) {
            return Ok(Field::Str(t.to_ascii_uppercase()));
        }
        return Err(format!("'{t}' is not a valid name"));
    }
    if !(first.is_ascii_digit() || first == b'+' || first == b'-' || first == b'.') {
        return Err(format!("'{t}' is neither a number nor a name"));
    }
    let body = t.strip_prefix(['+', '-']).unwrap_or(t);
    if !body.is_empty() && body.bytes().all(|b| b.is_ascii_digit()) {
        return t
            .parse::<i64>()
            .map(Field::Int)
            .map_err(|_| format!("integer '{t}' is out of range (|n| < 9.2e18)"));
    }
    parse_real(t).map(Field::Real)
}

/// Parse a Nastran real.
pub fn parse_real(t: &str) -> Result<f64, String> {
    // Plain decimals (`-25.03`, `.5`, `7.`) read as they stand: what the general path below
    // does with them too, without its copies.
    let digits = t.strip_prefix(['+', '-']).unwrap_or(t);
    if digits.contains('.') && digits.bytes().all(|b| b.is_ascii_digit() || b == b'.') {
        let v: f64 = digits
            .parse()
            .map_err(|_| format!("'{t}' is not a valid real number"))?;
        if !v.is_finite() {
            return Err(format!("real '{t}' overflows a double (|x| < 1.8e308)"));
        }
        return Ok(if t.starts_with('-') { -v } else { v });
    }
    let up = t.to_ascii_uppercase().replace('D', "E");
    let (sign, rest) = match up.as_bytes().first() {
        Some(b'-') => ("-", &up[1..]),
        Some(b'+') => ("", &up[1..]),
        _ => ("", &up[..]),
    };
    if !rest.contains('.') && !rest.contains('E') {
        return Err(format!(
            "'{t}' is not a number: a real needs a decimal point (1.5+6) or an E exponent"
        ));
    }
    // Find an exponent: an explicit E, or a sign after the mantissa (1.5+6).
    let normalised = if rest.contains('E') {
        format!("{sign}{rest}")
    } else if let Some(p) = rest[1.min(rest.len())..].find(['+', '-']).map(|p| p + 1) {
        format!("{sign}{}E{}", &rest[..p], &rest[p..])
    } else {
        format!("{sign}{rest}")
    };
    if normalised.contains("NAN") || normalised.contains("INF") {
        return Err(format!(
            "'{t}' is not a finite number (NaN and infinity are not allowed)"
        ));
    }
    let v: f64 = normalised
        .parse()
        .map_err(|_| format!("'{t}' is not a valid real number"))?;
    if !v.is_finite() {
        return Err(format!("real '{t}' overflows a double (|x| < 1.8e308)"));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Nastran's real forms (MSC Quick Reference Guide, "Format of Bulk Data Entries").
    #[test]
    fn nastran_reals() {
        let cases = [
            ("1.5+6", 1.5e6),
            ("8.7172-6", 8.7172e-6),
            (".83+5", 0.83e5),
            ("1.-3", 1e-3),
            ("1.5D+3", 1.5e3),
            ("-2.5E-2", -2.5e-2),
            ("10.5+6", 10.5e6),
            ("2.52-4", 2.52e-4),
            ("-.5", -0.5),
            ("7.", 7.0),
            ("1.E5", 1e5),
        ];
        for (s, v) in cases {
            match parse_field(s) {
                Ok(Field::Real(x)) => assert!((x - v).abs() <= 1e-15 * v.abs(), "{s}: {x}"),
                other => panic!("{s}: {other:?}"),
            }
        }
        assert_eq!(parse_field("123"), Ok(Field::Int(123)));
        assert_eq!(parse_field("-7"), Ok(Field::Int(-7)));
        assert_eq!(parse_field("thru"), Ok(Field::Str("THRU".into())));
        assert!(parse_field("1.0+400").is_err());
        assert!(parse_field("1+5").is_err(), "a real without a decimal point");
        assert!(parse_field("#x").is_err());
        assert!(parse_field("99999999999999999999").is_err());
    }
}
