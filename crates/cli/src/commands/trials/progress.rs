//! Progress of a `trials` run on stderr: an indicatif bar with the rate and ETA when stderr is
//! a terminal, otherwise a plain line after the first trial, then at most every
//! [`LINE_EVERY`], and at the end.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Least time between two plain progress lines.
pub const LINE_EVERY: Duration = Duration::from_secs(5);

/// `--progress`: how a run reports how far it has got.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProgressMode {
    /// A bar when stderr is a terminal, plain lines otherwise.
    Auto,
    /// Always the bar (drawn only on a terminal).
    Bar,
    /// Always plain lines.
    Lines,
    /// Nothing.
    Off,
}

/// The progress reporter of one run.
pub struct Progress {
    /// Trials this run has to do (its shard's seeds less those resumed).
    todo: u64,
    resumed: u64,
    done: u64,
    start: Instant,
    last_line: Option<Instant>,
    bar: Option<ProgressBar>,
    lines: bool,
}

impl Progress {
    /// A reporter for `todo` trials to run after `resumed` read back from the output file.
    pub fn new(mode: ProgressMode, todo: u64, resumed: u64) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let (bar, lines) = match mode {
            ProgressMode::Auto if terminal => (true, false),
            ProgressMode::Auto | ProgressMode::Lines => (false, true),
            ProgressMode::Bar => (true, false),
            ProgressMode::Off => (false, false),
        };
        let bar = (bar && todo > 0).then(|| {
            let b = ProgressBar::with_draw_target(Some(todo), ProgressDrawTarget::stderr());
            b.set_style(
                ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:32}] {pos}/{len} trials  {per_sec}  ETA {eta}  {msg}",
                )
                // The template is a constant: a bad one is a bug caught by the tests.
                .expect("a valid progress template")
                .progress_chars("=> "),
            );
            if resumed > 0 {
                b.set_message(format!("({resumed} resumed)"));
            }
            b
        });
        Self {
            todo,
            resumed,
            done: 0,
            start: Instant::now(),
            last_line: None,
            bar,
            lines,
        }
    }

    /// Prints `msg` on stderr without tearing the bar.
    pub fn println(&self, msg: &str) {
        match &self.bar {
            Some(b) => b.suspend(|| eprintln!("{msg}")),
            None => eprintln!("{msg}"),
        }
    }

    /// One more trial finished.
    pub fn tick(&mut self) {
        self.done += 1;
        if let Some(b) = &self.bar {
            b.inc(1);
        }
        if self.lines {
            let due = self.last_line.is_none_or(|t| t.elapsed() >= LINE_EVERY);
            if due || self.done == self.todo {
                self.print_line();
                self.last_line = Some(Instant::now());
            }
        }
    }

    /// The run is over: the bar is cleared (the summary follows).
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }

    fn print_line(&self) {
        let elapsed = self.start.elapsed().as_secs_f64();
        let rate = self.done as f64 / elapsed.max(1e-9);
        let left = self.todo - self.done;
        let eta = if left == 0 {
            "done".to_string()
        } else {
            format!("ETA {}", clock(left as f64 / rate))
        };
        let resumed = if self.resumed > 0 {
            format!(" (+{} resumed)", self.resumed)
        } else {
            String::new()
        };
        eprintln!(
            "cordon trials: {}/{} trials{resumed}, {:.3} trials/s, {} elapsed, {eta}",
            self.done,
            self.todo,
            rate,
            clock(elapsed)
        );
    }
}

/// Seconds as `1h02m03s`, `2m03s` or `3s`.
fn clock(seconds: f64) -> String {
    let s = seconds.round().max(0.0) as u64;
    match (s / 3600, s / 60 % 60, s % 60) {
        (0, 0, s) => format!("{s}s"),
        (0, m, s) => format!("{m}m{s:02}s"),
        (h, m, s) => format!("{h}h{m:02}m{s:02}s"),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn clock_reads_as_hours_minutes_seconds() {
        assert_eq!(super::clock(3.4), "3s");
        assert_eq!(super::clock(123.0), "2m03s");
        assert_eq!(super::clock(3723.0), "1h02m03s");
    }
}
