//! Dense linear algebra on the matrices steplab meets: force Jacobians,
//! Newton systems of implicit stages, amplification matrices of a state
//! (2×2 to 4×4) or of a chain of particles (`2N × 2N`).
//!
//! Three things, each the textbook algorithm: a row-major [`Matrix`], an LU
//! factorisation with partial pivoting ([`Lu`]), and the eigenvalues of a
//! real square matrix ([`eigenvalues`]: Householder reduction to Hessenberg
//! form, then Francis' implicit double-shift QR). Most of the matrices are
//! 3×3 and 4×4, where a blocked library spends more in its set-up than in
//! the arithmetic; a chain's few hundred rows are the largest.

use std::ops::{Index, IndexMut};

use num_complex::Complex64;

/// A dense real matrix, row-major: `m[(i, j)]` is row `i`, column `j`.
///
/// ```
/// use steplab::linalg::Matrix;
///
/// // ∂a/∂x of two springs in series, a = −K·x with K = [[2, −1], [−1, 1]].
/// let k = Matrix::from_fn(2, 2, |i, j| if i == j { 2.0 - i as f64 } else { -1.0 });
/// let jx = Matrix::from_fn(2, 2, |i, j| -k[(i, j)]);
/// assert_eq!((jx.nrows(), jx.ncols(), jx[(0, 0)], jx[(1, 0)]), (2, 2, -2.0, 1.0));
/// let mut z = Matrix::zeros(2, 3);
/// z[(1, 2)] = 5.0;
/// assert_eq!((z[(0, 0)], z[(1, 2)]), (0.0, 5.0));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    entries: Vec<f64>,
}

impl Matrix {
    /// The `rows × cols` matrix of zeros.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Matrix {
            rows,
            cols,
            entries: vec![0.0; rows * cols],
        }
    }

    /// The `rows × cols` matrix with entry `f(i, j)` at row `i`, column `j`.
    pub fn from_fn(rows: usize, cols: usize, mut f: impl FnMut(usize, usize) -> f64) -> Self {
        let mut entries = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            for j in 0..cols {
                entries.push(f(i, j));
            }
        }
        Matrix {
            rows,
            cols,
            entries,
        }
    }

    /// The number of rows.
    pub fn nrows(&self) -> usize {
        self.rows
    }

    /// The number of columns.
    pub fn ncols(&self) -> usize {
        self.cols
    }

    /// Whether every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.entries.iter().all(|e| e.is_finite())
    }

    fn row_mut(&mut self, i: usize) -> &mut [f64] {
        &mut self.entries[i * self.cols..(i + 1) * self.cols]
    }
}

impl Index<(usize, usize)> for Matrix {
    type Output = f64;

    #[inline]
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        debug_assert!(i < self.rows && j < self.cols);
        &self.entries[i * self.cols + j]
    }
}

impl IndexMut<(usize, usize)> for Matrix {
    #[inline]
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        debug_assert!(i < self.rows && j < self.cols);
        &mut self.entries[i * self.cols + j]
    }
}

/// `P·A = L·U` with partial pivoting (Golub & Van Loan, *Matrix
/// Computations*, Algorithm 3.4.1): `L` unit lower triangular below the
/// diagonal of `factors`, `U` on and above it; `P` the row exchanges
/// `k ↔ swaps[k]` in turn (LAPACK's `ipiv`), so that a solve permutes its
/// right-hand side in place.
///
/// A singular matrix factors without complaint; its solves divide by the
/// zero pivot and return infinities or NaN, which the Newton iteration
/// reports as [`StepError::Singular`](crate::model::StepError::Singular).
///
/// ```
/// use steplab::linalg::{Lu, Matrix};
///
/// // A zero in the first pivot position: the rows are exchanged.
/// let rows = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [2.0, 0.0, 3.0]];
/// let a = Matrix::from_fn(3, 3, |i, j| rows[i][j]);
/// let mut b = [4.0, 2.0, 8.0]; // A·(1, 1, 2)ᵀ
/// Lu::new(a).solve_in_place(&mut b);
/// assert!(b.iter().zip([1.0, 1.0, 2.0]).all(|(x, e)| (x - e).abs() < 1e-15));
/// ```
#[derive(Clone, Debug)]
pub struct Lu {
    factors: Matrix,
    swaps: Vec<usize>,
}

impl Lu {
    /// Factors the square matrix `a`.
    pub fn new(mut a: Matrix) -> Self {
        let n = a.nrows();
        assert_eq!(n, a.ncols(), "LU of a square matrix");
        let mut swaps = Vec::with_capacity(n);
        for k in 0..n {
            let pivot = (k..n).fold(k, |p, i| {
                if a[(i, k)].abs() > a[(p, k)].abs() {
                    i
                } else {
                    p
                }
            });
            swaps.push(pivot);
            if pivot != k {
                for j in 0..n {
                    a.entries.swap(k * n + j, pivot * n + j);
                }
            }
            let d = a[(k, k)];
            if d == 0.0 {
                continue;
            }
            // Row k against the rows below it, as slices, so that the update
            // of a row is one loop the compiler vectorises.
            let (upper, lower) = a.entries.split_at_mut((k + 1) * n);
            let pivot_row = &upper[k * n + k + 1..(k + 1) * n];
            for row in lower.chunks_exact_mut(n) {
                let l = row[k] / d;
                row[k] = l;
                for (e, u) in row[k + 1..].iter_mut().zip(pivot_row) {
                    *e -= l * u;
                }
            }
        }
        Lu { factors: a, swaps }
    }

    /// Overwrites `b` with `A⁻¹·b`: `L·y = P·b` forward, `U·x = y` backward.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let (n, f) = (self.swaps.len(), &self.factors);
        assert_eq!(b.len(), n, "right-hand side of the factored size");
        for (k, &pivot) in self.swaps.iter().enumerate() {
            b.swap(k, pivot);
        }
        for i in 0..n {
            let s: f64 = (0..i).map(|j| f[(i, j)] * b[j]).sum();
            b[i] -= s;
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|j| f[(i, j)] * b[j]).sum();
            b[i] = (b[i] - s) / f[(i, i)];
        }
    }
}

/// Sweeps of the QR iteration allowed in all, per row of the matrix (with at
/// least 10 rows counted): LAPACK `dlahqr`'s `ITMAX = 30·max(10, n)`, which
/// `dlahqr` allows afresh after each deflation and this allows once.
const QR_SWEEPS_PER_ROW: usize = 30;

/// Sweeps without a deflation after which an exceptional shift is taken, as
/// `dlahqr`'s `KEXSH`.
const EXCEPTIONAL_EVERY: usize = 10;

/// The eigenvalues of a real square matrix, in no particular order.
///
/// The matrix is first scaled by a power of two (exact) to largest entry
/// about 1, so that no product of two entries overflows and none of the
/// matrix's size underflows (products far below `ε` times its largest entry
/// may, harmlessly); the eigenvalues are scaled back. Then Householder
/// reduction to upper Hessenberg form (EISPACK `orthes`) and Francis'
/// implicit double-shift QR iteration (EISPACK `hqr`; Wilkinson & Reinsch,
/// *Handbook for Automatic Computation* II, contribution II/14; *Numerical
/// Recipes*, 3rd ed., §11.6). A subdiagonal entry deflates when it is below
/// `ε` times its two diagonal neighbours. Every 10 sweeps without a
/// deflation an exceptional shift is taken, from the top of the active block
/// and the bottom in turn (LAPACK's `dlahqr`), and at most `30·max(10, n)`
/// sweeps are taken in all. Both stages are orthogonal similarity
/// transformations, so each eigenvalue carries a round-off of order `ε·‖A‖`
/// times its condition number; steplab balances its amplification matrices
/// first (their units mix Δt and Ω²).
///
/// An error for a non-finite entry or when the sweeps run out. An
/// eigenvalue beyond `f64::MAX` comes back infinite.
///
/// ```
/// use steplab::linalg::{Matrix, eigenvalues};
///
/// // The cyclic permutation of three: its eigenvalues are the cube roots of
/// // unity, 1 and −1/2 ± i·√3/2 (the standard shifts stall on it; the
/// // exceptional ones move it).
/// let p = Matrix::from_fn(3, 3, |i, j| if i == (j + 1) % 3 { 1.0 } else { 0.0 });
/// let mut l = eigenvalues(&p).unwrap();
/// l.sort_by(|a, b| a.im.total_cmp(&b.im));
/// let h = 0.75f64.sqrt();
/// assert!((l[0].re + 0.5).abs() < 1e-14 && (l[0].im + h).abs() < 1e-14);
/// assert!((l[1].re - 1.0).abs() < 1e-14 && l[1].im.abs() < 1e-14);
/// assert!((l[2].re + 0.5).abs() < 1e-14 && (l[2].im - h).abs() < 1e-14);
/// ```
pub fn eigenvalues(m: &Matrix) -> Result<Vec<Complex64>, String> {
    let n = m.nrows();
    assert_eq!(n, m.ncols(), "eigenvalues of a square matrix");
    if !m.is_finite() {
        return Err("the matrix has an entry that is not finite".into());
    }
    let mut a = m.clone();
    let exponent = unit_scale(&mut a);
    hessenberg(&mut a);
    let mut out = vec![Complex64::new(0.0, 0.0); n];
    let norm: f64 = (0..n)
        .flat_map(|i| (i.saturating_sub(1)..n).map(move |j| (i, j)))
        .map(|(i, j)| a[(i, j)].abs())
        .sum();
    let budget = QR_SWEEPS_PER_ROW * n.max(10);
    let mut total = 0;
    // `active` rows and columns are still to deflate.
    let mut active = n;
    while active > 0 {
        let hi = active - 1;
        let mut since_deflation = 0;
        loop {
            let lo = deflation_point(&mut a, hi, norm);
            let x = a[(hi, hi)];
            if lo == hi {
                out[hi] = Complex64::new(x, 0.0);
                active -= 1;
                break;
            }
            let y = a[(hi - 1, hi - 1)];
            let w = a[(hi, hi - 1)] * a[(hi - 1, hi)];
            if lo == hi - 1 {
                [out[hi - 1], out[hi]] = block_roots(x, y - x, w);
                active -= 2;
                break;
            }
            if total == budget {
                return Err(format!(
                    "the QR iteration did not converge in {budget} sweeps"
                ));
            }
            since_deflation += 1;
            total += 1;
            let shifts = if since_deflation % EXCEPTIONAL_EVERY == 0 {
                // Exceptional shifts c + (3/4 ± 0.66i)·s: break a cycle of
                // the standard ones (the cyclic permutation's are 0).
                let (c, s) = if since_deflation % (2 * EXCEPTIONAL_EVERY) == 0 {
                    (x, a[(hi, hi - 1)].abs() + a[(hi - 1, hi - 2)].abs())
                } else {
                    (
                        a[(lo, lo)],
                        a[(lo + 1, lo)].abs() + a[(lo + 2, lo + 1)].abs(),
                    )
                };
                (c + 0.75 * s, c + 0.75 * s, -0.4375 * s * s)
            } else {
                (x, y, w)
            };
            double_shift_sweep(&mut a, lo, hi, shifts);
        }
    }
    let back = |l: Complex64| {
        Complex64::new(
            scale_by_power_of_two(l.re, exponent),
            scale_by_power_of_two(l.im, exponent),
        )
    };
    Ok(out.into_iter().map(back).collect())
}

/// Scales `a` by `2^−e` so that its largest entry lies in [1, 2), and
/// returns `e` (0 for the zero matrix). Exact but for entries that land
/// among the subnormals, far below `ε` times the largest.
fn unit_scale(a: &mut Matrix) -> i32 {
    let largest = a.entries.iter().fold(0.0_f64, |m, e| m.max(e.abs()));
    if largest == 0.0 {
        return 0;
    }
    let exponent = binary_exponent(largest);
    for e in &mut a.entries {
        *e = scale_by_power_of_two(*e, -exponent);
    }
    exponent
}

/// `e` with `2^e ≤ |x| < 2^(e+1)`, for finite non-zero `x` (subnormals too).
fn binary_exponent(x: f64) -> i32 {
    let bits = x.abs().to_bits();
    let field = ((bits >> 52) & 0x7ff) as i32;
    if field == 0 {
        // Subnormal: the leading one of the fraction sets the exponent.
        -1023 - (bits.leading_zeros() as i32 - 12)
    } else {
        field - 1023
    }
}

/// `x·2^e`, exact unless the result overflows or is subnormal: in at most
/// two factors that are themselves normal numbers.
fn scale_by_power_of_two(x: f64, e: i32) -> f64 {
    let factor = |e: i32| f64::from_bits(((e + 1023) as u64) << 52);
    let half = e / 2;
    x * factor(half) * factor(e - half)
}

/// The lowest row `lo ≤ hi` such that rows `lo..=hi` of the Hessenberg
/// matrix form an unreduced block: `a[lo][lo−1]` is negligible (set to 0)
/// or `lo = 0`.
fn deflation_point(a: &mut Matrix, hi: usize, norm: f64) -> usize {
    let mut lo = hi;
    while lo > 0 {
        let mut s = a[(lo - 1, lo - 1)].abs() + a[(lo, lo)].abs();
        if s == 0.0 {
            s = norm;
        }
        if a[(lo, lo - 1)].abs() <= f64::EPSILON * s {
            a[(lo, lo - 1)] = 0.0;
            break;
        }
        lo -= 1;
    }
    lo
}

/// The roots of the trailing 2×2 block `[[y, b], [c, x]]` given as `x`,
/// `y − x` and `w = b·c`: `λ = x + p ± √(p² + w)` with `p = (y − x)/2`. A
/// real pair takes the larger-magnitude root first and the other as
/// `x − w/z` (no cancellation).
fn block_roots(x: f64, y_minus_x: f64, w: f64) -> [Complex64; 2] {
    let p = 0.5 * y_minus_x;
    let q = p * p + w;
    let root = q.abs().sqrt();
    if q >= 0.0 {
        let z = p + root.copysign(p);
        let big = x + z;
        let small = if z == 0.0 { big } else { x - w / z };
        [Complex64::new(big, 0.0), Complex64::new(small, 0.0)]
    } else {
        [Complex64::new(x + p, root), Complex64::new(x + p, -root)]
    }
}

/// One implicit double-shift QR sweep on the unreduced block `lo..=hi`
/// (`hi ≥ lo + 2`), the shifts the roots of `λ² − (x + y)λ + (xy − w)`.
/// Starts where two consecutive subdiagonal entries are small enough for the
/// bulge to begin there, and chases it down with 3×3 Householder
/// reflections applied to the active rows and columns only (eigenvalues
/// alone need nothing else).
fn double_shift_sweep(a: &mut Matrix, lo: usize, hi: usize, (x, y, w): (f64, f64, f64)) {
    let eps = f64::EPSILON;
    let (mut p, mut q, mut r);
    let mut start = hi - 2;
    loop {
        let z = a[(start, start)];
        let (rr, ss) = (x - z, y - z);
        p = (rr * ss - w) / a[(start + 1, start)] + a[(start, start + 1)];
        q = a[(start + 1, start + 1)] - z - rr - ss;
        r = a[(start + 2, start + 1)];
        let s = p.abs() + q.abs() + r.abs();
        (p, q, r) = (p / s, q / s, r / s);
        if start == lo {
            break;
        }
        let u = a[(start, start - 1)].abs() * (q.abs() + r.abs());
        let v =
            p.abs() * (a[(start - 1, start - 1)].abs() + z.abs() + a[(start + 1, start + 1)].abs());
        if u <= eps * v {
            break;
        }
        start -= 1;
    }
    for i in start..hi - 1 {
        a[(i + 2, i)] = 0.0;
        if i != start {
            a[(i + 2, i - 1)] = 0.0;
        }
    }
    for k in start..hi {
        let mut scale = 0.0;
        if k != start {
            p = a[(k, k - 1)];
            q = a[(k + 1, k - 1)];
            r = if k + 1 != hi { a[(k + 2, k - 1)] } else { 0.0 };
            scale = p.abs() + q.abs() + r.abs();
            if scale != 0.0 {
                (p, q, r) = (p / scale, q / scale, r / scale);
            }
        }
        let s = (p * p + q * q + r * r).sqrt().copysign(p);
        if s == 0.0 {
            continue;
        }
        if k == start {
            if lo != start {
                a[(k, k - 1)] = -a[(k, k - 1)];
            }
        } else {
            a[(k, k - 1)] = -s * scale;
        }
        p += s;
        let (hx, hy, hz) = (p / s, q / s, r / s);
        let (hq, hr) = (q / p, r / p);
        let third = k + 1 != hi;
        for j in k..=hi {
            let mut t = a[(k, j)] + hq * a[(k + 1, j)];
            if third {
                t += hr * a[(k + 2, j)];
                a[(k + 2, j)] -= t * hz;
            }
            a[(k + 1, j)] -= t * hy;
            a[(k, j)] -= t * hx;
        }
        for i in lo..=hi.min(k + 3) {
            let mut t = hx * a[(i, k)] + hy * a[(i, k + 1)];
            if third {
                t += hz * a[(i, k + 2)];
                a[(i, k + 2)] -= t * hr;
            }
            a[(i, k + 1)] -= t * hq;
            a[(i, k)] -= t;
        }
    }
}

/// Reduces `a` to upper Hessenberg form `Qᵀ·a·Q` by Householder reflections
/// (EISPACK `orthes`): column `m − 1` below its subdiagonal is zeroed by
/// `H = I − u·uᵀ/h` applied from both sides.
fn hessenberg(a: &mut Matrix) {
    let n = a.nrows();
    let mut u = vec![0.0; n];
    for m in 1..n.saturating_sub(1) {
        let scale: f64 = (m..n).map(|i| a[(i, m - 1)].abs()).sum();
        if scale == 0.0 {
            continue;
        }
        let mut h = 0.0;
        for i in (m..n).rev() {
            u[i] = a[(i, m - 1)] / scale;
            h += u[i] * u[i];
        }
        let g = -h.sqrt().copysign(u[m]);
        h -= u[m] * g;
        u[m] -= g;
        for j in m..n {
            let f = (m..n).map(|i| u[i] * a[(i, j)]).sum::<f64>() / h;
            for i in m..n {
                a[(i, j)] -= f * u[i];
            }
        }
        for i in 0..n {
            let f = (m..n).map(|j| u[j] * a[(i, j)]).sum::<f64>() / h;
            let row = a.row_mut(i);
            for j in m..n {
                row[j] -= f * u[j];
            }
        }
        a[(m, m - 1)] = scale * g;
        for i in m + 1..n {
            a[(i, m - 1)] = 0.0;
        }
    }
}
