//! How the engine's data-parallel loops are split (shared by the force pass, the neighbour
//! list and the explicit integrator; the implicit solver splits at its own block size,
//! `integrator::implicit::linalg::CHUNK`).

/// Smallest chunk a parallel loop is split into: below this, thread hand-offs cost more than they save.
pub const MIN_CHUNK: usize = 4096;
