//! `colony-sim`: growing colonies of rod-shaped bacteria as 2D Hertzian
//! spherocylinders with overdamped dynamics, growth and division.
//!
//! Data model: [`colony::State`] (live cells as arrays + the lineage + time) is
//! advanced by [`simulation::Simulation::step`], an explicit pipeline of
//! neighbour list → forces → integrator → growth → division. The physics is in
//! [`contact`] and [`colony_geometry`]; the numerics in [`neighbor`], [`forces`] and
//! [`integrator`]; randomness in [`rng`] (counter-based, keyed by seed, cell id and purpose).
//! See docs/MODEL.md for the equations and every modelling choice.

pub mod active_set;
pub mod assignment;
pub mod colony;
pub mod contact;
pub mod contact_smoothed;
pub mod division;
pub mod forces;
pub mod growth;
pub mod initial;
pub mod integrator;
pub mod mutation;
pub mod neighbor;
pub mod nutrient;
pub mod outflow;
pub mod parallel;
pub mod params;
pub mod removal;
pub mod rng;
pub mod run;
pub mod simulation;
pub mod sleep;
pub mod strain;
pub mod walls;

pub use colony::{Colony, Lineage, LineageRecord, State};
pub use params::Params;
pub use simulation::{SimError, Simulation};
