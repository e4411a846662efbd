//! `steplab advise`.

use std::io::Write;

use steplab::analysis::{SCALED_MAX, advise};

use super::{Failure, all_if_empty};
use crate::cli::{AdviseArgs, Format};
use crate::output::{Table, num, opt, write_json};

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
            num(value),
            num(SCALED_MAX / rate)
        )));
    }
    let advice = advise(&all_if_empty(a.method), omega, delta, a.tolerance.tolerance);
    if a.format == Format::Json {
        return Ok(write_json(out, &advice)?);
    }
    let mut t = Table::new(vec![
        "rank",
        "method",
        "class",
        "like_exact",
        "period_error",
        "damping_ratio",
        "step_error",
        "evals",
        "solves",
        "solve",
    ]);
    for (i, v) in advice.verdicts.iter().enumerate() {
        t.push(vec![
            (i + 1).to_string(),
            v.method.clone(),
            v.class.name().into(),
            if v.qualitatively_right { "yes" } else { "no" }.into(),
            opt(v.period_error),
            opt(v.damping_ratio),
            num(v.step_error),
            v.force_evaluations.to_string(),
            v.linear_solves.to_string(),
            v.solve.to_string(),
        ]);
    }
    if a.format == Format::Csv {
        return Ok(t.write_csv(out)?);
    }
    writeln!(
        out,
        "Ω = Δt·√K = {}, δ = Δt·D = {}: the exact motion {}.",
        num(omega),
        num(delta),
        if omega == 0.0 && delta == 0.0 {
            "does not move: no stiffness and no damping (K = D = 0), so every consistent method is exact"
        } else if advice.exact_oscillates {
            "oscillates (δ < 2Ω)"
        } else {
            "decays without oscillating (δ ≥ 2Ω)"
        }
    )?;
    t.write_table(out)?;
    let best = &advice.verdicts[0];
    if best.qualitatively_right {
        writeln!(
            out,
            "recommended: {} (stable, {} like the exact motion, smallest one-step error |G − e^(AΔt)| = {} at {} force evaluations per step)",
            best.method,
            if advice.exact_oscillates {
                "oscillates"
            } else {
                "decays monotonically"
            },
            num(best.step_error),
            best.force_evaluations
        )?;
    } else {
        writeln!(
            out,
            "no method is stable and behaves like the exact motion at this Δt: reduce --dt (or see `steplab limits`)"
        )?;
    }
    Ok(())
}
