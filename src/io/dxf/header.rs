//! The header's `$INSUNITS` as written in the file.
//!
//! The `dxf` crate reads a `$INSUNITS` value outside its table as `Unitless`, so the loader
//! reads the values itself to refuse them: in a text file, the value of every group-70 pair
//! after a `9 / $INSUNITS` pair (until the next group 0 or 9, as the crate reads header
//! variables); in a binary file, the 16-bit value after each `$INSUNITS` name.

/// The sentinel that starts a binary DXF file.
const BINARY_SENTINEL: &[u8] = b"AutoCAD Binary DXF\r\n\x1a\0";

/// The largest `$INSUNITS` value of the AutoCAD table (24, US survey miles).
const MAX_INSUNITS: i64 = 24;

/// The first `$INSUNITS` value in `bytes` that is not an integer from 0 to 24, as written
/// (trimmed, and cut to 32 characters); `None` when every value is one, or when there is
/// none.
pub(super) fn bad_insunits(bytes: &[u8]) -> Option<String> {
    match bytes.strip_prefix(BINARY_SENTINEL) {
        Some(rest) => binary_values(rest)
            .into_iter()
            .find(|v| !(0..=MAX_INSUNITS).contains(&i64::from(*v)))
            .map(|v| v.to_string()),
        None => text_values(bytes)
            .into_iter()
            .find(|v| !in_table(v))
            .map(|v| v.chars().take(32).collect()),
    }
}

/// Whether a text value is a unit of the table: a number with an integer value from 0 to 24
/// (`4` or `4.0`; the crate reads shorts as numbers and truncates them).
fn in_table(v: &str) -> bool {
    v.parse::<f64>()
        .is_ok_and(|x| x.fract() == 0.0 && (0.0..=MAX_INSUNITS as f64).contains(&x))
}

/// The `$INSUNITS` values of a text file, trimmed.
fn text_values(bytes: &[u8]) -> Vec<String> {
    let bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    let mut lines = bytes
        .split(|&b| b == b'\n')
        .map(|l| String::from_utf8_lossy(l.trim_ascii()).into_owned());
    let mut values = Vec::new();
    let mut in_insunits = false;
    while let (Some(code), Some(value)) = (lines.next(), lines.next()) {
        match code.as_str() {
            "0" | "9" => in_insunits = code == "9" && value == "$INSUNITS",
            "70" if in_insunits => values.push(value),
            _ => {}
        }
    }
    values
}

/// The `$INSUNITS` values of a binary file (after the sentinel): group codes are two bytes
/// from R13 on (the file then starts with the two zero bytes of group 0), one byte before.
fn binary_values(rest: &[u8]) -> Vec<i16> {
    let name = b"$INSUNITS\0";
    let code: &[u8] = if rest.starts_with(&[0, 0]) {
        &[70, 0]
    } else {
        &[70]
    };
    let mut values = Vec::new();
    let mut at = 0;
    while let Some(i) = rest[at..].windows(name.len()).position(|w| w == name) {
        at += i + name.len();
        if let Some([lo, hi]) = rest[at..]
            .strip_prefix(code)
            .and_then(|v| v.first_chunk::<2>())
        {
            values.push(i16::from_le_bytes([*lo, *hi]));
        }
    }
    values
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_values_are_read_after_the_variable_name() {
        let file = b"  0\r\nSECTION\r\n  2\r\nHEADER\r\n  9\r\n$INSUNITS\r\n 70\r\n    99\r\n  9\r\n$OTHER\r\n 70\r\n     3\r\n  0\r\nENDSEC\r\n";
        assert_eq!(text_values(file), vec!["99".to_string()]);
        assert_eq!(bad_insunits(file), Some("99".into()));
        let good = String::from_utf8_lossy(file).replace("    99", "  4.0");
        assert_eq!(bad_insunits(good.as_bytes()), None);
        for bad in ["-1", "25", "2.5", "nan"] {
            let f = String::from_utf8_lossy(file).replace("    99", bad);
            assert_eq!(bad_insunits(f.as_bytes()), Some(bad.into()), "{bad}");
        }
    }

    #[test]
    fn binary_values_follow_the_name_with_one_or_two_byte_codes() {
        let mut two = BINARY_SENTINEL.to_vec();
        two.extend_from_slice(b"\0\0SECTION\0\x09\0$INSUNITS\0\x46\0\x63\0");
        assert_eq!(bad_insunits(&two), Some("99".into()));
        let mut one = BINARY_SENTINEL.to_vec();
        one.extend_from_slice(b"\0SECTION\0\x09$INSUNITS\0\x46\x04\0");
        assert_eq!(binary_values(&one[BINARY_SENTINEL.len()..]), vec![4]);
        assert_eq!(bad_insunits(&one), None);
    }
}
