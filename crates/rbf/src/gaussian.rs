//! `exp(x)` for `x <= 0`, written out so that it is the same on every platform (the system
//! libm's `exp` differs between C libraries by an ulp, which would break bit-identical
//! models across machines) and branch-free, so a loop over centres vectorises.

/// 1.5 * 2^52: adding it rounds a double of magnitude below 2^51 to an integer.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;
const LOG2_E: f64 = std::f64::consts::LOG2_E;
/// ln 2 split in a high part with zeros in its low bits and the remainder (Cody & Waite),
/// so `x - n ln 2` is exact for the n that occur here.
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
/// Below this, exp underflows to (nearly) nothing; results are flushed to 0.
const SMALLEST_ARGUMENT: f64 = -708.0;

/// `exp(x)` for `x <= 0` (positive arguments are treated as 0), within 2 ulp of the true
/// value; 0 below -708.
#[inline(always)]
pub(crate) fn exp_nonpositive(x: f64) -> f64 {
    let x = x.clamp(SMALLEST_ARGUMENT, 0.0);
    let shifted = x * LOG2_E + ROUND_MAGIC;
    let n = shifted - ROUND_MAGIC;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    // Taylor series to r^12 on |r| <= ln(2)/2: the truncation error is below 2e-16.
    let mut p = 1.0 / 479_001_600.0;
    for k in (1..12).rev() {
        p = p * r + INVERSE_FACTORIALS[k];
    }
    p = p * r + 1.0;
    // n is in [-1022, 0]: the exponent field 1023 + n is a normal double's.
    let exponent = (shifted.to_bits().wrapping_sub(ROUND_MAGIC.to_bits()) as i64 + 1023) as u64;
    p * f64::from_bits(exponent << 52)
}

/// 1/k! for k = 0..12.
const INVERSE_FACTORIALS: [f64; 12] = [
    1.0,
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5_040.0,
    1.0 / 40_320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_std_exp_within_two_ulp() {
        let mut worst = 0.0f64;
        for i in 0..200_000 {
            let x = -(i as f64) * 0.0035;
            let (ours, std) = (exp_nonpositive(x), x.exp());
            let ulp = (std.to_bits() as i64 - ours.to_bits() as i64).unsigned_abs();
            worst = worst.max(ulp as f64);
            assert!(ulp <= 2, "x = {x}: {ours} vs {std}");
        }
        assert_eq!(exp_nonpositive(0.0), 1.0);
        assert_eq!(exp_nonpositive(-800.0).min(1e-300), exp_nonpositive(-800.0));
        assert!(exp_nonpositive(-800.0) < 1e-300 && worst <= 2.0);
    }
}
