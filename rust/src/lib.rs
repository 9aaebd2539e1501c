//! pts: phase transfer sequences.
//!
//! The numeric core of the `pts` Python package: RSST change scores ([`rsst`]), peak picking
//! ([`peaks`]), PTS encoding ([`encode`]), LCS ([`lcs`]) and DTW/ED baselines ([`dtw`],
//! [`similarity`]). Pure Rust, no I/O; the Python binding (feature `python`) lives in `python/`, one file per core module.

pub mod cpu;
pub mod detect;
pub mod dtw;
mod dtw_matrix;
mod dtw_metric;
mod dtw_wave;
pub mod encode;
pub mod error;
pub mod interrupt;
pub mod lcs;
mod lcs_blocks;
mod lcs_lanes;
mod lcs_matrix;
mod lcs_short;
pub mod lcs_timed;
pub mod mlcs;
pub mod peaks;
pub mod pts_stream;
pub mod rsst;
pub mod similarity;

#[cfg(feature = "python")]
mod python;

pub use error::{Error, Result};
