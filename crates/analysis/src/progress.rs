//! Progress over frames on stderr, for the `colony analyze` commands.

use std::io::{IsTerminal, Write};
use std::time::Instant;

/// Progress over frames on stderr: a bar on a terminal, a line every 10 s otherwise.
pub struct Bar {
    on: bool,
    tty: bool,
    start: Instant,
    last: Option<Instant>,
    drawn: bool,
}

impl Bar {
    pub fn new(quiet: bool) -> Self {
        Bar { on: !quiet, tty: std::io::stderr().is_terminal(), start: Instant::now(), last: None, drawn: false }
    }
    pub fn update(&mut self, what: &str, done: usize, total: usize) {
        if !self.on {
            return;
        }
        let t = self.start.elapsed().as_secs_f64();
        if self.tty {
            let width = 24;
            let filled = (done * width).checked_div(total).unwrap_or(width);
            eprint!("\r{what:>7} [{}{}] {done}/{total}  {t:.1} s   ", "#".repeat(filled), "-".repeat(width - filled));
            let _ = std::io::stderr().flush();
            self.drawn = true;
        } else if self.last.map_or(t >= 10.0, |l| l.elapsed().as_secs_f64() >= 10.0) {
            eprintln!("[{t:>7.1} s] {what} {done}/{total}");
            self.last = Some(Instant::now());
        }
    }
    pub fn finish(&mut self) {
        if self.drawn {
            eprintln!();
            self.drawn = false;
        }
    }
}
