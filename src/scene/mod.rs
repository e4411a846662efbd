//! Scenes: real motion, run by the same method definitions the analysis
//! linearises. Each scene models no more than it needs: its state, its
//! force, its exact solution and invariants where they exist.

mod builtin;
mod chain;
mod fireworks;
mod orbit;
mod oscillator;
mod projectile;
mod study;

use std::time::Instant;

use serde::Serialize;

pub use builtin::{BuiltinScene, EXACT_SCENE_NAMES, SCENE_NAMES};
pub use chain::{Chain, ChainForce, step_limit as chain_step_limit};
pub use fireworks::{Fireworks, FireworksOptions, GRAVITY, Particles, SplitMix64, step_particles};
pub use orbit::{KeplerForce, Orbit};
pub use oscillator::Oscillator;
pub use projectile::{GravityDrag, Projectile};
pub use study::{
    Convergence, ROUND_OFF, WorkPoint, convergence, halving, log_slope, steps_to, work_precision,
};

use crate::method::Integrator;
use crate::model::{Counted, Force, Vector};

/// Energy growth beyond this factor counts as diverged.
pub const DIVERGENCE_FACTOR: f64 = 1e6;

/// A scene: a force, a start, and what is known about the motion.
pub trait Scene: Sync {
    /// Positions and velocities.
    type V: Vector;
    /// The force model.
    type F: Force<Self::V> + Sync;
    /// The force.
    fn force(&self) -> &Self::F;
    /// `(x₀, v₀)`.
    fn initial(&self) -> (Self::V, Self::V);
    /// The exact `(x(t), v(t))`, where known.
    fn exact(&self, _t: f64) -> Option<(Self::V, Self::V)> {
        None
    }
    /// The conserved (or, with damping, decaying) energy, where the scene has one.
    fn energy(&self, _x: &Self::V, _v: &Self::V) -> Option<f64> {
        None
    }
    /// Angular momentum, where the scene has one.
    fn angular_momentum(&self, _x: &Self::V, _v: &Self::V) -> Option<f64> {
        None
    }
}

/// The outcome of running a method on a scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Run {
    /// Method spec name.
    pub method: String,
    /// Step.
    pub dt: f64,
    /// Steps asked for.
    pub steps: usize,
    /// Steps taken (fewer when the run diverged or a step failed).
    pub steps_taken: usize,
    /// Time reached.
    pub t: f64,
    /// Final observed state.
    #[serde(rename = "final")]
    pub final_state: FinalState,
    /// `max |x − x_exact|∞` over the run, where the exact solution is known.
    pub max_position_error: Option<f64>,
    /// `|x − x_exact|∞` at the end.
    pub final_position_error: Option<f64>,
    /// `max |E − E₀|/|E₀|`.
    pub max_energy_error: Option<f64>,
    /// `|E − E₀|/|E₀|` at the end.
    pub final_energy_error: Option<f64>,
    /// `max |L − L₀|/|L₀|`, where the scene has an angular momentum.
    pub max_angular_momentum_error: Option<f64>,
    /// A state stopped being finite, or the energy exceeded 10⁶ × its start.
    pub diverged: bool,
    /// A step failed (singular Newton matrix, no convergence).
    pub step_error: Option<String>,
    /// Force evaluations made.
    pub force_evaluations: u64,
    /// Linear solves made.
    pub linear_solves: u64,
    /// Wall time of the run.
    pub wall_seconds: f64,
}

/// Positions and velocities at the end.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FinalState {
    /// Position components.
    pub x: Vec<f64>,
    /// Velocity components.
    pub v: Vec<f64>,
}

fn components<V: Vector>(v: &V) -> Vec<f64> {
    (0..v.dim()).map(|i| v.component(i)).collect()
}

fn max_abs_difference<V: Vector>(a: &V, b: &V) -> f64 {
    (0..a.dim())
        .map(|i| (a.component(i) - b.component(i)).abs())
        .fold(0.0, f64::max)
}

/// Running maximum that lets NaN win (a NaN error is the worst error).
fn worst(a: Option<f64>, b: f64) -> Option<f64> {
    Some(match a {
        Some(a) if a.is_nan() || b.is_nan() => f64::NAN,
        Some(a) => a.max(b),
        None => b,
    })
}

/// Runs `steps` steps of `dt`, observing after every step.
pub fn run<S: Scene, M: Integrator>(scene: &S, method: &M, dt: f64, steps: usize) -> Run {
    run_with_progress(scene, method, dt, steps, &|_| {})
}

/// Steps between two calls of [`run_with_progress`]'s `progress`.
pub const PROGRESS_STRIDE: usize = 1 << 12;

/// [`run`], calling `progress(steps taken)` every [`PROGRESS_STRIDE`] steps
/// (for a progress bar; not called at all for shorter runs).
pub fn run_with_progress<S: Scene, M: Integrator>(
    scene: &S,
    method: &M,
    dt: f64,
    steps: usize,
    progress: &dyn Fn(usize),
) -> Run {
    let counted = Counted::new(scene.force());
    let start = Instant::now();
    let (x0, v0) = scene.initial();
    let e0 = scene.energy(&x0, &v0);
    let l0 = scene.angular_momentum(&x0, &v0);
    let mut state = method.start(&counted, x0.clone(), v0.clone(), 0.0, dt);
    let (mut max_pos, mut max_energy, mut max_l) = (None, None, None);
    let (mut last_pos, mut last_energy) = (None, None);
    let (mut diverged, mut step_error, mut taken) = (false, None, 0);
    let mut observed = (x0, v0);
    for n in 1..=steps {
        if let Err(e) = method.step(&counted, &mut state, dt) {
            step_error = Some(e.to_string());
            break;
        }
        taken = n;
        if n % PROGRESS_STRIDE == 0 {
            progress(n);
        }
        // Observation is bookkeeping, not the method's work: not counted.
        observed = method.observe(scene.force(), &state, dt);
        let (x, v) = &observed;
        if let Some((xe, _)) = scene.exact(n as f64 * dt) {
            let err = max_abs_difference(x, &xe);
            max_pos = worst(max_pos, err);
            last_pos = Some(err);
        }
        if let (Some(e0), Some(e)) = (e0, scene.energy(x, v)) {
            let err = (e - e0).abs() / e0.abs();
            max_energy = worst(max_energy, err);
            last_energy = Some(err);
            // NaN energy counts as diverged too.
            let bounded = e.abs() <= DIVERGENCE_FACTOR * e0.abs();
            if !bounded {
                diverged = true;
            }
        }
        if let (Some(l0), Some(l)) = (l0, scene.angular_momentum(x, v)) {
            max_l = worst(max_l, (l - l0).abs() / l0.abs());
        }
        if !x.is_finite() || !v.is_finite() {
            diverged = true;
        }
        if diverged {
            break;
        }
    }
    let wall_seconds = start.elapsed().as_secs_f64();
    Run {
        method: method.info().name,
        dt,
        steps,
        steps_taken: taken,
        t: taken as f64 * dt,
        final_state: FinalState {
            x: components(&observed.0),
            v: components(&observed.1),
        },
        max_position_error: max_pos,
        final_position_error: last_pos,
        max_energy_error: max_energy,
        final_energy_error: last_energy,
        max_angular_momentum_error: max_l,
        diverged,
        step_error,
        force_evaluations: counted.evaluations(),
        linear_solves: counted.solves(),
        wall_seconds,
    }
}
