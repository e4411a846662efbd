//! Adaptive steps for methods that estimate their own error (embedded
//! Runge–Kutta pairs: `dopri5`, `dop853`, `bs3`, any `rk:FILE.toml` with `b_embedded`,
//! RKN pairs `rkn:FILE.toml` with `b_bar_embedded` and `b_embedded`).
//!
//! Each attempted step runs the method's own step code
//! ([`Integrator::step_with_error`]), which also returns the embedded error
//! estimate `e = q₊ − q̂₊`. The step is judged by the mixed tolerance in the
//! root-mean-square norm over the components of `x` and `v`,
//!
//! `err = √( (1/n)·Σ_i (e_i / (atol + rtol·max(|q_i|, |q₊_i|)))² )`,
//!
//! (Hairer, Nørsett and Wanner I, §II.4; scipy's `solve_ivp` uses the same
//! norm): accepted when `err ≤ 1`, retried smaller otherwise. The next step
//! comes from Gustafsson's PI controller ([`PiController`]).

use crate::math;
use std::fmt;
use std::time::Instant;

use serde::Serialize;

use super::trajectory::Sampler;
use super::{Run, RunCounts, Scene, Watch};
use crate::method::{ErrorEstimate, Integrator, State};
use crate::model::{Force, Vector};

/// The default largest number of attempted steps (accepted and rejected) of an adaptive run.
pub const MAX_STEPS: usize = 1_000_000;

/// The smallest relative tolerance accepted: 100ε. Below it the error
/// estimate is made of round-off and no step size can meet it.
pub const MIN_RTOL: f64 = 100.0 * f64::EPSILON;

/// What an adaptive run is asked to do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveOptions {
    /// Relative tolerance, at least [`MIN_RTOL`].
    pub rtol: f64,
    /// Absolute tolerance, ≥ 0.
    pub atol: f64,
    /// The run ends exactly here.
    pub t_end: f64,
    /// The first step; `None` estimates it (Hairer's starting-step algorithm, one force evaluation).
    pub first_dt: Option<f64>,
    /// The largest step allowed; `None` for no limit but the span.
    pub max_dt: Option<f64>,
    /// The smallest step allowed: a step the controller wants smaller is an
    /// error ([`AdaptiveError::StepTooSmall`]); `None` for the round-off of `t`.
    pub min_dt: Option<f64>,
    /// The most attempted steps before the run gives up with [`AdaptiveError::TooManySteps`].
    pub max_steps: usize,
}

impl AdaptiveOptions {
    /// `rtol`, `atol` to `t_end`, every other option at its default.
    pub fn new(rtol: f64, atol: f64, t_end: f64) -> Self {
        AdaptiveOptions {
            rtol,
            atol,
            t_end,
            first_dt: None,
            max_dt: None,
            min_dt: None,
            max_steps: MAX_STEPS,
        }
    }

    /// The options, or what is wrong with them.
    pub fn validated(self) -> Result<Self, AdaptiveError> {
        let bad = |m: String| Err(AdaptiveError::Invalid(m));
        if !(self.rtol.is_finite() && self.rtol >= MIN_RTOL) {
            return bad(format!(
                "rtol = {} cannot be met: give a finite relative tolerance of at least 100ε = {MIN_RTOL:.1e} (below that the error estimate is round-off)",
                self.rtol
            ));
        }
        if !(self.atol.is_finite() && self.atol >= 0.0) {
            return bad(format!(
                "atol = {} is not a tolerance: give a finite absolute tolerance ≥ 0",
                self.atol
            ));
        }
        if !(self.t_end.is_finite() && self.t_end > 0.0) {
            return bad(format!(
                "the span {} is not a time: give a finite end time > 0",
                self.t_end
            ));
        }
        for (name, value) in [
            ("first step", self.first_dt),
            ("max step", self.max_dt),
            ("min step", self.min_dt),
        ] {
            if let Some(h) = value
                && !(h.is_finite() && h > 0.0)
            {
                return bad(format!("the {name} {h} must be finite and > 0"));
            }
        }
        if let (Some(lo), Some(hi)) = (self.min_dt, self.max_dt)
            && lo > hi
        {
            return bad(format!(
                "the min step {lo} is above the max step {hi}: give min ≤ max"
            ));
        }
        if self.max_steps == 0 {
            return bad("max steps must be at least 1".into());
        }
        Ok(self)
    }
}

/// Why an adaptive run could not be done.
#[derive(Clone, Debug, PartialEq)]
pub enum AdaptiveError {
    /// The method has no embedded error estimate.
    NoEstimate(String),
    /// A tolerance, span or step limit that cannot be used.
    Invalid(String),
    /// More than `max_steps` attempted steps before `t_end`.
    TooManySteps {
        /// The limit.
        max_steps: usize,
        /// Where the run had got to.
        t: f64,
        /// Where it was to end.
        t_end: f64,
    },
    /// The step fell below the smallest allowed: `min_dt`, or the round-off of the time (`16ε·|t|`).
    StepTooSmall {
        /// Where.
        t: f64,
        /// The step.
        dt: f64,
        /// The smallest allowed.
        min_dt: f64,
    },
}

impl fmt::Display for AdaptiveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AdaptiveError::NoEstimate(method) => write!(
                f,
                "{method} has no embedded error estimate to adapt its step: choose dopri5, dop853, bs3, a tableau file with b_embedded (e.g. rk:examples/methods/rk4-embedded.toml) or an RKN pair (rkn:examples/methods/dprkn8.toml), or drop --adaptive"
            ),
            AdaptiveError::Invalid(m) => f.write_str(m),
            AdaptiveError::TooManySteps {
                max_steps,
                t,
                t_end,
            } => write!(
                f,
                "the adaptive run attempted {max_steps} steps and reached only t = {t:.6e} of {t_end:.6e}: raise --max-steps, loosen --rtol/--atol, or shorten --t-end"
            ),
            AdaptiveError::StepTooSmall { t, dt, min_dt } => write!(
                f,
                "the adaptive step fell to {dt:.3e} at t = {t:.6e}, below the smallest allowed ({min_dt:.3e}): the tolerance cannot be met there with larger steps; loosen --rtol/--atol or lower --min-dt"
            ),
        }
    }
}

impl std::error::Error for AdaptiveError {}

/// One attempted step of an adaptive run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepRecord {
    /// Where the step started.
    pub t: f64,
    /// Its length.
    pub dt: f64,
    /// Its scaled error `err` (accepted when ≤ 1; infinite when the step itself failed).
    pub error: f64,
    /// Whether it was accepted.
    pub accepted: bool,
}

/// How an adaptive run chose its steps (in [`Run::step_control`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StepControl {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// The norm the error is judged in.
    pub norm: &'static str,
    /// The controller.
    pub controller: String,
    /// The first step tried.
    pub first_dt: f64,
    /// The smallest accepted step.
    pub min_dt: f64,
    /// The median accepted step.
    pub median_dt: f64,
    /// The largest accepted step (the last one, cut to end at `t_end`, included).
    pub max_dt: f64,
}

/// What [`StepControl::norm`] says.
pub const NORM: &str =
    "rms over the components of x and v of |e_i| / (atol + rtol·max(|q_i|, |q₊_i|))";

/// Gustafsson's PI step-size controller, with the gains Hairer and Wanner
/// recommend (II, §IV.2): after an accepted step of scaled error `err`,
///
/// `Δt₊ = Δt · clamp(0.9 · err^(−0.7/k) · err_prev^(0.4/k), 0.2, 5)`,
///
/// with `k` one more than the order of the estimate and `err_prev` the
/// previous accepted step's error (at least 1e-4; 1 before the first). The
/// `err_prev` term damps the oscillation of accepted and rejected steps that a
/// pure `err^(−1/k)` controller falls into where stability, not accuracy,
/// limits the step. After a rejection the step shrinks by
/// `clamp(0.9·err^(−1/k), 0.2, 1)` and the next accepted step may not grow.
///
/// DOP853's stretched estimate runs with the pure controller
/// `0.9·err^(−1/k)` instead ([`PiController::integral`]), the default of
/// Hairer's `dop853.f` (β = 0) and scipy's: in a steady state the PI gains
/// aim each step at an error of `0.9^(k/0.3)`, 0.06 for `k = 8`, the pure
/// controller at `0.9^k`, 0.43.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PiController {
    k: f64,
    /// The gains `α` and `β` of `err^(−α/k)·err_prev^(β/k)`.
    gains: (f64, f64),
    /// `ln err_prev`, kept from the previous accepted step, so that a step
    /// costs one `ln` and one `exp`, not two `powf`.
    ln_err_prev: f64,
    rejected_last: bool,
}

impl PiController {
    /// The safety factor.
    pub const SAFETY: f64 = 0.9;
    /// The most a step may shrink at once.
    pub const MIN_FACTOR: f64 = 0.2;
    /// The most a step may grow at once.
    pub const MAX_FACTOR: f64 = 5.0;

    /// The PI controller for an estimate of order `q`: `k = q + 1`.
    pub fn new(estimate_order: u32) -> Self {
        Self::with_gains(estimate_order, (0.7, 0.4))
    }

    /// The pure controller `0.9·err^(−1/k)` (no `err_prev` term) for an
    /// estimate of order `q`, `k = q + 1`, with the same clamps.
    pub fn integral(estimate_order: u32) -> Self {
        Self::with_gains(estimate_order, (1.0, 0.0))
    }

    /// The controller that suits `estimate`: [`PiController::integral`] for a
    /// stretched estimate, [`PiController::new`] otherwise.
    pub fn for_estimate<V>(estimate: &ErrorEstimate<V>, estimate_order: u32) -> Self {
        match estimate {
            ErrorEstimate::Embedded(..) => Self::new(estimate_order),
            ErrorEstimate::Stretched { .. } => Self::integral(estimate_order),
        }
    }

    fn with_gains(estimate_order: u32, gains: (f64, f64)) -> Self {
        PiController {
            k: f64::from(estimate_order + 1),
            gains,
            ln_err_prev: 0.0,
            rejected_last: false,
        }
    }

    /// Judges a step of `dt` with scaled error `err`: whether it is accepted,
    /// and the step to try next.
    #[inline]
    pub fn judge(&mut self, dt: f64, err: f64) -> (bool, f64) {
        if err <= 1.0 {
            let ln_err = math::ln(err);
            let (alpha, beta) = self.gains;
            let pi = Self::SAFETY * math::exp((beta * self.ln_err_prev - alpha * ln_err) / self.k);
            let mut factor = pi.clamp(Self::MIN_FACTOR, Self::MAX_FACTOR);
            if self.rejected_last {
                factor = factor.min(1.0);
            }
            self.ln_err_prev = ln_err.max(-4.0 * std::f64::consts::LN_10);
            self.rejected_last = false;
            (true, dt * factor)
        } else {
            // NaN and ∞ (an overflowing or failed step) shrink the most.
            let factor = if err.is_finite() {
                (Self::SAFETY * math::powf(err, -1.0 / self.k)).clamp(Self::MIN_FACTOR, 1.0)
            } else {
                Self::MIN_FACTOR
            };
            self.rejected_last = true;
            (false, dt * factor)
        }
    }

    /// What [`StepControl::controller`] says.
    pub fn describe(&self) -> String {
        match self.gains {
            (1.0, 0.0) => format!(
                "I (Hairer's dop853): dt·clamp(0.9·err^(-1/{k}), 0.2, 5), k = {k}",
                k = self.k
            ),
            (alpha, beta) => format!(
                "PI (Gustafsson): dt·clamp(0.9·err^(-{alpha}/{k})·err_prev^({beta}/{k}), 0.2, 5), k = {k}",
                k = self.k
            ),
        }
    }
}

/// `err` of a step from `(x, v)` to `(x₊, v₊)` with error estimate `(ex, ev)` (see the module docs).
pub fn error_norm<V: Vector>(
    (ex, ev): (&V, &V),
    (x, v): (&V, &V),
    (x1, v1): (&V, &V),
    rtol: f64,
    atol: f64,
) -> f64 {
    let mut sum = 0.0;
    for (e, y, y1) in [(ex, x, x1), (ev, v, v1)] {
        for i in 0..e.dim() {
            let scale = atol + rtol * y.component(i).abs().max(y1.component(i).abs());
            let r = e.component(i) / scale;
            sum += r * r;
        }
    }
    (sum / (2 * ex.dim()) as f64).sqrt()
}

/// `err` of a step from `before` to `after` with the method's own error
/// estimate: [`error_norm`] of an embedded difference, and for DOP853's
/// stretched estimate `err₅² / √(err₅² + 0.01·err₃²)` of the two differences'
/// norms (Hairer's `dop853.f`; scipy's `DOP853` computes the same).
pub fn estimate_norm<V: Vector>(
    estimate: &ErrorEstimate<V>,
    before: (&V, &V),
    after: (&V, &V),
    rtol: f64,
    atol: f64,
) -> f64 {
    let norm = |(ex, ev): &(V, V)| error_norm((ex, ev), before, after, rtol, atol);
    match estimate {
        ErrorEstimate::Embedded(ex, ev) => error_norm((ex, ev), before, after, rtol, atol),
        ErrorEstimate::Stretched { high, low } => {
            let (high, low) = (norm(high), norm(low));
            let denominator = high * high + 0.01 * low * low;
            // Both zero: an exact step.
            if denominator == 0.0 {
                0.0
            } else {
                high * high / denominator.sqrt()
            }
        }
    }
}

/// `√((1/n)·Σ (p_i / (atol + rtol·|y_i|))²)` over the components of two pairs.
fn scaled_rms<V: Vector>(p: (&V, &V), y: (&V, &V), rtol: f64, atol: f64) -> f64 {
    let zero = (&p.0.zeros_like(), &p.1.zeros_like());
    error_norm(p, y, (zero.0, zero.1), rtol, atol)
}

/// Hairer's starting step (HNW I, §II.4): from `h₀ = 0.01·‖q₀‖/‖f₀‖`, one
/// explicit Euler step gives an estimate of the second derivative, and
/// `h = min(100·h₀, (0.01/max(‖f₀‖, ‖f′‖))^(1/k))`. Costs one evaluation
/// (`f₀` is left in the state's cache for the first step).
fn starting_step<V: Vector, F: Force<V>>(
    force: &F,
    state: &mut State<V>,
    k: f64,
    o: &AdaptiveOptions,
    most: f64,
) -> f64 {
    let a0 = state.accel_now(force);
    let (x0, v0) = (&state.x, &state.v);
    let d0 = scaled_rms((x0, v0), (x0, v0), o.rtol, o.atol);
    let d1 = scaled_rms((v0, &a0), (x0, v0), o.rtol, o.atol);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
    .min(most);
    let x1 = x0.plus(&[(h0, v0)]);
    let v1 = v0.plus(&[(h0, &a0)]);
    let a1 = force.accel(&x1, &v1, state.t + h0);
    let dv = v1.plus(&[(-1.0, v0)]);
    let da = a1.plus(&[(-1.0, &a0)]);
    let d2 = scaled_rms((&dv, &da), (x0, v0), o.rtol, o.atol) / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        math::powf(0.01 / d1.max(d2), 1.0 / k)
    };
    state.accel = Some(a0);
    (100.0 * h0).min(h1).min(most)
}

/// What [`drive`] did.
struct Outcome<V> {
    state: State<V>,
    accepted: usize,
    rejected: usize,
    first_dt: f64,
    controller: PiController,
}

/// The adaptive loop: `attempt` sees every attempted step, `accept` the state
/// after every accepted one (and stops the run by returning false).
fn drive<V: Vector, F: Force<V>, M: Integrator>(
    force: &F,
    method: &M,
    (x0, v0): (V, V),
    o: &AdaptiveOptions,
    attempt: &mut impl FnMut(StepRecord),
    accept: &mut impl FnMut(&State<V>) -> bool,
) -> Result<Outcome<V>, AdaptiveError> {
    let lower = method
        .embedded_order()
        .ok_or_else(|| AdaptiveError::NoEstimate(method.info().name))?;
    let lower = method.info().order.map_or(lower, |p| p.min(lower));
    // Chosen by the first estimate ([`PiController::for_estimate`]).
    let mut controller = None;
    let k = f64::from(lower + 1);
    let most = o.max_dt.unwrap_or(f64::INFINITY).min(o.t_end);
    let mut state = method.start(force, x0, v0, 0.0, o.first_dt.unwrap_or(most));
    let mut dt = match o.first_dt {
        Some(h) => h.min(most),
        // The estimate, but no smaller than the smallest step allowed.
        None => starting_step(force, &mut state, k, o, most)
            .max(o.min_dt.unwrap_or(0.0))
            .min(most),
    };
    let first_dt = dt;
    let (mut accepted, mut rejected) = (0, 0);
    while state.t < o.t_end {
        if accepted + rejected >= o.max_steps {
            return Err(AdaptiveError::TooManySteps {
                max_steps: o.max_steps,
                t: state.t,
                t_end: o.t_end,
            });
        }
        let t = state.t;
        // Within 1 % of the end: step to the end (no sliver of a last step).
        let last = t + 1.01 * dt >= o.t_end;
        let h = if last { o.t_end - t } else { dt };
        // The last step may be cut shorter than min_dt; the controller's may not.
        let round_off = 16.0 * f64::EPSILON * t.abs();
        if h <= round_off || (!last && h < o.min_dt.unwrap_or(0.0)) {
            let min_dt = round_off.max(o.min_dt.unwrap_or(0.0));
            return Err(AdaptiveError::StepTooSmall { t, dt: h, min_dt });
        }
        let before = state.clone();
        let err = match method.step_with_error(force, &mut state, h) {
            Ok(Some(estimate)) => {
                controller.get_or_insert_with(|| PiController::for_estimate(&estimate, lower));
                estimate_norm(
                    &estimate,
                    (&before.x, &before.v),
                    (&state.x, &state.v),
                    o.rtol,
                    o.atol,
                )
            }
            Ok(None) => return Err(AdaptiveError::NoEstimate(method.info().name)),
            // A failed step (Newton did not converge) is retried smaller.
            Err(_) => f64::INFINITY,
        };
        let (ok, next) = controller
            .get_or_insert_with(|| PiController::new(lower))
            .judge(h, err);
        attempt(StepRecord {
            t,
            dt: h,
            error: err,
            accepted: ok,
        });
        if ok {
            accepted += 1;
            if last {
                state.t = o.t_end;
            }
            if !accept(&state) {
                break;
            }
        } else {
            rejected += 1;
            state = before;
        }
        dt = next.min(most);
    }
    Ok(Outcome {
        state,
        accepted,
        rejected,
        first_dt,
        controller: controller.unwrap_or_else(|| PiController::new(lower)),
    })
}

/// Runs `method` adaptively on `scene` from `t = 0` to `o.t_end`, observing
/// after every accepted step; the history of every attempted step too.
pub fn run_adaptive<S: Scene, M: Integrator>(
    scene: &S,
    method: &M,
    o: &AdaptiveOptions,
) -> Result<(Run, Vec<StepRecord>), AdaptiveError> {
    run_watched(scene, method, o, None)
}

/// The adaptive run of [`run_adaptive`] and [`run_adaptive_sampled`](super::run_adaptive_sampled).
pub(super) fn run_watched<S: Scene, M: Integrator>(
    scene: &S,
    method: &M,
    o: &AdaptiveOptions,
    sampler: Option<Sampler<'_>>,
) -> Result<(Run, Vec<StepRecord>), AdaptiveError> {
    let o = o.validated()?;
    let counted = super::counted_force(scene);
    // Observation is bookkeeping, not the method's work: counted apart.
    let observer = super::counted_force(scene);
    let start = Instant::now();
    let (x0, v0) = scene.initial();
    let mut watch = Watch::new(scene, &x0, &v0, sampler);
    let mut history = Vec::new();
    let mut observed = (x0.clone(), v0.clone());
    let outcome = drive(
        &counted,
        method,
        (x0, v0),
        &o,
        &mut |r| history.push(r),
        &mut |state| {
            observed = method.observe(&observer, state, 0.0);
            watch.observe(state.t, &observed.0, &observed.1)
        },
    )?;
    let wall_seconds = start.elapsed().as_secs_f64();
    let mut dts: Vec<f64> = history
        .iter()
        .filter(|r| r.accepted)
        .map(|r| r.dt)
        .collect();
    dts.sort_by(f64::total_cmp);
    let control = StepControl {
        rtol: o.rtol,
        atol: o.atol,
        norm: NORM,
        controller: outcome.controller.describe(),
        first_dt: outcome.first_dt,
        min_dt: dts.first().copied().unwrap_or(f64::NAN),
        median_dt: dts.get(dts.len() / 2).copied().unwrap_or(f64::NAN),
        max_dt: dts.last().copied().unwrap_or(f64::NAN),
    };
    let counts = RunCounts {
        dt: None,
        steps: outcome.accepted,
        accepted: outcome.accepted,
        rejected: outcome.rejected,
        t: outcome.state.t,
        step_error: None,
        force_evaluations: counted.evaluations(),
        linear_solves: counted.solves(),
        wall_seconds,
        step_control: Some(control),
    };
    Ok((watch.finish(method.info().name, observed, counts), history))
}

/// The wall time of an adaptive run alone: no observation, no history (what a
/// work–precision study times).
pub fn time_adaptive<S: Scene, M: Integrator>(
    scene: &S,
    method: &M,
    o: &AdaptiveOptions,
) -> Result<f64, AdaptiveError> {
    let o = o.validated()?;
    let force = super::counted_force(scene);
    let start = Instant::now();
    let outcome = drive(
        &force,
        method,
        scene.initial(),
        &o,
        &mut |_| {},
        &mut |_| true,
    )?;
    std::hint::black_box(&outcome.state);
    Ok(start.elapsed().as_secs_f64())
}
