//! Seeded randomness: every draw of ductus comes from a ChaCha stream named by a user seed and a
//! path of indices (variant, item, …), so results do not depend on thread count or order.

use rand::SeedableRng;
use rand_chacha::ChaCha12Rng;

/// The random number generator of ductus.
pub type DuctusRng = ChaCha12Rng;

/// A generator for `seed` and the stream `path` (e.g. `[variant, word]`).
///
/// The 256-bit ChaCha key is a stable hash (SplitMix64 finalisers) of the seed and the path: the
/// same inputs give the same stream on every platform and in every version of this crate.
pub fn seeded_rng(seed: u64, path: &[u64]) -> DuctusRng {
    let mut state = mix(seed ^ 0x6475_6374_7573_2d31); // "ductus-1"
    for &p in path {
        state = mix(state ^ mix(p.wrapping_add(0x9e37_79b9_7f4a_7c15)));
    }
    let mut key = [0u8; 32];
    for (i, chunk) in key.chunks_exact_mut(8).enumerate() {
        state = mix(state.wrapping_add(i as u64 + 1));
        chunk.copy_from_slice(&state.to_le_bytes());
    }
    ChaCha12Rng::from_seed(key)
}

/// The SplitMix64 finaliser: a bijection of u64 with full avalanche.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn streams_are_stable_and_distinct() {
        let first = seeded_rng(7, &[0, 1]).next_u64();
        assert_eq!(first, seeded_rng(7, &[0, 1]).next_u64());
        assert_ne!(first, seeded_rng(7, &[1, 0]).next_u64());
        assert_ne!(first, seeded_rng(8, &[0, 1]).next_u64());
        assert_ne!(
            seeded_rng(7, &[]).next_u64(),
            seeded_rng(7, &[0]).next_u64()
        );
    }
}
