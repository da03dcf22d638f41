//! The one error type of the guidance crate.

/// Why a law or a path could not be built or evaluated.
///
/// Every variant names the offending parameter or input field, so that a
/// caller can report it without knowing the law's internals.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum GuidanceError {
    /// A parameter or input that must be finite is NaN or infinite.
    #[error("`{field}` must be finite, got {value}")]
    NonFinite {
        /// Name of the parameter or input field.
        field: &'static str,
        /// The value received.
        value: f64,
    },
    /// A parameter or input that must be strictly positive is not.
    #[error("`{field}` must be > 0, got {value}")]
    NonPositive {
        /// Name of the parameter or input field.
        field: &'static str,
        /// The value received.
        value: f64,
    },
    /// A parameter lies outside its open or closed interval.
    #[error("`{field}` must be in {range}, got {value}")]
    OutOfRange {
        /// Name of the parameter or input field.
        field: &'static str,
        /// The value received.
        value: f64,
        /// The accepted interval, as text (e.g. `(0, π/2)`).
        range: &'static str,
    },
    /// The path is singular at the UAV's position (e.g. on the axis of a
    /// helix, or where 1 − κ y₁ = 0), so the error space is undefined.
    #[error("the error space is singular here: {reason}")]
    Singular {
        /// What made the geometry singular.
        reason: &'static str,
    },
    /// Finite values outside the laws' numeric domain ([`crate::domain`]),
    /// where a term would overflow.
    #[error("outside the law's numeric domain: {fields}")]
    OutsideDomain {
        /// The fields out of bounds.
        fields: crate::domain::Fields,
    },
    /// A name that is not one of the allowed ones.
    #[error("unknown {what}: expected {expected}")]
    Unknown {
        /// What was named (`guard`).
        what: &'static str,
        /// The allowed names.
        expected: &'static str,
    },
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, GuidanceError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(GuidanceError::NonFinite { field, value })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, GuidanceError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(GuidanceError::NonPositive { field, value })
    }
}
