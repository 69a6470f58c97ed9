//! Checking that no NaN or infinity hides in a value: the test oracle of the NaN audit (the
//! NaN-injection property test, the fuzz targets). Inputs are refused where they enter (scene
//! verbs, readers, CLI options); this module checks outputs as a whole.

use std::fmt::Debug;

/// True when the `Debug` text of `value` shows a non-finite number (`NaN`, `inf`, `-inf`) outside
/// string literals, where a name may legitimately spell "NaN". Input: any `Debug` value (the
/// standard `f32`/`f64` formatting writes `NaN`, `inf` and `-inf`); output: whether one is present.
pub fn has_non_finite(value: &dyn Debug) -> bool {
    let text = format!("{value:?}");
    // Neither spelling anywhere: no word outside a string can be one (the common case, found by
    // the standard library's substring search without the scan below).
    if !text.contains("NaN") && !text.contains("inf") {
        return false;
    }
    // Words (runs of ASCII letters, digits and '_') outside string literals; a literal, its
    // quotes included, separates the words around it.
    let word = |w: &[u8]| w == b"NaN" || w == b"inf";
    let (mut in_string, mut escaped) = (false, false);
    let mut start = None;
    for (i, &b) in text.as_bytes().iter().enumerate() {
        if in_string {
            match (escaped, b) {
                (true, _) => escaped = false,
                (false, b'\\') => escaped = true,
                (false, b'"') => in_string = false,
                _ => {}
            }
        } else if b.is_ascii_alphanumeric() || b == b'_' {
            start.get_or_insert(i);
        } else {
            if let Some(s) = start.take()
                && word(&text.as_bytes()[s..i])
            {
                return true;
            }
            in_string = b == b'"';
        }
    }
    start.is_some_and(|s| word(&text.as_bytes()[s..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_numbers_are_seen_outside_strings_only() {
        assert!(has_non_finite(&(1.0, f64::NAN)));
        assert!(has_non_finite(&vec![f64::NEG_INFINITY]));
        assert!(has_non_finite(&Some(f32::INFINITY)));
        assert!(!has_non_finite(&("NaN", 1.0, "inf")));
        assert!(!has_non_finite(&(1e300, "a \"NaN\" b", f64::MAX, "info")));
        assert!(!has_non_finite(&(1.0, "plain", -2.5e-300)));
        assert!(has_non_finite(&("name", [0.5, f64::INFINITY])));
        assert!(has_non_finite(&f64::NAN));
        assert!(!has_non_finite(&("inferior", "x\\\"inf", 1.0)));
        assert!(has_non_finite(&("inferior", "x\\", f64::NEG_INFINITY)));
    }
}
