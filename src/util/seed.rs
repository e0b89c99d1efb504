//! Seeds of independent replicas (derivations/dsmc.md eq. 4.1), shared by DSMC and MD: one
//! run seed gives every replica its own stream, independent of the thread count.

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective mixer of 64-bit words.
#[inline]
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Seed of replica `r` of a run with seed `seed` (dsmc.md eq. 4.1): independent of thread count.
pub fn replica_seed(seed: u64, r: usize) -> u64 {
    splitmix64(splitmix64(seed) ^ splitmix64(0xD1B5_4A32_D192_ED03 ^ r as u64))
}
