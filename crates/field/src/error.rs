use thiserror::Error;

/// What makes a field problem unsolvable, naming the input.
#[derive(Debug, Error, PartialEq)]
pub enum FieldError {
    #[error("{field}: expected {expected}, got {got}")]
    Invalid { field: &'static str, expected: &'static str, got: String },
    #[error("{field} has {got} values, expected one per grid node ({expected})")]
    Length { field: &'static str, expected: usize, got: usize },
    #[error("no reservoir node: the field is undetermined (mark at least one node as fixed)")]
    NoReservoir,
}

impl FieldError {
    /// Every field error is a problem with the input (exit code 2 where a command reports it).
    pub fn is_bad_input(&self) -> bool {
        true
    }
}

pub(crate) fn check(
    ok: bool,
    field: &'static str,
    expected: &'static str,
    got: impl ToString,
) -> Result<(), FieldError> {
    if ok {
        Ok(())
    } else {
        Err(FieldError::Invalid { field, expected, got: got.to_string() })
    }
}
