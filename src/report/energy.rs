//! Figure 6: energy drift (E − E₀)/E₀ over many periods, on a log-magnitude
//! axis: bounded oscillation (symplectic methods) against secular drift, with
//! the bound implied by an exactly conserved quadratic form where there is one.

use plotters::prelude::*;

use super::style::*;
use super::{Context, Figure};
use crate::analysis::{Mat2, amplification_matrix_n, energy_error_bounds, invariant_quadratic};
use crate::method::{Integrator, Method, State};
use crate::model::LinearForce;

/// Plotted points per curve (each the largest |error| of its stretch of steps).
const BUCKETS: usize = 800;
const Y_RANGE: (f64, f64) = (1e-16, 1e3);

/// One energy-drift figure: Ω = Δt·√K and how many periods.
struct Setting {
    omega: f64,
    periods: f64,
    file: &'static str,
    title: &'static str,
}

const SETTINGS: [Setting; 2] = [
    Setting {
        omega: 0.1,
        periods: 100.0,
        file: "energy-drift.svg",
        title: "Energy error over 100 periods at Ω = Δt·√K = 0.1",
    },
    Setting {
        omega: 1.9,
        periods: 200.0,
        file: "energy-drift-near-limit.svg",
        title: "Energy error at Ω = 1.9, near symplectic Euler's limit",
    },
];

/// `|E_n − E₀|/E₀` for each step, `E = (v² + x²)/2` of the observed state on x'' = −x.
pub fn energy_errors(method: &Method, omega: f64, steps: usize) -> Vec<f64> {
    let force = LinearForce::spring(1.0, 0.0);
    let mut s = method.start(&force, 1.0, 0.0, 0.0, omega);
    let e0 = 0.5;
    (0..steps)
        .map(|_| {
            if method.step(&force, &mut s, omega).is_err() {
                return f64::NAN;
            }
            let (x, v) = method.observe(&force, &s, omega);
            ((0.5 * (x * x + v * v)) - e0).abs() / e0
        })
        .collect()
}

/// The largest `|E − E₀|/E₀` allowed by a conserved quadratic form of the step,
/// if the step has one: the energy, expressed in the method's own variables
/// (through `observe`, linear), ranges over the invariant ellipse of the start.
pub fn modified_energy_bound(method: &Method, omega: f64) -> Option<f64> {
    // G of the simulated setting itself (K = 1, Δt = Ω), so that Q is in the
    // same variables as the states stepped.
    let force = LinearForce::spring(1.0, 0.0);
    let m = amplification_matrix_n(method, &force, &0.0, omega).ok()?;
    let g: Mat2 = [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]];
    let q = invariant_quadratic(&g)?;
    // P maps the method's state to the observed (x, v); E = ½·qᵀPᵀPq.
    let observe = |x: f64, v: f64| method.observe(&force, &State::new(x, v, 0.0), omega);
    let (c0, c1) = (observe(1.0, 0.0), observe(0.0, 1.0));
    let p: Mat2 = [[c0.0, c1.0], [c0.1, c1.1]];
    let e: Mat2 = [
        [
            0.5 * (p[0][0] * p[0][0] + p[1][0] * p[1][0]),
            0.5 * (p[0][0] * p[0][1] + p[1][0] * p[1][1]),
        ],
        [
            0.5 * (p[0][0] * p[0][1] + p[1][0] * p[1][1]),
            0.5 * (p[0][1] * p[0][1] + p[1][1] * p[1][1]),
        ],
    ];
    let s0 = method.start(&force, 1.0, 0.0, 0.0, omega);
    let (lo, hi) = energy_error_bounds(&q, &e, [s0.x, s0.v]);
    Some(lo.abs().max(hi.abs()))
}

fn figure(ctx: &Context, setting: &Setting) -> Draw<Figure> {
    let methods = &ctx.options.methods;
    let steps = (setting.periods * std::f64::consts::TAU / setting.omega).ceil() as usize;
    // At least a period per point: within a period the error of a bounded
    // method oscillates, and the envelope is what tells bounded from drifting.
    let per_bucket = steps
        .div_ceil(BUCKETS)
        .max((std::f64::consts::TAU / setting.omega).ceil() as usize);
    let period_of = |n: usize| n as f64 * setting.omega / std::f64::consts::TAU;
    let curves: Vec<Curve> = methods
        .iter()
        .map(|m| {
            let errors = energy_errors(m, setting.omega, steps);
            let points = errors
                .chunks(per_bucket)
                .enumerate()
                .map(|(b, chunk)| {
                    // The envelope: NaN (diverged) wins, exact zeros sit on the floor.
                    let worst = chunk.iter().copied().fold(0.0, |a: f64, e| {
                        if e.is_nan() || a.is_nan() {
                            f64::NAN
                        } else {
                            a.max(e)
                        }
                    });
                    (period_of((b + 1) * per_bucket), worst.max(Y_RANGE.0))
                })
                .collect();
            Curve {
                method: m.clone(),
                points,
                label: None,
            }
        })
        .collect();
    let bounds: Vec<(Method, f64)> = methods
        .iter()
        .filter_map(|m| modified_energy_bound(m, setting.omega).map(|b| (m.clone(), b)))
        .filter(|(_, b)| *b > 1e-14)
        .collect();
    let x_max = setting.periods;
    let svg = line_chart(
        &LineChart {
            title: setting.title,
            x_desc: "t / T (periods)",
            y_desc: "|E − E₀| / E₀",
            y_clip: Y_RANGE,
            legend_title: "Method",
            curves,
            methods,
            extra_legend: vec![Entry {
                label: "bound from conserved Q".into(),
                colour: BLACK,
                line: true,
                dashed: true,
            }],
        },
        0.0..x_max,
        (Y_RANGE.0..Y_RANGE.1).log_scale(),
        &|_| Ok(()),
        &|chart| {
            for (m, b) in &bounds {
                chart.draw_series(DashedLineSeries::new(
                    vec![(0.0, *b), (x_max, *b)],
                    5,
                    5,
                    method_colour(m, methods).stroke_width(2),
                ))?;
            }
            Ok(())
        },
    )?;
    let listed: Vec<String> = bounds
        .iter()
        .map(|(m, b)| format!("{} {:.2e}", m.name(), b))
        .collect();
    Ok(Figure {
        file: setting.file.into(),
        title: setting.title.into(),
        caption: format!(
            "The largest energy error in each stretch of steps: a flat band is a bounded oscillation, a rising line secular drift \
             (forward Euler gains energy, backward Euler and RK4 lose it). Dotted lines: methods whose step conserves a quadratic \
             form Q exactly (GᵀQG = Q, solved for) cannot leave the bound it implies: {}.",
            if listed.is_empty() {
                "none".into()
            } else {
                listed.join(", ")
            }
        ),
        svg,
    })
}

pub fn figures(ctx: &Context) -> Draw<Vec<Figure>> {
    SETTINGS.iter().map(|s| figure(ctx, s)).collect()
}
