//! Braiding of point trajectories (e.g. the +½ defects): the braid the trajectories form and
//! its finite-time braiding exponent, per window of time (docs/ANALYSIS.md, "Braiding").
//!
//! [`measure_braid`] takes the trajectories and [`BraidParams`] and returns a
//! [`BraidResult`]: the trajectories' time span is cut into windows ([`windows`]), the strands
//! alive throughout a window are projected on the axis and their exchanges read as a braid word
//! ([`generators`]), and the word's stretching of a loop ([`loop_coords`]) gives the FTBE
//! ([`entropy`]). [`burau`] is an independent lower bound used to validate the loop
//! coordinates; [`tracks_csv`] reads trajectories from tables.

pub mod burau;
pub mod entropy;
pub mod generators;
pub mod loop_coords;
pub mod tracks_csv;
pub mod trajectory;
pub mod windows;

pub use trajectory::Trajectory;

/// Windows with fewer strands get no FTBE: a braid on two strands has zero entropy, so its
/// loop growth (the twisting of a pair) is not braiding.
pub const MIN_STRANDS: usize = 3;

/// Parameters of [`measure_braid`].
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BraidParams {
    /// Window length T, in the trajectories' time unit; `None`: [`DEFAULT_WINDOW_SAMPLES`]
    /// sampling intervals ([`windows::sampling_interval`]).
    pub window: Option<f64>,
    /// Projection axis, radians counter-clockwise from x. Default 0.
    pub axis: f64,
}

impl Default for BraidParams {
    fn default() -> Self {
        BraidParams { window: None, axis: 0.0 }
    }
}

/// The default window, in sampling intervals (frames): the study's +½ tracks live for at most
/// ~35 frames, most for a few, so longer windows leave too few strands alive throughout.
pub const DEFAULT_WINDOW_SAMPLES: f64 = 5.0;

/// Why [`measure_braid`] cannot measure.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum BraidError {
    #[error("window {0}: must be finite and > 0")]
    Window(f64),
    #[error("axis {0}: must be finite")]
    Axis(f64),
    #[error("no trajectories")]
    NoTrajectories,
    #[error("trajectory {id}: {message}")]
    Trajectory { id: u64, message: String },
    #[error("window {window} is longer than the trajectories' time span {span}")]
    WindowTooLong { window: f64, span: f64 },
    #[error("cannot choose a default window: all observations are at one time")]
    NoSamplingInterval,
    #[error("window {window} cuts the time span {span} into {count} windows, more than {MAX_WINDOWS}")]
    TooManyWindows { window: f64, span: f64, count: f64 },
}

/// The most windows one measurement makes (each looks at every trajectory).
pub const MAX_WINDOWS: usize = 100_000;

/// One window's braid.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct WindowResult {
    pub index: usize,
    pub t_start: f64,
    pub t_end: f64,
    /// Strands: trajectories alive throughout the window.
    pub strands: usize,
    /// Their ids, in input order (the order of strand numbers before projection).
    pub ids: Vec<u64>,
    /// The braid word (+i = σ_i, −i = σ_i^{−1}), in time order.
    pub word: Vec<i32>,
    /// Crossings where two strands coincided (sign undefined; [`generators`]).
    pub collisions: usize,
    /// ln(L(T)/L(0)) (`None` below [`MIN_STRANDS`] strands).
    pub log_stretch: Option<f64>,
    /// FTBE = ln(L(T)/L(0)) / T (`None` below [`MIN_STRANDS`] strands).
    pub ftbe: Option<f64>,
    /// The most exchanges one pair of strands made ([`generators::Word::max_pair_exchanges`]):
    /// ≤ 1 is a window without braiding, whatever its FTBE.
    pub max_pair_exchanges: usize,
}

/// The braid of the trajectories, per window.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BraidResult {
    /// Window length T used.
    pub window: f64,
    /// Projection axis, radians.
    pub axis: f64,
    /// Number of trajectories given.
    pub trajectories: usize,
    pub windows: Vec<WindowResult>,
    /// Windows with an FTBE (≥ [`MIN_STRANDS`] strands).
    pub measured: usize,
    /// Mean FTBE over the measured windows (None when there is none).
    pub ftbe_mean: Option<f64>,
    /// Sample standard deviation (n − 1) of the FTBE over the measured windows (None below 2).
    pub ftbe_std: Option<f64>,
    /// Total word length over the measured windows.
    pub generators_total: usize,
    /// Mean log-stretch ln(L(T)/L(0)) over the measured windows (None when there is none).
    pub log_stretch_mean: Option<f64>,
    /// Measured windows in which some pair of strands exchanged more than once (the only
    /// windows that can show braiding).
    pub windows_repeated: usize,
}

fn check(trajectories: &[Trajectory]) -> Result<(), BraidError> {
    for tr in trajectories {
        let bad = |message: String| BraidError::Trajectory { id: tr.id, message };
        if tr.t.is_empty() || tr.t.len() != tr.xy.len() {
            return Err(bad(format!("{} times but {} positions (need ≥ 1 of each)", tr.t.len(), tr.xy.len())));
        }
        if let Some(k) = (0..tr.t.len()).find(|&k| !tr.t[k].is_finite() || !tr.xy[k].iter().all(|v| v.is_finite())) {
            return Err(bad(format!("observation {k} is not finite")));
        }
        if let Some(k) = (1..tr.t.len()).find(|&k| tr.t[k] <= tr.t[k - 1]) {
            return Err(bad(format!("time {} at observation {k} is not after {}", tr.t[k], tr.t[k - 1])));
        }
    }
    Ok(())
}

/// The braid of `trajectories` per window, and its FTBE (see the module docs).
pub fn measure_braid(trajectories: &[Trajectory], params: &BraidParams) -> Result<BraidResult, BraidError> {
    if !params.axis.is_finite() {
        return Err(BraidError::Axis(params.axis));
    }
    if trajectories.is_empty() {
        return Err(BraidError::NoTrajectories);
    }
    check(trajectories)?;
    let window = match params.window {
        Some(w) => w,
        None => {
            DEFAULT_WINDOW_SAMPLES * windows::sampling_interval(trajectories).ok_or(BraidError::NoSamplingInterval)?
        }
    };
    if !(window.is_finite() && window > 0.0) {
        return Err(BraidError::Window(window));
    }
    let (t0, t1) = windows::span(trajectories).expect("trajectories");
    if window > (t1 - t0) * (1.0 + windows::TIME_TOL) {
        return Err(BraidError::WindowTooLong { window, span: t1 - t0 });
    }
    let count = windows::window_count(trajectories, window);
    if count > MAX_WINDOWS as f64 {
        return Err(BraidError::TooManyWindows { window, span: t1 - t0, count });
    }
    let mut out = Vec::new();
    for w in windows::windows(trajectories, window) {
        let word = generators::braid_word(&w.times, &w.positions, params.axis);
        let n = w.strands.len();
        let log_stretch = (n >= MIN_STRANDS).then(|| entropy::log_stretch(&word.generators, n));
        out.push(WindowResult {
            index: w.index,
            t_start: w.t_start,
            t_end: w.t_end,
            strands: n,
            ids: w.strands.iter().map(|&s| trajectories[s].id).collect(),
            word: word.generators,
            collisions: word.collisions,
            log_stretch,
            ftbe: log_stretch.map(|l| l / window),
            max_pair_exchanges: word.max_pair_exchanges,
        });
    }
    let values: Vec<f64> = out.iter().filter_map(|w| w.ftbe).collect();
    let m = values.len();
    let ftbe_mean = (m > 0).then(|| values.iter().sum::<f64>() / m as f64);
    let ftbe_std = ftbe_mean.filter(|_| m > 1).map(|mu| {
        let ss: f64 = values.iter().map(|v| (v - mu) * (v - mu)).sum();
        (ss / (m - 1) as f64).sqrt()
    });
    let generators_total = out.iter().filter(|w| w.ftbe.is_some()).map(|w| w.word.len()).sum();
    let stretches: Vec<f64> = out.iter().filter_map(|w| w.log_stretch).collect();
    let log_stretch_mean = (m > 0).then(|| stretches.iter().sum::<f64>() / m as f64);
    let windows_repeated = out.iter().filter(|w| w.ftbe.is_some() && w.max_pair_exchanges > 1).count();
    Ok(BraidResult {
        window,
        axis: params.axis,
        trajectories: trajectories.len(),
        measured: m,
        ftbe_mean,
        ftbe_std,
        generators_total,
        log_stretch_mean,
        windows_repeated,
        windows: out,
    })
}
