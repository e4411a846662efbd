//! `trajectory`: the path each method takes on a scene, one panel per
//! method over the exact solution — the (x, y) plane at equal scale for a
//! scene in two dimensions (the orbit's ellipse, the projectile's parabola),
//! the phase portrait (x, v) for one degree of freedom.

use rayon::prelude::*;

use super::series::{decimals4, method_series};
use super::{Kind, Plot, PlotError, Request, phrase};
use crate::figure::{Axis, Figure, Ink, Layer, Legend, Marker, Panel, Shape, Stroke, Swatch};
use crate::method::Method;
use crate::scene::{BuiltinScene, Orbit, Sample, Sampling};

/// The kind.
pub(super) const KIND: Kind = Kind {
    name: "trajectory",
    summary: "each method's path on a scene over the exact one: the (x, y) plane at equal scale (orbit, projectile), the phase portrait (x, v) for one degree of freedom",
    options: &["method", "scene", "dt", "t-end"],
    build,
};

/// Points kept per method's path, at most.
const PATH_POINTS: usize = 1000;

/// Samples of the exact solution per [`BuiltinScene::study_time`].
const EXACT_PER_PERIOD: usize = 240;

/// Periods drawn when no end is asked for (periodic scenes).
const PERIODS: f64 = 5.0;

/// The exact path's stroke: a wide light band under the methods' lines, so
/// that a path on it stays visible and no series colour is mistaken for it.
const EXACT: Stroke = Stroke::solid(Ink::BandAccent, 6.0);

/// The marker on each path's first point.
const START: Marker = Marker::new(Shape::Square, 4.0, Ink::Foreground);

/// The marker on the orbit's centre of attraction.
const CENTRE: Marker = Marker::new(Shape::Circle, 5.0, Ink::Foreground);

/// Panels per row, at most.
const COLUMNS: usize = 4;

/// What a panel shows of the state.
#[derive(Clone, Copy, PartialEq)]
enum View {
    /// Position components 0 and 1, equal scale.
    Plane,
    /// Position and velocity of one degree of freedom.
    Phase,
}

impl View {
    /// The view of `scene`: the plane for two position components, the
    /// phase portrait for one; an error for any other count.
    fn of(scene: &BuiltinScene) -> Result<View, PlotError> {
        let (x0, _) = scene.initial_state();
        match x0.len() {
            1 => Ok(View::Phase),
            2 => Ok(View::Plane),
            n => Err(PlotError(format!(
                "trajectory draws a scene with one or two position components, and {scene} has {n}: choose --scene projectile, oscillator, damped or orbit"
            ))),
        }
    }

    fn point(self, x: &[f64], v: &[f64]) -> (f64, f64) {
        match self {
            View::Plane => (x[0], x[1]),
            View::Phase => (x[0], v[0]),
        }
    }

    /// The labels of the horizontal and vertical axes.
    fn labels(self) -> (&'static str, &'static str) {
        match self {
            View::Plane => ("x", "y"),
            View::Phase => ("x", "v = dx/dt"),
        }
    }
}

/// What every panel shares: the view, the window and the exact path.
struct Frame {
    /// What each panel shows of the state.
    view: View,
    /// The exact path with a margin, when the scene has an exact solution.
    window: Option<((f64, f64), (f64, f64))>,
    /// The exact path as drawn, when the scene has an exact solution.
    exact: Option<Vec<(f64, f64)>>,
    /// The scene is the orbit, whose centre of attraction is drawn.
    orbit: bool,
}

impl Frame {
    /// The panel of `method`'s path `trace`, drawn in series `series`.
    fn panel(&self, method: &Method, trace: &Trace, series: usize) -> Panel {
        let path: Vec<(f64, f64)> = trace
            .x
            .iter()
            .zip(&trace.v)
            .map(|(x, v)| self.view.point(x, v))
            .collect();
        let axis = |label: &str, range: Option<(f64, f64)>| match range {
            Some((lo, hi)) => Axis::linear(label).range(lo, hi),
            None => Axis::linear(label),
        };
        let (x_label, y_label) = self.view.labels();
        let mut panel = Panel::chart(
            axis(x_label, self.window.map(|w| w.0)),
            axis(y_label, self.window.map(|w| w.1)),
        )
        .titled(method.name());
        if self.view == View::Plane {
            panel = panel.equal_scale();
        }
        if let Some(e) = &self.exact {
            panel = panel.with(Layer::line(e.clone(), EXACT, "exact solution"));
        }
        if self.orbit {
            panel = panel.with(Layer::Points {
                points: vec![(0.0, 0.0)],
                marker: CENTRE,
                label: "centre of attraction".into(),
            });
        }
        let first = path[0];
        panel
            .with(Layer::line(
                path,
                Stroke::series(series).width(1.5),
                method.name(),
            ))
            .with(Layer::Points {
                points: vec![first],
                marker: START,
                label: "start".into(),
            })
    }

    /// The legend: each method's line, then the exact path and the markers.
    fn legend(&self, methods: &[Method], series: &[usize]) -> Legend {
        let mut legend = Legend::titled("Method");
        for (m, s) in methods.iter().zip(series) {
            legend = legend.entry(m.name(), Swatch::Line(Stroke::series(*s).width(1.5), None));
        }
        if self.exact.is_some() {
            legend = legend.entry("exact solution", Swatch::Line(EXACT, None));
        }
        legend = legend.entry("start", Swatch::Marker(START));
        if self.orbit {
            legend = legend.entry("centre of attraction", Swatch::Marker(CENTRE));
        }
        legend
    }
}

/// The step and the end of the run: those asked for, else the scene's.
fn step_and_end(request: &Request, scene: &BuiltinScene) -> (f64, f64) {
    let dt = request.dt.unwrap_or(match scene {
        // Coarse enough that forward and backward Euler visibly spiral.
        BuiltinScene::Orbit(_) => 0.02,
        _ => scene.default_dt(),
    });
    let period = scene.study_time();
    let t_end = request.t_end.unwrap_or(match scene {
        BuiltinScene::Projectile(_) => period,
        _ => PERIODS * period,
    });
    (dt, t_end)
}

fn build(request: &Request) -> Result<Plot, PlotError> {
    let scene = request
        .scene
        .clone()
        .unwrap_or(BuiltinScene::Orbit(Orbit::default()));
    let methods = request.methods_or(Method::seed);
    let view = View::of(&scene)?;
    let (dt, t_end) = step_and_end(request, &scene);
    let steps = (t_end / dt).round().max(1.0) as usize;
    let every = steps.div_ceil(PATH_POINTS);
    let traces: Vec<Trace> = methods
        .par_iter()
        .map(|m| trace(&scene, m, dt, steps, every))
        .collect();
    let exact = exact_path(&scene, view, t_end, scene.study_time());
    // Every panel shows the same window: the exact path with a margin, so
    // that paths are compared at one scale and one that drifts away leaves it.
    let frame = Frame {
        view,
        window: exact.as_ref().map(|e| window(e, 0.25)),
        exact,
        orbit: matches!(scene, BuiltinScene::Orbit(_)),
    };
    let series = method_series(&methods);
    let panels: Vec<Panel> = methods
        .iter()
        .zip(&traces)
        .zip(&series)
        .map(|((m, tr), s)| frame.panel(m, tr, *s))
        .collect();
    let legend = frame.legend(&methods, &series);
    let names: Vec<String> = methods.iter().map(Method::name).collect();
    let t_shown = decimals4(steps as f64 * dt);
    let caption = caption(&scene, &frame, &names, &traces, dt, &t_shown);
    let columns = methods.len().clamp(1, COLUMNS);
    let rows = methods.len().div_ceil(columns).max(1);
    let figure_title = format!("{}, Δt = {dt}, to t = {t_shown}", scene_title(&scene));
    Ok(Plot {
        title: match &scene {
            BuiltinScene::Orbit(_) => "Orbit trajectories".to_string(),
            other => format!("Trajectories: {other}"),
        },
        caption,
        figure: Figure::grid(figure_title, panels, columns).legend(legend),
        size: (
            (340 * columns as u32 + 240).max(700),
            (300 * rows as u32 + 60).max(420),
        ),
    })
}

/// The scene as the figure's title names it.
fn scene_title(scene: &BuiltinScene) -> String {
    match scene {
        BuiltinScene::Orbit(o) => format!("Kepler orbit, e = {}", o.eccentricity),
        other => other.to_string(),
    }
}

/// The caption: the scene, the step and span, what the panels show, and
/// each method's energy change and why it stopped, where it did.
fn caption(
    scene: &BuiltinScene,
    frame: &Frame,
    names: &[String],
    traces: &[Trace],
    dt: f64,
    t_shown: &str,
) -> String {
    let energy: Vec<String> = names
        .iter()
        .zip(traces)
        .filter_map(|(n, tr)| {
            let (e0, e1) = (tr.energy[0], *tr.energy.last()?);
            (e0.is_finite() && e1.is_finite() && e0 != 0.0)
                .then(|| format!("{n} {}", relative(e1 - e0, e0.abs())))
        })
        .collect();
    let stopped: Vec<String> = names
        .iter()
        .zip(traces)
        .filter_map(|(n, tr)| tr.stopped.as_ref().map(|why| format!("{n} stops: {why}")))
        .collect();
    let what = match frame.view {
        View::Plane => "the path in the (x, y) plane, equal scale on both axes",
        View::Phase => "the phase portrait (x, v)",
    };
    let what = if frame.exact.is_some() {
        format!("{what}, over the exact one (the wide light line)")
    } else {
        what.to_string()
    };
    let scene_text = match scene {
        BuiltinScene::Orbit(o) => format!(
            "The Kepler orbit of eccentricity {} (inverse-square gravity, period 2π)",
            o.eccentricity
        ),
        other => format!("The {other} scene"),
    };
    let mut caption = format!(
        "{scene_text}, stepped with Δt = {dt} to t = {t_shown}: for each of {}, {what}, in one window for every panel (paths \
         that leave it are cut at its edge).",
        phrase(names),
    );
    if !energy.is_empty() {
        caption.push_str(&format!(
            " Energy at the end relative to the start: {}.",
            energy.join(", ")
        ));
    }
    if !stopped.is_empty() {
        caption.push_str(&format!(" {}.", stopped.join("; ")));
    }
    caption
}

/// The exact solution over `[0, t_end]` as drawn by `view` — one period when
/// the motion returns to its start after one (a closed path drawn once).
fn exact_path(
    scene: &BuiltinScene,
    view: View,
    t_end: f64,
    period: f64,
) -> Option<Vec<(f64, f64)>> {
    let start = scene.exact_state(0.0)?;
    let closes = scene.exact_state(period).is_some_and(|(x, v)| {
        let gap = x
            .iter()
            .zip(&start.0)
            .chain(v.iter().zip(&start.1))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        gap <= 1e-9
            * (1.0
                + start
                    .0
                    .iter()
                    .chain(&start.1)
                    .map(|c| c.abs())
                    .fold(0.0, f64::max))
    });
    let span = if closes { period.min(t_end) } else { t_end };
    let n = ((span / period) * EXACT_PER_PERIOD as f64)
        .ceil()
        .clamp(2.0, 4000.0) as usize;
    (0..=n)
        .map(|i| {
            let (x, v) = scene.exact_state(span * i as f64 / n as f64)?;
            Some(view.point(&x, &v))
        })
        .collect()
}

/// The extent of `points`, each side widened by `margin` of its span.
fn window(points: &[(f64, f64)], margin: f64) -> ((f64, f64), (f64, f64)) {
    let extent = |pick: fn(&(f64, f64)) -> f64| {
        let (lo, hi) = points
            .iter()
            .map(pick)
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        let pad = margin * (hi - lo).max(1e-9 * hi.abs().max(1.0));
        (lo - pad, hi + pad)
    };
    (extent(|p| p.0), extent(|p| p.1))
}

/// A relative change as a signed percentage (or in scientific notation when small).
fn relative(change: f64, of: f64) -> String {
    let r = change / of;
    if r.abs() >= 1e-3 {
        format!("{:+.1} %", 100.0 * r).replace('-', "−")
    } else if r == 0.0 {
        "±0".into()
    } else {
        format!("{r:+.1e}").replace('-', "−")
    }
}

/// The observed states of a run, as drawn.
struct Trace {
    /// Positions, component by component, at each kept sample.
    x: Vec<Vec<f64>>,
    /// Velocities, likewise.
    v: Vec<Vec<f64>>,
    /// The scene's energy at each kept sample (NaN where it has none).
    energy: Vec<f64>,
    /// Why the run stopped before its last step, if it did.
    stopped: Option<String>,
}

/// Runs `steps` steps of `dt`, keeping the finite states sampled at the
/// start, every `every` steps and after the last step taken.
fn trace(scene: &BuiltinScene, method: &Method, dt: f64, steps: usize, every: usize) -> Trace {
    let mut trace = Trace {
        x: Vec::new(),
        v: Vec::new(),
        energy: Vec::new(),
        stopped: None,
    };
    let mut sink = |s: &Sample<'_>| -> Result<(), std::convert::Infallible> {
        if s.x.iter().chain(s.v).all(|c| c.is_finite()) {
            trace.x.push(s.x.to_vec());
            trace.v.push(s.v.to_vec());
            trace.energy.push(s.energy.unwrap_or(f64::NAN));
        }
        Ok(())
    };
    let sampling = Sampling {
        every,
        sink: &mut sink,
    };
    let run = scene
        .run_sampled(method, dt, steps, &|_| {}, sampling)
        .unwrap_or_else(|never| match never {});
    trace.stopped = match (&run.step_error, run.diverged) {
        (Some(e), _) => Some(format!("a step failed at t = {:.4}: {e}", run.t)),
        (None, true) => Some(format!("it diverges by t = {:.4}", run.t)),
        (None, false) => None,
    };
    trace
}
