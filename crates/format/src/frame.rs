//! One frame of rods as columns: what the engine writes and every reader gets back.

/// The rods of one frame, one `Vec` per per-cell quantity (index i is rod i in every column).
///
/// Required columns are plain vectors; optional ones are `None` when a trajectory does not
/// carry them (a GSD file from elsewhere). Lengths in l0, time in l0/g, angles in radians.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CellFrame {
    /// Integrator step at this frame.
    pub step: u64,
    /// Simulated time (`log/time`); `None` when the file has none.
    pub time: Option<f64>,
    /// Rod diameter d0, the same for every rod (`NaN` for a frame without rods).
    pub diameter: f64,
    /// Centre positions.
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Long-axis angle θ (apolar).
    pub theta: Vec<f64>,
    /// Tip-to-tip length, caps included.
    pub length: Vec<f64>,
    /// Centre velocity (vx, vy).
    pub velocity: Option<Vec<[f64; 2]>>,
    /// dθ/dt.
    pub angular_velocity: Option<Vec<f64>>,
    /// Cell id, unique over the run (the lineage key).
    pub cell_id: Option<Vec<u64>>,
    /// Parent's cell id, `None` for a founder.
    pub parent_id: Option<Vec<Option<u64>>>,
    /// Divisions since the founder.
    pub generation: Option<Vec<u32>>,
    /// Elongation rate dl/dt.
    pub growth_rate: Option<Vec<f64>>,
    /// Strain index per rod (GSD `particles/typeid`); `None` for a run without a strain table,
    /// whose one GSD type is `rod`.
    pub strain: Option<Vec<u32>>,
    /// Strain names, indexed by strain (GSD `particles/types`); `Some` exactly when `strain` is.
    pub strain_names: Option<Vec<String>>,
}

impl CellFrame {
    /// Number of rods.
    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}
