//! A small, self-contained seeded pseudo-random generator for the irregular-wave phases.
//!
//! Written here (no crate) so that a given `wave.seed` gives the same sea on every platform,
//! compiler and dependency version: xoshiro256** (Blackman & Vigna 2018) with its state filled by
//! SplitMix64 (Steele, Lea & Flood 2014) from the 64-bit seed, as the xoshiro authors recommend.
//! Only integer operations with wrapping arithmetic and one exact conversion to f64 are used.

/// One step of SplitMix64: advance `state` by the golden-ratio increment and return the mixed
/// output
///
/// ```text
/// state += 0x9E3779B97F4A7C15
/// z = state; z = (z ^ (z >> 30)) · 0xBF58476D1CE4E5B9
///            z = (z ^ (z >> 27)) · 0x94D049BB133111EB
/// return z ^ (z >> 31)
/// ```
#[inline]
pub fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// xoshiro256** generator.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rng {
    s: [u64; 4],
}

impl Rng {
    /// Seed: s[0..4] = four successive SplitMix64 outputs from state = `seed`. (SplitMix64 is a
    /// bijection per step, so no seed gives the forbidden all-zero state in practice.)
    pub fn new(seed: u64) -> Rng {
        let mut sm = seed;
        let s = [
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
        ];
        Rng { s }
    }

    /// A generator with the raw state `s` (for the reference test vectors).
    pub fn from_state(s: [u64; 4]) -> Rng {
        Rng { s }
    }

    /// Next 64-bit output of xoshiro256**:
    ///
    /// ```text
    /// result = rotl(s1 · 5, 7) · 9
    /// t = s1 << 17;  s2 ^= s0;  s3 ^= s1;  s1 ^= s2;  s0 ^= s3;  s2 ^= t;  s3 = rotl(s3, 45)
    /// ```
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform deviate in [0, 1): the top 53 bits of [`Rng::next_u64`] times 2⁻⁵³ (exact in
    /// f64, every value a multiple of 2⁻⁵³, 1 never returned).
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_waves_rng_reference_vectors() {
        // SplitMix64, seed 1234567: the reference outputs of Vigna's splitmix64.c (also on
        // Rosetta Code, "Pseudo-random numbers/Splitmix64"). Exact.
        let mut st = 1234567u64;
        let expected = [
            6457827717110365317u64,
            3203168211198807973,
            9817491932198370423,
            4593380528125082431,
            16408922859458223821,
        ];
        for &e in &expected {
            assert_eq!(splitmix64(&mut st), e);
        }
        // xoshiro256** from state {1, 2, 3, 4}: the reference outputs of xoshiro256starstar.c as
        // used by rand_xoshiro's test. Exact.
        let mut r = Rng::from_state([1, 2, 3, 4]);
        let expected = [
            11520u64,
            0,
            1509978240,
            1215971899390074240,
            1216172134540287360,
            607988272756665600,
            16172922978634559625,
            8476171486693032832,
            10595114339597558777,
            2904607092377533576,
        ];
        for &e in &expected {
            assert_eq!(r.next_u64(), e);
        }
    }

    #[test]
    fn test_waves_rng_uniform_statistics() {
        // 200 000 uniforms: in [0, 1), mean 1/2 and variance 1/12 within 5 standard errors
        // (σ_mean = 0.289/√n ≈ 6.5e-4; σ_var ≈ 0.0745/√n ≈ 1.7e-4).
        let mut r = Rng::new(42);
        let n = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let u = r.uniform();
            assert!((0.0..1.0).contains(&u));
            s1 += u;
            s2 += u * u;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!((mean - 0.5).abs() < 5.0 * 6.5e-4, "mean {mean}");
        assert!((var - 1.0 / 12.0).abs() < 5.0 * 1.7e-4, "var {var}");
        // Same seed, same stream; different seed, different stream.
        let (mut a, mut b, mut c) = (Rng::new(7), Rng::new(7), Rng::new(8));
        let mut differs = false;
        for _ in 0..100 {
            let (x, y, z) = (a.next_u64(), b.next_u64(), c.next_u64());
            assert_eq!(x, y);
            differs |= x != z;
        }
        assert!(differs);
    }
}
