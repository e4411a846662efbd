//! Figure 5: phase-space area. An ensemble of nearby oscillator states (a
//! disc in (x, v)) is moved by each method's real step code; its area is
//! measured (shoelace) and compared with (det G)ⁿ.

use plotters::prelude::*;

use super::style::*;
use super::{Context, Figure};
use crate::analysis::amplification_matrix;
use crate::method::{Integrator, Method};
use crate::model::LinearForce;

/// The methods of the figure (those the report covers).
pub const METHODS: [&str; 5] = [
    "forward-euler",
    "backward-euler",
    "symplectic-euler",
    "rk4",
    "trapezoidal",
];
/// Time step on x'' = −x (Ω = 0.25).
pub const DT: f64 = 0.25;
/// Steps at which the ensemble is drawn (t = 0 … 6, about one period).
pub const SNAPSHOTS: [usize; 5] = [0, 6, 12, 18, 24];
/// Points on the disc boundary, its centre and radius.
const POINTS: usize = 64;
const CENTRE: (f64, f64) = (1.0, 0.0);
const RADIUS: f64 = 0.2;
const RANGE: f64 = 2.4;

/// Area of a closed polygon, `½|Σ xᵢyᵢ₊₁ − xᵢ₊₁yᵢ|`.
pub fn shoelace(p: &[(f64, f64)]) -> f64 {
    let n = p.len();
    0.5 * (0..n)
        .map(|i| p[i].0 * p[(i + 1) % n].1 - p[(i + 1) % n].0 * p[i].1)
        .sum::<f64>()
        .abs()
}

/// The ensemble (x, v) polygon after each snapshot's number of steps.
pub fn ensemble(method: &Method) -> Vec<Vec<(f64, f64)>> {
    let force = LinearForce::spring(1.0, 0.0);
    let mut states: Vec<_> = (0..POINTS)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / POINTS as f64;
            method.start(
                &force,
                CENTRE.0 + RADIUS * a.cos(),
                CENTRE.1 + RADIUS * a.sin(),
                0.0,
                DT,
            )
        })
        .collect();
    let mut out = Vec::new();
    let mut done = 0;
    for &n in &SNAPSHOTS {
        for s in states.iter_mut() {
            for _ in done..n {
                method
                    .step(&force, s, DT)
                    .expect("a linear step cannot fail");
            }
        }
        done = n;
        out.push(
            states
                .iter()
                .map(|s| method.observe(&force, s, DT))
                .collect(),
        );
    }
    out
}

/// `(n, measured area / initial area, (det G)ⁿ)` per snapshot.
pub fn area_ratios(method: &Method) -> Vec<(usize, f64, f64)> {
    let det = amplification_matrix(method, DT, 0.0).map_or(f64::NAN, |g| g.det());
    let polygons = ensemble(method);
    let a0 = shoelace(&polygons[0]);
    SNAPSHOTS
        .iter()
        .zip(&polygons)
        .map(|(n, p)| (*n, shoelace(p) / a0, det.powi(*n as i32)))
        .collect()
}

pub fn figures(ctx: &Context) -> Draw<Vec<Figure>> {
    let methods = ctx.selected(&METHODS);
    if methods.is_empty() {
        return Ok(vec![]);
    }
    let mut summary = Vec::new();
    let svg = render_svg((1500, 1040), &WHITE, |root| {
        let root = root.titled(
            "Phase-space area: a disc of states moved by each method (x'' = −x, Δt = 0.25)",
            font(TITLE),
        )?;
        let panels = root.split_evenly((2, 3));
        for (panel, method) in panels.iter().zip(&methods) {
            let colour = method_colour(method, &ctx.options.methods);
            let mut chart = plane(
                panel,
                Frame::Panel,
                &method.name(),
                ((-RANGE, RANGE), "x"),
                ((-RANGE, RANGE), "v"),
            )?;
            // The exact orbit of the disc's centre.
            chart.draw_series(LineSeries::new(
                (0..=200).map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / 200.0;
                    (a.cos(), -a.sin())
                }),
                RGBColor(190, 190, 190).stroke_width(1),
            ))?;
            for polygon in ensemble(method) {
                chart.draw_series([Polygon::new(polygon.clone(), colour.mix(0.25).filled())])?;
                let mut closed = polygon.clone();
                closed.push(polygon[0]);
                chart.draw_series([PathElement::new(closed, colour.stroke_width(2))])?;
            }
            let last = *area_ratios(method).last().expect("snapshots");
            chart.draw_series([Text::new(
                format!("n = {}: area × {:.4}", last.0, last.1),
                (-RANGE * 0.95, -RANGE * 0.78),
                font(LABEL),
            )])?;
            chart.draw_series([Text::new(
                format!("(det G)ⁿ = {:.4}", last.2),
                (-RANGE * 0.95, -RANGE * 0.92),
                font(LABEL),
            )])?;
            summary.push(format!(
                "{} × {:.4} (predicted {:.4})",
                method.name(),
                last.1,
                last.2
            ));
        }
        if let Some(panel) = panels.get(methods.len()) {
            let lines = [
                "The disc starts at (x, v) = (1, 0)",
                "with radius 0.2 and is drawn after",
                "0, 6, 12, 18 and 24 steps, every",
                "boundary point moved by the real step.",
                "",
                "Area is measured on the polygon",
                "(shoelace) and predicted as (det G)ⁿ:",
                "a linear step maps a polygon to a",
                "polygon, so the two agree exactly.",
            ];
            text_panel(panel, &lines)?;
        }
        Ok(())
    })?;
    Ok(vec![Figure {
        file: "phase-space-area.svg".into(),
        title: "Phase-space area".into(),
        caption: format!(
            "Nearby oscillator states moved by each method, as in the notes' phase-space plot: forward Euler spreads them \
             (area grows), backward Euler contracts them, symplectic Euler shears the disc but keeps its area. After 24 steps: {}.",
            summary.join("; ")
        ),
        svg,
    }])
}
