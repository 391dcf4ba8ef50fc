//! The colony state: live cells (structure of arrays) and the lineage of every
//! cell ever born.

use serde::{Deserialize, Serialize};

/// Live cells, one entry per cell in every array. The order is the memory
/// order (spatially sorted at each neighbour-list rebuild); identity is `id`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Colony {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// orientation angle of the long axis (rad)
    pub theta: Vec<f64>,
    /// total tip-to-tip length (caps included)
    pub length: Vec<f64>,
    /// growth rate dl/dt of this cell at full nutrient
    pub growth_rate: Vec<f64>,
    /// the factor on `growth_rate` in effect this step: the nutrient's Monod factor (set by the
    /// nutrient stage before each step); 1 without a nutrient field, so g·1 = g bit for bit
    pub growth_factor: Vec<f64>,
    /// cell id (index into the lineage)
    pub id: Vec<u64>,
    /// strain: index into the run's strain table (`Params::strains`), inherited at division
    pub strain: Vec<u32>,
    /// velocity and angular velocity of the most recent step
    pub vx: Vec<f64>,
    pub vy: Vec<f64>,
    pub omega: Vec<f64>,
    /// each cell's sleep state (`crate::sleep`, the rules in `crate::active_set`; all awake without `[active_set]`)
    pub sleep: Vec<crate::sleep::Sleep>,
}

impl Colony {
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Append a cell at rest, of strain 0.
    pub fn push(&mut self, x: f64, y: f64, theta: f64, length: f64, growth_rate: f64, id: u64) {
        self.push_of_strain(x, y, theta, length, growth_rate, id, 0);
    }

    /// Append a cell at rest, of strain `strain`.
    #[allow(clippy::too_many_arguments)]
    pub fn push_of_strain(&mut self, x: f64, y: f64, theta: f64, length: f64, growth_rate: f64, id: u64, strain: u32) {
        self.strain.push(strain);
        self.x.push(x);
        self.y.push(y);
        self.theta.push(theta);
        self.length.push(length);
        self.growth_rate.push(growth_rate);
        self.growth_factor.push(1.0);
        self.id.push(id);
        self.vx.push(0.0);
        self.vy.push(0.0);
        self.omega.push(0.0);
        self.sleep.push(Default::default());
    }

    /// Reorder every array by `perm` (new position k holds old cell perm[k]).
    pub fn permute(&mut self, perm: &[u32]) {
        fn apply<T: Copy>(v: &mut Vec<T>, perm: &[u32]) {
            let new: Vec<T> = perm.iter().map(|&k| v[k as usize]).collect();
            *v = new;
        }
        apply(&mut self.x, perm);
        apply(&mut self.y, perm);
        apply(&mut self.theta, perm);
        apply(&mut self.length, perm);
        apply(&mut self.growth_rate, perm);
        apply(&mut self.growth_factor, perm);
        apply(&mut self.id, perm);
        apply(&mut self.strain, perm);
        apply(&mut self.vx, perm);
        apply(&mut self.vy, perm);
        apply(&mut self.omega, perm);
        apply(&mut self.sleep, perm);
    }

    /// Keep the cells with `keep[i]` and drop the others, every array alike; the survivors
    /// keep their memory order (a stable compaction), so nothing about them changes but their
    /// index. Cell removal ([`crate::removal`]) uses it.
    pub fn retain(&mut self, keep: &[bool]) {
        fn apply<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
            let mut k = keep.iter();
            v.retain(|_| *k.next().expect("one flag per cell"));
        }
        assert_eq!(keep.len(), self.len(), "one flag per cell");
        apply(&mut self.x, keep);
        apply(&mut self.y, keep);
        apply(&mut self.theta, keep);
        apply(&mut self.length, keep);
        apply(&mut self.growth_rate, keep);
        apply(&mut self.growth_factor, keep);
        apply(&mut self.id, keep);
        apply(&mut self.strain, keep);
        apply(&mut self.vx, keep);
        apply(&mut self.vy, keep);
        apply(&mut self.omega, keep);
        apply(&mut self.sleep, keep);
    }

    /// The cells at `idx` (in that order), every array alike: the implicit solver's active
    /// set is solved on such a copy (`crate::integrator::implicit::active`).
    pub fn subset(&self, idx: &[usize]) -> Colony {
        fn pick<T: Copy>(v: &[T], idx: &[usize]) -> Vec<T> {
            idx.iter().map(|&i| v[i]).collect()
        }
        Colony {
            x: pick(&self.x, idx),
            y: pick(&self.y, idx),
            theta: pick(&self.theta, idx),
            length: pick(&self.length, idx),
            growth_rate: pick(&self.growth_rate, idx),
            growth_factor: pick(&self.growth_factor, idx),
            id: pick(&self.id, idx),
            strain: pick(&self.strain, idx),
            vx: pick(&self.vx, idx),
            vy: pick(&self.vy, idx),
            omega: pick(&self.omega, idx),
            sleep: pick(&self.sleep, idx),
        }
    }

    /// Σ l_i, the quantity division conserves.
    pub fn total_length(&self) -> f64 {
        self.length.iter().sum()
    }
}

/// One cell of the lineage.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LineageRecord {
    pub id: u64,
    /// parent id, `None` for founders
    pub parent: Option<u64>,
    pub birth_time: f64,
    /// `None` while alive
    pub division_time: Option<f64>,
    /// number of divisions since the founder (founders: 0)
    pub generation: u32,
    pub growth_rate: f64,
    /// strain index at birth (a cell's strain never changes during its life)
    pub strain: u32,
    /// when and why the cell left the colony without dividing (`None`: it divided or lives)
    pub removal: Option<Removal>,
}

/// A cell's removal from the colony ([`crate::removal`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Removal {
    /// the time of the step at whose end it was removed
    pub time: f64,
    pub reason: colony_format::RemovalReason,
}

/// Every cell ever born, indexed by id (ids are 0, 1, 2, … in birth order).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Lineage {
    pub records: Vec<LineageRecord>,
}

impl Lineage {
    /// The id the next newborn cell gets.
    pub fn next_id(&self) -> u64 {
        self.records.len() as u64
    }

    pub fn get(&self, id: u64) -> &LineageRecord {
        &self.records[id as usize]
    }

    pub fn push(&mut self, rec: LineageRecord) {
        debug_assert_eq!(rec.id, self.next_id());
        self.records.push(rec);
    }

    /// Write the lineage as `lineage.csv` (colony-format's layout); with `strain_column` (a run
    /// with a strain table) each row carries its strain index.
    pub fn write_csv<W: std::io::Write>(&self, w: W, strain_column: bool) -> std::io::Result<()> {
        self.write_csv_with_removal(w, strain_column, false)
    }

    /// [`Lineage::write_csv`], with the columns `removal_time,removal_reason` when
    /// `removal_columns` (a run that can remove cells, [`crate::Params::removes_cells`]).
    pub fn write_csv_with_removal<W: std::io::Write>(
        &self,
        w: W,
        strain_column: bool,
        removal_columns: bool,
    ) -> std::io::Result<()> {
        colony_format::lineage::write_csv_with_removal(
            w,
            self.records.iter().map(|r| r.row(strain_column)),
            removal_columns,
        )
    }
}

impl LineageRecord {
    /// The record as a row of the lineage file (its strain only with `strain_column`).
    pub fn row(&self, strain_column: bool) -> colony_format::LineageRow {
        colony_format::LineageRow {
            cell_id: self.id,
            parent_id: self.parent,
            birth_time: Some(self.birth_time),
            division_time: self.division_time,
            generation: Some(self.generation as u64),
            growth_rate: Some(self.growth_rate),
            strain: strain_column.then_some(self.strain as u64),
            removal_time: self.removal.map(|r| r.time),
            removal_reason: self.removal.map(|r| r.reason),
        }
    }
}

/// Everything that evolves: the live cells, the lineage, time and step count.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub colony: Colony,
    pub lineage: Lineage,
    pub time: f64,
    pub step: u64,
    /// the implicit integrator's next step as a fraction (0, 1] of its accuracy bound,
    /// adapted from the Newton iterations of the last step (kept here, in the
    /// checkpoint, so a resumed run takes the same steps); 1 for the explicit one
    pub step_scale: f64,
    /// when the strains were assigned at N0 (`crate::assignment`); `None` before, or without
    /// an assignment
    pub strains_assigned_at: Option<f64>,
    /// the nutrient field (`crate::nutrient`); `None` without one
    pub nutrient: Option<crate::nutrient::field::FieldState>,
}

impl Default for State {
    fn default() -> State {
        State {
            colony: Colony::default(),
            lineage: Lineage::default(),
            time: 0.0,
            step: 0,
            step_scale: 1.0,
            strains_assigned_at: None,
            nutrient: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `retain` keeps every per-cell array in step: each array of the survivors equals the
    /// original's entries at the kept indices (a regression test: an array added to `Colony`
    /// and not to `retain` leaves the arrays of unequal length or misaligned).
    #[test]
    fn retain_keeps_every_per_cell_array_in_step() {
        let mut c = Colony::default();
        for k in 0..6u64 {
            c.push(k as f64, 10.0 + k as f64, 0.1 * k as f64, 0.5 + 0.01 * k as f64, 1.0 + 0.1 * k as f64, k);
        }
        for i in 0..6 {
            c.strain[i] = i as u32;
            c.growth_factor[i] = 0.5 + i as f64;
            (c.vx[i], c.vy[i], c.omega[i]) = (i as f64, -(i as f64), 2.0 * i as f64);
            c.sleep[i] = crate::sleep::Sleep { rest: i as u32, length: 0.1 * i as f64 };
        }
        // `subset` of the kept indices is the same compaction
        let sub = c.subset(&[0, 2, 3, 5]);
        let keep = [true, false, true, true, false, true];
        let before = c.clone();
        c.retain(&keep);
        let kept: Vec<usize> = (0..6).filter(|&i| keep[i]).collect();
        assert_eq!(c.len(), kept.len());
        for (s, &i) in kept.iter().enumerate() {
            assert_eq!(c.id[s], before.id[i]);
            assert_eq!(
                (c.x[s], c.y[s], c.theta[s], c.length[s]),
                (before.x[i], before.y[i], before.theta[i], before.length[i])
            );
            assert_eq!(
                (c.growth_rate[s], c.growth_factor[s], c.strain[s]),
                (before.growth_rate[i], before.growth_factor[i], before.strain[i])
            );
            assert_eq!((c.vx[s], c.vy[s], c.omega[s]), (before.vx[i], before.vy[i], before.omega[i]));
            assert_eq!(c.sleep[s], before.sleep[i]);
        }
        assert_eq!(sub, c);
        assert!([
            c.y.len(),
            c.theta.len(),
            c.length.len(),
            c.growth_rate.len(),
            c.growth_factor.len(),
            c.strain.len(),
            c.vx.len(),
            c.vy.len(),
            c.omega.len(),
            c.sleep.len()
        ]
        .iter()
        .all(|&n| n == kept.len()));
    }
}
