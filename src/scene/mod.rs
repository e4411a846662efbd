//! Scenes: real motion, run by the same method definitions the analysis
//! linearises. Each scene models no more than it needs: its state, its
//! force, its exact solution and invariants where they exist.

mod adaptive;
mod builtin;
mod chain;
pub mod elliptic;
mod fireworks;
mod orbit;
mod oscillator;
mod peer;
mod pendulum;
mod plane;
mod projectile;
mod study;
mod trajectory;

use std::time::Instant;

use serde::Serialize;

pub use adaptive::{
    AdaptiveError, AdaptiveOptions, MAX_STEPS, MIN_RTOL, PiController, StepControl, StepRecord,
    error_norm, estimate_norm, run_adaptive, time_adaptive,
};
pub use builtin::{BuiltinScene, EXACT_SCENE_NAMES, SCENE_NAMES};
pub use chain::{Chain, ChainForce, step_limit as chain_step_limit};
pub use fireworks::{Fireworks, FireworksOptions, GRAVITY, Particles, SplitMix64, step_particles};
pub use orbit::{KeplerForce, Orbit};
pub use oscillator::Oscillator;
pub use peer::{PEER_COLUMNS, PeerPoint, PeerSet, cost_at_error, parse_peers};
pub use pendulum::{Pendulum, PendulumForce, Regime};
pub use plane::Vec2;
pub use projectile::{GravityDrag, Projectile};
pub use study::{
    Convergence, CostKind, ErrorKind, MAX_STUDY_STEPS, MIN_FITTED, ROUND_OFF, WorkPoint,
    check_study_steps, convergence, default_tolerances, halving, log_slope, round_off_floor,
    steps_to, work_precision, work_precision_adaptive,
};
pub use trajectory::{
    MAX_EVERY, Sample, SampledError, Sampling, run_adaptive_sampled, run_sampled,
};

use crate::method::Integrator;
use crate::model::{Counted, Force, Vector};
use trajectory::{Measured, Sampler};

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
    /// The period of the motion, where it is periodic.
    fn period(&self) -> Option<f64> {
        None
    }
}

/// The outcome of running a method on a scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Run {
    /// Method spec name.
    pub method: String,
    /// The fixed step; `None` for an adaptive run (see `step_control`).
    pub dt: Option<f64>,
    /// Steps asked for (fixed); accepted steps (adaptive).
    pub steps: usize,
    /// Steps taken (fewer than asked when the run diverged or a step failed).
    pub steps_taken: usize,
    /// Steps accepted: `steps_taken` for fixed steps.
    pub accepted_steps: usize,
    /// Steps an adaptive controller rejected (and retried smaller); 0 for fixed steps.
    pub rejected_steps: usize,
    /// Time reached.
    pub t: f64,
    /// Final observed state.
    #[serde(rename = "final")]
    pub final_state: FinalState,
    /// `max |x − x_exact|∞` over the run (after every accepted step), where the exact solution is known.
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
    /// Force evaluations made (an adaptive run's rejected steps and its
    /// starting-step estimate included).
    pub force_evaluations: u64,
    /// Linear solves made.
    pub linear_solves: u64,
    /// Wall time of the run.
    pub wall_seconds: f64,
    /// How an adaptive run chose its steps; `None` for fixed steps.
    pub step_control: Option<StepControl>,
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
        // NaN wins: a state that is no longer a number has no error bound.
        .fold(0.0, |m, d| {
            if m.is_nan() || d.is_nan() {
                f64::NAN
            } else {
                m.max(d)
            }
        })
}

/// Running maximum that lets NaN win (a NaN error is the worst error).
fn worst(a: Option<f64>, b: f64) -> Option<f64> {
    Some(match a {
        Some(a) if a.is_nan() || b.is_nan() => f64::NAN,
        Some(a) => a.max(b),
        None => b,
    })
}

/// What a run watches after each (accepted) step: the error against the
/// exact solution, the energy and angular momentum, divergence, and the
/// samples of a time series ([`trajectory`]). Bookkeeping, not the method's
/// work: its force evaluations are not counted, and the timed runs of a
/// work–precision study leave it out.
struct Watch<'a, 's, S: Scene> {
    scene: &'a S,
    e0: Option<f64>,
    l0: Option<f64>,
    max_pos: Option<f64>,
    last_pos: Option<f64>,
    max_energy: Option<f64>,
    last_energy: Option<f64>,
    max_l: Option<f64>,
    diverged: bool,
    /// Accepted steps observed.
    steps: usize,
    /// The time and measurement of the last observation (the start before any).
    last_t: f64,
    last: Measured,
    sampler: Option<Sampler<'s>>,
}

impl<'a, 's, S: Scene> Watch<'a, 's, S> {
    /// Watches a run from `(x₀, v₀)` at `t = 0`; the sampler, if any, gets the start at once.
    fn new(scene: &'a S, x0: &S::V, v0: &S::V, sampler: Option<Sampler<'s>>) -> Self {
        let mut watch = Watch {
            scene,
            e0: scene.energy(x0, v0),
            l0: scene.angular_momentum(x0, v0),
            max_pos: None,
            last_pos: None,
            max_energy: None,
            last_energy: None,
            max_l: None,
            diverged: false,
            steps: 0,
            last_t: 0.0,
            last: Measured {
                energy: None,
                energy_error: None,
                position_error: None,
            },
            sampler,
        };
        if watch.sampler.is_some() {
            watch.last = watch.measure(0.0, x0, v0);
            if let Some(s) = &mut watch.sampler {
                s.emit(0, 0.0, (x0, v0), &watch.last);
            }
        }
        watch
    }

    /// The energy and the errors of `(x, v)` at `t`.
    fn measure(&self, t: f64, x: &S::V, v: &S::V) -> Measured {
        let energy = self.scene.energy(x, v);
        Measured {
            energy,
            energy_error: self.e0.zip(energy).map(|(e0, e)| (e - e0).abs() / e0.abs()),
            position_error: self
                .scene
                .exact(t)
                .map(|(xe, _)| max_abs_difference(x, &xe)),
        }
    }

    /// Records `(x, v)` at `t` after one more accepted step; false once the
    /// run has diverged or the sampler's sink said stop.
    fn observe(&mut self, t: f64, x: &S::V, v: &S::V) -> bool {
        let m = self.measure(t, x, v);
        if let Some(err) = m.position_error {
            self.max_pos = worst(self.max_pos, err);
            self.last_pos = Some(err);
        }
        if let (Some(e0), Some(e), Some(err)) = (self.e0, m.energy, m.energy_error) {
            self.max_energy = worst(self.max_energy, err);
            self.last_energy = Some(err);
            // NaN energy counts as diverged too.
            let bounded = e.abs() <= DIVERGENCE_FACTOR * e0.abs();
            if !bounded {
                self.diverged = true;
            }
        }
        if let (Some(l0), Some(l)) = (self.l0, self.scene.angular_momentum(x, v)) {
            self.max_l = worst(self.max_l, (l - l0).abs() / l0.abs());
        }
        if !x.is_finite() || !v.is_finite() {
            self.diverged = true;
        }
        self.steps += 1;
        self.last_t = t;
        let mut go = !self.diverged;
        if let Some(s) = &mut self.sampler
            && s.due(self.steps)
        {
            go &= s.emit(self.steps, t, (x, v), &m);
        }
        self.last = m;
        go
    }

    /// The run's outcome, from what was watched and what the caller counted;
    /// the sampler gets the last observation if it has not had it.
    fn finish(mut self, method: String, observed: (S::V, S::V), counts: RunCounts) -> Run {
        if let Some(s) = &mut self.sampler
            && s.pending(self.steps)
        {
            s.emit(
                self.steps,
                self.last_t,
                (&observed.0, &observed.1),
                &self.last,
            );
        }
        Run {
            method,
            dt: counts.dt,
            steps: counts.steps,
            steps_taken: counts.accepted,
            accepted_steps: counts.accepted,
            rejected_steps: counts.rejected,
            t: counts.t,
            final_state: FinalState {
                x: components(&observed.0),
                v: components(&observed.1),
            },
            max_position_error: self.max_pos,
            final_position_error: self.last_pos,
            max_energy_error: self.max_energy,
            final_energy_error: self.last_energy,
            max_angular_momentum_error: self.max_l,
            diverged: self.diverged,
            step_error: counts.step_error,
            force_evaluations: counts.force_evaluations,
            linear_solves: counts.linear_solves,
            wall_seconds: counts.wall_seconds,
            step_control: counts.step_control,
        }
    }
}

/// What the driver of a run (fixed or adaptive) counted.
struct RunCounts {
    dt: Option<f64>,
    steps: usize,
    accepted: usize,
    rejected: usize,
    t: f64,
    step_error: Option<String>,
    force_evaluations: u64,
    linear_solves: u64,
    wall_seconds: f64,
    step_control: Option<StepControl>,
}

/// The scene's force as [`shared_force`](crate::model::shared_force): every
/// run steps through one.
pub(crate) fn counted_force<S: Scene>(scene: &S) -> Counted<'_, dyn Force<S::V> + '_> {
    crate::model::shared_force(scene.force())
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
    run_fixed(scene, method, dt, steps, progress, None)
}

/// The fixed-step loop of [`run_with_progress`] and [`run_sampled`].
fn run_fixed<S: Scene, M: Integrator>(
    scene: &S,
    method: &M,
    dt: f64,
    steps: usize,
    progress: &dyn Fn(usize),
    sampler: Option<Sampler<'_>>,
) -> Run {
    let counted = counted_force(scene);
    // Observation is bookkeeping, not the method's work: counted apart.
    let observer = counted_force(scene);
    let start = Instant::now();
    let (x0, v0) = scene.initial();
    let mut watch = Watch::new(scene, &x0, &v0, sampler);
    let mut state = method.start(&counted, x0.clone(), v0.clone(), 0.0, dt);
    let (mut step_error, mut taken) = (None, 0);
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
        observed = method.observe(&observer, &state, dt);
        if !watch.observe(n as f64 * dt, &observed.0, &observed.1) {
            break;
        }
    }
    let wall_seconds = start.elapsed().as_secs_f64();
    let counts = RunCounts {
        dt: Some(dt),
        steps,
        accepted: taken,
        rejected: 0,
        t: taken as f64 * dt,
        step_error,
        force_evaluations: counted.evaluations(),
        linear_solves: counted.solves(),
        wall_seconds,
        step_control: None,
    };
    watch.finish(method.info().name, observed, counts)
}

/// The wall time of `steps` steps of `dt` alone: no observation, no exact
/// solution, no energy (what a work–precision study times).
pub fn time_fixed<S: Scene, M: Integrator>(scene: &S, method: &M, dt: f64, steps: usize) -> f64 {
    let force = counted_force(scene);
    let start = Instant::now();
    let (x0, v0) = scene.initial();
    let mut state = method.start(&force, x0, v0, 0.0, dt);
    for _ in 0..steps {
        if method.step(&force, &mut state, dt).is_err() {
            break;
        }
    }
    std::hint::black_box(&state);
    start.elapsed().as_secs_f64()
}
