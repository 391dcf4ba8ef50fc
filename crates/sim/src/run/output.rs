//! What a run writes, as the run-format crate's types: the frame of a state. File names,
//! the codec, run.json and the lineage CSV are colony-format's (docs/OUTPUT.md).

use crate::colony::State;
use crate::params::Params;
use colony_format::CellFrame;

/// The frame of a state, every per-cell column included. The simulation runs in f64; the
/// codec stores the schema's f32. The strains are written only for a run with a strain table:
/// without one the frame keeps the one GSD type `rod` it had before strains existed.
pub fn cell_frame(state: &State, params: &Params) -> CellFrame {
    let c = &state.colony;
    let lin = &state.lineage;
    CellFrame {
        step: state.step,
        time: Some(state.time),
        diameter: params.diameter(),
        x: c.x.clone(),
        y: c.y.clone(),
        theta: c.theta.clone(),
        length: c.length.clone(),
        velocity: Some(c.vx.iter().zip(&c.vy).map(|(&a, &b)| [a, b]).collect()),
        angular_velocity: Some(c.omega.clone()),
        cell_id: Some(c.id.clone()),
        parent_id: Some(c.id.iter().map(|&v| lin.get(v).parent).collect()),
        generation: Some(c.id.iter().map(|&v| lin.get(v).generation).collect()),
        growth_rate: Some(c.growth_rate.clone()),
        strain: has_strain_table(params).then(|| c.strain.clone()),
        strain_names: has_strain_table(params).then(|| params.strain_names()),
    }
}

/// Whether the run declares strains (and so writes them to the trajectory and the lineage).
pub fn has_strain_table(params: &Params) -> bool {
    !params.strains.is_empty()
}

/// The sidecar of the nutrient field at trajectory frame `frame` (colony-format's `nutrient`).
pub fn nutrient_grid(
    f: &crate::nutrient::field::FieldState,
    n: &crate::nutrient::config::Nutrient,
    frame: u64,
    time: f64,
) -> colony_format::nutrient::NutrientGrid {
    colony_format::nutrient::NutrientGrid {
        frame,
        time,
        nx: f.nx,
        ny: f.ny,
        spacing: n.spacing,
        origin: f.origin(n.spacing),
        centre: f.centre,
        radius: f.radius,
        c_inf: n.c_inf,
        half_saturation: n.half_saturation,
        consumed: f.consumed,
        supplied: f.supplied,
    }
}
