//! Counter-based pseudo-random numbers for sweeps: the value of draw `index` of stream `stream`
//! under seed `seed` is a pure function of the three, so a sample's inputs do not depend on the
//! order, the thread or the shard that computes it (bit-identical sweeps for any thread count and
//! any sharding).
//!
//! The generator is SplitMix64 (Steele, Lea & Flood 2014, "Fast splittable pseudorandom number
//! generators", OOPSLA): its finaliser mixes a 64-bit counter into a well-distributed 64-bit word.
//! Here the counter is the three keys combined by further finaliser rounds.

/// SplitMix64's finaliser (the "mix64" of Steele et al. 2014): a bijection on 64-bit words.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// SplitMix64's increment (the golden-ratio constant).
const GAMMA: u64 = 0x9e37_79b9_7f4a_7c15;

/// A 64-bit pseudo-random word for (`seed`, `stream`, `index`).
pub fn word(seed: u64, stream: u64, index: u64) -> u64 {
    let s = mix(seed.wrapping_add(GAMMA));
    let t = mix(s ^ stream.wrapping_mul(GAMMA).wrapping_add(GAMMA));
    mix(t ^ index.wrapping_mul(GAMMA).wrapping_add(GAMMA))
}

/// A uniform number in the open interval (0, 1) for (`seed`, `stream`, `index`): the top 53
/// bits of [`word`], shifted by half a unit so that neither 0 nor 1 occurs (inverse CDFs of
/// unbounded distributions stay finite).
pub fn uniform(seed: u64, stream: u64, index: u64) -> f64 {
    ((word(seed, stream, index) >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// A uniform integer in 0..n (n > 0) for (`seed`, `stream`, `index`), by Lemire's
/// multiply-shift (bias below 2⁻³² for n < 2³²).
pub fn below(seed: u64, stream: u64, index: u64, n: u64) -> u64 {
    ((word(seed, stream, index) as u128 * n as u128) >> 64) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniforms_are_in_the_open_unit_interval_and_look_uniform() {
        let n = 200_000u64;
        let mut sum = 0.0;
        let mut sum2 = 0.0;
        let mut bins = [0u32; 10];
        for i in 0..n {
            let u = uniform(7, 3, i);
            assert!(u > 0.0 && u < 1.0);
            sum += u;
            sum2 += u * u;
            bins[(u * 10.0) as usize] += 1;
        }
        let mean = sum / n as f64;
        let var = sum2 / n as f64 - mean * mean;
        // Mean 1/2 and variance 1/12 within 5 standard errors.
        assert!(
            (mean - 0.5).abs() < 5.0 * (1.0 / 12.0 / n as f64).sqrt(),
            "{mean}"
        );
        assert!((var - 1.0 / 12.0).abs() < 2e-3, "{var}");
        for b in bins {
            assert!((b as f64 - 20_000.0).abs() < 5.0 * 134.2, "{bins:?}");
        }
    }

    #[test]
    fn draws_depend_only_on_their_keys() {
        assert_eq!(word(1, 2, 3), word(1, 2, 3));
        assert_ne!(word(1, 2, 3), word(1, 2, 4));
        assert_ne!(word(1, 2, 3), word(1, 3, 3));
        assert_ne!(word(1, 2, 3), word(2, 2, 3));
        for i in 0..1000 {
            assert!(below(5, 0, i, 7) < 7);
        }
    }
}
