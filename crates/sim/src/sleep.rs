//! One cell's sleep state for the active set (`crate::active_set`): how many steps it has been at
//! rest, and its length when it fell asleep. A plain per-cell record that `Colony` carries (and
//! the checkpoint with it), apart from the rules that change it.

use serde::{Deserialize, Serialize};

/// One cell's sleep state (`Colony::sleep`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Sleep {
    /// consecutive steps at rest (asleep once it reaches the active set's `steps`)
    pub rest: u32,
    /// the cell's length when it fell asleep (0 while awake)
    pub length: f64,
}

impl Sleep {
    /// Asleep: at rest for at least `steps` consecutive steps (`ActiveSet::steps`).
    #[inline]
    pub fn asleep(&self, steps: u64) -> bool {
        u64::from(self.rest) >= steps
    }
}
