//! Classifying an N×N grid of the (Ω, δ) plane, in parallel.
//!
//! The inner loop allocates nothing: each point steps two basis vectors on a
//! scalar spring (the method's own step, inlined) and takes the closed-form
//! 2×2 eigenvalues.

use rayon::prelude::*;
use serde::Serialize;

use super::eigen::{det2, eigenvalues_2x2, spectral_radius};
use super::linearise::amplification_matrix;
use super::spectrum::{Class, classify};
use crate::method::Integrator;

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
        if n <= 1 { self.lo } else { self.lo + (self.hi - self.lo) * (i as f64 / (n - 1) as f64) }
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
    /// det G, NaN when the step failed.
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
    fn add(mut self, class: Class) -> Self {
        match class {
            Class::Unstable => self.unstable += 1,
            Class::StableOscillating => self.stable_oscillating += 1,
            Class::StableMonotone => self.stable_monotone += 1,
        }
        self
    }

    fn merge(self, other: Self) -> Self {
        ClassCounts {
            unstable: self.unstable + other.unstable,
            stable_oscillating: self.stable_oscillating + other.stable_oscillating,
            stable_monotone: self.stable_monotone + other.stable_monotone,
        }
    }
}

/// Classifies one point; a failed step is unstable with NaN ρ and det.
#[inline]
pub fn classify_point<M: Integrator + ?Sized>(
    method: &M,
    omega: f64,
    delta: f64,
    tol: f64,
) -> SweepPoint {
    match amplification_matrix(method, omega, delta) {
        Ok(g) => {
            let eig = eigenvalues_2x2(&g);
            SweepPoint {
                omega,
                delta,
                class: classify(&eig, tol),
                spectral_radius: spectral_radius(&eig),
                det: det2(&g),
            }
        }
        Err(_) => SweepPoint {
            omega,
            delta,
            class: Class::Unstable,
            spectral_radius: f64::NAN,
            det: f64::NAN,
        },
    }
}

/// Every point of the grid, δ-major (row `j` holds δ_j and all Ω_i).
pub fn sweep<M: Integrator + ?Sized>(method: &M, grid: &Grid, tol: f64) -> Vec<SweepPoint> {
    let n = grid.resolution;
    let blank = SweepPoint {
        omega: 0.0,
        delta: 0.0,
        class: Class::Unstable,
        spectral_radius: 0.0,
        det: 0.0,
    };
    let mut points = vec![blank; n * n];
    points.par_chunks_mut(n.max(1)).enumerate().for_each(|(j, row)| {
        let delta = grid.delta.point(j, n);
        for (i, p) in row.iter_mut().enumerate() {
            *p = classify_point(method, grid.omega.point(i, n), delta, tol);
        }
    });
    points
}

/// How many points of the grid fall in each class (nothing stored per point).
pub fn sweep_counts<M: Integrator + ?Sized>(method: &M, grid: &Grid, tol: f64) -> ClassCounts {
    let n = grid.resolution;
    (0..n)
        .into_par_iter()
        .map(|j| {
            let delta = grid.delta.point(j, n);
            (0..n).fold(ClassCounts::default(), |c, i| {
                c.add(classify_point(method, grid.omega.point(i, n), delta, tol).class)
            })
        })
        .reduce(ClassCounts::default, ClassCounts::merge)
}
