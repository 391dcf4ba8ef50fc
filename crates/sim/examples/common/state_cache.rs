//! Shared by the development examples: grown colony states, cached in /tmp so that a later run
//! (of any of them) starts from the same state without growing it again.
use colony_sim::colony::State;
use colony_sim::initial::initial_state;
use colony_sim::{Params, Simulation};

/// The state at the first step with ≥ N cells, for each N of `sizes` (ascending), of one colony
/// grown with `p`; each is read from `/tmp/colony_state_{N}.bin` if there, else grown (from the
/// previous size) and written there. The file name does not record `p`: callers use the same
/// parameters (aspect ratio 10, the implicit integrator, the defaults).
pub fn cached_states(p: &Params, sizes: &[usize]) -> Vec<State> {
    let mut sim = Simulation::new(p.clone(), initial_state(p).unwrap());
    let mut out = Vec::new();
    for &n in sizes {
        let path = format!("/tmp/colony_state_{n}.bin");
        if let Ok(b) = std::fs::read(&path) {
            let s: State = bincode::deserialize(&b).unwrap();
            sim = Simulation::new(p.clone(), s.clone());
            out.push(s);
            continue;
        }
        while sim.num_cells() < n {
            sim.step(1.0).unwrap();
        }
        std::fs::write(&path, bincode::serialize(&sim.state).unwrap()).unwrap();
        out.push(sim.state.clone());
    }
    out
}
