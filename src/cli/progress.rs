//! Progress of a long command on stderr: on a terminal a bar with its ETA; otherwise (a log
//! file, a Slurm job) a line about every [`LINE_EVERY_S`] seconds, when an item finishes.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Seconds between two progress lines when stderr is not a terminal.
pub const LINE_EVERY_S: f64 = 30.0;

/// Counts finished items of `total` and shows it.
pub struct Progress {
    what: String,
    unit: &'static str,
    total: u64,
    done: u64,
    /// Items already done when this process started (a resumed checkpoint): not in the rate.
    done_before: u64,
    started: Instant,
    last_line: Instant,
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    /// `done` of `total` `unit`s of `what` already done; a bar when stderr is a terminal.
    pub fn new(what: &str, unit: &'static str, total: u64, done: u64) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(total).with_position(done);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "  {prefix} [{bar:30}] {pos}/{len} {msg} {elapsed_precise}, ETA {eta}",
                )
                .expect("valid template")
                .progress_chars("=> "),
            );
            b.set_prefix(what.to_string());
            b.set_message(unit);
            b.reset_eta();
            b
        });
        let now = Instant::now();
        Progress {
            what: what.to_string(),
            unit,
            total,
            done,
            done_before: done,
            started: now,
            last_line: now,
            bar,
        }
    }

    /// One more item done.
    pub fn inc(&mut self) {
        self.done += 1;
        match &self.bar {
            Some(b) => b.inc(1),
            None if self.last_line.elapsed().as_secs_f64() >= LINE_EVERY_S => {
                self.last_line = Instant::now();
                eprintln!("{}", self.line());
            }
            None => {}
        }
    }

    /// The progress line: `WHAT: 12/40 samples (30 %), 1 m 02 s, about 2 m 25 s left`.
    pub fn line(&self) -> String {
        let elapsed = self.started.elapsed();
        let left = eta(elapsed, self.done - self.done_before, self.total - self.done);
        let pct = if self.total == 0 { 100.0 } else { 100.0 * self.done as f64 / self.total as f64 };
        format!(
            "{}: {}/{} {} ({pct:.0} %), {}, {}",
            self.what,
            self.done,
            self.total,
            self.unit,
            clock(elapsed),
            left.map_or("no estimate yet".to_string(), |l| format!("about {} left", clock(l)))
        )
    }

    /// Clear the bar.
    pub fn finish(self) {
        if let Some(b) = self.bar {
            b.finish_and_clear();
        }
    }
}

/// Time left for `left` items at the rate of the `ran` items that took `elapsed`; None
/// before the first.
fn eta(elapsed: Duration, ran: u64, left: u64) -> Option<Duration> {
    (ran > 0).then(|| elapsed.mul_f64(left as f64 / ran as f64))
}

/// `1 h 02 m`, `3 m 05 s` or `12 s`.
fn clock(d: Duration) -> String {
    let s = d.as_secs();
    match (s / 3600, s / 60 % 60, s % 60) {
        (0, 0, s) => format!("{s} s"),
        (0, m, s) => format!("{m} m {s:02} s"),
        (h, m, _) => format!("{h} h {m:02} m"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_leaves_out_the_items_done_before() {
        assert_eq!(eta(Duration::from_secs(60), 0, 10), None);
        assert_eq!(eta(Duration::from_secs(60), 3, 6), Some(Duration::from_secs(120)));
        assert_eq!(clock(Duration::from_secs(125)), "2 m 05 s");
        assert_eq!(clock(Duration::from_secs(3720)), "1 h 02 m");
        assert_eq!(clock(Duration::from_secs(9)), "9 s");
    }
}
