//! The report's index, `README.md`: the limits tables, the seed's three test
//! equations per method with the measured figure behind each verdict, and
//! every figure with its caption.

use crate::math;
use std::fmt::Write;

use super::{Context, Figure};
use crate::analysis::{Limit, amplification_matrix, spectrum};
use crate::method::Method;
use crate::scene::{Projectile, run};

fn limit(l: Limit) -> String {
    l.value()
        .map_or_else(|| "unbounded".into(), |v| format!("{v:.6}"))
}

/// Position error at t = 1 of the projectile scene stepped with `dt`.
fn projectile_error(method: &Method, dt: f64) -> f64 {
    run(
        &Projectile::default(),
        method,
        dt,
        (1.0 / dt).round() as usize,
    )
    .final_position_error
    .unwrap_or(f64::NAN)
}

/// The constant-acceleration verdict: exact, or the observed order of the position error.
fn constant_acceleration(method: &Method) -> String {
    let (coarse, fine) = (
        projectile_error(method, 0.1),
        projectile_error(method, 0.05),
    );
    if coarse == 0.0 {
        "exact".into()
    } else if coarse < 1e-12 {
        format!("exact to round-off ({coarse:.0e})")
    } else {
        format!(
            "order {:.2} (error {coarse:.4} at Δt = 0.1)",
            math::log2(coarse / fine)
        )
    }
}

fn position_dependence(method: &Method, omega_stable: Limit) -> String {
    let stability = match omega_stable {
        Limit::Finite(0.0) => return "unstable for every Δt".into(),
        Limit::Finite(w) => format!("Ω < {w:.4}"),
        Limit::Unbounded => "stable for every Δt".into(),
    };
    match spectrum(method, 0.5, 0.0)
        .ok()
        .and_then(|s| s.damping_ratio)
    {
        Some(xi) if xi.abs() > 1e-12 => format!("{stability}, damps (ξ = {xi:.2e} at Ω = 0.5)"),
        _ => format!("{stability}, no damping"),
    }
}

fn velocity_dependence(monotone: Limit, stable: Limit) -> String {
    match (monotone, stable) {
        (Limit::Unbounded, _) => "always monotone".into(),
        (m, Limit::Unbounded) => format!("monotone to δ = {}, always stable", limit(m)),
        (m, s) => format!("monotone to δ = {}, stable to δ = {}", limit(m), limit(s)),
    }
}

/// The index document.
pub fn index(ctx: &Context, figures: &[Figure]) -> String {
    let o = &ctx.options;
    let mut md = String::new();
    let _ = writeln!(md, "{}\n", super::INDEX_HEADING);
    let _ = writeln!(
        md,
        "Written by `steplab report` (regenerate with `cargo run --release -- report`): {} methods, \
         Ω = Δt·√K up to {}, δ = Δt·D up to {}, stability maps sampled {}×{}. Every number and picture comes from \
         the methods' own step code, linearised on a = −Kx − Dv.\n",
        o.methods.len(),
        o.omega_max,
        o.delta_max,
        o.resolution,
        o.resolution
    );
    let _ = writeln!(md, "## Limits\n");
    let _ = writeln!(
        md,
        "| method | Ω_stable (a = −Kx) | δ_stable (a = −Dv) | δ_monotone | det G at Ω = 1 |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|");
    for (m, l) in ctx.methods() {
        let det = amplification_matrix(m, 1.0, 0.0).map_or(f64::NAN, |g| g.det());
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {det:.6} |",
            l.method,
            limit(l.omega_stable),
            limit(l.delta_stable),
            limit(l.delta_monotone)
        );
    }
    let _ = writeln!(md, "\n## The notes' three test equations\n");
    let _ = writeln!(
        md,
        "Constant acceleration: position error of the projectile scene after t = 1 (order from Δt = 0.1 and 0.05). \
         Position dependence: the oscillation limit and the algorithmic damping. Velocity dependence: the monotone \
         and stable limits of the decay.\n"
    );
    let _ = writeln!(
        md,
        "| method | constant acceleration | position dependence | velocity dependence |"
    );
    let _ = writeln!(md, "|---|---|---|---|");
    for (m, l) in ctx.methods() {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} |",
            l.method,
            constant_acceleration(m),
            position_dependence(m, l.omega_stable),
            velocity_dependence(l.delta_monotone, l.delta_stable)
        );
    }
    let _ = writeln!(md, "\n## Figures\n");
    for f in figures {
        let _ = writeln!(
            md,
            "### {}\n\n![{}]({})\n\n{}\n",
            f.title, f.title, f.file, f.caption
        );
    }
    md
}
