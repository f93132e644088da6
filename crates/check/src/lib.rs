//! # panhead-check
//!
//! The one rule behind every parameter check of the panhead crates. A check returns a
//! [`Violation`] naming the field, the value and what is allowed; each crate converts it
//! into its own error (`InvalidParameter { field, value, allowed }`), so the wording of a
//! bound is written once.
//!
//! A non-finite value never passes a bound: NaN and ±∞ are refused with the same message
//! as a value out of range.
//!
//! ```
//! use panhead_check::{min, Violation};
//!
//! assert!(min("span_length", 55.0, 0.0, false).is_ok());
//! let v: Violation = min("span_length", f64::NAN, 0.0, false).unwrap_err();
//! assert_eq!(v.allowed, "finite and > 0");
//! assert_eq!(min("tension", -1.0, 0.0, true).unwrap_err().allowed, "finite and ≥ 0");
//! ```

/// A value that a check refused.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// The parameter's name as the user wrote it (e.g. `setup.detection_width`).
    pub field: String,
    /// The value given.
    pub value: f64,
    /// What would have been accepted, in words (e.g. `finite and > 0`).
    pub allowed: String,
}

/// `impl From<Violation> for E` where `E` has a variant `InvalidParameter { field: String,
/// value: f64, allowed: String }`: each crate's error takes a violation in one line.
///
/// ```
/// #[derive(Debug)]
/// enum MyError {
///     InvalidParameter { field: String, value: f64, allowed: String },
/// }
/// panhead_check::from_violation!(MyError);
///
/// fn check(v: f64) -> Result<(), MyError> {
///     Ok(panhead_check::min("v", v, 0.0, false)?)
/// }
/// assert!(matches!(check(-1.0), Err(MyError::InvalidParameter { .. })));
/// ```
#[macro_export]
macro_rules! from_violation {
    ($error:ident) => {
        impl From<$crate::Violation> for $error {
            fn from(v: $crate::Violation) -> Self {
                $error::InvalidParameter {
                    field: v.field,
                    value: v.value,
                    allowed: v.allowed,
                }
            }
        }
    };
}

/// Passes when `ok` holds and `value` is finite; else the violation with `allowed` as the
/// words for what is allowed.
pub fn holds(field: &str, value: f64, ok: bool, allowed: &str) -> Result<(), Violation> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(Violation {
            field: field.to_string(),
            value,
            allowed: allowed.to_string(),
        })
    }
}

/// Passes when `value` is finite and `value > lo` (`value ≥ lo` when `inclusive`).
pub fn min(field: &str, value: f64, lo: f64, inclusive: bool) -> Result<(), Violation> {
    let ok = if inclusive { value >= lo } else { value > lo };
    let sign = if inclusive { "≥" } else { ">" };
    holds(field, value, ok, &format!("finite and {sign} {lo}"))
}

/// Passes when `lo ≤ value ≤ hi` (so never for NaN).
pub fn range(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), Violation> {
    holds(
        field,
        value,
        value >= lo && value <= hi,
        &format!("in [{lo}, {hi}]"),
    )
}

/// The index and value of the first non-finite sample of `x`, if any.
pub fn first_non_finite(x: &[f64]) -> Option<(usize, f64)> {
    x.iter()
        .position(|v| !v.is_finite())
        .map(|index| (index, x[index]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_refuse_what_they_say_and_every_non_finite_value() {
        assert!(min("a", 0.0, 0.0, true).is_ok());
        assert!(min("a", 0.0, 0.0, false).is_err());
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(min("a", bad, -1e300, true).is_err());
            assert!(range("a", bad, f64::NEG_INFINITY, f64::INFINITY).is_err());
            assert!(holds("a", bad, true, "x").is_err());
        }
        assert!(range("a", 1.0, 0.0, 1.0).is_ok());
        let v = range("frac", 1.5, 0.0, 1.0).unwrap_err();
        assert_eq!(
            (v.field.as_str(), v.value, v.allowed.as_str()),
            ("frac", 1.5, "in [0, 1]")
        );
        assert_eq!(first_non_finite(&[1.0, 2.0]), None);
        let (i, v) = first_non_finite(&[1.0, f64::NAN, f64::INFINITY]).unwrap();
        assert!(i == 1 && v.is_nan());
    }
}
