//! Progress of a run on stderr: an `indicatif` bar when stderr is a terminal, otherwise a plain
//! log line at most every [`LOG_EVERY`] of wall time (CI logs, `nohup`), and nothing when
//! disabled (`breakup run --quiet`, tests, validation).
//!
//! Rates are measured over the recent [`WINDOW`] of wall time, not since the start: a hybrid
//! run's particle count falls as fragments freeze, and its pace changes when the SPH work ends,
//! so a whole-run average says neither how fast it goes now nor when it ends.
//! - particle-steps/s: SPH particle-steps (each step counts the particles it stepped) per wall
//!   second over the window;
//! - ETA: the simulated time left divided by the simulated time advanced per wall second over
//!   the window; "ETA unknown" until the window spans [`MIN_SPAN`] of wall time or when the
//!   simulated time did not advance in it;
//! - a window without SPH work (every matter rigid, or frozen) is shown as "rigid bodies only".

use std::collections::VecDeque;
use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Wall time between two plain log lines.
pub const LOG_EVERY: Duration = Duration::from_secs(10);

/// Wall time over which rates and the ETA are measured.
pub const WINDOW: Duration = Duration::from_secs(30);

/// Shortest window that gives a rate.
pub const MIN_SPAN: Duration = Duration::from_millis(500);

/// Bar resolution: the bar's length in ticks of the end time.
const TICKS: u64 = 1000;

/// How progress is shown.
#[derive(Debug)]
enum Mode {
    Off,
    Bar(ProgressBar),
    Log { last: Instant },
}

/// One observation: wall clock, simulated time, Σ SPH particle-steps so far.
#[derive(Clone, Copy, Debug)]
struct Sample {
    wall: Instant,
    time: f64,
    particle_steps: u64,
}

/// The rates over the window, from its oldest and newest samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rates {
    /// SPH particle-steps per wall second.
    pub particle_steps_per_s: f64,
    /// Simulated seconds per wall second.
    pub sim_per_wall: f64,
}

/// Reports a run's progress; owned by the driver for one run.
#[derive(Debug)]
pub struct Progress {
    mode: Mode,
    end_time: f64,
    window: VecDeque<Sample>,
}

impl Progress {
    /// Progress towards `end_time` (s); `enabled = false` shows nothing.
    pub fn new(enabled: bool, end_time: f64) -> Self {
        let mode = if !enabled {
            Mode::Off
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::with_draw_target(Some(TICKS), ProgressDrawTarget::stderr());
            let style =
                ProgressStyle::with_template("{bar:30.cyan/blue} {msg} [{elapsed_precise}]")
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
            window: VecDeque::new(),
        }
    }

    /// Records that the simulation reached `time` (s) after `step` steps, with
    /// `particle_steps` SPH particle-steps in all so far.
    pub fn update(&mut self, time: f64, step: u64, particle_steps: u64) {
        if matches!(self.mode, Mode::Off) {
            return;
        }
        self.record(Instant::now(), time, particle_steps);
        let fraction = (time / self.end_time).clamp(0.0, 1.0);
        if let Mode::Bar(bar) = &self.mode {
            let ticks = (fraction * TICKS as f64) as u64;
            if ticks != bar.position() || step % 64 == 0 {
                bar.set_position(ticks);
                bar.set_message(self.line(time, step));
            }
        } else if let Mode::Log { last } = &self.mode {
            if last.elapsed() >= LOG_EVERY {
                eprintln!("{}", self.line(time, step));
                self.mode = Mode::Log {
                    last: Instant::now(),
                };
            }
        }
    }

    /// Adds a sample and drops those older than the window (keeping one that spans it).
    fn record(&mut self, wall: Instant, time: f64, particle_steps: u64) {
        self.window.push_back(Sample {
            wall,
            time,
            particle_steps,
        });
        while self.window.len() > 2 && wall.duration_since(self.window[1].wall) >= WINDOW {
            self.window.pop_front();
        }
    }

    /// The rates over the window; None while it spans less than [`MIN_SPAN`].
    pub fn rates(&self) -> Option<Rates> {
        let (a, b) = (self.window.front()?, self.window.back()?);
        let span = b.wall.duration_since(a.wall);
        if span < MIN_SPAN {
            return None;
        }
        let s = span.as_secs_f64();
        Some(Rates {
            particle_steps_per_s: (b.particle_steps - a.particle_steps) as f64 / s,
            sim_per_wall: (b.time - a.time) / s,
        })
    }

    /// Clears the bar (the run prints its own final line).
    pub fn finish(&mut self) {
        if let Mode::Bar(bar) = &self.mode {
            bar.finish_and_clear();
        }
    }

    /// `t = 2.10e-6 / 8.00e-6 s (26 %), step 1234, 1.23e6 particle-steps/s, ETA 35 s`.
    fn line(&self, time: f64, step: u64) -> String {
        let head = format!(
            "t = {time:.3e} / {:.3e} s ({:.0} %), step {step}",
            self.end_time,
            100.0 * (time / self.end_time).clamp(0.0, 1.0)
        );
        format!("{head}, {}", describe(self.rates(), self.end_time - time))
    }
}

/// The rate and ETA part of a progress line, `left` simulated seconds before the end.
pub fn describe(rates: Option<Rates>, left: f64) -> String {
    let Some(r) = rates else {
        return "rate and ETA unknown yet".into();
    };
    let work = if r.particle_steps_per_s > 0.0 {
        format!("{:.3e} particle-steps/s", r.particle_steps_per_s)
    } else {
        "rigid bodies only (no SPH work)".into()
    };
    let eta = if r.sim_per_wall > 0.0 {
        format!(
            "ETA {:.0} s at the recent pace",
            left.max(0.0) / r.sim_per_wall
        )
    } else {
        "ETA unknown (simulated time did not advance)".into()
    };
    format!("{work}, {eta}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn progress() -> Progress {
        Progress {
            mode: Mode::Off,
            end_time: 10.0,
            window: VecDeque::new(),
        }
    }

    #[test]
    fn rates_come_from_the_recent_window_only() {
        let mut p = progress();
        let t0 = Instant::now();
        // 100 s at 1e6 particle-steps/s, then 20 s of rigid-only steps advancing 0.1 s/s.
        for k in 0..=100u64 {
            p.record(t0 + Duration::from_secs(k), 0.01 * k as f64, 1_000_000 * k);
        }
        let r = p.rates().unwrap();
        assert!((r.particle_steps_per_s - 1e6).abs() < 1.0, "{r:?}");
        for k in 1..=40u64 {
            p.record(
                t0 + Duration::from_secs(100 + k),
                1.0 + 0.1 * k as f64,
                100_000_000,
            );
        }
        let r = p.rates().unwrap();
        assert_eq!(r.particle_steps_per_s, 0.0, "{r:?}");
        assert!((r.sim_per_wall - 0.1).abs() < 1e-9, "{r:?}");
        let line = describe(Some(r), 5.0);
        assert!(
            line.contains("rigid bodies only") && line.contains("ETA 50 s"),
            "{line}"
        );
    }

    #[test]
    fn eta_unknown_without_a_window_or_without_progress() {
        let mut p = progress();
        assert!(describe(p.rates(), 1.0).contains("unknown"));
        let t0 = Instant::now();
        p.record(t0, 1.0, 0);
        p.record(t0 + Duration::from_secs(2), 1.0, 500);
        let line = describe(p.rates(), 1.0);
        assert!(
            line.contains("250 particle-steps/s") || line.contains("2.500e2"),
            "{line}"
        );
        assert!(line.contains("ETA unknown"), "{line}");
    }
}
