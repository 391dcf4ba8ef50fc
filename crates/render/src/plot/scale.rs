//! Axis scales (linear, log₁₀), automatic limits and tick positions/labels.

/// Linear or base-10 logarithmic axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScaleKind {
    Linear,
    Log,
}

/// An axis scale with data limits lo < hi (lo > 0 for log).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    pub kind: ScaleKind,
    pub lo: f64,
    pub hi: f64,
}

/// One tick mark: major ticks carry a label.
#[derive(Debug, Clone, PartialEq)]
pub struct Tick {
    pub value: f64,
    pub label: Option<String>,
}

impl Scale {
    /// Position of `v` as a fraction of the axis: (v − lo)/(hi − lo), or
    /// (log v − log lo)/(log hi − log lo) on a log axis (NaN for v ≤ 0 there).
    pub fn frac(&self, v: f64) -> f64 {
        match self.kind {
            ScaleKind::Linear => (v - self.lo) / (self.hi - self.lo),
            ScaleKind::Log => {
                if v > 0.0 {
                    (v.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
                } else {
                    f64::NAN
                }
            }
        }
    }

    /// Whether `v` can be shown on this scale at all.
    pub fn valid(&self, v: f64) -> bool {
        v.is_finite() && (self.kind == ScaleKind::Linear || v > 0.0)
    }

    /// Tick marks inside [lo, hi]. Linear: multiples of a 1-2-5 step, about 5 of them.
    /// Log: every decade labelled 10ⁿ, with unlabelled minor ticks at 2–9 × 10ⁿ; when the
    /// range holds fewer than two decades, minor ticks 2 and 5 are labelled as numbers.
    pub fn ticks(&self) -> Vec<Tick> {
        let eps = 1e-9 * (self.hi - self.lo).abs();
        match self.kind {
            ScaleKind::Linear => {
                let step = nice_step(self.hi - self.lo, 5.0);
                let first = (self.lo / step - 1e-9).ceil() as i64;
                let last = (self.hi / step + 1e-9).floor() as i64;
                (first..=last)
                    .map(|k| k as f64 * step)
                    .map(|v| Tick { value: v, label: Some(format_value(v, step)) })
                    .collect()
            }
            ScaleKind::Log => {
                let (a, b) = (self.lo.log10().floor() as i32, self.hi.log10().ceil() as i32);
                let decades =
                    (a..=b).filter(|&e| 10f64.powi(e) >= self.lo - eps && 10f64.powi(e) <= self.hi + eps).count();
                let mut t = Vec::new();
                for e in a..=b {
                    for k in 1..10 {
                        let v = k as f64 * 10f64.powi(e);
                        if v < self.lo * (1.0 - 1e-9) || v > self.hi * (1.0 + 1e-9) {
                            continue;
                        }
                        let label = if k == 1 {
                            Some(pow10_label(e))
                        } else if decades < 2 && (k == 2 || k == 5) {
                            Some(format_value(v, 10f64.powi(e)))
                        } else {
                            None
                        };
                        t.push(Tick { value: v, label });
                    }
                }
                t
            }
        }
    }
}

/// Step from {1, 2, 5} × 10ᵏ closest to span/target (Heckbert's "nice numbers").
pub fn nice_step(span: f64, target: f64) -> f64 {
    let raw = (span / target).abs();
    if !(raw > 0.0 && raw.is_finite()) {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let nice = if f < 1.5 {
        1.0
    } else if f < 3.0 {
        2.0
    } else if f < 7.0 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

/// "10ⁿ" with Unicode superscripts (the minus is U+207B).
pub fn pow10_label(e: i32) -> String {
    let mut s = String::from("10");
    if e < 0 {
        s.push('⁻');
    }
    for c in e.unsigned_abs().to_string().chars() {
        s.push(SUPERSCRIPT[c.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// Format a tick value with as many decimals as the step needs; typographic minus (U+2212).
pub fn format_value(v: f64, step: f64) -> String {
    // snap round-off (e.g. 3 × 0.1 − 0.3) to an exact zero so it never prints as −0.0
    let v = if v.abs() < 1e-9 * step.abs() { 0.0 } else { v };
    let decimals = (-step.abs().log10() - 1e-9).ceil().max(0.0) as usize;
    let s = if v == 0.0 && (step.abs() >= 1e5 || step.abs() < 1e-4) {
        "0".to_string()
    } else if step.abs() >= 1e5 || step.abs() < 1e-4 {
        let e = v.abs().log10().floor() as i32;
        let m = v / 10f64.powi(e);
        format!("{}×{}", trim(format!("{m:.2}")), pow10_label(e))
    } else {
        format!("{v:.decimals$}")
    };
    s.replace('-', "−")
}

fn trim(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Limits with a fractional `margin` on each side (in log space for log axes); a zero span
/// is widened so the axis is never empty. Returns None when no value is usable.
pub fn auto_limits(kind: ScaleKind, lo: f64, hi: f64, margin: f64) -> (f64, f64) {
    match kind {
        ScaleKind::Linear => {
            let span = hi - lo;
            if span > 0.0 {
                (lo - margin * span, hi + margin * span)
            } else {
                let w = if lo != 0.0 { 0.1 * lo.abs() } else { 0.5 };
                (lo - w, hi + w)
            }
        }
        ScaleKind::Log => {
            let (a, b) = (lo.log10(), hi.log10());
            let span = b - a;
            if span > 0.0 {
                (10f64.powf(a - margin * span), 10f64.powf(b + margin * span))
            } else {
                (lo / 2.0, hi * 2.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_are_1_2_5() {
        assert_eq!(nice_step(10.0, 5.0), 2.0);
        assert_eq!(nice_step(1.0, 5.0), 0.2);
        assert_eq!(nice_step(30.0, 5.0), 5.0);
        assert_eq!(nice_step(35.0, 5.0), 10.0);
        assert_eq!(nice_step(0.09, 5.0), 0.02);
        assert_eq!(nice_step(900.0, 5.0), 200.0);
    }

    #[test]
    fn linear_ticks_and_labels() {
        let s = Scale { kind: ScaleKind::Linear, lo: -0.05, hi: 1.05 };
        let t: Vec<String> = s.ticks().into_iter().map(|t| t.label.unwrap()).collect();
        assert_eq!(t, ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let s = Scale { kind: ScaleKind::Linear, lo: -12.0, hi: 12.0 };
        let t: Vec<String> = s.ticks().into_iter().map(|t| t.label.unwrap()).collect();
        assert_eq!(t, ["−10", "−5", "0", "5", "10"]);
        assert_eq!(s.frac(0.0), 0.5);
    }

    #[test]
    fn log_ticks_decades_and_fraction() {
        let s = Scale { kind: ScaleKind::Log, lo: 0.01, hi: 100.0 };
        assert!((s.frac(10.0) - 0.75).abs() < 1e-12);
        assert!(s.frac(-1.0).is_nan());
        let t = s.ticks();
        let labels: Vec<&str> = t.iter().filter_map(|t| t.label.as_deref()).collect();
        assert_eq!(labels, ["10⁻²", "10⁻¹", "10⁰", "10¹", "10²"]);
        assert_eq!(t.len(), 4 * 9 + 1); // 9 ticks per decade plus the last decade
                                        // under two decades: 2 and 5 labelled too
        let s = Scale { kind: ScaleKind::Log, lo: 1.5, hi: 60.0 };
        let labels: Vec<String> = s.ticks().into_iter().filter_map(|t| t.label).collect();
        assert_eq!(labels, ["2", "5", "10¹", "20", "50"]);
    }

    #[test]
    fn limits_and_formatting() {
        assert_eq!(auto_limits(ScaleKind::Linear, 0.0, 10.0, 0.05), (-0.5, 10.5));
        let (a, b) = auto_limits(ScaleKind::Log, 1.0, 100.0, 0.05);
        assert!((a.log10() + 0.1).abs() < 1e-12 && (b.log10() - 2.1).abs() < 1e-12);
        assert_eq!(auto_limits(ScaleKind::Linear, 3.0, 3.0, 0.05), (2.7, 3.3));
        assert_eq!(format_value(250000.0, 1e5), "2.5×10⁵");
        assert_eq!(format_value(1e-17, 0.2), "0.0");
        assert_eq!(format_value(-1e-17, 1.0), "0");
        assert_eq!(pow10_label(-12), "10⁻¹²");
    }
}
