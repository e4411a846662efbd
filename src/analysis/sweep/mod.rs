//! Classifying an N×N grid of the (Ω, δ) plane, in parallel.
//!
//! Each row is classified by the lane kernels of [`lanes`]: the method's own
//! step, inlined, runs on several points at once, and every point gets the
//! class the scalar path ([`classify`], as `eig`) gives it, bit for
//! bit.

use rayon::prelude::*;
use serde::Serialize;

mod lanes;

use super::linearise::{Amplification, amplification_matrix};
use super::spectrum::{
    Class, classify, deciding_spectral_radius, outcome_status, serialize_outcome,
};
use crate::method::{Integrator, Method, MethodVisitor};
use crate::model::StepError;
use lanes::{column_omegas, count_row};

/// A closed interval `[lo, hi]` of Ω or δ.
///
/// ```
/// use steplab::analysis::Interval;
///
/// let i = Interval { lo: 0.0, hi: 4.0 };
/// assert_eq!((i.point(0, 5), i.point(1, 5), i.point(4, 5)), (0.0, 1.0, 4.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Interval {
    /// Point `i` of `n` evenly spaced points from `lo` to `hi` (`lo` when `n = 1`).
    #[inline]
    pub fn point(&self, i: usize, n: usize) -> f64 {
        if n <= 1 {
            self.lo
        } else {
            self.lo + (self.hi - self.lo) * (i as f64 / (n - 1) as f64)
        }
    }
}

/// An N×N grid: N values of Ω times N values of δ.
///
/// ```
/// use steplab::analysis::{Grid, Interval, sweep_counts};
/// use steplab::method::Method;
///
/// // Backward Euler is stable on the whole plane.
/// let grid = Grid {
///     omega: Interval { lo: 0.5, hi: 10.0 },
///     delta: Interval { lo: 0.0, hi: 10.0 },
///     resolution: 16,
/// };
/// let be: Method = "backward-euler".parse().unwrap();
/// assert_eq!(sweep_counts(&be, &grid, 1e-12).unstable, 0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Range of `Ω = Δt·√K`.
    pub omega: Interval,
    /// Range of `δ = Δt·D`.
    pub delta: Interval,
    /// Points per axis.
    pub resolution: usize,
}

/// One classified point.
///
/// ```
/// use steplab::analysis::{Class, Grid, Interval, sweep};
/// use steplab::method::Method;
///
/// // Forward Euler at Ω = 1, δ = 0: ρ = √2, det = 2.
/// let grid = Grid {
///     omega: Interval { lo: 1.0, hi: 1.0 },
///     delta: Interval { lo: 0.0, hi: 0.0 },
///     resolution: 1,
/// };
/// let fe: Method = "forward-euler".parse().unwrap();
/// let p = sweep(&fe, &grid, 1e-12)[0];
/// assert_eq!((p.class, p.det), (Ok(Class::Unstable), 2.0));
/// assert!((p.spectral_radius - 2f64.sqrt()).abs() < 1e-15);
/// ```
///
/// As JSON, `status` is `"ok"` or why the step failed ([`StepError::kind`])
/// and `class` is `null` where it failed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SweepPoint {
    /// Ω.
    pub omega: f64,
    /// δ.
    pub delta: f64,
    /// Unstable, stable-oscillating or stable-monotone; the step's error
    /// where it failed (a singular stage system, overflow): such a point
    /// has no class.
    #[serde(flatten, serialize_with = "serialize_outcome")]
    pub class: Result<Class, StepError>,
    /// ρ(G), NaN when the step failed.
    pub spectral_radius: f64,
    /// det G (on the method's whole state), NaN when the step failed.
    pub det: f64,
}

impl SweepPoint {
    /// `"ok"`, or why the step failed ([`StepError::kind`]).
    pub fn status(&self) -> &'static str {
        outcome_status(&self.class)
    }
}

/// Points per class.
///
/// Symplectic Euler without damping is stable exactly for Ω < 2:
///
/// ```
/// use steplab::analysis::{Grid, Interval, sweep_counts};
/// use steplab::method::Method;
///
/// let grid = Grid {
///     omega: Interval { lo: 0.25, hi: 3.75 },
///     delta: Interval { lo: 0.0, hi: 0.0 },
///     resolution: 8,
/// };
/// let se: Method = "symplectic-euler".parse().unwrap();
/// let c = sweep_counts(&se, &grid, 1e-12);
/// assert_eq!((c.unstable, c.stable_oscillating, c.stable_monotone), (4 * 8, 4 * 8, 0));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct ClassCounts {
    /// Unstable points.
    pub unstable: u64,
    /// Stable points where the numerical motion oscillates.
    pub stable_oscillating: u64,
    /// Stable points with monotone decay.
    pub stable_monotone: u64,
    /// Points where the step failed (a singular stage system, overflow):
    /// no class.
    pub failed: u64,
}

impl ClassCounts {
    /// Counts one point's class, a failed step as failed.
    pub(super) fn add(&mut self, class: Result<Class, StepError>) {
        match class {
            Ok(Class::Unstable) => self.unstable += 1,
            Ok(Class::StableOscillating) => self.stable_oscillating += 1,
            Ok(Class::StableMonotone) => self.stable_monotone += 1,
            Err(_) => self.failed += 1,
        }
    }

    fn merge(self, other: Self) -> Self {
        ClassCounts {
            unstable: self.unstable + other.unstable,
            stable_oscillating: self.stable_oscillating + other.stable_oscillating,
            stable_monotone: self.stable_monotone + other.stable_monotone,
            failed: self.failed + other.failed,
        }
    }
}

/// Classifies one point ([`classify`], as `eig` does); a failed step
/// gives its error and NaN ρ and det.
#[inline]
pub fn classify_point<M: Integrator + ?Sized>(
    method: &M,
    omega: f64,
    delta: f64,
    tol: f64,
) -> SweepPoint {
    match amplification_matrix(method, omega, delta) {
        Ok(g) => point_of(&g, omega, delta, tol),
        Err(e) => SweepPoint {
            omega,
            delta,
            class: Err(e),
            spectral_radius: f64::NAN,
            det: f64::NAN,
        },
    }
}

/// The class alone at one point ([`classify`]: no ρ), or the step's error.
#[inline]
fn class_at<M: Integrator + ?Sized>(
    method: &M,
    omega: f64,
    delta: f64,
    tol: f64,
) -> Result<Class, StepError> {
    amplification_matrix(method, omega, delta).map(|g| classify(&g, omega, tol))
}

/// Classifies one amplification matrix ([`classify`]) and gives its ρ.
#[inline]
fn point_of(g: &Amplification, omega: f64, delta: f64, tol: f64) -> SweepPoint {
    SweepPoint {
        omega,
        delta,
        class: Ok(classify(g, omega, tol)),
        spectral_radius: deciding_spectral_radius(g, omega),
        det: g.det(),
    }
}

const BLANK: SweepPoint = SweepPoint {
    omega: 0.0,
    delta: 0.0,
    class: Ok(Class::Unstable),
    spectral_radius: 0.0,
    det: 0.0,
};

/// Every point of the grid, δ-major (row `j` holds δ_j and all Ω_i), for
/// any [`Integrator`]; a built-in [`Method`] sweeps faster through
/// [`BuiltinSweep`].
///
/// ```
/// use steplab::analysis::{Class, Grid, Interval, sweep};
/// use steplab::method::Method;
///
/// // The leapfrog's Ω limit is 2: the row δ = 0 turns unstable past it.
/// let grid = Grid {
///     omega: Interval { lo: 0.5, hi: 3.5 },
///     delta: Interval { lo: 0.0, hi: 1.0 },
///     resolution: 4,
/// };
/// let lf: Method = "leapfrog".parse().unwrap();
/// let points = sweep(&lf, &grid, 1e-12);
/// let row0: Vec<Class> = points[..4].iter().map(|p| p.class.unwrap()).collect();
/// assert_eq!(row0[..2], [Class::StableOscillating; 2]);
/// assert_eq!(row0[2..], [Class::Unstable; 2]);
/// ```
pub fn sweep<M: Integrator + ?Sized>(method: &M, grid: &Grid, tol: f64) -> Vec<SweepPoint> {
    sweep_with_progress(method, grid, tol, &|| {})
}

/// [`sweep`], calling `row_done` after each row (from any thread).
pub fn sweep_with_progress<M: Integrator + ?Sized>(
    method: &M,
    grid: &Grid,
    tol: f64,
    row_done: &(dyn Fn() + Sync),
) -> Vec<SweepPoint> {
    let n = grid.resolution;
    let mut points = vec![BLANK; n * n];
    fill_rows(method, grid, tol, 0, &mut points, row_done);
    points
}

/// Fills `points` (whole rows) with rows `first`, `first + 1`, … in parallel.
fn fill_rows<M: Integrator + ?Sized>(
    method: &M,
    grid: &Grid,
    tol: f64,
    first: usize,
    points: &mut [SweepPoint],
    row_done: &(dyn Fn() + Sync),
) {
    let n = grid.resolution;
    let (omegas, _) = column_omegas(grid);
    for_each_row(points, n, &|r, row| {
        lanes::fill_row(method, &omegas, grid.delta.point(first + r, n), tol, row);
        row_done();
    });
}

/// Runs `fill(r, row)` on each row of `n` points, in parallel. Not generic:
/// rayon's machinery is compiled once here, not once per method family (the
/// row's kernel inside `fill` is what each family needs its own copy of).
fn for_each_row(
    points: &mut [SweepPoint],
    n: usize,
    fill: &(dyn Fn(usize, &mut [SweepPoint]) + Sync),
) {
    points
        .par_chunks_mut(n.max(1))
        .enumerate()
        .for_each(|(r, row)| fill(r, row));
}

/// The sum of `count(j)` over the rows `j < n`, in parallel; not generic, as
/// [`for_each_row`].
fn sum_rows(n: usize, count: &(dyn Fn(usize) -> ClassCounts + Sync)) -> ClassCounts {
    (0..n)
        .into_par_iter()
        .map(count)
        .reduce(ClassCounts::default, ClassCounts::merge)
}

/// Rows per block of [`sweep_blocks`]: enough to keep both cores busy, small
/// enough that a 4000 × 4000 sweep holds 64 rows (10 MB), not 640 MB.
pub(crate) const BLOCK_ROWS: usize = 64;

/// Every point of the grid, δ-major, handed to `sink` a block of
/// [`BLOCK_ROWS`] rows at a time, in order (the rows of a block computed in
/// parallel): for streaming output, memory one block regardless of N.
/// Stops at the first error `sink` returns.
pub(crate) fn sweep_blocks<M: Integrator + ?Sized, E>(
    method: &M,
    grid: &Grid,
    tol: f64,
    row_done: &(dyn Fn() + Sync),
    sink: &mut dyn FnMut(&[SweepPoint]) -> Result<(), E>,
) -> Result<(), E> {
    let n = grid.resolution;
    let mut block = vec![BLANK; n * BLOCK_ROWS.min(n.max(1))];
    for first in (0..n).step_by(BLOCK_ROWS) {
        let rows = BLOCK_ROWS.min(n - first);
        let points = &mut block[..rows * n];
        fill_rows(method, grid, tol, first, points, row_done);
        sink(points)?;
    }
    Ok(())
}

/// How many points of the grid fall in each class; nothing is stored per
/// point. See [`ClassCounts`] for an example.
pub fn sweep_counts<M: Integrator + ?Sized>(method: &M, grid: &Grid, tol: f64) -> ClassCounts {
    sweep_counts_with_progress(method, grid, tol, &|| {})
}

/// [`sweep_counts`], calling `row_done` after each row (from any thread).
pub fn sweep_counts_with_progress<M: Integrator + ?Sized>(
    method: &M,
    grid: &Grid,
    tol: f64,
    row_done: &(dyn Fn() + Sync),
) -> ClassCounts {
    let n = grid.resolution;
    let (omegas, columns) = column_omegas(grid);
    sum_rows(n, &|j| {
        let counts = count_row(method, (&omegas, columns), grid.delta.point(j, n), tol);
        row_done();
        counts
    })
}

/// [`sweep`] and [`sweep_counts`] for a built-in method, dispatched once so the
/// inner loop runs the family's step inlined (not behind the enum's match at
/// every step). The same points and counts as [`sweep`] and [`sweep_counts`].
///
/// ```
/// use steplab::analysis::{BuiltinSweep, Grid, Interval, sweep_counts};
/// use steplab::method::Method;
///
/// let grid = Grid {
///     omega: Interval { lo: 0.0, hi: 4.0 },
///     delta: Interval { lo: 0.0, hi: 4.0 },
///     resolution: 33,
/// };
/// let rk4: Method = "rk4".parse().unwrap();
/// let fast = BuiltinSweep { grid: &grid, tol: 1e-12, row_done: &|| {} };
/// assert_eq!(fast.counts(&rk4), sweep_counts(&rk4, &grid, 1e-12));
/// assert_eq!(fast.points(&rk4).len(), 33 * 33);
/// ```
pub struct BuiltinSweep<'a> {
    /// The grid.
    pub grid: &'a Grid,
    /// Round-off tolerance.
    pub tol: f64,
    /// Called after each row (for a progress bar).
    pub row_done: &'a (dyn Fn() + Sync),
}

impl BuiltinSweep<'_> {
    /// Every point, as [`sweep`].
    pub fn points(&self, method: &Method) -> Vec<SweepPoint> {
        struct Points<'a>(&'a BuiltinSweep<'a>);
        impl MethodVisitor for Points<'_> {
            type Output = Vec<SweepPoint>;
            fn visit<M: Integrator>(self, m: &M) -> Vec<SweepPoint> {
                sweep_with_progress(m, self.0.grid, self.0.tol, self.0.row_done)
            }
        }
        method.visit(Points(self))
    }

    /// Every point in blocks of rows, as `sweep_blocks`; stops at the first
    /// error `sink` returns, and returns it.
    pub fn blocks<E>(
        &self,
        method: &Method,
        sink: &mut dyn FnMut(&[SweepPoint]) -> Result<(), E>,
    ) -> Result<(), E> {
        // The sweep itself is not generic in `E`: a caller's error type would
        // otherwise compile every family's row kernels again in its crate.
        let mut failure = None;
        self.each_block(method, &mut |block| match sink(block) {
            Ok(()) => Ok(()),
            Err(e) => {
                failure = Some(e);
                Err(())
            }
        });
        failure.map_or(Ok(()), Err)
    }

    /// [`blocks`](Self::blocks) with the error kept by the caller.
    fn each_block(&self, method: &Method, sink: &mut dyn FnMut(&[SweepPoint]) -> Result<(), ()>) {
        struct Blocks<'a, 'b> {
            sweep: &'a BuiltinSweep<'a>,
            sink: &'b mut dyn FnMut(&[SweepPoint]) -> Result<(), ()>,
        }
        impl MethodVisitor for Blocks<'_, '_> {
            type Output = ();
            fn visit<M: Integrator>(self, m: &M) {
                let s = self.sweep;
                // The error is the caller's, kept in `blocks`.
                let _ = sweep_blocks(m, s.grid, s.tol, s.row_done, self.sink);
            }
        }
        method.visit(Blocks { sweep: self, sink });
    }

    /// Points per class, as [`sweep_counts`].
    pub fn counts(&self, method: &Method) -> ClassCounts {
        struct Counts<'a>(&'a BuiltinSweep<'a>);
        impl MethodVisitor for Counts<'_> {
            type Output = ClassCounts;
            fn visit<M: Integrator>(self, m: &M) -> ClassCounts {
                sweep_counts_with_progress(m, self.0.grid, self.0.tol, self.0.row_done)
            }
        }
        method.visit(Counts(self))
    }
}
