//! Where the time of `colony analyze` goes (`colony analyze INPUT --timings`): seconds per
//! stage, in the order the stages first ran. With more than one thread stages overlap (frames
//! are measured in parallel, and a per-frame stage reports its sum over frames; the H0
//! ensemble runs beside them), so they may add up to more than the wall time; with one thread
//! they add up to it.

use std::time::{Duration, Instant};

/// Seconds spent in each stage.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Timings {
    stages: Vec<(&'static str, Duration)>,
}

impl Timings {
    /// Adds `d` to `stage` (a new stage goes last).
    pub fn add(&mut self, stage: &'static str, d: Duration) {
        match self.stages.iter_mut().find(|(s, _)| *s == stage) {
            Some((_, t)) => *t += d,
            None => self.stages.push((stage, d)),
        }
    }

    /// Runs `f`, adding its wall time to `stage`.
    pub fn time<T>(&mut self, stage: &'static str, f: impl FnOnce() -> T) -> T {
        let start = Instant::now();
        let out = f();
        self.add(stage, start.elapsed());
        out
    }

    /// Adds every stage of `other`.
    pub fn merge(&mut self, other: &Timings) {
        for &(s, d) in &other.stages {
            self.add(s, d);
        }
    }

    /// (stage, time) in the order the stages first ran.
    pub fn stages(&self) -> &[(&'static str, Duration)] {
        &self.stages
    }

    /// A table for stderr: one `stage  seconds` line per stage, then `total` = `wall`.
    pub fn table(&self, wall: Duration) -> String {
        let mut s = String::from("stage            seconds\n");
        for (name, d) in &self.stages {
            s += &format!("{name:<16} {:>7.2}\n", d.as_secs_f64());
        }
        s += &format!("{:<16} {:>7.2}\n", "total (wall)", wall.as_secs_f64());
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stages_accumulate_in_first_seen_order() {
        let mut t = Timings::default();
        t.add("b", Duration::from_millis(5));
        t.add("a", Duration::from_millis(1));
        t.add("b", Duration::from_millis(7));
        let mut u = Timings::default();
        u.add("c", Duration::from_millis(2));
        u.add("a", Duration::from_millis(3));
        t.merge(&u);
        let want = [("b", 12), ("a", 4), ("c", 2)].map(|(s, ms)| (s, Duration::from_millis(ms)));
        assert_eq!(t.stages(), &want);
        assert_eq!(t.time("d", || 42), 42);
        assert_eq!(t.stages().last().map(|s| s.0), Some("d"));
        let table = t.table(Duration::from_millis(1500));
        assert!(
            table.contains("b                   0.01\n") && table.ends_with("total (wall)        1.50\n"),
            "{table}"
        );
    }
}
