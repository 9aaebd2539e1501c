//! The one error type of the numeric core.
//!
//! Every fallible function returns [`Result`]; the Python binding maps it to `ValueError`
//! in one place (`python.rs`), so no panic and no opaque message reaches a user.

use std::fmt;

/// What went wrong, in words that say what was expected.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Error {
    /// An argument is outside its allowed range, has the wrong shape, or is not finite.
    InvalidArgument(String),
    /// A matrix decomposition failed to converge (only possible for pathological input).
    Numerical(String),
    /// The host asked a long computation to stop (Ctrl-C; see [`crate::interrupt`]).
    Interrupted,
}

/// Shorthand for results of the core.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Builds an [`Error::InvalidArgument`] from anything printable.
    pub fn invalid(msg: impl Into<String>) -> Self {
        Error::InvalidArgument(msg.into())
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidArgument(m) => f.write_str(m),
            Error::Numerical(m) => write!(f, "numerical failure: {m}"),
            Error::Interrupted => f.write_str("interrupted"),
        }
    }
}

impl std::error::Error for Error {}

/// Fails unless every value of `x` is finite; `what` names the argument in the message.
pub fn ensure_finite(x: &[f64], what: &str) -> Result<()> {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::invalid(format!(
            "{what} must be finite (no NaN or inf), found {} at index {i}",
            x[i]
        ))),
    }
}
