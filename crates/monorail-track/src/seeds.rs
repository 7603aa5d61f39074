//! The project's one seed derivation, SplitMix64 (Steele, Lea & Flood, OOPSLA 2014): every
//! seed the code derives from a user's seed (an irregularity profile's, a study sample's)
//! goes through these functions.

/// SplitMix64's increment, the odd integer nearest 2^64 / phi.
const GOLDEN_GAMMA: u64 = 0x9e37_79b9_7f4a_7c15;

/// SplitMix64's output function (its "mix64" finalizer): a bijection of u64 with full
/// avalanche, so nearby inputs give unrelated outputs.
#[inline]
fn finalize(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// One SplitMix64 step from state `z`: the output of `z + gamma`.
#[inline]
pub fn splitmix64(z: u64) -> u64 {
    finalize(z.wrapping_add(GOLDEN_GAMMA))
}

/// The seed of stream `stream` of `seed`: the output function of `seed ^ stream gamma`
/// (stream `3 k + part` is part `part` of surface `k`'s irregularity profiles).
#[inline]
pub fn stream_seed(seed: u64, stream: u64) -> u64 {
    finalize(seed ^ stream.wrapping_mul(GOLDEN_GAMMA))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_gives_the_reference_sequence() {
        // The first outputs of SplitMix64 seeded with 0, as published with the reference
        // implementation (Vigna's splitmix64.c): state 0, then 0 + gamma, 0 + 2 gamma, ...
        let mut state = 0u64;
        let mut next = || {
            let out = splitmix64(state);
            state = state.wrapping_add(GOLDEN_GAMMA);
            out
        };
        assert_eq!(next(), 0xe220_a839_7b1d_cdaf);
        assert_eq!(next(), 0x6e78_9e6a_a1b9_65f4);
        assert_eq!(next(), 0x06c4_5d18_8009_454f);
    }

    #[test]
    fn stream_zero_is_the_output_function_of_the_seed_itself() {
        // seed ^ 0 = seed: stream 0 is the finalizer of the seed, i.e. the SplitMix64 step
        // from seed - gamma.
        for seed in [0u64, 1, 11, u64::MAX] {
            assert_eq!(
                stream_seed(seed, 0),
                splitmix64(seed.wrapping_sub(GOLDEN_GAMMA))
            );
        }
    }
}
