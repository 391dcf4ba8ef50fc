//! What every integrator sees and returns: the step context, the trait, the contact check.

use crate::colony::Colony;
use crate::contact::ContactLaw;
use crate::forces::Forces;
use crate::neighbor::NeighborStage;
use crate::params::Params;

/// What an integrator may touch during a step.
pub struct StepContext<'a> {
    pub colony: &'a mut Colony,
    /// the neighbour stage, its list current for the state before the step; an integrator
    /// that moves cells within its step asks it again ([`NeighborStage::update`])
    pub neighbors: &'a mut NeighborStage,
    /// forces on the current state (fresh, unless [`Integrator::final_contacts`] gives them)
    pub forces: &'a mut Forces,
    pub law: ContactLaw,
    pub params: &'a Params,
    /// the step control state carried between steps ([`crate::colony::State::step_scale`])
    pub step_scale: &'a mut f64,
}

/// One mechanics step.
pub trait Integrator: Send {
    fn name(&self) -> &'static str;
    /// Advance by at most `dt_limit`; store each cell's velocity and angular
    /// velocity of this step in the colony; return the step taken (> 0).
    fn step(&mut self, ctx: StepContext<'_>, dt_limit: f64) -> f64;
    /// True when the integrator grows the cells itself, with the growth stage's
    /// [`crate::growth::grow`] inside its step (so that it can relax the mechanics
    /// against the new lengths); the simulation then skips its own growth stage.
    fn applies_growth(&self) -> bool {
        false
    }
    /// Whether the neighbour stage may refresh the list for a few moved or divided cells
    /// instead of rebuilding it (read once, when the simulation sets up its
    /// [`NeighborStage`]). The explicit reference keeps the full rebuilds its validated
    /// trajectories were made with.
    fn refreshes_list(&self) -> bool {
        false
    }
    /// Work counters for diagnostics and benchmarks (name, cumulative count).
    fn diagnostics(&self) -> Vec<(&'static str, u64)> {
        Vec::new()
    }
    /// The contacts of the configuration the last step ended on, from the integrator's
    /// own final evaluation. An integrator that gives them does not need the forces on
    /// the state before its step: the simulation then skips that evaluation and checks
    /// these after the step instead (`None`: the simulation evaluates and checks the
    /// forces before every step).
    fn final_contacts(&self) -> Option<ContactCheck> {
        None
    }
    /// The walls its own force evaluations must include (an integrator that evaluates only
    /// through the simulation's [`Forces`] has them there already).
    fn set_walls(&mut self, _walls: crate::walls::Walls) {}
}

/// What the simulation's failure check needs of one configuration (cells by id).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactCheck {
    /// the deepest overlap h and the cells of that pair (None when nothing touches)
    pub max_overlap: f64,
    pub pair: Option<[u64; 2]>,
    /// a cell with a non-finite force or position
    pub non_finite: Option<u64>,
    /// the deepest wall overlap and its cell (by id) and wall (None when no cell touches a wall)
    pub wall_overlap: f64,
    pub wall: Option<(u64, u32)>,
}
