//! Integrators of the overdamped mechanics, swappable behind one trait ([`step`]).
//!
//! An integrator advances positions and orientations by one step, given the
//! forces on the current state (already computed and checked by the
//! simulation, unless the integrator reports its own final contacts), and returns
//! the step it took. It does not own the other stages of the pipeline:
//! - the neighbour list is the neighbour stage's ([`crate::neighbor::NeighborStage`]):
//!   current when the step starts; an integrator whose step moves the cells (the
//!   implicit solver's iterates) asks the same stage to bring it up to date, and carries
//!   the permutation of a rebuild to its own per-cell buffers;
//! - growth is the growth stage's ([`crate::growth::grow`]): the simulation grows the
//!   cells after the step, except for an integrator that grows them inside its step
//!   ([`Integrator::applies_growth`]: backward Euler, which relaxes the mechanics against
//!   the grown lengths) — and that calls the same function, so every integrator shares one
//!   growth law;
//! - division is the simulation's, after the step, for every integrator alike.

pub mod explicit_euler;
pub mod implicit;
pub mod step;

pub use explicit_euler::ExplicitEuler;
pub use implicit::BackwardEuler;
pub use step::{ContactCheck, Integrator, StepContext};

use crate::params::IntegratorKind;

/// The integrator a run asks for.
pub fn make_integrator(kind: IntegratorKind) -> Box<dyn Integrator> {
    match kind {
        IntegratorKind::Explicit => Box::new(ExplicitEuler),
        IntegratorKind::Implicit => Box::new(BackwardEuler::default()),
    }
}
