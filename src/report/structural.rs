//! The textbook charts of structural dynamics (Hilber–Hughes–Taylor 1977,
//! Chung–Hulbert 1993, Bathe 2007): spectral radius, period elongation and
//! algorithmic damping of the unconditionally stable implicit families
//! against Δt/T = Ω/2π, from each method's own step.

use plotters::prelude::*;

use super::style::*;
use super::{Context, Figure};
use crate::analysis::{rho_infinity, spectral_radius_at, spectrum};
use crate::method::Method;

/// The members drawn: the α family's defaults and two more generalized-α
/// members, Newmark average acceleration, Wilson-θ, Bathe and BDF2.
pub const MEMBERS: [&str; 9] = [
    "newmark-average-acceleration",
    "generalized-alpha:rho=0.8",
    "generalized-alpha:rho=0.5",
    "generalized-alpha:rho=0",
    "hht-alpha:alpha=-0.1",
    "wbz-alpha:alpha=-0.1",
    "wilson-theta:theta=1.4",
    "bathe",
    "bdf2",
];

/// Δt/T from 0.01 to 100 on the spectral-radius chart.
const RATIO: (f64, f64) = (0.01, 100.0);
/// Δt/T up to this on the accuracy charts (beyond it the period errors are large).
const ACCURACY_MAX: f64 = 0.4;
const SAMPLES: usize = 300;

/// The members, parsed.
pub fn members() -> Vec<Method> {
    MEMBERS
        .iter()
        .map(|s| s.parse().expect("built-in spec"))
        .collect()
}

fn omega_of(ratio: f64) -> f64 {
    std::f64::consts::TAU * ratio
}

pub fn figures(_ctx: &Context) -> Draw<Vec<Figure>> {
    let methods = members();
    let log_curve = |m: &Method| Curve {
        method: m.clone(),
        label: None,
        points: (0..=SAMPLES)
            .map(|i| {
                let r = RATIO.0 * (RATIO.1 / RATIO.0).powf(i as f64 / SAMPLES as f64);
                (r, spectral_radius_at(m, omega_of(r), 0.0))
            })
            .collect(),
    };
    let spec = LineChart {
        title: "Spectral radius against Δt/T (x'' = −Kx, T = 2π/√K)",
        x_desc: "Δt / T",
        y_desc: "ρ(G)",
        y_clip: (0.0, 1.05),
        legend_title: "Method (dot: ρ∞)",
        curves: methods.iter().map(log_curve).collect(),
        methods: &methods,
        extra_legend: vec![],
    };
    let rho_svg = line_chart(
        &spec,
        (RATIO.0..RATIO.1).log_scale(),
        0.0..1.05,
        &|_| Ok(()),
        &|chart| {
            // ρ∞ marked at the right edge: where every curve must arrive.
            for m in &methods {
                let colour = method_colour(m, &methods);
                chart.draw_series([Circle::new((RATIO.1, rho_infinity(m)), 6, colour.filled())])?;
            }
            Ok(())
        },
    )?;
    let accuracy = |pick: fn(f64, f64) -> f64, which: usize| -> Vec<Curve> {
        methods
            .iter()
            .map(|m| Curve {
                method: m.clone(),
                label: None,
                points: (1..=SAMPLES)
                    .map(|i| {
                        let r = ACCURACY_MAX * i as f64 / SAMPLES as f64;
                        let s = spectrum(m, omega_of(r), 0.0).ok();
                        let value = s
                            .and_then(|s| {
                                if which == 0 {
                                    s.period_error
                                } else {
                                    s.damping_ratio
                                }
                            })
                            .unwrap_or(f64::NAN);
                        (r, pick(value, r))
                    })
                    .collect(),
            })
            .collect()
    };
    // Period elongation (T_numerical − T)/T = Ω/θ − 1 is the period error.
    let period_spec = LineChart {
        title: "Period elongation against Δt/T (x'' = −Kx)",
        x_desc: "Δt / T",
        y_desc: "(T̄ − T) / T",
        y_clip: (-0.05, 0.4),
        legend_title: "Method",
        curves: accuracy(|v, _| v, 0),
        methods: &methods,
        extra_legend: vec![],
    };
    let period_svg = line_chart(
        &period_spec,
        0.0..ACCURACY_MAX,
        -0.05..0.4,
        &|_| Ok(()),
        &|_| Ok(()),
    )?;
    let damping_spec = LineChart {
        title: "Algorithmic damping ratio against Δt/T (x'' = −Kx)",
        x_desc: "Δt / T",
        y_desc: "ξ̄ = −ln ρ / θ",
        y_clip: (-0.01, 0.3),
        legend_title: "Method",
        curves: accuracy(|v, _| v, 1),
        methods: &methods,
        extra_legend: vec![],
    };
    let damping_svg = line_chart(
        &damping_spec,
        0.0..ACCURACY_MAX,
        -0.01..0.3,
        &|_| Ok(()),
        &|_| Ok(()),
    )?;
    Ok(vec![
        Figure {
            file: "structural-spectral-radius.svg".into(),
            title: "Structural dynamics: spectral radius against Δt/T".into(),
            caption: "The chart of the structural-dynamics textbooks: ρ of each unconditionally stable implicit method \
                      on the undamped oscillator, against the step in periods. Well-resolved modes (Δt/T ≪ 1) keep ρ ≈ 1; \
                      unresolved stiff modes (Δt/T ≫ 1) are damped to ρ∞ (dots). Newmark average acceleration keeps ρ = 1 \
                      everywhere (no control of high frequencies); generalized-α with ρ∞ = 0.8, 0.5, 0 and HHT/WBZ with \
                      α = −0.1 trade a little low-frequency damping for it; Bathe and BDF2 annihilate them (ρ∞ = 0). \
                      Generalized-α and HHT carry the acceleration, so G is 3×3; BDF2 carries the previous step (4×4)."
                .into(),
            svg: rho_svg,
        },
        Figure {
            file: "structural-period-elongation.svg".into(),
            title: "Structural dynamics: period elongation".into(),
            caption: "Relative period error Ω/θ − 1 of the principal eigenvalue pair: every second-order method \
                      lengthens the period like (Δt/T)²; generalized-α with ρ∞ = 0 and BDF2 most, Bathe least (at Δt/T = 0.1 \
                      under 2 %, half of average acceleration's)."
                .into(),
            svg: period_svg,
        },
        Figure {
            file: "structural-damping.svg".into(),
            title: "Structural dynamics: algorithmic damping".into(),
            caption: "Numerical damping ratio −ln ρ/θ of the principal pair (the exact motion has none): the price each \
                      method pays at resolved frequencies for damping the unresolved ones. Average acceleration pays none \
                      and damps nothing; generalized-α with ρ∞ = 0.8 damps resolved modes more than ten times less (at Δt/T = 0.1) than HHT and WBZ \
                      with α = −0.1 (ρ∞ = 0.82), the point of its design; Bathe damps little there although its ρ∞ is 0."
                .into(),
            svg: damping_svg,
        },
    ])
}
