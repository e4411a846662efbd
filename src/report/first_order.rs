//! Figure 7: first-order motion (smoke, dust: x' = λx). Stability regions of
//! the one-step rules in the complex z = Δt·λ plane.
//!
//! Derived from the same second-order step code: on a = −Kx − Dv the system
//! q' = Aq has eigenvalues λ, λ̄ with λ² + Dλ + K = 0, and a rule applied to
//! q = (x, v) gives G = R(ΔtA) with eigenvalues R(z), R(z̄). So
//! |R(z)| = ρ(G(Ω = |z|, δ = −2 Re z)).

use plotters::prelude::*;

use super::style::*;
use super::{Context, Figure};
use crate::analysis::spectral_radius_at;
use crate::method::Method;

/// Rules on the first-order system (symplectic and Newmark methods are not).
pub const METHODS: [&str; 5] = [
    "forward-euler",
    "backward-euler",
    "trapezoidal",
    "rk3",
    "rk4",
];
const RE: (f64, f64) = (-4.0, 1.5);
const IM: (f64, f64) = (-3.5, 3.5);
const SAMPLES: usize = 240;
const REGION: RGBColor = RGBColor(178, 208, 236);

/// `|R(z)|` of a first-order rule, from its step.
pub fn amplification(method: &Method, re: f64, im: f64) -> f64 {
    let omega = re.hypot(im);
    let rho = spectral_radius_at(method, omega, -2.0 * re);
    if rho.is_nan() { f64::INFINITY } else { rho }
}

pub fn figures(ctx: &Context) -> Draw<Vec<Figure>> {
    let methods = ctx.selected(&METHODS);
    if methods.is_empty() {
        return Ok(vec![]);
    }
    let tol = ctx.options.tolerance;
    let mut intervals = Vec::new();
    let svg = render_svg((1500, 1040), &WHITE, |root| {
        let root = root.titled(
            "First-order motion x' = λx: where |R(Δt·λ)| ≤ 1 (blue)",
            font(TITLE),
        )?;
        let panels = root.split_evenly((2, 3));
        for (panel, method) in panels.iter().zip(&methods) {
            let (_, limits) = ctx
                .methods()
                .find(|(m, _)| *m == method)
                .expect("selected from the context");
            let mut chart = plane(
                panel,
                Frame::Panel,
                &method.name(),
                (RE, "Re Δt·λ"),
                (IM, "Im Δt·λ"),
            )?;
            let (dx, dy) = (
                (RE.1 - RE.0) / SAMPLES as f64,
                (IM.1 - IM.0) / SAMPLES as f64,
            );
            let mut cells = Vec::new();
            for j in 0..SAMPLES {
                let im = IM.0 + (j as f64 + 0.5) * dy;
                let row: Vec<bool> = (0..SAMPLES)
                    .map(|i| amplification(method, RE.0 + (i as f64 + 0.5) * dx, im) <= 1.0 + tol)
                    .collect();
                for (first, last, stable) in runs(&row, |s| *s) {
                    if stable {
                        let x0 = RE.0 + first as f64 * dx;
                        let x1 = RE.0 + (last + 1) as f64 * dx;
                        cells.push(Rectangle::new(
                            [(x0, im - 0.5 * dy), (x1, im + 0.5 * dy)],
                            REGION.filled(),
                        ));
                    }
                }
            }
            chart.draw_series(cells)?;
            let axis = RGBColor(90, 90, 90).stroke_width(1);
            chart.draw_series([
                PathElement::new(vec![(RE.0, 0.0), (RE.1, 0.0)], axis),
                PathElement::new(vec![(0.0, IM.0), (0.0, IM.1)], axis),
            ])?;
            // The intervals on the axes are the analysis' limits: real = delta_stable, imaginary = omega_stable.
            let real = limits
                .delta_stable
                .value()
                .unwrap_or(f64::INFINITY)
                .min(-RE.0);
            let imag = limits
                .omega_stable
                .value()
                .unwrap_or(f64::INFINITY)
                .min(IM.1);
            let thick = BLACK.stroke_width(4);
            chart.draw_series([PathElement::new(vec![(-real, 0.0), (0.0, 0.0)], thick)])?;
            if imag > 0.0 {
                chart.draw_series([PathElement::new(vec![(0.0, -imag), (0.0, imag)], thick)])?;
            }
            let text = |l: crate::analysis::Limit| {
                l.value()
                    .map_or_else(|| "∞".to_string(), |v| format!("{v:.4}"))
            };
            let label_real = format!("real: [−{}, 0]", text(limits.delta_stable));
            let label_imag = format!("imaginary: ±{}i", text(limits.omega_stable));
            chart.draw_series([
                Text::new(label_real.clone(), (RE.0 + 0.15, IM.0 + 0.95), font(LABEL)),
                Text::new(label_imag.clone(), (RE.0 + 0.15, IM.0 + 0.45), font(LABEL)),
            ])?;
            intervals.push(format!("{} {label_real}, {label_imag}", method.name()));
        }
        if let Some(panel) = panels.get(methods.len()) {
            let lines = [
                "Blue: |R(z)| ≤ 1, the step does not",
                "amplify e^(λt) with z = Δt·λ.",
                "",
                "Thick black: the real interval",
                "(damping, δ_stable) and imaginary",
                "interval (oscillation, Ω_stable)",
                "found by the limit search.",
            ];
            text_panel(panel, &lines)?;
        }
        Ok(())
    })?;
    Ok(vec![Figure {
        file: "first-order-stability.svg".into(),
        title: "First-order motion: stability regions".into(),
        caption: format!(
            "For particles without inertia (x' = λx) the step multiplies x by R(Δt·λ); blue is where it does not grow. \
             Backward Euler is stable on the whole left half-plane and beyond, the trapezoidal rule exactly on it; forward \
             Euler only in the disc |1 + z| ≤ 1, which touches the imaginary axis at 0 alone. Intervals: {}.",
            intervals.join("; ")
        ),
        svg,
    }])
}
