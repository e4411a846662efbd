//! `decay`: the damping test equation `a = −D·v`. One step multiplies the
//! velocity by `r(δ)`, `δ = Δt·D` (the exact factor is `e^(−δ)`); the decay
//! is stable while `|r| ≤ 1` and monotone while `0 ≤ r ≤ 1`.

use crate::math;
use rayon::prelude::*;

use super::series::{
    Curve, PAST_LIMIT_DASH, curve_layers, limit_along, method_series, samples, short, value_at,
};
use super::{Kind, Plot, PlotError, Request, phrase};
use crate::analysis::internals::velocity_decay;
use crate::analysis::{Limit, LimitOptions, delta_monotone, delta_stable};
use crate::figure::{Axis, Figure, Ink, Layer, Legend, Marker, Panel, Shape, Stroke, Swatch};
use crate::method::Method;

/// The kind.
pub(super) const KIND: Kind = Kind {
    name: "decay",
    summary: "the velocity factor r(δ) of one step on a = −Dv against δ = Δt·D, with the stable (|r| ≤ 1) and monotone (0 ≤ r ≤ 1) bands and each method's limits",
    options: &["method", "delta-max", "tolerance"],
    build,
};

/// The δ range drawn when none is asked for.
const DEFAULT_MAX: f64 = 4.0;

/// Samples per curve.
const SAMPLES: usize = 600;

/// The vertical range shows the bands whole and at most this far past them:
/// past `|r| = 2` every curve is far outside the stable band, dotted, and
/// would only squeeze the bands.
const R_SHOWN: f64 = 2.0;

/// The exact factor's line: wide and grey under the curves, a stroke no
/// method's curve has in any theme (print dashes the curves, not this).
const EXACT_STROKE: Stroke = Stroke::solid(Ink::Muted, 6.0);

/// The monotone limit's marker.
fn monotone_marker(series: usize) -> Marker {
    Marker {
        shape: Shape::Circle,
        size: 4.5,
        ink: Ink::Series(series),
    }
}

/// A method's limits on `a = −Dv` (stable, monotone) and its curve `r(δ)`.
type Decay = (Limit, Limit, Vec<(f64, f64)>);

fn build(request: &Request) -> Result<Plot, PlotError> {
    let methods = request.methods_or(Method::seed);
    let hi = request.delta_max.unwrap_or(DEFAULT_MAX);
    let options = LimitOptions {
        tolerance: request.tolerance,
        ..LimitOptions::default()
    };
    let deltas = samples(0.0, hi, SAMPLES, false);
    let computed: Vec<Decay> = methods
        .par_iter()
        .map(|m| {
            let points = deltas.iter().map(|&d| (d, velocity_decay(m, d))).collect();
            (
                delta_stable(m, &options),
                delta_monotone(m, &options),
                points,
            )
        })
        .collect();
    let series = method_series(&methods);
    let names: Vec<String> = methods.iter().map(Method::name).collect();
    let curves: Vec<Curve> = names
        .iter()
        .zip(&computed)
        .zip(&series)
        .map(|((name, (stable, _, points)), s)| Curve {
            label: name.clone(),
            note: String::new(),
            series: *s,
            points: points.clone(),
            limit: limit_along(*stable, 1.0).filter(|d| *d < hi),
        })
        .collect();
    let (layers, legend) = curve_layers(&curves, Legend::titled("Method"));
    let marks = monotone_marks(&curves, &computed, hi);
    let marked = !marks.is_empty();
    let legend = band_legend(legend, marked);
    let exact: Vec<(f64, f64)> = deltas.iter().map(|&d| (d, math::exp(-d))).collect();
    let panel = Panel::chart(Axis::linear("δ = Δt·D").range(0.0, hi), r_axis(&computed))
        .with(Layer::Band {
            x: None,
            y: Some((-1.0, 1.0)),
            fill: Ink::BandLight,
        })
        .with(Layer::Band {
            x: None,
            y: Some((0.0, 1.0)),
            fill: Ink::BandAccent,
        })
        .with(Layer::line(exact, EXACT_STROKE, "exact e^(−δ)"))
        .with_all(layers)
        .with_all(marks);
    let dotted = curves.iter().any(|c| c.limit.is_some());
    let caption = caption(&names, &computed, dotted, marked);
    let title = "Velocity decay on a = −Dv: v₊ = r·v";
    Ok(Plot {
        title: title.into(),
        caption,
        figure: Figure::single(title, panel).legend(legend),
        size: (1000, 680),
    })
}

/// A mark on each curve where it leaves the monotone band, inside `δ < hi`.
fn monotone_marks(curves: &[Curve], computed: &[Decay], hi: f64) -> Vec<Layer> {
    let mut marks = Vec::new();
    for (c, (_, monotone, _)) in curves.iter().zip(computed) {
        let at = limit_along(*monotone, 1.0).filter(|d| *d < hi);
        if let (Some(d), Some(r)) = (at, value_at(&c.points, at)) {
            marks.push(Layer::mark((d, r), monotone_marker(c.series), ""));
        }
    }
    marks
}

/// `legend` with the monotone mark (when `marked`), the exact line and the bands.
fn band_legend(mut legend: Legend, marked: bool) -> Legend {
    if marked {
        legend = legend.entry(
            "leaves the monotone band (●)",
            Swatch::Marker(Marker {
                ink: Ink::Muted,
                ..monotone_marker(0)
            }),
        );
    }
    legend
        .entry("exact e^(−δ)", Swatch::Line(EXACT_STROKE, None))
        .entry("|r| ≤ 1: stable", Swatch::Fill(Ink::BandLight))
        .entry("0 ≤ r ≤ 1: monotone", Swatch::Fill(Ink::BandAccent))
}

/// The r axis: the curves' finite range, widened to show both bands whole
/// and cut at [`R_SHOWN`].
fn r_axis(computed: &[Decay]) -> Axis {
    let values = computed
        .iter()
        .flat_map(|(_, _, p)| p.iter().map(|q| q.1))
        .filter(|r| r.is_finite());
    let (lo, top) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
        (lo.min(r), hi.max(r))
    });
    Axis::linear("r(δ)").range(lo.clamp(-R_SHOWN, -1.05), top.clamp(1.05, R_SHOWN))
}

/// The caption: what the curves and bands mean, how curves are marked
/// (`dotted` past a stability limit, `marked` where they leave the monotone
/// band) and each method's limits.
fn caption(names: &[String], computed: &[Decay], dotted: bool, marked: bool) -> String {
    let limit_text = |l: &Limit| match l {
        Limit::Finite(v) => format!("δ = {}", short(*v, 4)),
        Limit::Unbounded => "every δ".into(),
    };
    let limits: Vec<String> = names
        .iter()
        .zip(computed)
        .map(|(n, (stable, monotone, _))| {
            format!(
                "{n} monotone to {}, stable to {}",
                limit_text(monotone),
                limit_text(stable)
            )
        })
        .collect();
    let past = PAST_LIMIT_DASH.name();
    let marking = match (dotted, marked) {
        (true, true) => format!(
            "Curves turn {past} past their stability limit (◆) and are marked where they leave the monotone band (●). "
        ),
        (true, false) => format!("Curves turn {past} past their stability limit (◆). "),
        (false, true) => "Curves are marked where they leave the monotone band (●). ".into(),
        (false, false) => String::new(),
    };
    format!(
        "The factor r by which one step multiplies the velocity under pure damping a = −Dv, for {}; the exact factor e^(−δ) \
         is the wide {} grey line under the curves. Inside the band 0 ≤ r ≤ 1 the decay is monotone; inside |r| ≤ 1 it is stable, and below 0 it flips \
         sign each step. {marking}Limits: {}.",
        phrase(names),
        EXACT_STROKE.dash.name(),
        limits.join("; ")
    )
}
