//! Speed against accuracy: work–precision (error against cost) and
//! convergence (error against Δt, the slope is the order) on scenes.

use plotters::prelude::*;

use super::style::*;
use super::{Context, Figure};
use crate::method::Method;
use crate::scene::{BuiltinScene, Convergence, Orbit, Oscillator, Projectile, WorkPoint};

const ERROR_RANGE: (f64, f64) = (1e-14, 10.0);

fn finite_positive(points: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    points
        .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > 0.0)
        .collect()
}

/// Final position error against force evaluations, log–log, one line per method.
pub fn work_precision_svg(
    scene: &BuiltinScene,
    methods: &[Method],
    points: &[Vec<WorkPoint>],
) -> Draw<String> {
    let curves: Vec<Curve> = methods
        .iter()
        .zip(points)
        .map(|(m, ps)| Curve {
            method: m.clone(),
            label: None,
            points: finite_positive(ps.iter().filter(|p| !p.diverged).map(|p| {
                (
                    p.force_evaluations as f64,
                    p.final_position_error.unwrap_or(f64::NAN),
                )
            })),
        })
        .collect();
    let (lo, hi) = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.0))
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    let (lo, hi) = if lo.is_finite() {
        (lo / 1.5, hi * 1.5)
    } else {
        (1.0, 10.0)
    };
    let title = format!(
        "Work–precision on {}: error against force evaluations",
        scene.name()
    );
    line_chart(
        &LineChart {
            title: &title,
            x_desc: "force evaluations",
            y_desc: "final position error",
            y_clip: ERROR_RANGE,
            legend_title: "Method",
            curves,
            methods,
            extra_legend: vec![],
        },
        (lo..hi).log_scale(),
        (ERROR_RANGE.0..ERROR_RANGE.1).log_scale(),
        &|_| Ok(()),
        &|_| Ok(()),
    )
}

/// Largest position error against Δt, log–log; the legend gives each slope.
pub fn convergence_svg(
    scene: &BuiltinScene,
    methods: &[Method],
    results: &[Convergence],
) -> Draw<String> {
    let curves: Vec<Curve> = methods
        .iter()
        .zip(results)
        .filter(|(_, r)| r.order.is_some())
        .map(|(m, r)| Curve {
            method: m.clone(),
            label: Some(format!("{} ({:.2})", m.name(), r.order.unwrap_or(f64::NAN))),
            points: finite_positive(r.points.iter().copied()),
        })
        .collect();
    let dts: Vec<f64> = results
        .iter()
        .flat_map(|r| r.points.iter().map(|p| p.0))
        .collect();
    let lo = dts.iter().copied().fold(f64::INFINITY, f64::min) / 1.3;
    let hi = dts.iter().copied().fold(0.0, f64::max) * 1.3;
    let exact = exact_methods(methods, results);
    let title = format!(
        "Convergence on {}: largest position error against Δt",
        scene.name()
    );
    let extra = if exact.is_empty() {
        vec![]
    } else {
        vec![Entry {
            label: format!("exact: {}", exact.len()),
            colour: WHITE,
            line: false,
            dashed: false,
        }]
    };
    line_chart(
        &LineChart {
            title: &title,
            x_desc: "Δt",
            y_desc: "max |x − x_exact|",
            y_clip: ERROR_RANGE,
            legend_title: "Method (observed order)",
            curves,
            methods,
            extra_legend: extra,
        },
        (lo..hi).log_scale(),
        (ERROR_RANGE.0..ERROR_RANGE.1).log_scale(),
        &|_| Ok(()),
        &|_| Ok(()),
    )
}

/// The methods that are exact (to round-off) on the scene: no order.
fn exact_methods(methods: &[Method], results: &[Convergence]) -> Vec<String> {
    methods
        .iter()
        .zip(results)
        .filter(|(_, r)| r.order.is_none())
        .map(|(m, _)| m.name())
        .collect()
}

fn exact_list(methods: &[Method], results: &[Convergence]) -> String {
    let exact = exact_methods(methods, results);
    if exact.is_empty() {
        "none".into()
    } else {
        exact.join(", ")
    }
}

pub fn figures(ctx: &Context) -> Draw<Vec<Figure>> {
    let methods = &ctx.options.methods;
    let mut figures = Vec::new();
    for scene in [
        BuiltinScene::Oscillator(Oscillator::new(1.0, 0.0)),
        BuiltinScene::Orbit(Orbit::default()),
    ] {
        let points: Vec<Vec<WorkPoint>> =
            methods.iter().map(|m| scene.work_precision(m, 1)).collect();
        figures.push(Figure {
            file: format!("work-precision-{}.svg", scene.name()),
            title: format!("Work–precision: {}", scene.name()),
            caption: format!(
                "Final position error after one period of the {} against the force evaluations spent, for twelve step sizes per \
                 method: lower left is better. A steeper line is a higher order; at equal cost the higher-order methods win by \
                 orders of magnitude once the error is small. Diverged runs are left out.",
                scene.name()
            ),
            svg: work_precision_svg(&scene, methods, &points)?,
        });
    }
    for scene in [
        BuiltinScene::Oscillator(Oscillator::new(1.0, 0.0)),
        BuiltinScene::Projectile(Projectile::default()),
    ] {
        let results: Vec<Convergence> = methods.iter().map(|m| scene.convergence(m)).collect();
        let orders: Vec<String> = results
            .iter()
            .filter_map(|r| r.order.map(|o| format!("{} {o:.2}", r.method)))
            .collect();
        let oscillator = scene.name() == "oscillator";
        figures.push(Figure {
            file: format!("convergence-{}.svg", scene.name()),
            title: format!("Convergence: {}", scene.name()),
            caption: format!(
                "Largest position error over the run against Δt (five halvings){}; the least-squares slope is the observed order: {}.{} \
                 Exact to round-off, so not drawn: {}.",
                if oscillator { ", from (x₀, v₀) = (1, 1), which excites every error term" } else { "" },
                if orders.is_empty() { "none".into() } else { orders.join(", ") },
                if oscillator { " Fox–Goodwin is second order although its period error is fourth order." } else { "" },
                exact_list(methods, &results)
            ),
            svg: convergence_svg(&scene, methods, &results)?,
        });
    }
    Ok(figures)
}
