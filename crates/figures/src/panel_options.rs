//! The options of the single-run panels, apart from the panel table (`crate::panels`) so that
//! the panel files it lists can take them without importing the table.

use crate::maps::Region;

/// Options of the single-run panels.
#[derive(Clone, Debug, Default)]
pub struct PanelOptions {
    /// Zoom box of Fig. 3d/e (x0, x1, y0, y1); default: around the defect nearest the centre.
    pub zoom: Option<Region>,
}
