//! Classes decided from a small `G`'s entries or characteristic polynomial,
//! without its eigenvalues: no square root, division or branch, so that the
//! lanes of a sweep vectorise. Each decision says where round-off could
//! change it; there the eigenvalues decide ([`super::spectrum`]).

use std::ops::{Add, Mul, Neg, Sub};

use super::eigen::DOUBLE_ROOT_RELATIVE;
use super::linearise::Mat2;

/// What the class of a 2×2 `G` needs, decided from the half trace `h = τ/2`
/// and the discriminant `disc = ((a − d)/2)² + b·c` (the same two numbers as
/// [`Eig2`](super::Eig2), with the same double-root rule) by comparisons of squares: no
/// square root, no division, no branch, so that lanes of a sweep vectorise.
///
/// - real pair (`disc ≥ 0`): `ρ = |h| + √disc ≤ r` (`r = 1 + tol`) ⟺
///   `e = r − |h| ≥ 0` and `disc ≤ e²`; both roots `≥ −tol` ⟺ the smaller,
///   `h − √disc`, is: `l = h + tol ≥ 0` and `disc ≤ l²`;
/// - complex pair: `ρ² = h² + |disc| ≤ r²`; monotone only within round-off of
///   the real axis, `|disc| ≤ tol²` and `l ≥ 0`.
///
/// `finite` is false where a square overflowed (entries beyond about 1e154)
/// or an entry is not finite: there [`Decision2`] is not to be trusted and
/// [`Eig2`](super::Eig2) (with `hypot`) decides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Decision2 {
    /// `ρ ≤ 1 + tol`.
    pub stable: bool,
    /// Both eigenvalues real (within `tol`) and `≥ −tol`.
    pub real_non_negative: bool,
    /// Every square finite: the two flags above are exact comparisons.
    pub finite: bool,
}

impl Decision2 {
    /// The decision for `m` (see the type's docs).
    #[inline(always)]
    pub fn new(m: &Mat2, tol: f64) -> Self {
        let [[a, b], [c, d]] = *m;
        let half_trace = 0.5 * (a + d);
        let half_diff = 0.5 * (a - d);
        let bc = b * c;
        let h2 = half_trace * half_trace;
        let disc = half_diff * half_diff + bc;
        let scale = h2 + half_diff * half_diff + bc.abs();
        let disc = if disc.abs() <= DOUBLE_ROOT_RELATIVE * scale {
            0.0
        } else {
            disc
        };
        let r = 1.0 + tol;
        let edge = r - half_trace.abs();
        let low = half_trace + tol;
        let real = disc >= 0.0;
        // `&`, not `&&`, and both sides computed: no branches.
        let stable_real = (edge >= 0.0) & (disc <= edge * edge);
        let stable_complex = h2 - disc <= r * r;
        let monotone_real = (low >= 0.0) & (disc <= low * low);
        let monotone_complex = (low >= 0.0) & (-disc <= tol * tol);
        Decision2 {
            stable: if real { stable_real } else { stable_complex },
            real_non_negative: if real {
                monotone_real
            } else {
                monotone_complex
            },
            finite: scale.is_finite(),
        }
    }
}

/// A safety factor on the round-off bounds of [`Decision3`].
pub const DECISION3_ROUND_OFF: f64 = 128.0 * f64::EPSILON;

/// The class of a 3×3 `G` decided from its characteristic polynomial
/// `p(λ) = λ³ + a·λ² + b·λ + c` (`a = −tr G`, `b` the sum of the principal
/// 2×2 minors, `c = −det G`) instead of its eigenvalues, with no root,
/// division or branch, so that lanes of a sweep vectorise — where round-off
/// cannot change the answer:
///
/// - **stable**, every root in `|λ| ≤ r = 1 + tol`: Jury's conditions on
///   `q(z) = p(r·z)/r³ = z³ + A·z² + B·z + C`: `q(1) ≥ 0`, `−q(−1) ≥ 0`,
///   `|C| ≤ 1`, `1 − C² ≥ |B − A·C|`;
/// - **real and non-negative**: the discriminant
///   `D = 18abc − 4a³c + a²b² − 4b³ − 27c² > 0` (three distinct real roots)
///   and, the roots being real, Descartes' rule on `p(μ − tol)`: its
///   coefficients alternate in sign (every root `≥ −tol`).
///
/// Each quantity is trusted only beyond its round-off bound,
/// `DECISION3_ROUND_OFF` times the size of the terms it is made of
/// (`(1 + max|g_ij|)^k` for a polynomial of degree `k` in the entries).
/// Closer to a boundary — near Ω = 0, where two roots approach 1 and `q(1)`
/// is as small as its round-off; at multiple roots, where `D` is; a complex
/// pair within `tol` of the real axis, which counts as real and makes
/// `|D| ≤ 4·tol²·(2R)⁴` (`R = 3·max|g_ij|` bounds the roots) — `decided`
/// is false and the eigenvalues decide (QR iteration, with clusters merged,
/// and the `|Im λ| ≤ tol` rule).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Decision3 {
    /// `ρ ≤ 1 + tol` (where `decided`).
    pub stable: bool,
    /// Every eigenvalue real and `≥ −tol` (where `decided`).
    pub real_non_negative: bool,
    /// Round-off cannot change the two flags' class.
    pub decided: bool,
}

impl Decision3 {
    /// The decision for `m` (see the type's docs).
    #[inline(always)]
    pub fn new(m: &[[f64; 3]; 3], tol: f64) -> Self {
        let [[g00, g01, g02], [g10, g11, g12], [g20, g21, g22]] = *m;
        let size = 1.0
            + [g00, g01, g02, g10, g11, g12, g20, g21, g22]
                .iter()
                .fold(0.0_f64, |s, g| s.max(g.abs()));
        let (s2, s3) = (size * size, size * size * size);
        let bound = |degree: f64| DECISION3_ROUND_OFF * degree;
        let a = -(g00 + g11 + g22);
        let b = (g00 * g11 - g01 * g10) + (g00 * g22 - g02 * g20) + (g11 * g22 - g12 * g21);
        let det = g00 * (g11 * g22 - g12 * g21) - g01 * (g10 * g22 - g12 * g20)
            + g02 * (g10 * g21 - g11 * g20);
        let c = -det;
        let r = 1.0 + tol;
        let (ca, cb, cc) = (a / r, b / (r * r), c / (r * r * r));
        // Each condition x ≥ 0, with its round-off bound e: decided where |x| > e.
        let conditions = [
            (1.0 + ca + cb + cc, bound(s3)),
            (1.0 - ca + cb - cc, bound(s3)),
            (1.0 - cc.abs(), bound(s3)),
            (1.0 - cc * cc - (cb - ca * cc).abs(), bound(s3 * s3)),
        ];
        let stable = conditions
            .iter()
            .fold(true, |all, (x, _)| all & (*x >= 0.0));
        let stability_decided = conditions
            .iter()
            .fold(true, |all, (x, e)| all & (x.abs() > *e));
        // One violated condition beyond round-off decides "unstable" alone.
        let surely_unstable = conditions
            .iter()
            .fold(false, |any, (x, e)| any | (*x < -*e));
        let disc =
            18.0 * a * b * c - 4.0 * a * a * a * c + a * a * b * b - 4.0 * b * b * b - 27.0 * c * c;
        // A pair u ± iη with η ≤ tol counts as real; it makes |D| ≤ 4η²·(2R)⁴
        // (R = 3·max|g_ij| bounds every root), which must stay undecided.
        let reach = 6.0 * size;
        // Products, not `powi`: in the sweep's target-feature code `powi`
        // can stay a library call, which spills the lanes around it.
        let near_axis = 4.0 * tol * tol * (reach * reach) * (reach * reach);
        let disc_bound = bound(s3 * s3) + near_axis;
        let t = tol;
        let shifted = [
            -(a - 3.0 * t),
            b - 2.0 * a * t + 3.0 * t * t,
            -(c - b * t + a * t * t - t * t * t),
        ];
        let non_negative = shifted.iter().fold(true, |all, x| all & (*x >= 0.0));
        let signs_decided = shifted
            .iter()
            .zip([bound(size), bound(s2), bound(s3)])
            .fold(true, |all, (x, e)| all & (x.abs() > e));
        let complex = disc < -disc_bound;
        let real = disc > disc_bound;
        let finite = (size * s3 * s3).is_finite();
        let decided =
            finite & (surely_unstable | (stability_decided & (complex | (real & signs_decided))));
        Decision3 {
            stable: stable & !surely_unstable,
            real_non_negative: real & non_negative,
            decided,
        }
    }
}

/// A safety factor on the round-off bounds of [`Decision4`]: `ε` times the
/// depth of its longest chain of operations (about 60, from `G`'s entries to
/// the discriminant), twice over.
pub const DECISION4_ROUND_OFF: f64 = 128.0 * f64::EPSILON;

/// A value and its size: the same expression evaluated on the absolute
/// values of its inputs. A sum or product of `k` levels computed in floating
/// point is within about `k·ε·size` of the exact one (Higham, *Accuracy and
/// Stability of Numerical Algorithms*, §3.1), however much cancels.
#[derive(Clone, Copy, Debug)]
struct Bounded {
    value: f64,
    size: f64,
}

impl Bounded {
    #[inline(always)]
    fn exact(x: f64) -> Self {
        Bounded {
            value: x,
            size: x.abs(),
        }
    }

    /// `k·x` for an exact constant `k`.
    #[inline(always)]
    fn times(self, k: f64) -> Self {
        Bounded {
            value: k * self.value,
            size: k.abs() * self.size,
        }
    }

    #[inline(always)]
    fn abs(self) -> Self {
        Bounded {
            value: self.value.abs(),
            size: self.size,
        }
    }

    /// `x ≥ 0`, and whether round-off cannot change that: `|x| > e` with
    /// `e = DECISION4_ROUND_OFF·size + extra`.
    #[inline(always)]
    fn sign(self, extra: f64) -> (bool, bool) {
        let e = DECISION4_ROUND_OFF * self.size + extra;
        (self.value >= 0.0, self.value.abs() > e)
    }
}

impl Add for Bounded {
    type Output = Bounded;
    #[inline(always)]
    fn add(self, o: Bounded) -> Bounded {
        Bounded {
            value: self.value + o.value,
            size: self.size + o.size,
        }
    }
}

impl Sub for Bounded {
    type Output = Bounded;
    #[inline(always)]
    fn sub(self, o: Bounded) -> Bounded {
        Bounded {
            value: self.value - o.value,
            size: self.size + o.size,
        }
    }
}

impl Mul for Bounded {
    type Output = Bounded;
    #[inline(always)]
    fn mul(self, o: Bounded) -> Bounded {
        Bounded {
            value: self.value * o.value,
            size: self.size * o.size,
        }
    }
}

impl Neg for Bounded {
    type Output = Bounded;
    #[inline(always)]
    fn neg(self) -> Bounded {
        Bounded {
            value: -self.value,
            size: self.size,
        }
    }
}

/// The class of a 4×4 `G` (BDF2's `(x, v, x₋, v₋)`) decided from its
/// characteristic polynomial `p(λ) = λ⁴ + a·λ³ + b·λ² + c·λ + d` (`a = −tr G`,
/// `b` the sum of the principal 2×2 minors, `c` minus the sum of the
/// principal 3×3 ones, `d = det G`), as [`Decision3`] does for 3×3:
///
/// - **stable**, every root in `|λ| ≤ r = 1 + tol`: Jury's conditions on
///   `q(z) = p(r·z)/r⁴ = z⁴ + A·z³ + B·z² + C·z + D`: `q(1) ≥ 0`,
///   `q(−1) ≥ 0`, `|D| ≤ 1`, `1 − D² ≥ |b₃|` and `b₀² − b₃² ≥ |b₀b₂ − b₃b₁|`
///   with `b₀ = D² − 1`, `b₁ = DC − A`, `b₂ = DB − B`, `b₃ = DA − C`. All
///   strictly: every root inside; any one violated: a root outside (each is
///   `≥ 0` on the closure of the polynomials with roots inside the disc);
/// - **real and non-negative**: four distinct real roots where the
///   discriminant `Δ = Π_{i<j}(λᵢ − λⱼ)² > 0` and `P = 8b − 3a² < 0` and
///   `D₀ = 64d − 16b² + 16a²b − 16ac − 3a⁴ < 0`; `Δ < 0` is one complex pair,
///   `Δ > 0` with `P > 0` or `D₀ > 0` two; then, the roots being real,
///   Descartes' rule on `p(μ − tol)`: its coefficients alternate in sign.
///
/// Each quantity is trusted only beyond `DECISION4_ROUND_OFF` times its
/// size (the same expression on absolute values, computed alongside: tighter
/// than [`Decision3`]'s powers of `1 + max|g_ij|`, which for degree 16 would
/// leave half the plane undecided). `Δ` is also not trusted within
/// `4·tol²·(2R)¹⁰` (`R`, the largest absolute row sum of `G`, bounds the
/// roots): a pair within `tol` of the real axis counts as real, and makes
/// `|Δ|` at most that. Where anything is undecided, the eigenvalues decide.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Decision4 {
    /// `ρ ≤ 1 + tol` (where `decided`).
    pub stable: bool,
    /// Every eigenvalue real and `≥ −tol` (where `decided`).
    pub real_non_negative: bool,
    /// Round-off cannot change the two flags' class.
    pub decided: bool,
}

impl Decision4 {
    /// The decision for `m` (see the type's docs).
    #[inline(always)]
    pub fn new(m: &[[f64; 4]; 4], tol: f64) -> Self {
        // Literal arrays, not `array::map`: in the sweep's target-feature
        // code its closures are not always inlined.
        let row = |i: usize| {
            let e = |j: usize| Bounded::exact(m[i][j]);
            [e(0), e(1), e(2), e(3)]
        };
        let g = [row(0), row(1), row(2), row(3)];
        let row_sum = |i: usize| m[i][0].abs() + m[i][1].abs() + m[i][2].abs() + m[i][3].abs();
        let radius = row_sum(0).max(row_sum(1)).max(row_sum(2)).max(row_sum(3));
        // 2×2 minors of rows (0, 1) and of rows (2, 3), columns (j, k).
        let minor = |r: usize, j: usize, k: usize| g[r][j] * g[r + 1][k] - g[r][k] * g[r + 1][j];
        let minors = |r: usize| {
            [
                minor(r, 0, 1),
                minor(r, 0, 2),
                minor(r, 0, 3),
                minor(r, 1, 2),
                minor(r, 1, 3),
                minor(r, 2, 3),
            ]
        };
        let (top, bottom) = (minors(0), minors(2));
        // Laplace along rows (0, 1): det = Σ ± top(j, k)·bottom(complement).
        let det = top[0] * bottom[5] - top[1] * bottom[4] + top[2] * bottom[3] + top[3] * bottom[2]
            - top[4] * bottom[1]
            + top[5] * bottom[0];
        let principal2 = |i: usize, j: usize| g[i][i] * g[j][j] - g[i][j] * g[j][i];
        let principal3 = |i: usize, j: usize, k: usize| {
            g[i][i] * principal2(j, k) - g[i][j] * (g[j][i] * g[k][k] - g[j][k] * g[k][i])
                + g[i][k] * (g[j][i] * g[k][j] - g[j][j] * g[k][i])
        };
        let a = -(g[0][0] + g[1][1] + g[2][2] + g[3][3]);
        let b = principal2(0, 1)
            + principal2(0, 2)
            + principal2(0, 3)
            + principal2(1, 2)
            + principal2(1, 3)
            + principal2(2, 3);
        let c = -(principal3(0, 1, 2)
            + principal3(0, 1, 3)
            + principal3(0, 2, 3)
            + principal3(1, 2, 3));
        let d = det;
        let one = Bounded::exact(1.0);

        // Stability: Jury on q(z) = p(r·z)/r⁴.
        // Multiplied by 1/rᵏ, not divided by rᵏ: a division per lane costs
        // more than the rest of the decision (the bounds absorb the rounding).
        let inverse = 1.0 / (1.0 + tol);
        let (ca, cb, cc, cd) = (
            a.times(inverse),
            b.times(inverse * inverse),
            c.times(inverse * inverse * inverse),
            d.times(inverse * inverse * (inverse * inverse)),
        );
        let b0 = cd * cd - one;
        let b1 = cd * cc - ca;
        let b2 = cd * cb - cb;
        let b3 = cd * ca - cc;
        let jury = [
            one + ca + cb + cc + cd,
            one - ca + cb - cc + cd,
            one - cd.abs(),
            -b0 - b3.abs(),
            b0 * b0 - b3 * b3 - (b0 * b2 - b3 * b1).abs(),
        ];
        let conditions = [
            jury[0].sign(0.0),
            jury[1].sign(0.0),
            jury[2].sign(0.0),
            jury[3].sign(0.0),
            jury[4].sign(0.0),
        ];
        let stable = conditions.iter().fold(true, |all, (s, _)| all & *s);
        let stability_decided = conditions.iter().fold(true, |all, (_, sure)| all & *sure);
        let surely_unstable = conditions
            .iter()
            .fold(false, |any, (s, sure)| any | (!*s & *sure));

        // Real roots: the discriminant, then P and D₀.
        let (a2, b2_, c2) = (a * a, b * b, c * c);
        let (a3, b3_) = (a2 * a, b2_ * b);
        let d2 = d * d;
        let disc = (d2 * d).times(256.0) - (a * c * d2).times(192.0) - (b2_ * d2).times(128.0)
            + (b * c2 * d).times(144.0)
            - (c2 * c2).times(27.0)
            + (a2 * b * d2).times(144.0)
            - (a2 * c2 * d).times(6.0)
            - (a * b2_ * c * d).times(80.0)
            + (a * b * c2 * c).times(18.0)
            + (b2_ * b2_ * d).times(16.0)
            - (b3_ * c2).times(4.0)
            - (a2 * a2 * d2).times(27.0)
            + (a3 * b * c * d).times(18.0)
            - (a3 * c2 * c).times(4.0)
            - (a2 * b3_ * d).times(4.0)
            + a2 * b2_ * c2;
        let reach2 = (2.0 * radius) * (2.0 * radius);
        let reach4 = reach2 * reach2;
        let near_axis = 4.0 * tol * tol * (reach4 * reach4) * reach2;
        let (disc_positive, disc_decided) = disc.sign(near_axis);
        let p = b.times(8.0) - a2.times(3.0);
        let d0 = d.times(64.0) - b2_.times(16.0) + (a2 * b).times(16.0)
            - (a * c).times(16.0)
            - (a2 * a2).times(3.0);
        let (p_non_negative, p_decided) = p.sign(0.0);
        let (d0_non_negative, d0_decided) = d0.sign(0.0);
        let p_positive = p_non_negative & p_decided;
        let d0_positive = d0_non_negative & d0_decided;
        let p_negative = !p_non_negative & p_decided;
        let d0_negative = !d0_non_negative & d0_decided;
        let real = disc_positive & disc_decided & p_negative & d0_negative;
        let complex = disc_decided & (!disc_positive | p_positive | d0_positive);

        // Descartes on p(μ − t): coefficients +, −, +, −, + ⟺ every root ≥ −t.
        let t = Bounded::exact(tol);
        let (t2, t3) = (t * t, t * t * t);
        let shifted = [
            (-(a - t.times(4.0))).sign(0.0),
            (t2.times(6.0) - (a * t).times(3.0) + b).sign(0.0),
            (-(-t3.times(4.0) + (a * t2).times(3.0) - (b * t).times(2.0) + c)).sign(0.0),
            (t2 * t2 - a * t3 + b * t2 - c * t + d).sign(0.0),
        ];
        let non_negative = shifted.iter().fold(true, |all, (s, _)| all & *s);
        let signs_decided = shifted.iter().fold(true, |all, (_, sure)| all & *sure);

        // An overflowed size (entries beyond about 1e19) or a non-finite entry.
        let finite = jury
            .iter()
            .fold(disc.size + near_axis, |s, x| s + x.size)
            .is_finite();
        let decided =
            finite & (surely_unstable | (stability_decided & (complex | (real & signs_decided))));
        Decision4 {
            stable: stable & !surely_unstable,
            real_non_negative: real & non_negative,
            decided,
        }
    }
}

/// `(stable, real_non_negative, decided)` of [`Decision3`] for `size` 3 or
/// [`Decision4`] for 4, from the matrix's entries `entry(i, j)`; `None` for
/// other sizes. One entry point for the sweep's lanes and for `eig`, so the
/// two decide alike.
#[inline(always)]
pub fn polynomial_decision(
    size: usize,
    entry: impl Fn(usize, usize) -> f64,
    tol: f64,
) -> Option<(bool, bool, bool)> {
    match size {
        3 => {
            let row = |i: usize| [entry(i, 0), entry(i, 1), entry(i, 2)];
            let d = Decision3::new(&[row(0), row(1), row(2)], tol);
            Some((d.stable, d.real_non_negative, d.decided))
        }
        4 => {
            let row = |i: usize| [entry(i, 0), entry(i, 1), entry(i, 2), entry(i, 3)];
            let d = Decision4::new(&[row(0), row(1), row(2), row(3)], tol);
            Some((d.stable, d.real_non_negative, d.decided))
        }
        _ => None,
    }
}
