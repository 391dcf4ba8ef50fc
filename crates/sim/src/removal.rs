//! Removing cells from a running colony: death and outflow (docs/MODEL.md, "Death", "Outflow
//! boundaries"). One mechanism serves both.
//!
//! At the end of every step, after division and before the strain assignment at N0, the live
//! cells that are due are removed:
//! - **death**: cell i of strain s dies with the constant hazard δ_s = `death_rate`. Its death
//!   time is drawn once, as a pure function of the seed and its id: t_i = t0_i + E_i/δ_s with
//!   E_i = −ln(1 − U) a unit exponential keyed by (seed, id, [`Purpose::Death`]) and t0_i its
//!   birth time. It is removed at the end of the first step that ends at t ≥ t_i: the death
//!   time is independent of the step size and thread count, the removal is resolved to one
//!   step. A cell alive when the strains are assigned at N0 (its hazard may change then)
//!   restarts its clock there with a fresh draw (counter 1): for a constant hazard the residual
//!   lifetime of a survivor is again exponential (memorylessness), so this is exact. A cell that
//!   reaches its division length in the step it is due to die divides (division runs first),
//!   which shortens lifetimes by less than one step. δ = 0 draws nothing.
//! - **outflow**: a cell whose centre is outside the `[outflow]` box ([`crate::outflow`]).
//!
//! A cell due for both is recorded as a death. The removal itself ([`remove`]) compacts every
//! per-cell array stably (the survivors keep their memory order, positions, velocities and
//! lengths, bit for bit) and writes each removed cell's lineage record (time, reason). The
//! simulation then marks the neighbour list stale, so the next step rebuilds it; the implicit
//! integrator keeps no per-cell state between steps beyond the colony's own arrays (its warm
//! start is the stored velocities, its step control the scalar `State::step_scale`), so it
//! continues from the compacted colony as from any other.

use crate::colony::{Removal, State};
use crate::params::Params;
use crate::rng::{uniform, Purpose};
use colony_format::RemovalReason;

/// The unit exponential of cell `id`'s death clock (`restart` 0 at birth, 1 after the
/// assignment at N0).
#[inline]
pub fn unit_exponential(seed: u64, id: u64, restart: u64) -> f64 {
    // 1 − U ∈ (0, 1]: finite, ≥ 0
    -(1.0 - uniform(seed, id, Purpose::Death, restart)).ln()
}

/// The time cell `id` (born at `birth`) dies at hazard `delta` > 0, given the time the strains
/// were assigned (a cell born at or before it restarts its clock there).
pub fn death_time(seed: u64, id: u64, birth: f64, assigned_at: Option<f64>, delta: f64) -> f64 {
    match assigned_at {
        Some(ta) if birth <= ta => ta + unit_exponential(seed, id, 1) / delta,
        _ => birth + unit_exponential(seed, id, 0) / delta,
    }
}

/// The cells due for removal at the state's time: indices in memory order, each with its
/// reason. Empty, and nothing drawn, for a run without death rates or outflow box.
pub fn due(state: &State, params: &Params) -> Vec<(usize, RemovalReason)> {
    if !params.removes_cells() {
        return Vec::new();
    }
    let delta: Vec<f64> = params.traits().death_rate;
    let outflow = params.outflow.as_ref();
    let (c, t) = (&state.colony, state.time);
    (0..c.len())
        .filter_map(|i| {
            let d = delta[c.strain[i] as usize];
            if d > 0.0 {
                let id = c.id[i];
                let birth = state.lineage.get(id).birth_time;
                if t >= death_time(params.seed, id, birth, state.strains_assigned_at, d) {
                    return Some((i, RemovalReason::Death));
                }
            }
            match outflow {
                Some(o) if !o.contains(c.x[i], c.y[i]) => Some((i, RemovalReason::Outflow)),
                _ => None,
            }
        })
        .collect()
}

/// Remove the cells `due` (indices in increasing order, each with its reason) at the state's
/// time: a stable compaction of every per-cell array, and each removed cell's lineage record
/// closed with the time and reason.
pub fn remove(state: &mut State, due: &[(usize, RemovalReason)]) {
    if due.is_empty() {
        return;
    }
    let mut keep = vec![true; state.colony.len()];
    for &(i, reason) in due {
        debug_assert!(keep[i], "a cell removed twice");
        keep[i] = false;
        let id = state.colony.id[i];
        let rec = &mut state.lineage.records[id as usize];
        debug_assert!(rec.division_time.is_none() && rec.removal.is_none(), "cell {id} is not alive");
        rec.removal = Some(Removal { time: state.time, reason });
    }
    state.colony.retain(&keep);
}

/// Counts of removed cells by reason, from the lineage (deaths, outflows).
pub fn counts(state: &State) -> (u64, u64) {
    state.lineage.records.iter().fold((0, 0), |(d, o), r| match r.removal.map(|x| x.reason) {
        Some(RemovalReason::Death) => (d + 1, o),
        Some(RemovalReason::Outflow) => (d, o + 1),
        None => (d, o),
    })
}
