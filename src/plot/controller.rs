//! `controller`: an adaptive controller on a stiff damper, held at the
//! stability limit the analysis predicts.
//!
//! On x'' = −Kx − Dv with D² ≫ K the fast mode e^(−Dt) is gone after a few
//! 1/D, and accuracy alone would then allow steps of the slow time scale D/K.
//! An explicit method's step multiplies the fast mode's remnant by R(−Δt·D),
//! which grows once Δt·D passes δ_stable (the end of R's real stability
//! interval); the error estimate sees it and the controller steps back, so
//! the accepted Δt·D settles at δ_stable (Hairer and Wanner, *Solving ODEs
//! II*, §IV.2, "stiffness detected by the step size control").

use rayon::prelude::*;

use super::series::{method_series, shape_name};
use super::{Kind, Plot, PlotError, Request, phrase};
use crate::analysis::{LimitOptions, limits};
use crate::figure::{Axis, Dash, Figure, Ink, Layer, Legend, Marker, Panel, Shape, Stroke, Swatch};
use crate::method::{Integrator, Method, Tableau, parse_tableau};
use crate::scene::{AdaptiveOptions, BuiltinScene, Oscillator, StepRecord};

/// The kind.
pub(super) const KIND: Kind = Kind {
    name: "controller",
    summary: "an adaptive controller's accepted Δt·D against t on a stiff damper (default K = 1, D = 1000 over 2 s), each method's stability limit δ_stable drawn",
    options: &["method", "scene", "t-end", "tolerance"],
    build,
};

/// RK4 with a first-same-as-last fifth stage and a third-order embedded solution.
const RK4_EMBEDDED: &str = include_str!("../../examples/methods/rk4-embedded.toml");

/// The stiff damper drawn by default: `K = 1`, `D = 1000`, over 2 s.
const STIFF: (f64, f64, f64) = (1.0, 1000.0, 2.0);

/// The controller's tolerances.
const RTOL: f64 = 1e-6;
const ATOL: f64 = 1e-9;

/// After this many time constants 1/D of the fast mode, e^(−Dt) is below
/// round-off: the steps from then on are the settled ones.
const SETTLED_AFTER: f64 = 100.0;

/// The rejected steps' marker.
const REJECTED: Shape = Shape::Triangle;

/// The methods drawn when none are named: dopri5, bs3 and RK4(3) from
/// examples/methods/rk4-embedded.toml.
pub fn default_methods() -> Vec<Method> {
    let rk4: Tableau = parse_tableau(RK4_EMBEDDED, "examples/methods/rk4-embedded.toml")
        .expect("the committed example parses");
    vec![
        Method::Dopri5,
        Method::Bs3,
        Method::Tableau(std::sync::Arc::new(rk4)),
    ]
}

/// One method's run: its steps and the analysis' limit.
struct Held {
    method: Method,
    history: Vec<StepRecord>,
    /// `None`: stable for every Δt·D.
    delta_stable: Option<f64>,
    /// The median accepted Δt·D once settled.
    median: f64,
}

fn build(request: &Request) -> Result<Plot, PlotError> {
    let (k, d) = match &request.scene {
        None => (STIFF.0, STIFF.1),
        Some(BuiltinScene::Oscillator(o)) if o.force.d > 0.0 => (o.force.k, o.force.d),
        Some(other) => {
            return Err(PlotError(format!(
                "controller draws Δt·D on a damped oscillator, not on {}: give --scene damped --k K --d D (default K = 1, D = 1000)",
                other.name()
            )));
        }
    };
    let t_end = request.t_end.unwrap_or(STIFF.2);
    let methods = request.methods_or(default_methods);
    if let Some(m) = methods.iter().find(|m| m.embedded_order().is_none()) {
        return Err(PlotError(format!(
            "-m {m}: {m} has no embedded error estimate to control its steps: choose dopri5, dop853, bs3 or a tableau file with b_embedded (e.g. rk:examples/methods/rk4-embedded.toml)"
        )));
    }
    let scene = BuiltinScene::Oscillator(Oscillator::new(k, d));
    let options = AdaptiveOptions::new(RTOL, ATOL, t_end);
    let limit_options = LimitOptions {
        tolerance: request.tolerance,
        ..LimitOptions::default()
    };
    let settle = SETTLED_AFTER / d;
    let held: Vec<Held> = methods
        .par_iter()
        .map(|method| {
            let (_, history) = scene
                .run_adaptive(method, &options)
                .map_err(|e| PlotError(format!("{method}: {e}")))?;
            let delta_stable = limits(method, &limit_options)
                .delta_stable
                .value()
                .filter(|v| *v > 0.0);
            let median = settled_median(&history, d, settle, t_end);
            Ok(Held {
                method: method.clone(),
                history,
                delta_stable,
                median,
            })
        })
        .collect::<Result<_, PlotError>>()?;
    Ok(figure(&held, k, d, t_end, settle))
}

/// The steps the controller chose: accepted, after t = 0 (the first is the
/// starting estimate) and before the last (cut to end at `t_end`).
fn chosen(history: &[StepRecord], t_end: f64) -> impl Iterator<Item = &StepRecord> {
    history
        .iter()
        .filter(move |s| s.accepted && s.t > 0.0 && s.t + s.dt < t_end)
}

/// The median accepted `Δt·D` after `settle`.
fn settled_median(history: &[StepRecord], d: f64, settle: f64, t_end: f64) -> f64 {
    let mut settled: Vec<f64> = chosen(history, t_end)
        .filter(|s| s.t > settle)
        .map(|s| s.dt * d)
        .collect();
    settled.sort_by(f64::total_cmp);
    settled.get(settled.len() / 2).copied().unwrap_or(f64::NAN)
}

/// The top of the frame: above every accepted step and every limit.
fn frame_top(held: &[Held], accepted: &[Vec<(f64, f64)>]) -> f64 {
    let top = accepted
        .iter()
        .flatten()
        .map(|p| p.1)
        .chain(held.iter().filter_map(|h| h.delta_stable))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
        * 1.1;
    if top > 0.0 { top } else { 1.0 }
}

/// The dashed line of a method's δ_stable, in series `i`.
fn limit_stroke(i: usize) -> Stroke {
    Stroke::series(i).dashed(Dash::Dashed).width(1.5)
}

/// One method's layers in series `i`: its limit, its accepted steps
/// `points`, and its rejected steps (arrows on the edge above `top`).
fn method_layers(h: &Held, points: &[(f64, f64)], i: usize, d: f64, top: f64) -> Vec<Layer> {
    let mut layers = Vec::new();
    if let Some(limit) = h.delta_stable {
        layers.push(Layer::HLine {
            y: limit,
            stroke: limit_stroke(i),
        });
    }
    layers.push(Layer::line(
        points.to_vec(),
        Stroke::series(i),
        h.method.name(),
    ));
    let marker = Marker {
        shape: REJECTED,
        size: 5.0,
        ink: Ink::Series(i),
    };
    let rejected: Vec<(f64, f64)> = h
        .history
        .iter()
        .filter(|s| !s.accepted && s.t > 0.0)
        .map(|s| (s.t, s.dt * d))
        .collect();
    layers.push(Layer::Points {
        points: rejected.iter().copied().filter(|p| p.1 <= top).collect(),
        marker,
        label: format!("{} rejected steps", h.method.name()),
    });
    layers.extend(
        rejected
            .iter()
            .filter(|p| p.1 > top)
            .map(|p| Layer::mark((p.0, f64::INFINITY), marker, "")),
    );
    layers
}

fn figure(held: &[Held], k: f64, d: f64, t_end: f64, settle: f64) -> Plot {
    let methods: Vec<Method> = held.iter().map(|h| h.method.clone()).collect();
    let series = method_series(&methods);
    let accepted: Vec<Vec<(f64, f64)>> = held
        .iter()
        .map(|h| chosen(&h.history, t_end).map(|s| (s.t, s.dt * d)).collect())
        .collect();
    // The frame holds every accepted step and every limit; rejected steps above it are arrows on its edge.
    let top = frame_top(held, &accepted);
    let mut layers = Vec::new();
    let mut legend = Legend::titled("Method (settled Δt·D)");
    for ((h, points), &i) in held.iter().zip(&accepted).zip(&series) {
        layers.extend(method_layers(h, points, i, d, top));
        legend = legend.entry(
            format!("{} ({:.4})", h.method.name(), h.median),
            Swatch::Line(Stroke::series(i), None),
        );
    }
    let reference = Stroke {
        ink: Ink::Foreground,
        ..limit_stroke(0)
    };
    legend = legend
        .entry("δ_stable (steplab limits)", Swatch::Line(reference, None))
        .entry("rejected step", Swatch::Marker(Marker::of(REJECTED)));
    let t_first = accepted
        .iter()
        .flatten()
        .map(|p| p.0)
        .fold(f64::INFINITY, f64::min);
    let x_axis = if t_first.is_finite() {
        Axis::log("t (s)").to(t_end)
    } else {
        Axis::log("t (s)")
    };
    let panel =
        Panel::chart(x_axis, Axis::linear("accepted Δt·D").range(0.0, top)).with_all(layers);
    let title = "Adaptive steps held at the stability limit";
    Plot {
        title: "Adaptive steps limited by stability, not accuracy".into(),
        caption: caption(held, k, d, t_end, settle),
        figure: Figure::single(title, panel).legend(legend),
        size: (1000, 680),
    }
}

fn caption(held: &[Held], k: f64, d: f64, t_end: f64, settle: f64) -> String {
    let names: Vec<String> = held.iter().map(|h| h.method.name()).collect();
    let limited: Vec<String> = held
        .iter()
        .filter_map(|h| {
            h.delta_stable.map(|l| {
                format!(
                    "{} {:.5} against δ_stable {l:.5}",
                    h.method.name(),
                    h.median
                )
            })
        })
        .collect();
    let unbounded: Vec<String> = held
        .iter()
        .filter(|h| h.delta_stable.is_none())
        .map(|h| format!("{} {:.5}", h.method.name(), h.median))
        .collect();
    let mut s = format!(
        "{} run adaptively (rtol {RTOL:e}, atol {ATOL:e}, PI controller) on the damped oscillator with K = {k}, D = {d} over \
         {t_end} s: accepted Δt·D against t (the last step, cut to end at t = {t_end}, left out), rejected steps as {} \
         (an arrow on the top edge where one is above the frame). The fast mode e^(−Dt) is gone after a few 1/D = {} s and \
         the solution is then smooth enough for much longer steps.",
        phrase(&names),
        shape_name(REJECTED),
        1.0 / d
    );
    if !limited.is_empty() {
        s += &format!(
            " Yet each explicit controller settles on the dashed line of its method's δ_stable from `steplab limits` \
             (median accepted Δt·D after t = {settle}: {}): beyond it |R(−Δt·D)| > 1 amplifies the rounding-level remnant of \
             the stiff mode, the error estimate sees it grow and the controller steps back. No tolerance lets a method past \
             its stability limit.",
            phrase(&limited)
        );
    }
    if !unbounded.is_empty() {
        s += &format!(
            " Stable for every Δt·D, so without a line and free to take steps of the slow time scale (median after t = {settle}): {}.",
            phrase(&unbounded)
        );
    }
    s
}
