//! Cooperative interruption of long computations.
//!
//! The core knows nothing of signals: a host (the Python binding) installs one check with
//! [`set_hook`]; long loops call [`Checker::check`] between batches, which runs the hook at most
//! every [`INTERVAL`] and returns [`Error::Interrupted`] when it reports an interrupt. With no
//! hook installed (Rust users, `cargo test`), checking costs a branch.

use std::sync::OnceLock;
use std::time::{Duration, Instant};

use crate::error::{Error, Result};

/// Least time between two runs of the hook (a Ctrl-C is seen within this, plus one batch).
pub const INTERVAL: Duration = Duration::from_millis(20);

static HOOK: OnceLock<fn() -> bool> = OnceLock::new();

/// Installs the interrupt check (`true`: stop). Only the first call takes effect.
pub fn set_hook(hook: fn() -> bool) {
    let _ = HOOK.set(hook);
}

/// Throttled calls of the hook for one computation.
#[derive(Debug)]
pub struct Checker {
    last: Instant,
}

impl Default for Checker {
    fn default() -> Self {
        Checker {
            last: Instant::now(),
        }
    }
}

impl Checker {
    /// Err(Interrupted) if the hook, run when [`INTERVAL`] has passed since its last run,
    /// reports an interrupt.
    pub fn check(&mut self) -> Result<()> {
        let Some(hook) = HOOK.get() else {
            return Ok(());
        };
        if self.last.elapsed() < INTERVAL {
            return Ok(());
        }
        self.last = Instant::now();
        if hook() {
            return Err(Error::Interrupted);
        }
        Ok(())
    }
}
