//! Growing one colony in memory from its initial condition to N cells, keeping
//! the states the statistics need (at N/4, N/2, the allele assignment and N) as
//! analysis snapshots.

use anyhow::{bail, Result};
use colony_analysis::lineage::{Lineage, LineageRecord, MissingParents};
use colony_analysis::{Rod, Snapshot};
use colony_sim::initial::initial_state;
use colony_sim::{Params, Simulation, State};
use std::time::Instant;

/// A grown colony: the captured states and what the growth cost.
pub struct Grown {
    /// First states with N ≥ ⌈N/4⌉, ⌈N/2⌉, N (in that order).
    pub quarter: Snapshot,
    pub half: Snapshot,
    pub last: Snapshot,
    /// First state with N ≥ allele_cells (where the alleles are assigned).
    pub assignment: Snapshot,
    /// The lineage at the end (it contains every cell of every captured state).
    pub lineage: Lineage,
    /// The simulation at the end (for the overlaps, from the engine's own contact law).
    pub sim: Simulation,
    pub wall_s: f64,
}

/// The analysis view of the live cells: positions, orientations, lengths,
/// velocities of the last step, ids and parents.
pub fn snapshot(state: &State, diameter: f64) -> Snapshot {
    let c = &state.colony;
    let rods = (0..c.len())
        .map(|i| Rod {
            vx: c.vx[i],
            vy: c.vy[i],
            id: Some(c.id[i]),
            parent: state.lineage.get(c.id[i]).parent,
            ..Rod::new(c.x[i], c.y[i], c.theta[i], c.length[i])
        })
        .collect();
    Snapshot::new(rods, diameter, state.time)
}

/// The simulation's lineage as the analysis crate's validated forest.
pub fn lineage(lin: &colony_sim::Lineage) -> Result<Lineage> {
    let records = lin
        .records
        .iter()
        .map(|r| LineageRecord {
            cell_id: r.id,
            parent_id: r.parent,
            birth_time: Some(r.birth_time),
            division_time: r.division_time,
            generation: Some(r.generation as u64),
            growth_rate: Some(r.growth_rate),
            strain: None,
            removal_time: r.removal.map(|x| x.time),
            removal_reason: r.removal.map(|x| x.reason),
        })
        .collect();
    Ok(Lineage::from_records(records, MissingParents::Error, "simulation lineage", None)?)
}

/// Grows from `params`' initial condition until the colony holds `params.max_cells`
/// cells. A colony that has not got there by `max_time` is an error (so a run
/// cannot loop forever), as is any numerical failure of the engine.
pub fn grow(params: &Params, allele_cells: usize) -> Result<Grown> {
    let n = params.max_cells as usize;
    let d0 = params.diameter();
    let targets = [n.div_ceil(4), n.div_ceil(2), allele_cells, n];
    let mut kept: [Option<Snapshot>; 4] = Default::default();
    let mut sim = Simulation::new(params.clone(), initial_state(params)?);
    let start = Instant::now();
    loop {
        let cells = sim.num_cells();
        for (t, k) in targets.iter().zip(kept.iter_mut()) {
            if k.is_none() && cells >= *t {
                *k = Some(snapshot(&sim.state, d0));
            }
        }
        if cells >= n {
            break;
        }
        if sim.state.time >= params.max_time {
            bail!(
                "{cells} cells at max_time = {} (N = {n} not reached; raise it with --set max_time=…)",
                params.max_time
            );
        }
        // the integrator bounds its own step (explicit: stability and dt_max; implicit: growth per step)
        sim.step(1.0)?;
    }
    let wall_s = start.elapsed().as_secs_f64();
    let lineage = lineage(&sim.state.lineage)?;
    let [quarter, half, assignment, last] = kept.map(|k| k.expect("every target ≤ N is passed on the way to N"));
    Ok(Grown { quarter, half, last, assignment, lineage, sim, wall_s })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapshot_and_lineage_carry_ids_and_parents() {
        let p = Params { aspect_ratio: 5.0, max_cells: 6, seed: 2, ..Params::default() };
        let g = grow(&p, 3).unwrap();
        assert!(g.last.rods.len() >= 6 && g.quarter.rods.len() >= 2 && g.half.rods.len() >= 3);
        assert!(g.assignment.rods.len() >= 3 && g.assignment.rods.len() <= g.last.rods.len());
        assert_eq!(g.last.diameter, 0.2);
        let st = &g.sim.state;
        assert_eq!(g.lineage.len(), st.lineage.records.len());
        for (i, r) in g.last.rods.iter().enumerate() {
            assert_eq!((r.x, r.theta, r.id), (st.colony.x[i], st.colony.theta[i], Some(st.colony.id[i])));
            let rec = st.lineage.get(r.id.unwrap());
            assert_eq!(r.parent, rec.parent);
            // depth in the analysis forest = generation in the simulation's lineage
            assert_eq!(g.lineage.depth(g.lineage.node(rec.id).unwrap()), rec.generation);
        }
        assert_eq!(g.last.time, st.time);
    }

    #[test]
    fn a_colony_that_cannot_reach_n_in_time_is_an_error() {
        let p = Params { aspect_ratio: 5.0, max_cells: 50, max_time: 0.5, ..Params::default() };
        let e = grow(&p, 25).err().unwrap().to_string();
        assert!(e.contains("max_time"), "{e}");
    }
}
