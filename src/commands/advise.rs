//! `steplab advise`.

use std::io::Write;

use crate::analysis::{Advice, DOUBLE_ROOT_RELATIVE, Limit, SCALED_MAX, advise, outcome_text};
use serde::Serialize;

use super::{Failure, all_if_empty};
use crate::cli::AdviseArgs;
use crate::export::{self, Cell, Table, Tabular, num};

/// The advice, and the step it was given for.
#[derive(Serialize)]
struct Advised {
    #[serde(flatten)]
    advice: Advice,
    /// Δt.
    dt: f64,
}

impl Tabular for Advised {
    fn table(&self) -> Table {
        let advice = &self.advice;
        let mut t = Table::rows([
            "rank",
            "method",
            "class",
            "like_exact",
            "period_error",
            "damping_ratio",
            "step_error",
            "dt_max",
            "evals",
            "solves",
            "solve",
        ]);
        for (i, v) in advice.verdicts.iter().enumerate() {
            t.push(vec![
                Cell::Count(i as u64 + 1),
                Cell::text(&v.method),
                Cell::Text(outcome_text(&v.class)),
                Cell::Flag(v.qualitatively_right),
                Cell::opt(v.period_error),
                Cell::opt(v.damping_ratio),
                Cell::opt(v.step_error.is_finite().then_some(v.step_error)),
                Cell::Limit(match v.step_limit {
                    Limit::Finite(s) => Limit::Finite(s * self.dt),
                    unbounded => unbounded,
                }),
                Cell::Count(v.force_evaluations),
                Cell::Count(v.linear_solves),
                Cell::Text(v.solve.to_string()),
            ]);
        }
        t.before.push(format!(
            "Ω = Δt·√K = {}, δ = Δt·D = {}: the exact motion {}. dt_max: the largest step each method is stable at on this oscillator.",
            num(advice.omega),
            num(advice.delta),
            if advice.omega == 0.0 && advice.delta == 0.0 {
                "does not move: no stiffness and no damping (K = D = 0), so every consistent method is exact"
            } else if advice.exact_oscillates {
                "oscillates (δ < 2Ω)"
            } else {
                "decays without oscillating (δ ≥ 2Ω)"
            }
        ));
        let best = &advice.verdicts[0];
        t.after.push(if best.qualitatively_right {
            format!(
                "recommended: {} (stable, {} like the exact motion, smallest one-step error |G − e^(AΔt)| = {} at {} force evaluations per step)",
                best.method,
                if advice.exact_oscillates {
                    "oscillates"
                } else {
                    "decays monotonically"
                },
                num(best.step_error),
                best.force_evaluations
            )
        } else if advice.exact_oscillates && turn_per_step(advice) < DOUBLE_ROOT_RELATIVE.sqrt() {
            // A pair 1 ± iθ has discriminant −θ²: below the round-off of
            // its terms it is a double real root, for every method alike.
            format!(
                "no method shows the oscillation: one step turns the exact motion by {} rad, below √(64ε) ≈ 1.2e-7, where a pair of roots is a double real root in double precision; a larger --dt resolves it",
                num(turn_per_step(advice))
            )
        } else {
            "no method is stable and behaves like the exact motion at this Δt: reduce --dt (or see `steplab limits`)".into()
        });
        t
    }
}

/// The exact motion's turn per step, `√(Ω² − δ²/4)` (its damped frequency
/// times Δt), written as `Ω·√(1 − (δ/2Ω)²)` so that a tiny Ω does not underflow.
fn turn_per_step(advice: &Advice) -> f64 {
    let (omega, delta) = (advice.omega, advice.delta);
    if omega == 0.0 {
        return 0.0;
    }
    let ratio = 0.5 * delta / omega;
    omega * (1.0 - ratio * ratio).max(0.0).sqrt()
}

pub fn run(a: AdviseArgs, out: &mut impl Write) -> Result<(), Failure> {
    let omega = a.dt * a.k.sqrt();
    let delta = a.dt * a.d;
    if omega > SCALED_MAX || delta > SCALED_MAX {
        let (name, value, rate) = if omega > SCALED_MAX {
            ("Ω = Δt·√K", omega, a.k.sqrt())
        } else {
            ("δ = Δt·D", delta, a.d)
        };
        return Err(Failure::input(format!(
            "{name} = {} is above 1e8, the largest steplab analyses (every method is at its Ω → ∞ limit there): give --dt at most {}",
            crate::export::exact(value),
            crate::export::exact(SCALED_MAX / rate)
        )));
    }
    let advice = advise(&all_if_empty(a.method), omega, delta, a.tolerance.tolerance);
    Ok(export::write(&Advised { advice, dt: a.dt }, a.format, out)?)
}
