//! `square += a^T a` for the streamed least squares, with the bits of nalgebra's
//! `square.gemm_tr(1.0, a, a, 1.0)`: every entry is the same products summed in the same
//! order (nalgebra's dot: eight running sums over rows `8k + r`, then folded pairwise, then
//! the rows past the last multiple of eight one by one).
//!
//! The Gram update is most of IRLS's time. Done as nalgebra does it, one dot product per
//! entry, it streams a column of the block from L2 for every entry and runs four two-lane
//! chains of additions. On a CPU with AVX2 (detected at run time by `pulp`, so the binaries
//! stay portable, with safe code) four columns `j..j + 4` are dotted with each column `i`
//! at once, so column `i` is read once for four entries, and an entry's eight running sums
//! are two vectors of four lanes. Lane-wise products and sums round as scalar ones do, and
//! Rust never fuses a product and a sum, so the bits do not depend on the CPU.

use nalgebra::DMatrix;

/// `square += a^T a`, where `a` is the first `rows` rows of `block` (column-major).
pub(crate) fn add_gram(square: &mut DMatrix<f64>, block: &DMatrix<f64>, rows: usize) {
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = pulp::x86::V3::try_new() {
        return simd.vectorize(|| avx2::add_gram(simd, square, block, rows));
    }
    add_gram_by_entry(square, block, rows);
}

/// One nalgebra dot product per entry `i <= j`, mirrored to `(j, i)`: entry `(j, i)` is
/// the same dot product as `(i, j)`.
fn add_gram_by_entry(square: &mut DMatrix<f64>, block: &DMatrix<f64>, rows: usize) {
    let a = block.rows(0, rows);
    for j in 0..square.ncols() {
        let column = a.column(j);
        for i in 0..=j {
            accumulate(square, i, j, a.column(i).dot(&column));
        }
    }
}

/// Adds the dot product `dot` of columns `i` and `j` to both entries, in gemm_tr's own
/// expression (alpha = beta = 1).
#[inline(always)]
fn accumulate(square: &mut DMatrix<f64>, i: usize, j: usize, dot: f64) {
    let value = 1.0 * dot + 1.0 * square[(i, j)];
    square[(i, j)] = value;
    square[(j, i)] = value;
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use nalgebra::DMatrix;
    use pulp::f64x4;
    use pulp::x86::V3;

    use super::accumulate;

    /// Columns dotted together against each earlier column.
    const TILE: usize = 4;

    /// The entries of [`add_gram_by_entry`](super::add_gram_by_entry), [`TILE`] columns at
    /// a time against each earlier column.
    #[inline(always)]
    pub(super) fn add_gram(simd: V3, square: &mut DMatrix<f64>, block: &DMatrix<f64>, rows: usize) {
        let p = square.ncols();
        let stride = block.nrows();
        let data = block.as_slice();
        let column = |i: usize| &data[i * stride..i * stride + rows];
        let mut first = 0;
        while first + TILE <= p {
            let tile = [
                column(first),
                column(first + 1),
                column(first + 2),
                column(first + 3),
            ];
            for i in 0..first {
                let dots = dots_with(simd, column(i), tile);
                for (t, dot) in dots.into_iter().enumerate() {
                    accumulate(square, i, first + t, dot);
                }
            }
            for j in first..first + TILE {
                for i in first..=j {
                    accumulate(square, i, j, dots_with(simd, column(i), [column(j)])[0]);
                }
            }
            first += TILE;
        }
        for j in first..p {
            for i in 0..=j {
                accumulate(square, i, j, dots_with(simd, column(i), [column(j)])[0]);
            }
        }
    }

    #[inline(always)]
    fn load(x: &[f64], r: usize) -> f64x4 {
        let v: &[f64; 4] = x[r..r + 4].try_into().expect("four rows");
        f64x4(v[0], v[1], v[2], v[3])
    }

    /// `x`'s dot product with each of `ys` (as long as `x`), each in nalgebra's order: the
    /// running sum of rows `8k + r` is lane `r` of `low` for `r < 4`, lane `r - 4` of `high`
    /// otherwise.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    fn dots_with<const N: usize>(simd: V3, x: &[f64], ys: [&[f64]; N]) -> [f64; N] {
        let n = x.len();
        let whole = n - n % 8;
        let zero = simd.splat_f64x4(0.0);
        let (mut low, mut high) = ([zero; N], [zero; N]);
        let mut r = 0;
        while r < whole {
            let (x_low, x_high) = (load(x, r), load(x, r + 4));
            for t in 0..N {
                low[t] = simd.add_f64x4(low[t], simd.mul_f64x4(x_low, load(ys[t], r)));
                high[t] = simd.add_f64x4(high[t], simd.mul_f64x4(x_high, load(ys[t], r + 4)));
            }
            r += 8;
        }
        let mut out = [0.0; N];
        for t in 0..N {
            let (a, b) = (low[t], high[t]);
            let mut total = 0.0f64;
            total += a.0 + b.0;
            total += a.1 + b.1;
            total += a.2 + b.2;
            total += a.3 + b.3;
            for r in whole..n {
                total += x[r] * ys[t][r];
            }
            out[t] = total;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `kernel` against `gemm_tr`, on blocks whose rows are and are not multiples of eight
    /// and whose columns do and do not fill the tiles, added to three times.
    fn gives_gemm_trs_bits(name: &str, kernel: impl Fn(&mut DMatrix<f64>, &DMatrix<f64>, usize)) {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let shapes = [
            (1, 1),
            (7, 3),
            (8, 2),
            (9, 8),
            (16, 5),
            (256, 17),
            (250, 101),
            (255, 100),
            (256, 4),
            (31, 7),
        ];
        for (rows, p) in shapes {
            let mut ours = DMatrix::<f64>::zeros(p, p);
            let mut theirs = DMatrix::<f64>::zeros(p, p);
            for _ in 0..3 {
                let block = DMatrix::from_fn(rows + 3, p, |_, _| rng.random::<f64>() * 4.0 - 2.0);
                kernel(&mut ours, &block, rows);
                theirs.gemm_tr(1.0, &block.rows(0, rows), &block.rows(0, rows), 1.0);
            }
            let bits = |m: &DMatrix<f64>| m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&ours), bits(&theirs), "{name}: {rows} rows of {p}");
        }
    }

    #[test]
    fn the_dispatched_update_gives_gemm_trs_bits() {
        gives_gemm_trs_bits("dispatched", add_gram);
    }

    #[test]
    fn the_update_by_entry_gives_gemm_trs_bits() {
        gives_gemm_trs_bits("by entry", add_gram_by_entry);
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_tiled_update_in_avx2_gives_gemm_trs_bits() {
        let Some(simd) = pulp::x86::V3::try_new() else {
            // As every test that needs what a machine lacks: under CI it fails.
            assert!(
                std::env::var_os("CI").is_none(),
                "CI=true and this CPU has no AVX2"
            );
            eprintln!("no AVX2 on this CPU: the tiled update is not used here");
            return;
        };
        gives_gemm_trs_bits("tiled", |square, block, rows| {
            simd.vectorize(|| avx2::add_gram(simd, square, block, rows));
        });
    }

    /// The test above could pass with the order of the sums wrong only if the data hid it:
    /// summing the eight running sums in another order changes some bits on the same data.
    #[test]
    fn another_order_of_the_running_sums_is_seen() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let block = DMatrix::from_fn(256, 16, |_, _| rng.random::<f64>() * 4.0 - 2.0);
        let mut theirs = DMatrix::<f64>::zeros(16, 16);
        theirs.gemm_tr(1.0, &block, &block, 1.0);
        let differs = (0..16).any(|j| {
            let x = block.column(j);
            let mut sums = [0.0f64; 8];
            for (r, v) in x.iter().enumerate() {
                sums[r % 8] += v * v;
            }
            let plain: f64 = sums.iter().sum();
            plain.to_bits() != theirs[(j, j)].to_bits()
        });
        assert!(differs);
    }
}
