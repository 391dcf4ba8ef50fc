//! Growing one colony in memory from its initial condition to N cells, keeping
//! the states the statistics need (at N/4, N/2, the allele assignment and N) as
//! analysis snapshots; optionally with checkpoints, so that a killed run continues.

use anyhow::{bail, Context, Result};
use colony_analysis::lineage::{Lineage, LineageRecord, MissingParents};
use colony_analysis::{Rod, Snapshot};
use colony_sim::initial::initial_state;
use colony_sim::run::checkpoint::params_hash;
use colony_sim::{Params, Simulation, State};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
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

/// A run's checkpoints (`--checkpoint-every`): every `every` of simulated time the neighbour
/// list is rebuilt (as `colony run` does at each frame, so that the order of every sum after it
/// is a function of the state alone) and the state, with the states captured so far, is written
/// atomically to `path`. A run that finds `path` continues from it bit for bit; the file is
/// removed when the run reaches N. The integrator's own counters (the diagnostics column) then
/// cover the last segment only.
pub struct Checkpoints {
    pub path: PathBuf,
    pub every: f64,
    /// stop with an error after this many checkpoints, as a kill would (for the tests)
    pub stop_after: Option<u32>,
}

/// What a checkpoint holds.
#[derive(Serialize, Deserialize)]
struct Saved {
    state: State,
    /// the states captured at the targets so far (see [`grow`])
    captured: Vec<Option<State>>,
    steps: u64,
    rebuilds: u64,
    divisions: u64,
    pair_evaluations: u64,
    wall_s: f64,
}

fn save(c: &Checkpoints, sim: &Simulation, captured: &[Option<State>], wall_s: f64) -> Result<()> {
    let s = &sim.stats;
    let saved = Saved {
        state: sim.state.clone(),
        captured: captured.to_vec(),
        steps: s.steps,
        rebuilds: s.rebuilds,
        divisions: s.divisions,
        pair_evaluations: s.pair_evaluations,
        wall_s,
    };
    let body = bincode::serialize(&saved).context("encoding a checkpoint")?;
    colony_format::checkpoint::save(&c.path, &params_hash(&sim.params), &body)
        .with_context(|| format!("writing {}", c.path.display()))
}

/// The checkpoint at `path`, checked against the run's parameters.
fn load(path: &Path, params: &Params) -> Result<Saved> {
    let env = colony_format::checkpoint::load(path)?;
    if env.params_hash != params_hash(params) {
        bail!("{}: a checkpoint of other parameters (delete it to start this run again)", path.display());
    }
    bincode::deserialize(&env.body).with_context(|| format!("{}: the checkpoint cannot be decoded", path.display()))
}

/// Grows from `params`' initial condition until the colony holds `params.max_cells`
/// cells, with checkpoints if `checkpoints` is given (continuing from one it finds). A colony
/// that has not got there by `max_time` is an error (so a run cannot loop forever), as is any
/// numerical failure of the engine.
pub fn grow(params: &Params, allele_cells: usize, checkpoints: Option<&Checkpoints>) -> Result<Grown> {
    let n = params.max_cells as usize;
    let d0 = params.diameter();
    let targets = [n.div_ceil(4), n.div_ceil(2), allele_cells, n];
    let resumed = match checkpoints.filter(|c| c.path.exists()) {
        Some(c) => Some(load(&c.path, params)?),
        None => None,
    };
    let (mut sim, mut captured, wall_before) = match resumed {
        Some(saved) => {
            let mut sim = Simulation::new(params.clone(), saved.state);
            sim.rebuild_neighbors();
            sim.stats.steps = saved.steps;
            sim.stats.rebuilds = saved.rebuilds;
            sim.stats.divisions = saved.divisions;
            sim.stats.pair_evaluations = saved.pair_evaluations;
            (sim, saved.captured, saved.wall_s)
        }
        None => (Simulation::new(params.clone(), initial_state(params)?), vec![None; targets.len()], 0.0),
    };
    if captured.len() != targets.len() {
        bail!("a checkpoint with {} captured states (expected {})", captured.len(), targets.len());
    }
    let next_after = |t: f64, every: f64| ((t / every).floor() + 1.0) * every;
    let mut next = checkpoints.map(|c| next_after(sim.state.time, c.every));
    let mut saves = 0;
    let start = Instant::now();
    loop {
        let cells = sim.num_cells();
        for (t, k) in targets.iter().zip(captured.iter_mut()) {
            if k.is_none() && cells >= *t {
                *k = Some(sim.state.clone());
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
        if let (Some(c), Some(due)) = (checkpoints, next) {
            if sim.state.time >= due {
                sim.rebuild_neighbors();
                save(c, &sim, &captured, wall_before + start.elapsed().as_secs_f64())?;
                saves += 1;
                if c.stop_after == Some(saves) {
                    bail!("stopped after {saves} checkpoints");
                }
                next = Some(next_after(sim.state.time, c.every));
            }
        }
        // the integrator bounds its own step (explicit: stability and dt_max; implicit: growth per step)
        sim.step(1.0)?;
    }
    let wall_s = wall_before + start.elapsed().as_secs_f64();
    let lineage = lineage(&sim.state.lineage)?;
    let mut kept = captured
        .iter()
        .map(|s| s.as_ref().map(|s| snapshot(s, d0)).expect("every target ≤ N is passed on the way to N"));
    let (quarter, half, assignment, last) =
        (kept.next().unwrap(), kept.next().unwrap(), kept.next().unwrap(), kept.next().unwrap());
    if let Some(c) = checkpoints.filter(|c| c.path.exists()) {
        std::fs::remove_file(&c.path).with_context(|| format!("removing {}", c.path.display()))?;
    }
    Ok(Grown { quarter, half, last, assignment, lineage, sim, wall_s })
}

#[cfg(test)]
mod tests {
    use super::*;
    use colony_sim::params::IntegratorKind;

    #[test]
    fn snapshot_and_lineage_carry_ids_and_parents() {
        let p = Params { aspect_ratio: 5.0, max_cells: 6, seed: 2, ..Params::default() };
        let g = grow(&p, 3, None).unwrap();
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

    /// Every rod of two snapshots, bit for bit.
    fn same(a: &Snapshot, b: &Snapshot) -> bool {
        a.time == b.time
            && a.rods.len() == b.rods.len()
            && a.rods.iter().zip(&b.rods).all(|(p, q)| {
                [p.x, p.y, p.theta, p.length, p.vx, p.vy].map(f64::to_bits)
                    == [q.x, q.y, q.theta, q.length, q.vx, q.vy].map(f64::to_bits)
                    && (p.id, p.parent) == (q.id, q.parent)
            })
    }

    #[test]
    fn a_run_killed_after_a_checkpoint_continues_bit_for_bit() {
        let dir = tempfile::tempdir().unwrap();
        for integrator in [IntegratorKind::Implicit, IntegratorKind::Explicit] {
            let p = Params { aspect_ratio: 3.0, max_cells: 60, seed: 4, integrator, ..Params::default() };
            let ck = |name: &str, stop_after| Checkpoints { path: dir.path().join(name), every: 0.5, stop_after };
            let whole = grow(&p, 20, Some(&ck("whole", None))).unwrap();
            assert!(!dir.path().join("whole").exists(), "removed at the end");
            let e = grow(&p, 20, Some(&ck("killed", Some(3)))).err().unwrap().to_string();
            assert!(e.contains("stopped after 3"), "{e}");
            assert!(dir.path().join("killed").exists());
            let resumed = grow(&p, 20, Some(&ck("killed", None))).unwrap();
            for (a, b) in [
                (&whole.quarter, &resumed.quarter),
                (&whole.half, &resumed.half),
                (&whole.assignment, &resumed.assignment),
                (&whole.last, &resumed.last),
            ] {
                assert!(same(a, b), "{integrator:?}: N = {}", a.rods.len());
            }
            assert_eq!(whole.sim.stats.steps, resumed.sim.stats.steps, "{integrator:?}");
            assert_eq!(whole.sim.stats.rebuilds, resumed.sim.stats.rebuilds, "{integrator:?}");
        }
    }

    #[test]
    fn a_checkpoint_of_other_parameters_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let p = Params { aspect_ratio: 3.0, max_cells: 40, seed: 4, ..Params::default() };
        let ck = |stop_after| Checkpoints { path: dir.path().join("k"), every: 0.5, stop_after };
        assert!(grow(&p, 20, Some(&ck(Some(1)))).is_err());
        let other = Params { seed: 5, ..p };
        let e = grow(&other, 20, Some(&ck(None))).err().unwrap().to_string();
        assert!(e.contains("other parameters"), "{e}");
    }

    #[test]
    fn a_colony_that_cannot_reach_n_in_time_is_an_error() {
        let p = Params { aspect_ratio: 5.0, max_cells: 50, max_time: 0.5, ..Params::default() };
        let e = grow(&p, 25, None).err().unwrap().to_string();
        assert!(e.contains("max_time"), "{e}");
    }
}
