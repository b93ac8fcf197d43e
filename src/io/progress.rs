//! Progress of a run on stderr: an `indicatif` bar (simulated time, steps, particle-steps/s,
//! ETA) when stderr is a terminal, otherwise a plain log line at most every [`LOG_EVERY`] of wall
//! time (CI logs, `nohup`), and nothing when disabled (`breakup run --quiet`, tests, validation).

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Wall time between two plain log lines.
pub const LOG_EVERY: Duration = Duration::from_secs(10);

/// Bar resolution: the bar's length in ticks of the end time.
const TICKS: u64 = 1000;

/// How progress is shown.
#[derive(Debug)]
enum Mode {
    Off,
    Bar(ProgressBar),
    Log { last: Instant },
}

/// Reports a run's progress; owned by the driver for one run.
#[derive(Debug)]
pub struct Progress {
    mode: Mode,
    end_time: f64,
    particles: usize,
    start: Instant,
}

impl Progress {
    /// Progress towards `end_time` (s) of a run of `particles` particles; `enabled = false`
    /// shows nothing.
    pub fn new(enabled: bool, end_time: f64, particles: usize) -> Self {
        let mode = if !enabled {
            Mode::Off
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::with_draw_target(Some(TICKS), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template(
                "{bar:30.cyan/blue} {msg} [{elapsed_precise}, ETA {eta}]",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar());
            bar.set_style(style);
            Mode::Bar(bar)
        } else {
            Mode::Log {
                last: Instant::now(),
            }
        };
        Progress {
            mode,
            end_time,
            particles,
            start: Instant::now(),
        }
    }

    /// Records that the simulation reached `time` (s) after `step` steps.
    pub fn update(&mut self, time: f64, step: u64) {
        let fraction = (time / self.end_time).clamp(0.0, 1.0);
        if let Mode::Bar(bar) = &self.mode {
            let ticks = (fraction * TICKS as f64) as u64;
            if ticks != bar.position() || step % 64 == 0 {
                bar.set_position(ticks);
                bar.set_message(self.line(time, step, None));
            }
        } else if let Mode::Log { last } = &mut self.mode {
            if last.elapsed() >= LOG_EVERY {
                *last = Instant::now();
                let wall = self.start.elapsed().as_secs_f64();
                let eta = (fraction > 0.0).then(|| wall * (1.0 - fraction) / fraction);
                eprintln!("{}", self.line(time, step, eta));
            }
        }
    }

    /// Clears the bar (the run prints its own final line).
    pub fn finish(&mut self) {
        if let Mode::Bar(bar) = &self.mode {
            bar.finish_and_clear();
        }
    }

    /// `t = 2.10e-6 / 8.00e-6 s (26 %), step 1234, 1.23e6 particle-steps/s[, ETA 35 s]`.
    fn line(&self, time: f64, step: u64, eta_s: Option<f64>) -> String {
        let wall = self.start.elapsed().as_secs_f64().max(1e-9);
        let rate = self.particles as f64 * step as f64 / wall;
        let mut s = format!(
            "t = {time:.3e} / {:.3e} s ({:.0} %), step {step}, {rate:.3e} particle-steps/s",
            self.end_time,
            100.0 * (time / self.end_time).clamp(0.0, 1.0)
        );
        if let Some(eta) = eta_s {
            s.push_str(&format!(", ETA {eta:.0} s"));
        }
        s
    }
}
