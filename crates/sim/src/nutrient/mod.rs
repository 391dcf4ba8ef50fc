//! Nutrient-limited growth (issue 20): a diffusing nutrient on a grid that grows with the colony,
//! taken up by the cells, whose growth it limits (docs/MODEL.md, "Nutrient-limited growth").
//! `config`: the `[nutrient]` table; `kernel`: the one sampling/deposit kernel; `field`: the
//! field's state (in the checkpoint); `stage`: the solve of each step.

pub mod config;
pub mod field;
pub mod kernel;
pub mod stage;
