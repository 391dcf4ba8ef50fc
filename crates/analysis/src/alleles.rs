//! Two neutral alleles and the heterozygosity H0 (in progress).

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix,
/// used as a counter-based generator so that random draws depend only on
/// their key, not on the order they are made in.
///
/// # Example
/// ```
/// use colony_analysis::alleles::splitmix64;
/// assert_eq!(splitmix64(0), 0xe220a8397b1dcdaf);
/// ```
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Uniform double in [0, 1) from a 64-bit key (53 high bits).
pub fn unit_f64(key: u64) -> f64 {
    (splitmix64(key) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}
