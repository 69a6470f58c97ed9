//! Checking that no NaN or infinity hides in a value: the test oracle of the NaN audit (the
//! NaN-injection property test, the fuzz targets). Inputs are refused where they enter (scene
//! verbs, readers, CLI options); this module checks outputs as a whole.

use std::fmt::Debug;

/// True when the `Debug` text of `value` shows a non-finite number (`NaN`, `inf`, `-inf`) outside
/// string literals, where a name may legitimately spell "NaN". Input: any `Debug` value (the
/// standard `f32`/`f64` formatting writes `NaN`, `inf` and `-inf`); output: whether one is present.
pub fn has_non_finite(value: &dyn Debug) -> bool {
    let text = format!("{value:?}");
    let mut outside = String::with_capacity(text.len());
    let mut in_string = false;
    let mut escaped = false;
    for c in text.chars() {
        if in_string {
            match (escaped, c) {
                (true, _) => escaped = false,
                (false, '\\') => escaped = true,
                (false, '"') => in_string = false,
                _ => {}
            }
        } else {
            if c == '"' {
                in_string = true;
            }
            outside.push(c);
        }
    }
    outside
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .any(|word| word == "NaN" || word == "inf")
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
    }
}
