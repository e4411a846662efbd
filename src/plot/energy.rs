//! `energy`: the relative energy error `|E − E₀|/E₀` of a run against time,
//! on a log axis — a bounded oscillation (symplectic methods) against secular
//! drift — with, on the oscillator, the bound implied by a quadratic form the
//! step conserves exactly. Any scene with an energy; runs through the
//! time-series sampler ([`crate::scene::run_sampled`]), reduced to the largest
//! error per stretch of steps as they are taken.

use std::convert::Infallible;

use rayon::prelude::*;

use super::series::{Curve, Envelope, curve_layers, method_series, short};
use super::{Kind, Plot, PlotError, Request, phrase};
use crate::analysis::conserved_form_energy_bound;
use crate::figure::{Axis, Dash, Figure, Ink, Layer, Legend, Marker, Panel, Shape, Stroke, Swatch};
use crate::method::Method;
use crate::scene::{BuiltinScene, Oscillator, Sample, Sampling, Scene, steps_to};

/// The kind.
pub(super) const KIND: Kind = Kind {
    name: "energy",
    summary: "relative energy error |E − E₀|/E₀ against time (in periods where the scene has one) on --scene (default the oscillator, 100 periods at Ω = 0.1), log axis; on the oscillator, the bound of a quadratic form the step conserves",
    options: &["method", "scene", "dt", "t-end"],
    build,
};

/// How long a run lasts without `--t-end`: this many periods (or study spans
/// of a scene without a period).
pub const PERIODS: f64 = 100.0;

/// The most points per curve: about one per pixel column at the default size.
const BUCKETS: usize = 800;

/// The dash of a conserved form's bound; the caption names it from here.
pub const BOUND_DASH: Dash = Dash::Dashed;

/// A bound below this is round-off: the step conserves the energy itself.
const ROUND_OFF_BOUND: f64 = 1e-14;

/// The stroke of a bound: thin, in the foreground colour, over the curves
/// (an envelope that reaches its bound would hide a line in its own colour).
const BOUND_STROKE: Stroke = Stroke {
    ink: Ink::Foreground,
    width: 1.25,
    dash: BOUND_DASH,
};

/// One method's run, as drawn.
struct Trace {
    /// The largest error per stretch, against time in the axis' unit.
    points: Vec<(f64, f64)>,
    /// Where the run ended, in the axis' unit.
    end: f64,
    diverged: bool,
    step_error: Option<String>,
}

/// The scene asked for (the undamped oscillator by default); an error when
/// it has no energy.
fn scene_with_energy(request: &Request) -> Result<BuiltinScene, PlotError> {
    let scene = request
        .scene
        .clone()
        .unwrap_or(BuiltinScene::Oscillator(Oscillator::new(1.0, 0.0)));
    if !scene.has_energy() {
        return Err(PlotError(format!(
            "--scene {} has no energy to track: choose a scene with one",
            scene.name()
        )));
    }
    Ok(scene)
}

/// A horizontal line to `x_max` at each method's bound, where it has one.
fn bound_lines(bounds: &[Option<f64>], names: &[String], x_max: f64) -> Vec<Layer> {
    bounds
        .iter()
        .zip(names)
        .filter_map(|(bound, name)| {
            bound.map(|b| {
                Layer::line(
                    vec![(0.0, b), (x_max, b)],
                    BOUND_STROKE,
                    format!("{name}: bound from conserved Q"),
                )
            })
        })
        .collect()
}

/// An upward arrow in its series' ink.
fn arrow(ink: Ink) -> Marker {
    Marker {
        shape: Shape::ArrowUp,
        size: 6.0,
        ink,
    }
}

/// An arrow at the last point of each run that diverged.
fn divergence_marks(traces: &[Trace], series: &[usize]) -> Vec<Layer> {
    traces
        .iter()
        .zip(series)
        .filter_map(|(t, s)| match (t.diverged, t.points.last()) {
            (true, Some(last)) => Some(Layer::mark(*last, arrow(Ink::Series(*s)), "")),
            _ => None,
        })
        .collect()
}

/// Each method's error curve, in its series, under its name.
fn curves(names: &[String], traces: &[Trace], series: &[usize]) -> Vec<Curve> {
    names
        .iter()
        .zip(traces)
        .zip(series)
        .map(|((name, t), s)| Curve {
            label: name.clone(),
            note: String::new(),
            series: *s,
            points: t.points.clone(),
            limit: None,
        })
        .collect()
}

fn build(request: &Request) -> Result<Plot, PlotError> {
    let methods = request.methods_or(Method::seed);
    let scene = scene_with_energy(request)?;
    let period = scene.period();
    let dt = request.dt.unwrap_or_else(|| scene.default_dt());
    let t_end = request
        .t_end
        .unwrap_or_else(|| PERIODS * period.unwrap_or_else(|| scene.study_time()));
    let steps = steps_to(t_end, dt);
    let unit = period.unwrap_or(1.0);
    // At least a period per point: within a period the error of a bounded
    // method oscillates, and the envelope is what tells bounded from drifting.
    let per = steps
        .div_ceil(BUCKETS)
        .max(period.map_or(1, |p| (p / dt).ceil() as usize));
    let traces: Vec<Trace> = methods
        .par_iter()
        .map(|m| trace(&scene, m, dt, steps, per, unit))
        .collect();
    let series = method_series(&methods);
    let names: Vec<String> = methods.iter().map(Method::name).collect();
    let (layers, mut legend) =
        curve_layers(&curves(&names, &traces, &series), Legend::titled("Method"));
    // The span asked for (the run's whole steps may end a fraction of a step short).
    let x_max = t_end / unit;
    let bounds = bounds(&scene, &methods, dt);
    if bounds.iter().any(Option::is_some) {
        legend = legend.entry("bound from a conserved Q", Swatch::Line(BOUND_STROKE, None));
    }
    let marks = divergence_marks(&traces, &series);
    if !marks.is_empty() {
        legend = legend.entry("diverged there", Swatch::Marker(arrow(Ink::Muted)));
    }
    let x_label = if period.is_some() {
        "t / T (periods)"
    } else {
        "t"
    };
    let panel = Panel::chart(
        Axis::linear(x_label).range(0.0, x_max),
        Axis::log("|E − E₀| / E₀"),
    )
    .with_all(layers)
    .with_all(bound_lines(&bounds, &names, x_max))
    .with_all(marks);
    let step = step_text(&scene, dt);
    let span = match period {
        Some(_) => format!("over {} periods", short(x_max, 3)),
        None => format!("to t = {}", short(x_max, 3)),
    };
    let title = format!("Energy error {span} at {step} ({})", scene.name());
    let caption = caption(&names, &traces, &bounds, per, &scene, &step, period);
    Ok(Plot {
        title: title.clone(),
        caption,
        figure: Figure::single(title, panel).legend(legend),
        size: (1000, 680),
    })
}

/// Runs `method` on `scene`, keeping the largest error of each `per` steps.
fn trace(
    scene: &BuiltinScene,
    method: &Method,
    dt: f64,
    steps: usize,
    per: usize,
    unit: f64,
) -> Trace {
    let mut envelope = Envelope::new(per);
    let mut sink = |s: &Sample<'_>| -> Result<(), Infallible> {
        // The start has no error; a scene whose energy is 0 gives none.
        if s.step > 0 {
            envelope.push(s.t / unit, s.energy_error.unwrap_or(f64::NAN));
        }
        Ok(())
    };
    let sampling = Sampling {
        every: 1,
        sink: &mut sink,
    };
    let run = scene
        .run_sampled(method, dt, steps, &|_| {}, sampling)
        .unwrap_or_else(|never| match never {});
    Trace {
        points: envelope.finish(),
        end: run.t / unit,
        diverged: run.diverged,
        step_error: run.step_error,
    }
}

/// Each method's bound from a conserved quadratic form, where the scene is
/// the undamped oscillator (linear, so that the step is its amplification
/// matrix) and the step conserves one above round-off.
fn bounds(scene: &BuiltinScene, methods: &[Method], dt: f64) -> Vec<Option<f64>> {
    match scene {
        BuiltinScene::Oscillator(o) if o.force.d == 0.0 => methods
            .iter()
            .map(|m| {
                conserved_form_energy_bound(m, o.force.k, dt, o.initial())
                    .filter(|b| *b > ROUND_OFF_BOUND)
            })
            .collect(),
        _ => vec![None; methods.len()],
    }
}

/// The step as the title and caption say it: `Ω = Δt·√K` on the oscillator.
fn step_text(scene: &BuiltinScene, dt: f64) -> String {
    match scene {
        BuiltinScene::Oscillator(o) if o.force.d == 0.0 => {
            format!("Ω = Δt·√K = {}", short(dt * o.force.k.sqrt(), 4))
        }
        _ => format!("Δt = {}", short(dt, 4)),
    }
}

fn caption(
    names: &[String],
    traces: &[Trace],
    bounds: &[Option<f64>],
    per: usize,
    scene: &BuiltinScene,
    step: &str,
    period: Option<f64>,
) -> String {
    let at = |x: f64| match period {
        Some(_) => format!("t/T = {}", short(x, 3)),
        None => format!("t = {}", short(x, 3)),
    };
    let mut text = format!(
        "The largest relative energy error |E − E₀|/E₀ in each stretch of {per} steps, for {} on the {} scene at {step}: \
         a flat band is a bounded oscillation, a rising line secular drift.",
        phrase(names),
        scene.name()
    );
    let listed: Vec<String> = names
        .iter()
        .zip(bounds)
        .filter_map(|(n, b)| b.map(|b| format!("{n} {b:.2e}")))
        .collect();
    if !listed.is_empty() {
        text.push_str(&format!(
            " Thin {} lines: the bound implied by a quadratic form Q that the step conserves exactly (GᵀQG = Q, solved for), \
             which the error cannot leave: {}.",
            BOUND_DASH.name(),
            phrase(&listed)
        ));
    }
    let diverged: Vec<String> = names
        .iter()
        .zip(traces)
        .filter(|(_, t)| t.diverged)
        .map(|(n, t)| format!("{n} at {}", at(t.end)))
        .collect();
    if !diverged.is_empty() {
        text.push_str(&format!(
            " Diverged (the energy left 10⁶·E₀, or the state overflowed), drawn until then and marked ↑: {}.",
            phrase(&diverged)
        ));
    }
    let failed: Vec<String> = names
        .iter()
        .zip(traces)
        .filter_map(|(n, t)| {
            t.step_error
                .as_ref()
                .map(|e| format!("{n} at {} ({e})", at(t.end)))
        })
        .collect();
    if !failed.is_empty() {
        text.push_str(&format!(
            " A step failed, drawn until then: {}.",
            phrase(&failed)
        ));
    }
    text
}
