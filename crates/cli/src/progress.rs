//! The progress bar of `gtt fly`: simulation time and real-time factor, on
//! a terminal only (off a terminal nothing but the summary is printed).

use std::io::IsTerminal;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

pub struct Progress {
    bar: Option<ProgressBar>,
    start: Instant,
    last_draw_s: f64,
}

impl Progress {
    pub fn new(duration_s: f64) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = ProgressBar::new(duration_s.ceil().max(1.0) as u64);
            let style = ProgressStyle::with_template("{bar:40} {pos:>6}/{len} s sim  {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar());
            b.set_style(style);
            b
        });
        Self {
            bar,
            start: Instant::now(),
            last_draw_s: -1.0,
        }
    }

    /// Called at every log tick with the simulation time.
    pub fn update(&mut self, t_s: f64) {
        let Some(bar) = &self.bar else { return };
        if t_s - self.last_draw_s < 1.0 {
            return;
        }
        self.last_draw_s = t_s;
        let wall = self.start.elapsed().as_secs_f64().max(1e-9);
        bar.set_position(t_s as u64);
        bar.set_message(format!("{:.0}x real time", t_s / wall));
    }

    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}
