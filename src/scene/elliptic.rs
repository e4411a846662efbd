//! Elliptic integrals of the first kind and the Jacobi elliptic functions in
//! double precision: what the pendulum's exact motion is made of.
//!
//! A modulus is given as `k` together with its complement `k' = √(1 − k²)`:
//! near `k = 1` (a pendulum swinging nearly to the top) the information is in
//! `k'`, which `√(1 − k²)` would lose (at an amplitude of 3.1 rad,
//! `k' = cos 1.55 ≈ 0.021` loses three digits that way; at π − 10⁻⁶ twelve).
//! Everything here is computed from the arithmetic–geometric mean of 1 and
//! `k'`, without a subtraction that cancels.

use crate::math;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Steps the AGM may take: from `k' = 10⁻³⁰⁰` it takes 14 to reach `c_n ≤ ε·a_n`.
const MAX_AGM: usize = 24;

/// A modulus `k`, its complement `k'`, and the arithmetic–geometric mean of
/// 1 and `k'` (DLMF 19.8.1): `a₀ = 1`, `b₀ = k'`, `c₀ = k`,
/// `a_{n+1} = (a_n + b_n)/2`, `b_{n+1} = √(a_n·b_n)`,
/// `c_{n+1} = (a_n − b_n)/2 = c_n²/(4a_{n+1})` (the first form while `b_n < a_n/2`,
/// the second, without the cancellation, after), to `c_N ≤ ε·a_N`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Modulus {
    k: f64,
    kc: f64,
    big_k: f64,
    a: [f64; MAX_AGM],
    b: [f64; MAX_AGM],
    c: [f64; MAX_AGM],
    n: usize,
}

/// The Jacobi elliptic functions and the amplitude at one argument.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jacobi {
    /// `sn(u, k) = sin am(u, k)`.
    pub sn: f64,
    /// `cn(u, k) = cos am(u, k)`.
    pub cn: f64,
    /// `dn(u, k) = √(1 − k²·sn²)`.
    pub dn: f64,
    /// The amplitude `am(u, k) = φ` with `F(φ, k) = u`, continuous in `u`
    /// (`am(u + 2K) = am(u) + π`, DLMF 22.16.2).
    pub am: f64,
}

impl Modulus {
    /// The modulus `k ∈ [0, 1]` with its complement `kc = √(1 − k²)`, which the
    /// caller passes because it usually knows it more accurately than
    /// `√(1 − k²)` (the pendulum: `k' = cos(θ_max/2)`).
    pub fn new(k: f64, kc: f64) -> Self {
        let mut m = Modulus {
            k,
            kc,
            big_k: f64::INFINITY,
            a: [0.0; MAX_AGM],
            b: [0.0; MAX_AGM],
            c: [0.0; MAX_AGM],
            n: 0,
        };
        (m.a[0], m.b[0], m.c[0]) = (1.0, kc, k);
        // k' = 0: the AGM of 1 and 0 is 0 and K = ∞ (the separatrix).
        if kc > 0.0 {
            while m.c[m.n] > f64::EPSILON * m.a[m.n] && m.n + 1 < MAX_AGM {
                let n = m.n;
                m.a[n + 1] = 0.5 * (m.a[n] + m.b[n]);
                m.b[n + 1] = (m.a[n] * m.b[n]).sqrt();
                // (a − b)/2 where it does not cancel; c²/(4a) where it would, once
                // k_n ≤ 1/3: the squaring doubles c's relative error at every step,
                // which only a small c_n/a_n can afford.
                m.c[n + 1] = if m.b[n] < 0.5 * m.a[n] {
                    0.5 * (m.a[n] - m.b[n])
                } else {
                    m.c[n] * m.c[n] / (4.0 * m.a[n + 1])
                };
                m.n += 1;
            }
            m.big_k = FRAC_PI_2 / m.a[m.n];
        }
        m
    }

    /// The modulus `k ∈ [0, 1]`, its complement computed as `√((1 − k)(1 + k))`.
    pub fn from_k(k: f64) -> Self {
        Modulus::new(k, ((1.0 - k) * (1.0 + k)).sqrt())
    }

    /// `k`.
    pub fn k(&self) -> f64 {
        self.k
    }

    /// `k' = √(1 − k²)`.
    pub fn complement(&self) -> f64 {
        self.kc
    }

    /// The complete elliptic integral of the first kind,
    /// `K(k) = ∫₀^{π/2} dφ/√(1 − k²sin²φ) = π/(2·AGM(1, k'))` (DLMF 19.8.5);
    /// `∞` at `k = 1`.
    pub fn complete_first_kind(&self) -> f64 {
        self.big_k
    }

    /// The incomplete elliptic integral of the first kind `F(φ, k)` for
    /// `φ ∈ [−π, π]` given by `(sin φ, cos φ)`: for `cos φ ≥ 0`,
    /// `F = sin φ·R_F(cos²φ, 1 − k²sin²φ, 1)` (DLMF 19.25.5) with
    /// `1 − k²sin²φ = cos²φ + k'²sin²φ`, and beyond `|φ| = π/2`
    /// `F(±π ∓ ψ) = ±2K − F(ψ)` (the integrand is even and π-periodic).
    pub fn incomplete_first_kind(&self, sin_phi: f64, cos_phi: f64) -> f64 {
        let (s, c) = (sin_phi, cos_phi);
        let f = s * carlson_rf(c * c, c * c + self.kc * self.kc * s * s, 1.0);
        if c >= 0.0 {
            f
        } else {
            2.0 * self.big_k.copysign(s) - f
        }
    }

    /// `sn`, `cn`, `dn` and `am` at `u`.
    ///
    /// The argument is reduced to `w ∈ [0, K/2]` by the periods and the
    /// quarter-period shift (DLMF Table 22.4.3):
    /// `u → u − 4K·round(u/4K)`, sn odd, cn and dn even,
    /// `sn(2K − w) = sn w`, `cn(2K − w) = −cn w`, `dn(2K − w) = dn w`, and
    /// `sn(K − w) = cd w`, `cn(K − w) = k'·sd w`, `dn(K − w) = k'·nd w`, so that
    /// all three come out with a small relative error, zeros included.
    ///
    /// At `w`, the descending Landen (Gauss) transformation (DLMF 22.7.i;
    /// Abramowitz & Stegun 16.12) takes `k` down the AGM to `k_N = c_N/a_N ≤ ε`,
    /// where `sn = sin(a_N·w)`, `cn = cos(a_N·w)`, `dn = 1` (to `O(k_N²)`), and climbs back with
    /// `k_n = c_n/a_n`, `1 + k_n = a_{n−1}/a_n`, `1 − k_n = b_{n−1}/a_n`:
    /// `sn ← (1 + k_n)·sn/D`, `cn ← cn·dn/D`, `dn ← ((1 − k_n) + k_n·cn²)/D`,
    /// `D = 1 + k_n·sn²` (DLMF 22.7.1–22.7.3, the last rewritten with
    /// `dn² = 1 − k_n²sn²`). Every step is a ratio of sums of positive terms:
    /// nothing cancels, even at `k' → 0`. (Abramowitz & Stegun 16.4's form of
    /// the same descent, `φ_{n−1} = (φ_n + asin((c_n/a_n)·sin φ_n))/2`, loses
    /// `1/√(1 − x²)` in each `asin(x)` as `k → 1`.)
    ///
    /// The relative error is a few ε, but near the zeros of sn and cn: there
    /// the rounding of `K` itself, `ε·K` absolute, is what is left.
    ///
    /// At `k = 1` (`k' = 0`): `tanh u`, `sech u`, `sech u`, `gd u` (DLMF 22.5.ii).
    pub fn jacobi(&self, u: f64) -> Jacobi {
        if self.kc == 0.0 {
            let sech = 1.0 / math::cosh(u);
            return Jacobi {
                sn: math::tanh(u),
                cn: sech,
                dn: sech,
                am: math::atan(math::sinh(u)),
            };
        }
        let big_k = self.big_k;
        let turns = (u / (4.0 * big_k)).round();
        let r = (-turns).mul_add(4.0 * big_k, u);
        let upper = r.abs() > big_k;
        let w = if upper {
            2.0 * big_k - r.abs()
        } else {
            r.abs()
        };
        let (sn, cn, dn) = if w <= 0.5 * big_k {
            self.landen(w)
        } else {
            let (s, c, d) = self.landen(big_k - w);
            (c / d, self.kc * s / d, self.kc / d)
        };
        // am(w) ∈ [0, π/2] on [0, K]; am(2K − w) = π − am(w).
        let am_w = math::atan2(sn, cn);
        let (cn, am) = if upper { (-cn, PI - am_w) } else { (cn, am_w) };
        let sign = if r < 0.0 { -1.0 } else { 1.0 };
        Jacobi {
            sn: sign * sn,
            cn,
            dn,
            am: TAU * turns + sign * am,
        }
    }

    /// `(sn w, cn w, dn w)` for `w ∈ [0, K/2]` by the Gauss transformation,
    /// carrying `1 − cn` and `1 − dn` beside `cn` and `dn`:
    /// `1 − cn ← (k_n·sn² + (1 − cn) + (1 − dn)·cn)/D`,
    /// `1 − dn ← k_n·(sn² + (1 − cn)(1 + cn))/D` (the same climb, subtracted
    /// from 1 exactly). Each step keeps whichever of `x`, `1 − x` is below ½ and
    /// takes the other from it: near `cn, dn = 1`, climbing `cn` alone would
    /// triple its error at every level with `k_n ≈ 1` (`dn ← k·cn²/D` doubles
    /// it, `cn ← cn·dn/D` adds it back).
    fn landen(&self, w: f64) -> (f64, f64, f64) {
        let x = self.a[self.n] * w;
        let (mut sn, mut cn) = math::sin_cos(x);
        let half = math::sin(0.5 * x);
        let mut one_minus_cn = 2.0 * half * half;
        let (mut dn, mut one_minus_dn) = (1.0, 0.0);
        for j in (1..=self.n).rev() {
            let kj = self.c[j] / self.a[j];
            let ks2 = kj * sn * sn;
            let d = 1.0 + ks2;
            let next_cn = cn * dn / d;
            let next_one_minus_cn = (ks2 + one_minus_cn + one_minus_dn * cn) / d;
            let next_dn = (self.b[j - 1] / self.a[j] + kj * cn * cn) / d;
            let next_one_minus_dn = kj * (sn * sn + one_minus_cn * (1.0 + cn)) / d;
            (cn, one_minus_cn) = smaller_exact(next_cn, next_one_minus_cn);
            (dn, one_minus_dn) = smaller_exact(next_dn, next_one_minus_dn);
            sn = self.a[j - 1] / self.a[j] * sn / d;
        }
        (sn, cn, dn)
    }
}

/// `(x, 1 − x)` from two estimates of them: the one below ½ kept, the other
/// its difference from 1 (exact to half an ulp there).
fn smaller_exact(x: f64, one_minus_x: f64) -> (f64, f64) {
    if one_minus_x < 0.5 {
        (1.0 - one_minus_x, one_minus_x)
    } else {
        (x, 1.0 - x)
    }
}

/// Carlson's symmetric integral `R_F(x, y, z) = ½∫₀^∞ dt/√((t+x)(t+y)(t+z))`
/// for `x, y, z ≥ 0`, at most one of them 0, by the duplication theorem
/// (DLMF 19.36.1; B. C. Carlson, "Numerical computation of real or complex
/// elliptic integrals", Numer. Algorithms 10 (1995) 13–26): iterate
/// `λ = √x√y + √y√z + √z√x`, `(x, y, z) ← (x + λ, y + λ, z + λ)/4` until
/// `X, Y = 1 − x/A, 1 − y/A` (`A` their mean, `Z = −X − Y`) are below 10⁻³,
/// then `R_F = A^{−1/2}(1 − E₂/10 + E₃/14 + E₂²/24 − 3E₂E₃/44)`,
/// `E₂ = XY − Z²`, `E₃ = XYZ`: the truncation is `O(10⁻¹⁸)`.
fn carlson_rf(x: f64, y: f64, z: f64) -> f64 {
    if [x, y, z].iter().filter(|v| **v == 0.0).count() >= 2 {
        return f64::INFINITY;
    }
    let (mut x, mut y, mut z) = (x, y, z);
    // Each duplication divides the spread by 4: 60 of them cover any range of doubles.
    for _ in 0..60 {
        let mean = (x + y + z) / 3.0;
        let (dx, dy) = (1.0 - x / mean, 1.0 - y / mean);
        let dz = -(dx + dy);
        if dx.abs().max(dy.abs()).max(dz.abs()) < 1e-3 {
            let e2 = dx * dy - dz * dz;
            let e3 = dx * dy * dz;
            return (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0)
                / mean.sqrt();
        }
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lambda = sx * sy + sy * sz + sz * sx;
        (x, y, z) = (
            0.25 * (x + lambda),
            0.25 * (y + lambda),
            0.25 * (z + lambda),
        );
    }
    f64::NAN
}
