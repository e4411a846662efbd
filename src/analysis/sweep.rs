//! Classifying an N×N grid of the (Ω, δ) plane, in parallel.
//!
//! A row is walked in chunks of `L` columns (8 on AVX-512, 4 otherwise; see
//! [`crate::simd`]): the method's own step, inlined, runs on the basis vectors
//! of all `L` points at once, and nothing is allocated. Counting decides a 2×2
//! `G` by [`Decision2`] and a 3×3 one by [`Decision3`] on every lane, counts in
//! vector registers; points that need more — Ω = 0 (the deflated rigid root),
//! a 3×3 polynomial within round-off of a boundary, 4×4 states, overflow —
//! go through [`classify_matrix`] one at a time, as `eig` does.

use rayon::prelude::*;
use serde::Serialize;

use super::decision::{Decision2, polynomial_decision};
use super::linearise::{
    Amplification, MAX_STATE, amplification_lanes_into, amplification_lanes_xv,
    amplification_matrix, lane_matrix,
};
use super::spectrum::{Class, class_of_matrix, classify_matrix};
use crate::method::{Integrator, Method, MethodVisitor, Slot};
use crate::model::VecN;
use crate::simd::{self, LaneKernel};

/// A closed interval `[lo, hi]` of Ω or δ.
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
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SweepPoint {
    /// Ω.
    pub omega: f64,
    /// δ.
    pub delta: f64,
    /// Unstable, stable-oscillating or stable-monotone.
    pub class: Class,
    /// ρ(G), NaN when the step failed.
    pub spectral_radius: f64,
    /// det G (on the method's whole state), NaN when the step failed.
    pub det: f64,
}

/// Points per class.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct ClassCounts {
    /// Unstable points.
    pub unstable: u64,
    /// Stable points where the numerical motion oscillates.
    pub stable_oscillating: u64,
    /// Stable points with monotone decay.
    pub stable_monotone: u64,
}

impl ClassCounts {
    fn merge(self, other: Self) -> Self {
        ClassCounts {
            unstable: self.unstable + other.unstable,
            stable_oscillating: self.stable_oscillating + other.stable_oscillating,
            stable_monotone: self.stable_monotone + other.stable_monotone,
        }
    }
}

/// Classifies one point ([`classify_matrix`], as `eig` does); a failed step
/// is unstable with NaN ρ and det.
#[inline]
pub fn classify_point<M: Integrator + ?Sized>(
    method: &M,
    omega: f64,
    delta: f64,
    tol: f64,
) -> SweepPoint {
    match amplification_matrix(method, omega, delta) {
        Ok(g) => point_of(&g, omega, delta, tol),
        Err(_) => SweepPoint {
            omega,
            delta,
            class: Class::Unstable,
            spectral_radius: f64::NAN,
            det: f64::NAN,
        },
    }
}

/// The class alone at one point ([`class_of_matrix`]: no ρ); a failed step is unstable.
#[inline]
fn class_at<M: Integrator + ?Sized>(method: &M, omega: f64, delta: f64, tol: f64) -> Class {
    match amplification_matrix(method, omega, delta) {
        Ok(g) => class_of_matrix(&g, omega, tol),
        Err(_) => Class::Unstable,
    }
}

/// Classifies one amplification matrix ([`classify_matrix`]).
#[inline]
fn point_of(g: &Amplification, omega: f64, delta: f64, tol: f64) -> SweepPoint {
    let (class, spectral_radius) = classify_matrix(g, omega, tol);
    SweepPoint {
        omega,
        delta,
        class,
        spectral_radius,
        det: g.det(),
    }
}

/// The Ω of each column, computed once per sweep (no division per point),
/// and the row's length: the list is padded to a multiple of [`simd::LANES`]
/// by repeating the last column (computed, never counted or written).
fn column_omegas(grid: &Grid) -> (Vec<f64>, usize) {
    let n = grid.resolution;
    let padded = n.div_ceil(simd::LANES) * simd::LANES;
    let omegas = (0..padded)
        .map(|i| grid.omega.point(i.min(n.saturating_sub(1)), n))
        .collect();
    (omegas, n)
}

/// What a row kernel does with one chunk of `L` columns (see [`for_each_chunk`]).
/// A trait, not a closure: a closure is not inlined into the caller's
/// instruction set ([`simd`]), the trait's `#[inline(always)]` method is.
trait ChunkVisitor<const S: usize, const L: usize> {
    /// Walk two chunks per iteration (see [`walk_chunks`]): worth its
    /// compile time only where the step is the cost, not the output.
    const PAIRS: bool;

    /// `start`: the chunk's first column; `omega`: its `L` values of Ω (the
    /// last column repeated past the end of the row); `g`: the `L` matrices,
    /// `None` where some lane failed to step or Ω = 0 (the rigid-body root is
    /// deflated, [`classify_matrix`]). Returns false to have the chunk
    /// handed to [`ChunkVisitor::point_by_point`] instead.
    fn chunk(&mut self, start: usize, omega: &[f64; L], g: Option<&[[VecN<L>; S]; S]>) -> bool;

    /// The chunks [`ChunkVisitor::chunk`] declined, one point at a time.
    fn point_by_point(&mut self, start: usize, omega: &[f64; L]);
}

/// How a walk obtains the `L` matrices of a chunk: the method's own step on
/// the basis vectors ([`amplification_lanes_into`]).
trait ProbeLanes<const S: usize, const L: usize> {
    /// `G` at each `(Ω_l, δ)` written to `g`; false where a lane failed to
    /// step. Written in place, not returned: each return copied `G`.
    fn matrices(&self, omega: &[f64; L], delta: f64, g: &mut [[VecN<L>; S]; S]) -> bool;
}

/// Probes any layout through its slots.
struct SlotProbe<'a, M: ?Sized, const S: usize> {
    method: &'a M,
    slots: [Slot; S],
}

impl<M: Integrator + ?Sized, const S: usize, const L: usize> ProbeLanes<S, L>
    for SlotProbe<'_, M, S>
{
    #[inline(always)]
    fn matrices(&self, omega: &[f64; L], delta: f64, g: &mut [[VecN<L>; S]; S]) -> bool {
        amplification_lanes_into::<M, S, L>(self.method, self.slots, omega, &[delta; L], g).is_ok()
    }
}

/// Probes the `(x, v)` layout through its fields ([`amplification_lanes_xv`]).
struct XvProbe<'a, M: ?Sized>(&'a M);

impl<M: Integrator + ?Sized, const S: usize, const L: usize> ProbeLanes<S, L> for XvProbe<'_, M> {
    #[inline(always)]
    fn matrices(&self, omega: &[f64; L], delta: f64, g: &mut [[VecN<L>; S]; S]) -> bool {
        // Used with S = 2 only; the indices just satisfy the type.
        let Ok(xv) = amplification_lanes_xv::<M, L>(self.0, omega, &[delta; L]) else {
            return false;
        };
        for (i, row) in g.iter_mut().enumerate() {
            for (j, entry) in row.iter_mut().enumerate() {
                *entry = xv[i % 2][j % 2];
            }
        }
        true
    }
}

/// Walks one row (fixed δ) in chunks of `L` columns, stepping the method on
/// all `L` lanes at once ([`amplification_lanes_into`]).
#[inline(always)]
fn for_each_chunk<M, V, const S: usize, const L: usize>(
    method: &M,
    (omegas, columns): (&[f64], usize),
    delta: f64,
    visitor: &mut V,
) where
    M: Integrator + ?Sized,
    V: ChunkVisitor<S, L>,
{
    let layout = method.layout();
    let slots: [Slot; S] = std::array::from_fn(|i| layout[i].slot);
    let omegas = &omegas[..columns.div_ceil(L) * L];
    if S == 2 && slots[..] == [Slot::X, Slot::V] {
        walk_chunks(&XvProbe(method), omegas, delta, visitor);
    } else {
        walk_chunks(&SlotProbe { method, slots }, omegas, delta, visitor);
    }
}

/// The walk of [`for_each_chunk`]. The chunks the visitor declines go point
/// by point *outside* the inner loop, so that the inner loop makes no call
/// (across a call, however rarely taken, the compiler must assume that
/// memory changed; measured 1.0–1.1× in an A/B).
#[inline(always)]
fn walk_chunks<P, V, const S: usize, const L: usize>(
    probe: &P,
    omegas: &[f64],
    delta: f64,
    visitor: &mut V,
) where
    P: ProbeLanes<S, L>,
    V: ChunkVisitor<S, L>,
{
    // `omegas` is a whole number of chunks (see `column_omegas`).
    let chunk_of =
        |c: usize| -> &[f64; L] { omegas[c * L..(c + 1) * L].try_into().expect("chunks of L") };
    let chunks = omegas.len() / L;
    let mut c = 0;
    // The chunks' matrices, written in place by the probe.
    let mut g1 = [[VecN([0.0; L]); S]; S];
    let mut g2 = g1;
    while c < chunks {
        // Two chunks at a time: their steps are independent chains of
        // operations that the processor overlaps (a step whose time is
        // latency — a division, a chain of stages — gains: Newmark, the α
        // family, implicit midpoint 10–20 % in an A/B; the rest unchanged).
        while V::PAIRS && c + 1 < chunks {
            simd::keep_lanes_in_registers();
            let (o1, o2) = (chunk_of(c), chunk_of(c + 1));
            if o1.contains(&0.0) || o2.contains(&0.0) {
                break;
            }
            let ok1 = probe.matrices(o1, delta, &mut g1);
            let ok2 = probe.matrices(o2, delta, &mut g2);
            if !visitor.chunk(c * L, o1, ok1.then_some(&g1)) {
                break;
            }
            c += 1;
            if !visitor.chunk(c * L, o2, ok2.then_some(&g2)) {
                break;
            }
            c += 1;
        }
        // One at a time: the row's last chunk, Ω = 0, a declined chunk.
        while c < chunks {
            simd::keep_lanes_in_registers();
            let omega = chunk_of(c);
            let ok = !omega.contains(&0.0) && probe.matrices(omega, delta, &mut g1);
            if !visitor.chunk(c * L, omega, ok.then_some(&g1)) {
                break;
            }
            c += 1;
        }
        if c < chunks {
            visitor.point_by_point(c * L, chunk_of(c));
            c += 1;
        }
    }
}

/// Class counts of one row: [`Decision2`] / [`Decision3`] on every lane at
/// once (no square root, no division, counts in registers), and
/// [`classify_matrix`] lane by lane where those do not decide.
#[derive(Clone, Copy)]
struct CountRow<'a, M: ?Sized, const S: usize> {
    method: &'a M,
    /// Ω per column, padded ([`column_omegas`]).
    omegas: &'a [f64],
    columns: usize,
    delta: f64,
    tol: f64,
}

/// A row's counts so far, one counter per lane (in `f64`: exact to 2⁵³,
/// and added with the same vector instructions as the decision).
struct LaneCounts<'a, M: ?Sized, const S: usize, const L: usize> {
    row: &'a CountRow<'a, M, S>,
    unstable: [f64; L],
    monotone: [f64; L],
}

impl<M: Integrator + ?Sized, const S: usize, const L: usize> ChunkVisitor<S, L>
    for LaneCounts<'_, M, S, L>
{
    const PAIRS: bool = true;

    /// Every lane is counted, the padding past the end of the row too
    /// ([`count_row`] takes it off once per row): no mask per chunk.
    #[inline(always)]
    fn chunk(&mut self, _start: usize, _omega: &[f64; L], g: Option<&[[VecN<L>; S]; S]>) -> bool {
        let tol = self.row.tol;
        if let (2, Some(g)) = (S, g) {
            // 1.0 or 0.0 per lane: vector selects and adds, nothing leaves
            // the vector registers.
            let mut lane_unstable = [0.0; L];
            let mut lane_monotone = [0.0; L];
            let mut finite = true;
            for l in 0..L {
                let m = [[g[0][0].0[l], g[0][1].0[l]], [g[1][0].0[l], g[1][1].0[l]]];
                let d = Decision2::new(&m, tol);
                lane_unstable[l] = if d.stable { 0.0 } else { 1.0 };
                lane_monotone[l] = if d.stable & d.real_non_negative {
                    1.0
                } else {
                    0.0
                };
                finite &= d.finite;
            }
            if finite {
                for l in 0..L {
                    self.unstable[l] += lane_unstable[l];
                    self.monotone[l] += lane_monotone[l];
                }
                return true;
            }
        }
        // The same shape as the 2×2 block above, on purpose: folded into one
        // block through a shared per-lane helper, symplectic Euler's
        // one-thread rate fell from 320 to 140 M points/s (an inliner cliff).
        if let (3 | 4, Some(g)) = (S, g) {
            let mut lane_unstable = [0.0; L];
            let mut lane_monotone = [0.0; L];
            let mut decided = true;
            for l in 0..L {
                let m: [[f64; S]; S] =
                    std::array::from_fn(|i| std::array::from_fn(|j| g[i][j].0[l]));
                let (stable, real_non_negative, sure) =
                    polynomial_decision(S, |i, j| m[i][j], tol).expect("S is 3 or 4");
                lane_unstable[l] = if stable { 0.0 } else { 1.0 };
                lane_monotone[l] = if stable & real_non_negative { 1.0 } else { 0.0 };
                decided &= sure;
            }
            if decided {
                for l in 0..L {
                    self.unstable[l] += lane_unstable[l];
                    self.monotone[l] += lane_monotone[l];
                }
                return true;
            }
        }
        false
    }

    /// Each lane's `G` recomputed from its Ω (the same bits as the lanes'),
    /// classified as `eig` does: overflowed squares, an undecided 3×3
    /// polynomial, a failed step, Ω = 0. Out of line and cold.
    #[cold]
    #[inline(never)]
    fn point_by_point(&mut self, _start: usize, omega: &[f64; L]) {
        let CountRow {
            method, delta, tol, ..
        } = *self.row;
        for (l, &omega) in omega.iter().enumerate() {
            let (unstable, monotone) = indicators(class_at(method, omega, delta, tol));
            self.unstable[l] += unstable;
            self.monotone[l] += monotone;
        }
    }
}

/// `(1, 0)` for unstable, `(0, 1)` for monotone, `(0, 0)` for oscillating.
#[inline]
fn indicators(class: Class) -> (f64, f64) {
    match class {
        Class::Unstable => (1.0, 0.0),
        Class::StableMonotone => (0.0, 1.0),
        Class::StableOscillating => (0.0, 0.0),
    }
}

impl<M: Integrator + ?Sized, const S: usize> CountRow<'_, M, S> {
    #[inline(always)]
    fn count<const L: usize>(&self) -> LaneTotals {
        let mut counts = LaneCounts {
            row: self,
            unstable: [0.0; L],
            monotone: [0.0; L],
        };
        let columns = (self.omegas, self.columns);
        for_each_chunk::<M, _, S, L>(self.method, columns, self.delta, &mut counts);
        LaneTotals {
            unstable: counts.unstable.iter().map(|c| *c as u64).sum(),
            monotone: counts.monotone.iter().map(|c| *c as u64).sum(),
            padding: (self.columns.div_ceil(L) * L - self.columns) as u64,
        }
    }
}

/// What a row's lanes counted: the padding past its end too (see [`count_row`]).
struct LaneTotals {
    unstable: u64,
    monotone: u64,
    /// Lanes past the end of the row, each a copy of its last column.
    padding: u64,
}

/// One kernel per size of state, each dispatched on its own, so that a
/// kernel holds the code of one size only (the 4×4 decision is large).
impl<M: Integrator + ?Sized, const S: usize> LaneKernel for CountRow<'_, M, S> {
    type Output = LaneTotals;
    #[inline(always)]
    fn run<const L: usize>(self) -> LaneTotals {
        self.count::<L>()
    }
}

/// [`CountRow`]'s counts of one row, through the kernel for the method's
/// size of state. The padding lanes repeat the row's last column, so they
/// were counted in its class: that class is taken off here, outside the
/// kernels, which then hold no fallback classification but the cold one.
fn count_row<M: Integrator + ?Sized>(
    method: &M,
    (omegas, columns): (&[f64], usize),
    delta: f64,
    tol: f64,
) -> ClassCounts {
    fn lanes<M: Integrator + ?Sized, const S: usize>(
        method: &M,
        (omegas, columns): (&[f64], usize),
        delta: f64,
        tol: f64,
    ) -> LaneTotals {
        simd::dispatch(CountRow::<M, S> {
            method,
            omegas,
            columns,
            delta,
            tol,
        })
    }
    let row = (omegas, columns);
    let totals = match method.layout().len() {
        2 => lanes::<M, 2>(method, row, delta, tol),
        3 => lanes::<M, 3>(method, row, delta, tol),
        _ => lanes::<M, MAX_STATE>(method, row, delta, tol),
    };
    let (last_unstable, last_monotone) = if totals.padding > 0 {
        indicators(class_at(method, omegas[columns - 1], delta, tol))
    } else {
        (0.0, 0.0)
    };
    let unstable = totals.unstable - totals.padding * last_unstable as u64;
    let monotone = totals.monotone - totals.padding * last_monotone as u64;
    ClassCounts {
        unstable,
        stable_oscillating: columns as u64 - unstable - monotone,
        stable_monotone: monotone,
    }
}

/// Every point of one row: the method stepped on every lane at once, then
/// each lane's matrix classified as [`classify_point`] does.
struct PointsRow<'a, M: ?Sized> {
    method: &'a M,
    /// Ω per column, padded ([`column_omegas`]); the row is as long as the grid.
    omegas: &'a [f64],
    delta: f64,
    tol: f64,
    row: &'a mut [SweepPoint],
}

impl<M: Integrator + ?Sized, const S: usize, const L: usize> ChunkVisitor<S, L>
    for PointsRow<'_, M>
{
    const PAIRS: bool = false;

    #[inline(always)]
    fn chunk(&mut self, start: usize, omega: &[f64; L], g: Option<&[[VecN<L>; S]; S]>) -> bool {
        let Some(g) = g else { return false };
        let (delta, tol) = (self.delta, self.tol);
        let end = (start + L).min(self.row.len());
        for (l, p) in self.row[start..end].iter_mut().enumerate() {
            *p = point_of(&lane_matrix(g, l), omega[l], delta, tol);
        }
        true
    }

    fn point_by_point(&mut self, start: usize, omega: &[f64; L]) {
        let (method, delta, tol) = (self.method, self.delta, self.tol);
        let end = (start + L).min(self.row.len());
        for (l, p) in self.row[start..end].iter_mut().enumerate() {
            *p = classify_point(method, omega[l], delta, tol);
        }
    }
}

impl<M: Integrator + ?Sized> PointsRow<'_, M> {
    #[inline(always)]
    fn fill<const S: usize, const L: usize>(mut self) {
        let columns = (self.omegas, self.row.len());
        for_each_chunk::<M, _, S, L>(self.method, columns, self.delta, &mut self);
    }
}

impl<M: Integrator + ?Sized> LaneKernel for PointsRow<'_, M> {
    type Output = ();
    #[inline(always)]
    fn run<const L: usize>(self) {
        match self.method.layout().len() {
            2 => self.fill::<2, L>(),
            3 => self.fill::<3, L>(),
            _ => self.fill::<MAX_STATE, L>(),
        }
    }
}

const BLANK: SweepPoint = SweepPoint {
    omega: 0.0,
    delta: 0.0,
    class: Class::Unstable,
    spectral_radius: 0.0,
    det: 0.0,
};

/// Every point of the grid, δ-major (row `j` holds δ_j and all Ω_i).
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
    points
        .par_chunks_mut(n.max(1))
        .enumerate()
        .for_each(|(r, row)| {
            // Baseline instructions only: a point's ρ, det and its CSV or JSON
            // text cost far more than its step, and three builds of this
            // kernel per method would cost compile time for nothing. The
            // results are the same bits on every instruction set.
            PointsRow {
                method,
                omegas: &omegas,
                delta: grid.delta.point(first + r, n),
                tol,
                row,
            }
            .run::<4>();
            row_done();
        });
}

/// Rows per block of [`sweep_blocks`]: enough to keep both cores busy, small
/// enough that a 4000 × 4000 sweep holds 64 rows (10 MB), not 640 MB.
pub const BLOCK_ROWS: usize = 64;

/// Every point of the grid, δ-major, handed to `sink` a block of
/// [`BLOCK_ROWS`] rows at a time, in order (the rows of a block computed in
/// parallel): for streaming output, memory one block regardless of N.
/// Stops at the first error `sink` returns.
pub fn sweep_blocks<M: Integrator + ?Sized, E>(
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

/// How many points of the grid fall in each class; nothing is stored per point.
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
    (0..n)
        .into_par_iter()
        .map(|j| {
            let counts = count_row(method, (&omegas, columns), grid.delta.point(j, n), tol);
            row_done();
            counts
        })
        .reduce(ClassCounts::default, ClassCounts::merge)
}

/// [`sweep`] and [`sweep_counts`] for a built-in method, dispatched once so the
/// inner loop runs the family's step inlined (about 1.6× faster than through
/// the enum).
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

    /// Every point in blocks of rows, as [`sweep_blocks`].
    pub fn blocks<E>(
        &self,
        method: &Method,
        sink: &mut dyn FnMut(&[SweepPoint]) -> Result<(), E>,
    ) -> Result<(), E> {
        struct Blocks<'a, 'b, E> {
            sweep: &'a BuiltinSweep<'a>,
            sink: &'b mut dyn FnMut(&[SweepPoint]) -> Result<(), E>,
        }
        impl<E> MethodVisitor for Blocks<'_, '_, E> {
            type Output = Result<(), E>;
            fn visit<M: Integrator>(self, m: &M) -> Result<(), E> {
                let s = self.sweep;
                sweep_blocks(m, s.grid, s.tol, s.row_done, self.sink)
            }
        }
        method.visit(Blocks { sweep: self, sink })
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
