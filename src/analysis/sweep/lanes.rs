//! The sweep's lane kernels: a row of the grid walked in chunks of `L`
//! columns, the method's own step (inlined) run on the basis vectors of all
//! `L` points at once ([`Lanes`], on the lane force [`LaneSprings`]), nothing
//! allocated. Nothing outside this module sees a lane: [`count_row`] and
//! [`fill_row`] take and give whole rows.
//!
//! Counting decides a 2×2 `G` by [`Decision2`] and a 3×3 or 4×4 one by
//! [`polynomial_decision`] on every lane, counts in vector registers; points
//! that need more — Ω = 0 (the deflated rigid root), a polynomial within
//! round-off of a boundary, overflow, a failed step — go through the scalar
//! classification one at a time, as `eig` does, so both agree bit for bit.

use crate::linalg::Matrix;

use super::{ClassCounts, Grid, SweepPoint, class_at, classify_point, point_of};
use crate::analysis::decision::{Decision2, polynomial_decision};
use crate::analysis::linearise::{Amplification, MAX_STATE};
use crate::analysis::spectrum::Class;
use crate::method::{Integrator, Slot, State};
use crate::model::{Force, StepError};
use crate::simd::{self, LaneKernel, Lanes};

/// `L` scalar springs side by side, `a_l = −K_l·x_l − D_l·v_l`: the force
/// of a chunk of `L` points of a sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
struct LaneSprings<const L: usize> {
    /// Stiffness per lane.
    k: [f64; L],
    /// Damping per lane.
    d: [f64; L],
}

impl<const L: usize> Force<Lanes<L>> for LaneSprings<L> {
    // Always inlined: a kernel is compiled for its instruction set only with
    // its force inlined into it.
    #[inline(always)]
    fn accel(&self, x: &Lanes<L>, v: &Lanes<L>, _t: f64) -> Lanes<L> {
        // The same expression as `LinearForce` with a₀ = 0, so lanes match scalars bitwise.
        Lanes(std::array::from_fn(|l| {
            0.0 - self.k[l] * x.0[l] - self.d[l] * v.0[l]
        }))
    }
    #[inline(always)]
    fn solve_linearised(
        &self,
        _x: &Lanes<L>,
        _v: &Lanes<L>,
        _t: f64,
        cx: f64,
        cv: f64,
        r: &Lanes<L>,
    ) -> Result<Lanes<L>, StepError> {
        let m: [f64; L] = std::array::from_fn(|l| 1.0 + cx * self.k[l] + cv * self.d[l]);
        if m.iter().any(|m| *m == 0.0 || !m.is_finite()) {
            return Err(StepError::Singular);
        }
        Ok(Lanes(std::array::from_fn(|l| r.0[l] / m[l])))
    }
    fn jacobians(&self, _x: &Lanes<L>, _v: &Lanes<L>, _t: f64) -> Option<(Matrix, Matrix)> {
        Some((
            Matrix::from_fn(L, L, |i, j| if i == j { -self.k[i] } else { 0.0 }),
            Matrix::from_fn(L, L, |i, j| if i == j { -self.d[i] } else { 0.0 }),
        ))
    }
    #[inline(always)]
    fn diagonal_jacobians(
        &self,
        _x: &Lanes<L>,
        _v: &Lanes<L>,
        _t: f64,
    ) -> Option<(Lanes<L>, Lanes<L>)> {
        Some((
            Lanes(std::array::from_fn(|l| -self.k[l])),
            Lanes(std::array::from_fn(|l| -self.d[l])),
        ))
    }
    #[inline(always)]
    fn is_linear(&self) -> bool {
        true
    }
    #[inline(always)]
    fn is_velocity_free(&self) -> bool {
        self.d.iter().all(|d| *d == 0.0)
    }
}

/// `G(Ω_l, δ)` for `L` points at once, for a state of `S` components in the
/// given slots of the method's [`Integrator::layout`]: the same step code on
/// [`Lanes`]; `g[i][j].0[l]` is entry `(i, j)` of point `l`'s matrix. Lanes
/// never mix, so each lane's matrix is bit for bit [`amplification_matrix`]'s.
/// Written into `g`, not returned: a chunk keeps one `G` in place (a 3×3 `G`
/// of 8 lanes is 576 bytes, and a return would copy it).
#[inline(always)]
fn amplification_lanes_into<M: Integrator + ?Sized, const S: usize, const L: usize>(
    method: &M,
    slots: [Slot; S],
    omega: &[f64; L],
    delta: &[f64; L],
    g: &mut [[Lanes<L>; S]; S],
) -> Result<(), StepError> {
    let force = LaneSprings {
        k: std::array::from_fn(|l| omega[l] * omega[l]),
        d: *delta,
    };
    let zero = Lanes([0.0; L]);
    for j in 0..S {
        let mut state = State::new(zero, zero, 0.0);
        *state.slot_mut(slots[j]) = Lanes([1.0; L]);
        method.step(&force, &mut state, 1.0)?;
        for (i, row) in g.iter_mut().enumerate() {
            row[j] = *state.slot(slots[i]);
        }
    }
    Ok(())
}

/// [`amplification_lanes_into`] for the `(x, v)` layout ([`crate::method::XV`]),
/// reading the fields directly: with no slot lookup the compiler keeps both
/// probe states in registers (the slot form leaves them on the stack and
/// copies `G` twice per chunk). Bit for bit the same matrices.
#[inline(always)]
fn amplification_lanes_xv<M: Integrator + ?Sized, const L: usize>(
    method: &M,
    omega: &[f64; L],
    delta: &[f64; L],
) -> Result<[[Lanes<L>; 2]; 2], StepError> {
    let force = LaneSprings {
        k: std::array::from_fn(|l| omega[l] * omega[l]),
        d: *delta,
    };
    let (zero, one) = (Lanes([0.0; L]), Lanes([1.0; L]));
    let mut from_x = State::new(one, zero, 0.0);
    method.step(&force, &mut from_x, 1.0)?;
    let mut from_v = State::new(zero, one, 0.0);
    method.step(&force, &mut from_v, 1.0)?;
    Ok([[from_x.x, from_v.x], [from_x.v, from_v.v]])
}

/// Lane `l` of [`amplification_lanes_into`]'s matrices as an [`Amplification`].
#[inline]
fn lane_matrix<const S: usize, const L: usize>(g: &[[Lanes<L>; S]; S], l: usize) -> Amplification {
    let mut entries = [[0.0; MAX_STATE]; MAX_STATE];
    for (row, lanes) in entries.iter_mut().zip(g) {
        for (entry, lane) in row.iter_mut().zip(lanes) {
            *entry = lane.0[l];
        }
    }
    Amplification::from_entries(S, entries)
}

/// The Ω of each column, computed once per sweep (no division per point),
/// and the row's length: the list is padded to a multiple of [`simd::LANES`]
/// by repeating the last column (computed, never counted or written).
pub(super) fn column_omegas(grid: &Grid) -> (Vec<f64>, usize) {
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
    /// deflated, [`classify`](crate::analysis::classify)). Returns false to have the chunk
    /// handed to [`ChunkVisitor::point_by_point`] instead.
    fn chunk(&mut self, start: usize, omega: &[f64; L], g: Option<&[[Lanes<L>; S]; S]>) -> bool;

    /// The chunks [`ChunkVisitor::chunk`] declined, one point at a time.
    fn point_by_point(&mut self, start: usize, omega: &[f64; L]);
}

/// How a walk obtains the `L` matrices of a chunk: the method's own step on
/// the basis vectors ([`amplification_lanes_into`]).
trait ProbeLanes<const S: usize, const L: usize> {
    /// `G` at each `(Ω_l, δ)` written to `g`; false where a lane failed to
    /// step. Written in place, not returned: each return copied `G`.
    fn matrices(&self, omega: &[f64; L], delta: f64, g: &mut [[Lanes<L>; S]; S]) -> bool;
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
    fn matrices(&self, omega: &[f64; L], delta: f64, g: &mut [[Lanes<L>; S]; S]) -> bool {
        amplification_lanes_into::<M, S, L>(self.method, self.slots, omega, &[delta; L], g).is_ok()
    }
}

/// Probes the `(x, v)` layout through its fields ([`amplification_lanes_xv`]).
struct XvProbe<'a, M: ?Sized>(&'a M);

impl<M: Integrator + ?Sized, const S: usize, const L: usize> ProbeLanes<S, L> for XvProbe<'_, M> {
    #[inline(always)]
    fn matrices(&self, omega: &[f64; L], delta: f64, g: &mut [[Lanes<L>; S]; S]) -> bool {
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
/// memory changed).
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
    let mut g1 = [[Lanes([0.0; L]); S]; S];
    let mut g2 = g1;
    while c < chunks {
        // Two chunks at a time: their steps are independent chains of
        // operations that the processor overlaps, which is what a step whose
        // time is latency (a division, a chain of stages: Newmark, the α
        // family, implicit midpoint) needs.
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
/// [`classify`](crate::analysis::classify) lane by lane where those do not decide.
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
    /// Failed steps, found point by point only.
    failed: u64,
}

impl<M: Integrator + ?Sized, const S: usize, const L: usize> ChunkVisitor<S, L>
    for LaneCounts<'_, M, S, L>
{
    const PAIRS: bool = true;

    /// Every lane is counted, the padding past the end of the row too
    /// ([`count_row`] takes it off once per row): no mask per chunk.
    #[inline(always)]
    fn chunk(&mut self, _start: usize, _omega: &[f64; L], g: Option<&[[Lanes<L>; S]; S]>) -> bool {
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
        // block through a shared per-lane helper, the 2×2 kernels fall off
        // an inliner cliff.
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
            let (unstable, monotone, failed) = indicators(class_at(method, omega, delta, tol));
            self.unstable[l] += unstable;
            self.monotone[l] += monotone;
            self.failed += failed;
        }
    }
}

/// `(1, 0, 0)` for unstable, `(0, 1, 0)` for monotone, `(0, 0, 0)` for
/// oscillating, `(0, 0, 1)` for a failed step.
#[inline]
fn indicators(class: Result<Class, StepError>) -> (f64, f64, u64) {
    match class {
        Ok(Class::Unstable) => (1.0, 0.0, 0),
        Ok(Class::StableMonotone) => (0.0, 1.0, 0),
        Ok(Class::StableOscillating) => (0.0, 0.0, 0),
        Err(_) => (0.0, 0.0, 1),
    }
}

impl<M: Integrator + ?Sized, const S: usize> CountRow<'_, M, S> {
    #[inline(always)]
    fn count<const L: usize>(&self) -> LaneTotals {
        let mut counts = LaneCounts {
            row: self,
            unstable: [0.0; L],
            monotone: [0.0; L],
            failed: 0,
        };
        let columns = (self.omegas, self.columns);
        for_each_chunk::<M, _, S, L>(self.method, columns, self.delta, &mut counts);
        LaneTotals {
            unstable: counts.unstable.iter().map(|c| *c as u64).sum(),
            monotone: counts.monotone.iter().map(|c| *c as u64).sum(),
            failed: counts.failed,
            padding: (self.columns.div_ceil(L) * L - self.columns) as u64,
        }
    }
}

/// What a row's lanes counted: the padding past its end too (see [`count_row`]).
struct LaneTotals {
    unstable: u64,
    monotone: u64,
    failed: u64,
    /// Lanes past the end of the row, each a copy of its last column.
    padding: u64,
}

/// `$body` with the constant `$S` bound to the size of `G` that steps
/// `$method` (of type `$M`): the type's one size where it has one
/// ([`Integrator::LAYOUT`]), so that no kernel of another size is compiled
/// for it (an `if const` branch not taken is not compiled), or its own
/// layout's size where the type has none. `$points` where the two disagree
/// (a type whose `layout` overrides its `LAYOUT`): the point-by-point path,
/// which reads the layout.
macro_rules! with_state_size {
    ($M:ty, $method:expr, $S:ident => $body:expr, $points:expr) => {{
        let size = $method.layout().len();
        let fixed = const { fixed_size::<$M>() };
        if fixed != 0 && fixed != size {
            $points
        } else if const { fixed_size::<$M>() == 2 } {
            const $S: usize = 2;
            $body
        } else if const { fixed_size::<$M>() == 3 } {
            const $S: usize = 3;
            $body
        } else if const { fixed_size::<$M>() == MAX_STATE } {
            const $S: usize = MAX_STATE;
            $body
        } else {
            match size {
                2 => {
                    const $S: usize = 2;
                    $body
                }
                3 => {
                    const $S: usize = 3;
                    $body
                }
                _ => {
                    const $S: usize = MAX_STATE;
                    $body
                }
            }
        }
    }};
}

/// `M::LAYOUT`'s length; 0 where the layout varies from value to value.
const fn fixed_size<M: Integrator + ?Sized>() -> usize {
    match M::LAYOUT {
        Some(layout) => layout.len(),
        None => 0,
    }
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
pub(super) fn count_row<M: Integrator + ?Sized>(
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
    let totals = with_state_size!(M, method, S => lanes::<M, S>(method, row, delta, tol), {
        let mut counts = ClassCounts::default();
        for &omega in &omegas[..columns] {
            counts.add(class_at(method, omega, delta, tol));
        }
        return counts;
    });
    let (last_unstable, last_monotone, last_failed) = if totals.padding > 0 {
        indicators(class_at(method, omegas[columns - 1], delta, tol))
    } else {
        (0.0, 0.0, 0)
    };
    let unstable = totals.unstable - totals.padding * last_unstable as u64;
    let monotone = totals.monotone - totals.padding * last_monotone as u64;
    let failed = totals.failed - totals.padding * last_failed;
    ClassCounts {
        unstable,
        stable_oscillating: columns as u64 - unstable - monotone - failed,
        stable_monotone: monotone,
        failed,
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
    fn chunk(&mut self, start: usize, omega: &[f64; L], g: Option<&[[Lanes<L>; S]; S]>) -> bool {
        let Some(g) = g else { return false };
        let (delta, tol) = (self.delta, self.tol);
        let end = (start + L).min(self.row.len());
        for (l, p) in self.row[start..end].iter_mut().enumerate() {
            let g = lane_matrix(g, l);
            *p = if g.is_finite() {
                point_of(&g, omega[l], delta, tol)
            } else {
                // Overflowed: the scalar path gives the step's error.
                classify_point(self.method, omega[l], delta, tol)
            };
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
        let (method, delta, tol) = (self.method, self.delta, self.tol);
        with_state_size!(M, method, S => self.fill::<S, L>(), {
            for (p, &omega) in self.row.iter_mut().zip(self.omegas) {
                *p = classify_point(method, omega, delta, tol);
            }
        })
    }
}

/// Every point of one row (fixed δ) into `row`: the method stepped on every
/// lane at once, then each lane's matrix classified as [`classify_point`]
/// does. Baseline instructions only: a point's ρ, det and its CSV or JSON
/// text cost far more than its step, and three builds of this kernel per
/// method would cost compile time for nothing. The results are the same bits
/// on every instruction set.
pub(super) fn fill_row<M: Integrator + ?Sized>(
    method: &M,
    omegas: &[f64],
    delta: f64,
    tol: f64,
    row: &mut [SweepPoint],
) {
    PointsRow {
        method,
        omegas,
        delta,
        tol,
        row,
    }
    .run::<4>();
}
