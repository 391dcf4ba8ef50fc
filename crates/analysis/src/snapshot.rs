//! The input every measure works on: one frame of rods.
//!
//! Units follow the simulation (lengths in l0, time in l0/g), but nothing here
//! assumes them: an experimentalist's table in micrometres works the same way
//! as long as all lengths share one unit.

/// One rod (spherocylinder) in a frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Rod {
    /// Centre position.
    pub x: f64,
    pub y: f64,
    /// Orientation angle of the long axis, radians (apolar: θ and θ+π are the same rod).
    pub theta: f64,
    /// Total tip-to-tip length, caps included.
    pub length: f64,
    /// Centre velocity (0 when unknown).
    pub vx: f64,
    pub vy: f64,
    /// Cell id, unique over the whole run (lineage key). `None` when unknown.
    pub id: Option<u64>,
    /// Parent cell id (`None` for a founder or when unknown).
    pub parent: Option<u64>,
    /// Allele label when given by the input table.
    pub allele: Option<u32>,
    /// Strain index (the trajectory's `particles/typeid`) of a run with a strain table; `None`
    /// otherwise. Kept apart from `allele`: alleles are the analysis's labels, painted at N0.
    pub strain: Option<u32>,
}

impl Rod {
    /// A rod at rest with no identity.
    pub fn new(x: f64, y: f64, theta: f64, length: f64) -> Self {
        Rod { x, y, theta, length, vx: 0.0, vy: 0.0, id: None, parent: None, allele: None, strain: None }
    }
    /// Unit vector along the long axis.
    pub fn axis(&self) -> (f64, f64) {
        (self.theta.cos(), self.theta.sin())
    }
}

/// One frame: the rods, their common diameter, and the time.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub rods: Vec<Rod>,
    /// Rod diameter d0 (same for every rod).
    pub diameter: f64,
    /// Simulated time (l0/g), or the frame index for tables without time.
    pub time: f64,
}

impl Snapshot {
    pub fn new(rods: Vec<Rod>, diameter: f64, time: f64) -> Self {
        Snapshot { rods, diameter, time }
    }
    /// Centre of mass weighted by rod area (length × diameter; caps ignored).
    pub fn center_of_mass(&self) -> (f64, f64) {
        let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
        for r in &self.rods {
            sx += r.length * r.x;
            sy += r.length * r.y;
            sw += r.length;
        }
        if sw > 0.0 {
            (sx / sw, sy / sw)
        } else {
            (0.0, 0.0)
        }
    }
}
