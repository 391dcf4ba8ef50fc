//! One point's trajectory as observed: times (strictly increasing) and positions, with gaps
//! where it was not seen, read between observations as a straight line.

/// A trajectory: observations of one point, in time order.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Trajectory {
    /// The input's id (the track id of tracks.csv, the `id` column of a plain table).
    pub id: u64,
    /// Observation times, strictly increasing.
    pub t: Vec<f64>,
    /// Positions at those times.
    pub xy: Vec<[f64; 2]>,
}

impl Trajectory {
    /// First and last observation time.
    pub fn span(&self) -> (f64, f64) {
        (self.t[0], self.t[self.t.len() - 1])
    }

    /// The position at time `s`, linear between the observations around it (across a gap as
    /// well: the tracker bridges at most a few frames), the end position within `tol` beyond
    /// either end, `None` further out.
    pub fn at(&self, s: f64, tol: f64) -> Option<[f64; 2]> {
        let (t0, t1) = self.span();
        if s < t0 - tol || s > t1 + tol {
            return None;
        }
        let k = self.t.partition_point(|&t| t <= s);
        if k == 0 {
            return Some(self.xy[0]);
        }
        if k == self.t.len() {
            return Some(self.xy[k - 1]);
        }
        let (ta, tb) = (self.t[k - 1], self.t[k]);
        let f = (s - ta) / (tb - ta);
        let (a, b) = (self.xy[k - 1], self.xy[k]);
        Some([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_across_a_gap() {
        let tr = Trajectory { id: 7, t: vec![0.0, 1.0, 4.0], xy: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 3.0]] };
        assert_eq!(tr.at(0.5, 0.0), Some([0.5, 0.0]));
        assert_eq!(tr.at(2.0, 0.0), Some([1.0, 1.0]));
        assert_eq!(tr.at(4.0, 0.0), Some([1.0, 3.0]));
        assert_eq!(tr.at(4.1, 0.0), None);
        assert_eq!(tr.at(4.1, 0.2), Some([1.0, 3.0]));
        assert_eq!(tr.at(-1e-9, 1e-6), Some([0.0, 0.0]));
    }
}
