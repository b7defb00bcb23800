//! The error of a parameter outside the range it accepts, shared by every crate that checks
//! its inputs.

use std::fmt;

/// A parameter outside the range it accepts: which field, the value given, and what the field
/// accepts. Displayed as ``` `field` must be accepted (got value) ```.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InvalidParameter {
    /// The field as a scene names it (`k_n`, `radius`), nested fields joined by dots
    /// (`thresholds.c_n`).
    pub field: String,
    /// The value given, as written.
    pub value: String,
    /// What the field accepts, to follow "must be".
    pub accepted: String,
}

impl InvalidParameter {
    /// The field `field` given `value` (written with `{:?}`), which must be `accepted`.
    pub fn new(field: impl Into<String>, value: impl fmt::Debug, accepted: impl Into<String>) -> Self {
        Self { field: field.into(), value: format!("{value:?}"), accepted: accepted.into() }
    }

    /// The same error for the field nested under `parent`.
    pub fn within(mut self, parent: &str) -> Self {
        self.field = format!("{parent}.{}", self.field);
        self
    }
}

impl fmt::Display for InvalidParameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}` must be {} (got {})", self.field, self.accepted, self.value)
    }
}

impl std::error::Error for InvalidParameter {}

/// For the callers that gather messages as text (a scene's refusals).
impl From<InvalidParameter> for String {
    fn from(error: InvalidParameter) -> Self {
        error.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_message_names_the_nested_field_the_value_and_the_range() {
        let error = InvalidParameter::new("c_n", -1.0, "positive").within("thresholds");
        assert_eq!(error.to_string(), "`thresholds.c_n` must be positive (got -1.0)");
    }
}
