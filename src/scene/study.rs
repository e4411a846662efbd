//! Speed against accuracy on scenes: convergence orders and work–precision.

use serde::Serialize;

use super::{Run, Scene, run};
use crate::method::Integrator;

/// Steps to reach `t_end` with step `dt` (rounded to the nearest whole step).
pub fn steps_to(t_end: f64, dt: f64) -> usize {
    (t_end / dt).round().max(1.0) as usize
}

/// `n` step sizes halving from `dt_max`.
pub fn halving(dt_max: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| dt_max / 2f64.powi(k as i32)).collect()
}

/// The least-squares slope of `ln y` against `ln x`.
pub fn log_slope(points: &[(f64, f64)]) -> f64 {
    let logs: Vec<(f64, f64)> = points.iter().map(|(x, y)| (x.ln(), y.ln())).collect();
    let n = logs.len() as f64;
    let (mx, my) = (
        logs.iter().map(|p| p.0).sum::<f64>() / n,
        logs.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = logs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = logs.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// A method's observed order on a scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Convergence {
    /// Method spec name.
    pub method: String,
    /// Least-squares slope of log(largest position error over the run) against log Δt;
    /// `None` when the method is exact here (every error at round-off).
    pub order: Option<f64>,
    /// `(Δt, largest position error)` behind it. The largest error, not the
    /// final one: at special times (a whole period) phase errors cancel to
    /// second order and would inflate the order.
    pub points: Vec<(f64, f64)>,
}

/// Errors below this (relative to the motion's size, about 1 in every scene) are round-off.
pub const ROUND_OFF: f64 = 1e-11;

/// The observed order of `method` on `scene` over `t_end`, from the step sizes `dts`.
pub fn convergence<S: Scene, M: Integrator>(
    scene: &S,
    method: &M,
    t_end: f64,
    dts: &[f64],
) -> Convergence {
    let points: Vec<(f64, f64)> = dts
        .iter()
        .map(|&dt| {
            (
                dt,
                run(scene, method, dt, steps_to(t_end, dt))
                    .max_position_error
                    .unwrap_or(f64::NAN),
            )
        })
        .collect();
    let exact = points.iter().all(|p| p.1 < ROUND_OFF);
    Convergence {
        method: method.info().name,
        order: (!exact).then(|| log_slope(&points)),
        points,
    }
}

/// One run of a work–precision study.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorkPoint {
    /// Method spec name.
    pub method: String,
    /// Step.
    pub dt: f64,
    /// Steps to the end time.
    pub steps: usize,
    /// Error against the exact solution at the end.
    pub final_position_error: Option<f64>,
    /// Largest relative energy error.
    pub max_energy_error: Option<f64>,
    /// Cost, deterministic.
    pub force_evaluations: u64,
    /// Cost, deterministic: implicit solves.
    pub linear_solves: u64,
    /// Cost, measured: the median wall time of `repeats` runs.
    pub wall_seconds: f64,
    /// The run diverged (its error is meaningless).
    pub diverged: bool,
}

/// Runs `method` on `scene` to `t_end` at each of `dts`, `repeats` times for the wall time.
pub fn work_precision<S: Scene, M: Integrator>(
    scene: &S,
    method: &M,
    t_end: f64,
    dts: &[f64],
    repeats: usize,
) -> Vec<WorkPoint> {
    dts.iter()
        .map(|&dt| {
            let steps = steps_to(t_end, dt);
            let mut runs: Vec<Run> = (0..repeats.max(1))
                .map(|_| run(scene, method, dt, steps))
                .collect();
            runs.sort_by(|a, b| a.wall_seconds.total_cmp(&b.wall_seconds));
            let median = runs.swap_remove(runs.len() / 2);
            WorkPoint {
                method: median.method,
                dt,
                steps,
                final_position_error: median.final_position_error,
                max_energy_error: median.max_energy_error,
                force_evaluations: median.force_evaluations,
                linear_solves: median.linear_solves,
                wall_seconds: median.wall_seconds,
                diverged: median.diverged,
            }
        })
        .collect()
}
