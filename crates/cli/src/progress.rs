//! Progress display: a one-line bar on a terminal, periodic log lines otherwise.

use colony_sim::run::Progress;
use std::io::{IsTerminal, Write};
use std::time::Instant;

pub struct Reporter {
    tty: bool,
    start: Instant,
    last_line: Option<Instant>,
}

impl Reporter {
    pub fn new() -> Self {
        Reporter { tty: std::io::stderr().is_terminal(), start: Instant::now(), last_line: None }
    }

    pub fn update(&mut self, p: &Progress) {
        let wall = self.start.elapsed().as_secs_f64();
        // rough ETA: the explicit step shrinks and the work per step grows with N,
        // so cost per simulated time ∝ N^1.6; remaining ≈ wall·((N_max/N)^1.6 − 1)
        let by_cells = wall * (((p.max_cells as f64) / (p.cells.max(1) as f64)).powf(1.6) - 1.0);
        let by_time = if p.time > 0.0 { wall * (p.max_time - p.time) / p.time } else { f64::INFINITY };
        let eta = by_cells.min(by_time).max(0.0);
        let frac =
            ((p.cells.max(1) as f64).ln() / (p.max_cells.max(2) as f64).ln()).max(p.time / p.max_time).clamp(0.0, 1.0);
        if self.tty {
            let width = 24;
            let filled = (frac * width as f64) as usize;
            let bar: String = "#".repeat(filled) + &"-".repeat(width - filled);
            eprint!(
                "\r[{bar}] {:>7}/{} cells  t = {:.3}  {:.0} steps/s  dt {:.1e}{}  ETA ~{}   ",
                p.cells,
                p.max_cells,
                p.time,
                p.steps_per_second,
                p.last_dt,
                awake(p),
                fmt_secs(eta)
            );
            let _ = std::io::stderr().flush();
        } else if self.last_line.is_none_or(|t| t.elapsed().as_secs_f64() >= 10.0) {
            eprintln!("{}", log_line(wall, p));
            self.last_line = Some(Instant::now());
        }
    }

    pub fn finish(&mut self) {
        if self.tty {
            eprintln!();
        }
    }
}

/// The line a run writes to a log (stderr not a terminal) every 10 s.
fn log_line(wall: f64, p: &Progress) -> String {
    format!(
        "[{:>8.1}s] cells {} / {}  t = {:.4}  steps {}  frames {}  {:.0} steps/s  dt {:.2e}{}",
        wall,
        p.cells,
        p.max_cells,
        p.time,
        p.steps,
        p.frames,
        p.steps_per_second,
        p.last_dt,
        awake(p)
    )
}

/// With `[active_set]`: the share of the cells awake (the rest are asleep, frozen in place).
fn awake(p: &Progress) -> String {
    match p.awake {
        Some(a) => format!("  awake {:.1} %", 100.0 * a as f64 / p.cells.max(1) as f64),
        None => String::new(),
    }
}

fn fmt_secs(s: f64) -> String {
    if !s.is_finite() {
        return "?".into();
    }
    let s = s as u64;
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, s % 3600 / 60)
    } else if s >= 60 {
        format!("{}m{:02}s", s / 60, s % 60)
    } else {
        format!("{s}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn progress(awake: Option<usize>) -> Progress {
        Progress {
            cells: 2000,
            max_cells: 25000,
            time: 1.5,
            max_time: 100.0,
            steps: 640,
            frames: 4,
            steps_per_second: 120.0,
            last_dt: 3.3e-3,
            awake,
        }
    }

    #[test]
    fn the_log_line_shows_the_awake_share_only_with_an_active_set() {
        let line = log_line(12.0, &progress(None));
        assert_eq!(line, "[    12.0s] cells 2000 / 25000  t = 1.5000  steps 640  frames 4  120 steps/s  dt 3.30e-3");
        assert!(log_line(12.0, &progress(Some(1381))).ends_with("dt 3.30e-3  awake 69.0 %"));
        assert!(log_line(12.0, &progress(Some(0))).ends_with("awake 0.0 %"));
    }
}
