//! The strain of every rod of a frame, checked against the strain table: the input of the
//! spatial strain measures (`strain_h0`, `strain_tau`, `sectors`, `clone_shape`, `segregation`).

use crate::interface::InterfaceError;
use crate::neighbors::NeighborError;
use crate::snapshot::Snapshot;

/// Why a spatial strain measure could not be computed. All are bad input or bad parameters.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum StrainSpaceError {
    #[error("rod {rod} of the frame at time {time} has no strain")]
    Missing { rod: usize, time: f64 },
    #[error("rod {rod} of the frame at time {time} has strain {strain} but the table names only {strains} strains")]
    OutOfTable { rod: usize, time: f64, strain: u32, strains: usize },
    #[error("rod {rod} of the frame at time {time} has a non-finite position, angle or length")]
    NonFinite { rod: usize, time: f64 },
    #[error("rod {rod} of the frame at time {time} has no id, so it cannot be placed in the lineage")]
    MissingId { rod: usize, time: f64 },
    #[error("rod {rod} of the frame at time {time} has id {id}, which is not in the lineage")]
    UnknownCell { rod: usize, time: f64, id: u64 },
    #[error("bad parameter: {0}")]
    BadParams(String),
    #[error(transparent)]
    Interface(#[from] InterfaceError),
    #[error(transparent)]
    Neighbors(#[from] NeighborError),
}

/// `strain[i]` of every rod, each checked to be in `0..strains`, and every rod checked finite.
pub fn strain_labels(snap: &Snapshot, strains: usize) -> Result<Vec<u32>, StrainSpaceError> {
    snap.rods
        .iter()
        .enumerate()
        .map(|(rod, r)| {
            if !(r.x.is_finite() && r.y.is_finite() && r.theta.is_finite() && r.length.is_finite()) {
                return Err(StrainSpaceError::NonFinite { rod, time: snap.time });
            }
            let s = r.strain.ok_or(StrainSpaceError::Missing { rod, time: snap.time })?;
            if s as usize >= strains {
                return Err(StrainSpaceError::OutOfTable { rod, time: snap.time, strain: s, strains });
            }
            Ok(s)
        })
        .collect()
}

/// The unordered strain pairs (a, b), a < b, in the order (0,1), (0,2), …, (1,2), …
pub fn strain_pairs(strains: usize) -> Vec<(usize, usize)> {
    (0..strains).flat_map(|a| (a + 1..strains).map(move |b| (a, b))).collect()
}

/// A finite number > 0, else a `BadParams` naming it.
pub(crate) fn positive(name: &str, v: f64) -> Result<f64, StrainSpaceError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(StrainSpaceError::BadParams(format!("{name} = {v} must be finite and > 0")))
    }
}
