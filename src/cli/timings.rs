//! `--timings`: wall-clock seconds of each stage of a command, printed as one line per stage
//! (`timing <stage>: <seconds> s`) and a total, when asked for.

use std::time::Instant;

/// Stage timer: [`StageTimer::lap`] closes the current stage.
pub struct StageTimer {
    enabled: bool,
    start: Instant,
    last: Instant,
}

impl StageTimer {
    /// A timer that prints only when `enabled`.
    pub fn new(enabled: bool) -> StageTimer {
        let now = Instant::now();
        StageTimer {
            enabled,
            start: now,
            last: now,
        }
    }

    /// Prints the seconds since the previous lap (or the start) as stage `name`.
    pub fn lap(&mut self, name: &str) {
        let now = Instant::now();
        if self.enabled {
            println!(
                "timing {name}: {:.3} s",
                now.duration_since(self.last).as_secs_f64()
            );
        }
        self.last = now;
    }

    /// Prints the seconds since the start as `total`.
    pub fn total(&self) {
        if self.enabled {
            println!(
                "timing total: {:.3} s",
                Instant::now().duration_since(self.start).as_secs_f64()
            );
        }
    }
}
