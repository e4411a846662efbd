//! The amplification matrix `G` of one step, obtained by stepping basis vectors.
//!
//! On `a = −K·x − D·v` a step is linear, `q₊ = G·q`, where `q` is the method's
//! whole state ([`Integrator::layout`]): `(x, v)` for one-step methods,
//! `(x, v, a)` for the α family, `(x, v, x₋, v₋)` for BDF2. Column `j` of `G`
//! is the step applied to the basis vector `e_j`; no separate formula for `G`
//! exists anywhere.

use std::ops::Index;

use crate::linalg::Matrix;

use crate::method::{Integrator, State};
use crate::model::{Force, LinearForce, StepError, Vector};

/// A 2×2 matrix, row-major: `m[i][j]`.
pub type Mat2 = [[f64; 2]; 2];

/// The largest state on one degree of freedom: `(x, v)` and an acceleration
/// or the previous step carried, or four positions (a four-step method).
pub(crate) const MAX_STATE: usize = 4;

/// `G` on one degree of freedom: `size × size` (2 to 4), row-major,
/// `g[i][j]`; rows and columns follow the method's [`Integrator::layout`].
///
/// Symplectic Euler preserves phase-space area, `det G = 1`:
///
/// ```
/// use steplab::analysis::amplification_matrix;
/// use steplab::method::Method;
///
/// let se: Method = "symplectic-euler".parse().unwrap();
/// let g = amplification_matrix(&se, 0.7, 0.0).unwrap();
/// assert_eq!(g.size(), 2);
/// assert!((g.det() - 1.0).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Amplification {
    size: usize,
    entries: [[f64; MAX_STATE]; MAX_STATE],
}

impl Amplification {
    /// Every entry is finite (the step did not overflow).
    pub(crate) fn is_finite(&self) -> bool {
        self.entries.iter().flatten().all(|e| e.is_finite())
    }
}

impl Index<usize> for Amplification {
    type Output = [f64];
    /// Row `i` (of length [`Amplification::size`]).
    fn index(&self, i: usize) -> &[f64] {
        &self.entries[i][..self.size]
    }
}

impl Amplification {
    /// A matrix from its rows.
    pub fn from_rows(rows: &[&[f64]]) -> Self {
        let size = rows.len();
        assert!((1..=MAX_STATE).contains(&size), "G is 1×1 to 4×4");
        let mut entries = [[0.0; MAX_STATE]; MAX_STATE];
        for (i, row) in rows.iter().enumerate() {
            assert_eq!(row.len(), size, "G must be square");
            entries[i][..size].copy_from_slice(row);
        }
        Amplification { size, entries }
    }

    /// The matrix of `size × size` entries, `entries[i][j]` for `i, j < size`
    /// (the rest zero).
    #[inline]
    pub(crate) fn from_entries(size: usize, entries: [[f64; MAX_STATE]; MAX_STATE]) -> Self {
        Amplification { size, entries }
    }

    /// `m`, the size of the state.
    pub fn size(&self) -> usize {
        self.size
    }

    /// The 2×2 matrix of a method on `(x, v)`; `None` for larger states.
    pub fn mat2(&self) -> Option<Mat2> {
        (self.size == 2).then(|| {
            [
                [self.entries[0][0], self.entries[0][1]],
                [self.entries[1][0], self.entries[1][1]],
            ]
        })
    }

    /// As a dense [`Matrix`].
    pub fn to_matrix(&self) -> Matrix {
        Matrix::from_fn(self.size, self.size, |i, j| self.entries[i][j])
    }

    /// The rows, as nested vectors (JSON).
    pub fn rows(&self) -> Vec<Vec<f64>> {
        (0..self.size).map(|i| self[i].to_vec()).collect()
    }

    /// Largest `|g_ij|`: the scale of `G`'s round-off.
    pub fn max_abs(&self) -> f64 {
        (0..self.size)
            .flat_map(|i| self[i].iter())
            .fold(0.0, |m, g| m.max(g.abs()))
    }

    /// `det G`: the factor by which a step scales volume in the method's state
    /// (phase-space area for `(x, v)`). Closed form for 2×2, Laplace expansion beyond.
    pub fn det(&self) -> f64 {
        fn det_of(m: &[[f64; MAX_STATE]; MAX_STATE], rows: &[usize], cols: &[usize]) -> f64 {
            match rows.len() {
                1 => m[rows[0]][cols[0]],
                2 => {
                    m[rows[0]][cols[0]] * m[rows[1]][cols[1]]
                        - m[rows[0]][cols[1]] * m[rows[1]][cols[0]]
                }
                _ => {
                    let (sub_rows, mut total) = (&rows[1..], 0.0);
                    for (k, &c) in cols.iter().enumerate() {
                        let sub_cols: Vec<usize> =
                            cols.iter().copied().filter(|&x| x != c).collect();
                        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                        total += sign * m[rows[0]][c] * det_of(m, sub_rows, &sub_cols);
                    }
                    total
                }
            }
        }
        let idx: Vec<usize> = (0..self.size).collect();
        det_of(&self.entries, &idx, &idx)
    }

    /// `max_ij |G_ij − H_ij|`.
    pub fn max_difference(&self, other: &Amplification) -> f64 {
        assert_eq!(self.size, other.size);
        (0..self.size)
            .flat_map(|i| (0..self.size).map(move |j| (i, j)))
            .fold(0.0, |m, (i, j)| m.max((self[i][j] - other[i][j]).abs()))
    }
}

/// `G(Ω, δ)` for one degree of freedom: one step with Δt = 1 on
/// `a = −Ω²·x − δ·v` (so `Ω = Δt·√K`, `δ = Δt·D`), on the method's own state.
///
/// Forward Euler's is `[[1, 1], [−Ω², 1 − δ]]`; generalized-α's is 3×3 on
/// `(x, v, a)`:
///
/// ```
/// use steplab::analysis::amplification_matrix;
/// use steplab::method::Method;
///
/// let fe: Method = "forward-euler".parse().unwrap();
/// let g = amplification_matrix(&fe, 0.5, 0.2).unwrap();
/// assert_eq!(g.rows(), vec![vec![1.0, 1.0], vec![-0.25, 0.8]]);
/// let ga: Method = "generalized-alpha:rho=0.8".parse().unwrap();
/// assert_eq!(amplification_matrix(&ga, 0.5, 0.2).unwrap().size(), 3);
/// ```
#[inline]
pub fn amplification_matrix<M: Integrator + ?Sized>(
    method: &M,
    omega: f64,
    delta: f64,
) -> Result<Amplification, StepError> {
    let force = LinearForce::spring(omega * omega, delta);
    let layout = method.layout();
    let mut g = Amplification {
        size: layout.len(),
        entries: [[0.0; MAX_STATE]; MAX_STATE],
    };
    for (j, probe) in layout.iter().enumerate() {
        let mut state = State::new(0.0, 0.0, 0.0);
        *state.slot_mut(probe.slot) = 1.0;
        method.step(&force, &mut state, 1.0)?;
        for (i, row) in layout.iter().enumerate() {
            g.entries[i][j] = *state.slot(row.slot);
        }
    }
    if g.is_finite() {
        Ok(g)
    } else {
        Err(StepError::Overflow)
    }
}

/// `G` for any linear force on any dimension: the `mn × mn` matrix of one
/// step of length `dt` on the method's state (component by component of its
/// layout, each `n` long: positions first, then velocities, then what it
/// carries), where `n` is the dimension of `zero` (the zero vector of the problem).
///
/// The force must be linear (homogeneous) for `G` to mean anything.
///
/// Two independent springs: `G` is the 2×2 one twice over.
///
/// ```
/// use steplab::analysis::{amplification_matrix, amplification_matrix_n};
/// use steplab::method::Method;
/// use steplab::model::{DVector, LinearForce};
///
/// let se: Method = "symplectic-euler".parse().unwrap();
/// let force = LinearForce::spring(0.49, 0.0);
/// let g4 = amplification_matrix_n(&se, &force, &DVector::zeros(2), 1.0).unwrap();
/// let g2 = amplification_matrix(&se, 0.7, 0.0).unwrap();
/// assert_eq!((g4.nrows(), g4[(0, 2)], g4[(1, 3)]), (4, g2[0][1], g2[0][1]));
/// ```
pub fn amplification_matrix_n<M, V, F>(
    method: &M,
    force: &F,
    zero: &V,
    dt: f64,
) -> Result<Matrix, StepError>
where
    M: Integrator + ?Sized,
    V: Vector,
    F: Force<V>,
{
    let n = zero.dim();
    let layout = method.layout();
    let size = layout.len() * n;
    let mut g = Matrix::zeros(size, size);
    for (pj, probe) in layout.iter().enumerate() {
        for c in 0..n {
            let mut state = State::new(zero.clone(), zero.clone(), 0.0);
            state.slot_mut(probe.slot).set_component(c, 1.0);
            method.step(force, &mut state, dt)?;
            for (pi, row) in layout.iter().enumerate() {
                let out = state.slot(row.slot);
                for i in 0..n {
                    g[(pi * n + i, pj * n + c)] = out.component(i);
                }
            }
        }
    }
    Ok(g)
}
