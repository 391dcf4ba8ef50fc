//! Counter-based random numbers keyed by (seed, cell id, purpose).
//!
//! Every random number in a run is a pure function of the run seed, the id of
//! the cell it belongs to and what it is for (HOOMD-blue's approach). Nothing
//! depends on the order in which cells are visited or on the thread count, and
//! a resumed run draws exactly the numbers the uninterrupted run would have.
//!
//! The mixing function is the SplitMix64 finaliser (Steele, Lea & Flood,
//! OOPSLA 2014) applied in a chain over the key words, which passes BigCrush
//! as a hash of a counter.

/// What a random number is used for; part of the key so streams never collide.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    /// The growth rate of a newborn cell.
    GrowthRate = 1,
    /// The orientation perturbation of a newborn cell.
    DivisionAngle = 2,
    /// Orientation noise of initial conditions.
    Initial = 3,
    /// Whether a newborn cell switches strain (`crate::mutation`).
    Mutation = 4,
    /// Strain assignment at N0 (`crate::assignment`).
    Assignment = 5,
    /// A cell's death clock, the unit exponential of `crate::removal`.
    Death = 6,
}

#[inline]
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// 64 random bits for (seed, id, purpose, counter).
#[inline]
pub fn random_u64(seed: u64, id: u64, purpose: Purpose, counter: u64) -> u64 {
    let mut h = splitmix64(seed);
    h = splitmix64(h ^ id);
    h = splitmix64(h ^ (purpose as u64));
    splitmix64(h ^ counter)
}

/// A uniform number in [0, 1) with 53 random bits.
#[inline]
pub fn uniform(seed: u64, id: u64, purpose: Purpose, counter: u64) -> f64 {
    (random_u64(seed, id, purpose, counter) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_moments_and_histogram() {
        let n = 200_000u64;
        let mut sum = 0.0;
        let mut sum2 = 0.0;
        let mut bins = [0u64; 20];
        for id in 0..n {
            let u = uniform(7, id, Purpose::GrowthRate, 0);
            assert!((0.0..1.0).contains(&u));
            sum += u;
            sum2 += u * u;
            bins[(u * 20.0) as usize] += 1;
        }
        let mean = sum / n as f64;
        let var = sum2 / n as f64 - mean * mean;
        // standard errors: 1/sqrt(12 n) ≈ 6.5e-4 for the mean
        assert!((mean - 0.5).abs() < 4.0 * 6.5e-4, "{mean}");
        assert!((var - 1.0 / 12.0).abs() < 2e-3, "{var}");
        // chi-square with 19 dof: 99.9% quantile ≈ 43.8
        let e = n as f64 / 20.0;
        let chi2: f64 = bins.iter().map(|&b| (b as f64 - e).powi(2) / e).sum();
        assert!(chi2 < 43.8, "chi2 {chi2}");
    }

    #[test]
    fn streams_differ_by_every_key_word() {
        let base = random_u64(1, 2, Purpose::GrowthRate, 0);
        assert_ne!(base, random_u64(2, 2, Purpose::GrowthRate, 0));
        assert_ne!(base, random_u64(1, 3, Purpose::GrowthRate, 0));
        assert_ne!(base, random_u64(1, 2, Purpose::DivisionAngle, 0));
        assert_ne!(base, random_u64(1, 2, Purpose::GrowthRate, 1));
        assert_eq!(base, random_u64(1, 2, Purpose::GrowthRate, 0));
    }

    #[test]
    fn neighbouring_ids_are_uncorrelated() {
        let n = 100_000u64;
        let xs: Vec<f64> = (0..n).map(|i| uniform(3, i, Purpose::DivisionAngle, 0) - 0.5).collect();
        let c: f64 = xs.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (n as f64 - 1.0);
        // lag-1 autocovariance; sd ≈ (1/12)/sqrt(n) ≈ 2.6e-4
        assert!(c.abs() < 1.2e-3, "{c}");
    }
}
