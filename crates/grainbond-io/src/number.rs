//! Text form of floating-point numbers and the finiteness check shared by all writers.

use std::path::Path;

use crate::IoError;

/// Formats `value` in the shortest form that parses back to the same bits.
///
/// Plain decimal notation (`0.25`, `-3`, `1234.5`) for magnitudes in `[1e-4, 1e15)` and zero,
/// scientific notation (`1.5e-7`, `6.02e23`) otherwise, so a value like `1e300` does not turn
/// into 301 digits. Both forms are Rust's shortest round-trip representations and are read
/// correctly by spreadsheets, NumPy and VTK. Callers check finiteness first.
pub(crate) fn format_f64(value: f64) -> String {
    let magnitude = value.abs();
    if magnitude == 0.0 || (1e-4..1e15).contains(&magnitude) { format!("{value}") } else { format!("{value:e}") }
}

/// Formats `value` rounded to `digits` significant digits, without trailing zeros, for
/// human-facing labels (`12.35`, `0.001234`, `3`, `2.5e6`). Non-finite values print as
/// `NaN`, `inf`, `-inf`.
pub(crate) fn format_significant(value: f64, digits: usize) -> String {
    if !value.is_finite() {
        return format!("{value}");
    }
    let digits = digits.max(1);
    let rounded: f64 = format!("{value:.*e}", digits - 1).parse().unwrap_or(value);
    let magnitude = rounded.abs();
    if magnitude == 0.0 {
        "0".to_owned()
    } else if (1e-3..1e6).contains(&magnitude) {
        format!("{rounded}")
    } else {
        format!("{rounded:e}")
    }
}

/// Returns an [`IoError::NonFinite`] for the first NaN or infinite value in `values`.
pub(crate) fn check_finite(
    path: &Path,
    what: impl FnOnce() -> String,
    values: impl IntoIterator<Item = f64>,
) -> Result<(), IoError> {
    match values.into_iter().enumerate().find(|(_, v)| !v.is_finite()) {
        None => Ok(()),
        Some((index, value)) => Err(IoError::NonFinite { path: path.to_path_buf(), what: what(), index, value }),
    }
}

#[cfg(test)]
mod tests {
    use super::{format_f64, format_significant};

    #[test]
    fn formatted_values_round_trip_bitwise() {
        let values = [
            0.0,
            -0.0,
            1.0,
            -2.5,
            0.1,
            1.0 / 3.0,
            1e-4,
            9.999e-5,
            1e15,
            123_456_789.123,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            -f64::MAX,
            std::f64::consts::PI * 1e-12,
        ];
        for value in values {
            let text = format_f64(value);
            let back: f64 = text.parse().unwrap();
            assert_eq!(back.to_bits(), value.to_bits(), "{value} -> {text}");
        }
    }

    #[test]
    fn uses_plain_notation_for_everyday_magnitudes() {
        assert_eq!(format_f64(0.25), "0.25");
        assert_eq!(format_f64(-3.0), "-3");
        assert_eq!(format_f64(1.5e-7), "1.5e-7");
        assert_eq!(format_f64(1e300), "1e300");
    }

    #[test]
    fn significant_digits_for_labels() {
        assert_eq!(format_significant(12.3456, 4), "12.35");
        assert_eq!(format_significant(0.001_234_56, 4), "0.001235");
        assert_eq!(format_significant(3.0, 4), "3");
        assert_eq!(format_significant(-0.0, 4), "0");
        assert_eq!(format_significant(2_500_000.0, 4), "2.5e6");
        assert_eq!(format_significant(0.1 + 0.2, 10), "0.3");
        assert_eq!(format_significant(f64::NAN, 4), "NaN");
    }
}
