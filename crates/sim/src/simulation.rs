//! The explicit pipeline of one step (rapier style: plain state, explicit stages).
//!
//! step(dt_limit):
//! 1. neighbour stage ([`NeighborStage::update`]): the list brought up to date if stale or a
//!    cell moved > skin/2 (refreshed for a few cells where the integrator allows it, else
//!    rebuilt with the spatial sort);
//! 2. forces on the current state; failure check (NaN, overlap > max_overlap·d0);
//!    with a nutrient field, the nutrient stage ([`crate::nutrient::stage::solve_field`]): the
//!    field solved for the cells where they are, each cell's growth factor set;
//! 3. integrator: positions and orientations advance by dt ≤ dt_limit, velocities stored;
//! 4. growth stage [`crate::growth::grow`] (skipped when the integrator grows the cells
//!    inside its step, with the same function), time += dt;
//! 5. division of every cell with l ≥ l0; the neighbour stage adds the daughters' pairs or
//!    marks the list stale ([`NeighborStage::divided`]);
//! 6. removal of the cells that died or left the outflow box ([`crate::removal`]); the list
//!    is then marked stale ([`NeighborStage::removed`]).

use crate::colony::State;
use crate::contact::ContactLaw;
use crate::division::divide_ready;
use crate::forces::Forces;
use crate::growth::grow;
use crate::integrator::{make_integrator, ContactCheck, Integrator, StepContext};
use crate::neighbor::{ListUpdate, NeighborStage, VerletList};
use crate::nutrient::stage::{account, solve_field, FieldFailure, StageTimes};
use crate::params::Params;
use crate::walls::{WallSet, Walls};
use std::sync::Arc;

/// A numerical failure, with where and when it happened.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("overlap {overlap:.4e} between cells {a} and {b} exceeds max_overlap·d0 = {limit:.4e} at time {time} (step {step})")]
    Overlap { time: f64, step: u64, a: u64, b: u64, overlap: f64, limit: f64 },
    #[error("non-finite force or position on cell {id} at time {time} (step {step})")]
    NonFinite { time: f64, step: u64, id: u64 },
    #[error("overlap {overlap:.4e} between cell {id} and wall {wall} (walls[{wall}]) exceeds max_overlap·d0 = {limit:.4e} at time {time} (step {step})")]
    WallOverlap { time: f64, step: u64, id: u64, wall: u32, overlap: f64, limit: f64 },
    #[error("{failure} at time {time} (step {step})")]
    Nutrient { time: f64, step: u64, failure: FieldFailure },
}

/// Counters for diagnostics and benchmarks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    pub steps: u64,
    pub rebuilds: u64,
    /// list updates for a few moved or divided cells instead of a rebuild (implicit integrator)
    pub refreshes: u64,
    pub divisions: u64,
    /// cells removed (death or outflow) in this session (the run's totals are in the lineage)
    pub removals: u64,
    /// pair evaluations (list entries evaluated, touching or not)
    pub pair_evaluations: u64,
    pub last_dt: f64,
    /// wall seconds in the nutrient stage in this session (benchmarks)
    pub nutrient_seconds: f64,
    /// where that time went (layout, deposit, solve, sampling) and the solver's iterations
    pub nutrient_parts: StageTimes,
}

/// A colony and everything needed to advance it.
pub struct Simulation {
    pub params: Params,
    pub state: State,
    law: ContactLaw,
    neighbors: NeighborStage,
    forces: Forces,
    forces_fresh: bool,
    integrator: Box<dyn Integrator>,
    pub stats: Stats,
}

/// The assignment of strains at N0, if the run has one and it is still ahead.
fn assign_strains(state: &mut State, params: &Params) {
    if let (Some(a), None) = (&params.assign_strains, state.strains_assigned_at) {
        crate::assignment::assign_once(state, a, &params.traits(), params.seed);
    }
}

impl Simulation {
    pub fn new(params: Params, mut state: State) -> Simulation {
        // founders that are already N0 or more get their strains before the first step (a
        // resumed state that has them keeps them)
        assign_strains(&mut state, &params);
        let law = ContactLaw::of(&params);
        // a fresh run's field exists from its first frame on (a resumed state carries its own)
        if let (Some(n), None) = (&params.nutrient, &state.nutrient) {
            // the first solve starts from c∞ everywhere; a failure there shows again at the first step
            let _ = solve_field(&mut state, n, law.d0, None, &mut StageTimes::default());
        }
        let mut integrator = make_integrator(params.integrator);
        let neighbors = NeighborStage::new(law.d0, params.skin * law.d0, integrator.refreshes_list());
        let mut forces = Forces::default();
        if !params.walls.is_empty() {
            let c = &state.colony;
            let centres: Vec<[f64; 2]> = c.x.iter().zip(&c.y).map(|(&x, &y)| [x, y]).collect();
            let walls: Walls = Arc::new(WallSet::facing(&params.walls, &centres));
            forces.set_walls(walls.clone());
            integrator.set_walls(walls);
        }
        Simulation { params, state, law, neighbors, forces, forces_fresh: false, integrator, stats: Stats::default() }
    }

    pub fn num_cells(&self) -> usize {
        self.state.colony.len()
    }

    /// The current neighbour list (for benchmarks and diagnostics).
    pub fn neighbor_list(&self) -> &VerletList {
        self.neighbors.list()
    }

    pub fn law(&self) -> ContactLaw {
        self.law
    }

    /// The integrator in use (for its name and work counters).
    pub fn integrator(&self) -> &dyn Integrator {
        self.integrator.as_ref()
    }

    /// Rebuild the neighbour list now (spatial sort included). The runner does
    /// this at every frame, so the memory order, and with it every floating-point
    /// sum, is a function of the state at the frame alone: a run resumed from a
    /// checkpoint continues bit for bit.
    pub fn rebuild_neighbors(&mut self) {
        self.neighbors.rebuild(&mut self.state.colony);
        self.stats.rebuilds += 1;
        self.forces_fresh = false;
    }

    /// Make list and forces current and check the state; the forces are reused by the next step.
    pub fn refresh(&mut self) -> Result<&Forces, SimError> {
        self.update_list();
        if !self.forces_fresh {
            self.forces.compute(&self.state.colony, self.neighbors.list(), self.law);
            self.stats.pair_evaluations += self.neighbors.list().pairs.len() as u64;
            self.forces_fresh = true;
        }
        self.check()?;
        Ok(&self.forces)
    }

    /// Make the neighbour list current (the neighbour stage decides how) and count what it did.
    fn update_list(&mut self) {
        match self.neighbors.update(&mut self.state.colony) {
            ListUpdate::Current => {}
            ListUpdate::Refreshed => {
                self.stats.refreshes += 1;
                self.forces_fresh = false;
            }
            ListUpdate::Rebuilt { .. } => {
                self.stats.rebuilds += 1;
                self.forces_fresh = false;
            }
        }
    }

    fn check(&self) -> Result<(), SimError> {
        let (t, step) = (self.state.time, self.state.step);
        let c = &self.state.colony;
        if let Some(i) = self.forces.first_non_finite() {
            return Err(SimError::NonFinite { time: t, step, id: c.id[i] });
        }
        if let Some(i) = (0..c.len()).find(|&i| !(c.x[i].is_finite() && c.y[i].is_finite() && c.theta[i].is_finite())) {
            return Err(SimError::NonFinite { time: t, step, id: c.id[i] });
        }
        let limit = self.params.max_overlap * self.law.d0;
        if self.forces.max_overlap > limit {
            let [a, b] = self.forces.max_overlap_pair.expect("overlap implies a pair");
            return Err(SimError::Overlap {
                time: t,
                step,
                a: c.id[a as usize],
                b: c.id[b as usize],
                overlap: self.forces.max_overlap,
                limit,
            });
        }
        if let Some((i, wall)) = self.forces.max_wall_contact.filter(|_| self.forces.max_wall_overlap > limit) {
            let overlap = self.forces.max_wall_overlap;
            return Err(SimError::WallOverlap { time: t, step, id: c.id[i as usize], wall, overlap, limit });
        }
        Ok(())
    }

    /// The failure check on an integrator's report of the configuration it ended on.
    fn check_final(&self, check: ContactCheck) -> Result<(), SimError> {
        let (time, step) = (self.state.time, self.state.step);
        if let Some(id) = check.non_finite {
            return Err(SimError::NonFinite { time, step, id });
        }
        let limit = self.params.max_overlap * self.law.d0;
        match check.pair {
            Some([a, b]) if check.max_overlap > limit => {
                return Err(SimError::Overlap { time, step, a, b, overlap: check.max_overlap, limit })
            }
            _ => {}
        }
        match check.wall {
            Some((id, wall)) if check.wall_overlap > limit => {
                Err(SimError::WallOverlap { time, step, id, wall, overlap: check.wall_overlap, limit })
            }
            _ => Ok(()),
        }
    }

    /// The nutrient stage (`crate::nutrient::stage`): with a field, solve it for the cells as they
    /// are now (in the memory order the integrator will see) and set their growth factors.
    fn nutrient_stage(&mut self) -> Result<(), SimError> {
        let pressure = self.pressure_factors();
        let Some(n) = &self.params.nutrient else {
            if let Some(p) = pressure {
                self.state.colony.growth_factor = p;
            }
            return Ok(());
        };
        let t0 = std::time::Instant::now();
        let r = solve_field(&mut self.state, n, self.law.d0, pressure.as_deref(), &mut self.stats.nutrient_parts);
        self.stats.nutrient_seconds += t0.elapsed().as_secs_f64();
        r.map_err(|failure| SimError::Nutrient { time: self.state.time, step: self.state.step, failure })
    }

    /// With `growth_pressure` = p_c: every cell's max(0, 1 − p_i/p_c), p_i its contact pressure on
    /// the state before the step (the forces are evaluated here if the integrator did not need them).
    fn pressure_factors(&mut self) -> Option<Vec<f64>> {
        let pc = self.params.growth_pressure?;
        if !self.forces_fresh {
            self.forces.compute(&self.state.colony, self.neighbors.list(), self.law);
            self.forces_fresh = true;
        }
        let p = self.forces.pressure(&self.state.colony, self.neighbors.list());
        Some(p.into_iter().map(|p| (1.0 - p / pc).max(0.0)).collect())
    }

    /// One step of at most `dt_limit`; returns the step taken.
    ///
    /// The failure check runs on the state before the step, with the forces evaluated
    /// there; or, for an integrator that reports its final contacts (the implicit one,
    /// which evaluates them anyway), on the configuration the step ended on, before the
    /// divisions.
    pub fn step(&mut self, dt_limit: f64) -> Result<f64, SimError> {
        if self.integrator.final_contacts().is_none() {
            self.refresh()?;
        } else {
            // the list as `refresh` leaves it, so the trajectory is the same either way
            self.update_list();
        }
        self.nutrient_stage()?;
        let ctx = StepContext {
            colony: &mut self.state.colony,
            neighbors: &mut self.neighbors,
            forces: &mut self.forces,
            law: self.law,
            params: &self.params,
            step_scale: &mut self.state.step_scale,
        };
        let dt = self.integrator.step(ctx, dt_limit);
        self.forces_fresh = false;
        if !self.integrator.applies_growth() {
            grow(&mut self.state.colony, dt);
        }
        account(&mut self.state, dt);
        self.state.time = if dt >= dt_limit { self.state.time + dt_limit } else { self.state.time + dt };
        self.state.step += 1;
        if let Some(check) = self.integrator.final_contacts() {
            self.check_final(check)?;
        }
        let mut mothers = divide_ready(&mut self.state, &self.params);
        if !mothers.is_empty() {
            mothers.sort_unstable();
            if self.neighbors.divided(&self.state.colony, &mothers) {
                self.stats.refreshes += 1;
            }
            self.stats.divisions += mothers.len() as u64;
        }
        let due = crate::removal::due(&self.state, &self.params);
        if !due.is_empty() {
            crate::removal::remove(&mut self.state, &due);
            self.neighbors.removed();
            self.stats.removals += due.len() as u64;
            if self.params.active_set.is_some() {
                // wake rule (e): a removal changes its neighbours' forces (`crate::active_set`)
                crate::active_set::wake_all(&mut self.state.colony);
            }
        }
        assign_strains(&mut self.state, &self.params);
        self.stats.steps += 1;
        self.stats.last_dt = dt;
        Ok(dt)
    }

    /// One step towards `t_end`: at most `t_end − time`, and landing on `t_end`
    /// exactly (not up to rounding) when the step reaches it, so frames sit on
    /// t_k = k·frame_interval bit for bit.
    pub fn step_toward(&mut self, t_end: f64) -> Result<f64, SimError> {
        let remaining = t_end - self.state.time;
        let dt = self.step(remaining)?;
        if dt >= remaining {
            self.state.time = t_end;
        }
        Ok(dt)
    }

    /// Step until `time == t_end` exactly (the last step is shortened), the colony reaches
    /// `max_cells`, or it has no cells left.
    pub fn advance_to(&mut self, t_end: f64, max_cells: usize) -> Result<(), SimError> {
        while self.state.time < t_end && self.num_cells() < max_cells && self.num_cells() > 0 {
            self.step_toward(t_end)?;
        }
        Ok(())
    }
}
