//! Figure 4: relative period error and algorithmic damping ratio against
//! Δt·√K, log–log: the standard accuracy charts for oscillators.

use plotters::prelude::*;

use super::style::*;
use super::{Context, Figure};
use crate::analysis::spectrum;
use crate::method::Method;

const SAMPLES: usize = 300;
const OMEGA_MIN: f64 = 0.01;
const Y_RANGE: (f64, f64) = (1e-10, 1.0);

/// `(Ω, period error, damping ratio)` along a log-spaced Ω axis at δ = 0.
fn accuracy(method: &Method, omega_max: f64) -> Vec<(f64, f64, f64)> {
    (0..=SAMPLES)
        .map(|i| {
            let w = OMEGA_MIN * (omega_max / OMEGA_MIN).powf(i as f64 / SAMPLES as f64);
            match spectrum(method, w, 0.0) {
                Ok(s) => (
                    w,
                    s.period_error.unwrap_or(f64::NAN),
                    s.damping_ratio.unwrap_or(f64::NAN),
                ),
                Err(_) => (w, f64::NAN, f64::NAN),
            }
        })
        .collect()
}

/// Names of the methods for which `pick` is negative (or zero) at a reference Ω.
fn names_where(
    methods: &[Method],
    data: &[Vec<(f64, f64, f64)>],
    pick: impl Fn(&(f64, f64, f64)) -> bool,
) -> String {
    let names: Vec<String> = methods
        .iter()
        .zip(data)
        .filter(|(_, d)| pick(&d[SAMPLES / 2]))
        .map(|(m, _)| m.name())
        .collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

pub fn figures(ctx: &Context) -> Draw<Vec<Figure>> {
    let methods = &ctx.options.methods;
    let w_max = ctx.options.omega_max.clamp(0.1, 3.0);
    let data: Vec<Vec<(f64, f64, f64)>> = methods.iter().map(|m| accuracy(m, w_max)).collect();
    let magnitude = |v: f64| if v.abs() > 0.0 { v.abs() } else { f64::NAN };
    let curves = |value: &dyn Fn(&(f64, f64, f64)) -> f64| -> Vec<Curve> {
        methods
            .iter()
            .zip(&data)
            .map(|(m, d)| Curve {
                method: m.clone(),
                label: None,
                points: d.iter().map(|p| (p.0, magnitude(value(p)))).collect(),
            })
            .collect()
    };
    let reference = data.first().map_or(0.0, |d| d[SAMPLES / 2].0);

    let chart = |title: &str, y_desc: &str, value: &dyn Fn(&(f64, f64, f64)) -> f64| {
        line_chart(
            &LineChart {
                title,
                x_desc: "Ω = Δt·√K",
                y_desc,
                y_clip: Y_RANGE,
                legend_title: "Method",
                curves: curves(value),
                methods,
                extra_legend: vec![],
            },
            (OMEGA_MIN..w_max).log_scale(),
            (Y_RANGE.0..Y_RANGE.1).log_scale(),
            &|_| Ok(()),
            &|_| Ok(()),
        )
    };
    let period = chart(
        "Relative period error |T_num/T − 1|",
        "|period error|",
        &|p| p.1,
    )?;
    let damping = chart(
        "Algorithmic damping ratio |ξ| = |ln ρ| / θ",
        "|ξ|",
        &|p| p.2,
    )?;
    let short = names_where(methods, &data, |p| p.1 < 0.0);
    let undamped = names_where(methods, &data, |p| p.2.abs() < 1e-12);
    let amplifying = names_where(methods, &data, |p| p.2 < -1e-12);
    Ok(vec![
        Figure {
            file: "period-error.svg".into(),
            title: "Period error".into(),
            caption: format!(
                "How much longer (or shorter) the numerical period 2πΔt/θ is than the exact 2π/√K, for λ = ρe^(±iθ); the slope \
                 is the order of the phase error (Fox–Goodwin's is fourth order). Periods too short at Ω = {reference:.2}: {short}."
            ),
            svg: period,
        },
        Figure {
            file: "damping-ratio.svg".into(),
            title: "Algorithmic damping".into(),
            caption: format!(
                "Damping the method adds to an undamped oscillator, −ln ρ/θ. Not drawn because it is zero: {undamped}. \
                 Negative (the method amplifies, drawn as |ξ|): {amplifying}."
            ),
            svg: damping,
        },
    ])
}
