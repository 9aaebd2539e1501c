//! The local cost of DTW and how a path's cost is reported.

use crate::error::{Error, Result};

/// The local cost and how the path cost is reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// Sum of squared differences along the path, square-rooted at the end (default).
    Euclidean,
    /// Sum of absolute differences along the path.
    Abs,
}

impl Metric {
    /// Parses `euclidean | abs`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "euclidean" => Ok(Metric::Euclidean),
            "abs" => Ok(Metric::Abs),
            _ => Err(Error::invalid(format!(
                "unknown metric '{s}'; allowed: 'euclidean', 'abs'"
            ))),
        }
    }
}
