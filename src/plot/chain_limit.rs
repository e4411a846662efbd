//! `chain-limit`: the largest stable Δt of a chain of N springs against N,
//! from the chain's own 2N × 2N amplification matrix, beside the
//! single-oscillator limit at its highest mode, Ω_stable/ω_max with
//! ω_max = 2√k·sin(Nπ/(2(N+1))) (a coupled linear system is as stable as
//! its stiffest mode: the step acts on each mode alone).

use rayon::prelude::*;

use super::series::{method_series, same_values, twin_style, twins};
use super::{Kind, Plot, PlotError, Request, phrase};
use crate::analysis::{Limit, LimitOptions, omega_stable};
use crate::figure::{Axis, Figure, Layer, Legend, Marker, Panel, Shape, Stroke, Swatch};
use crate::method::Method;
use crate::scene::{Chain, chain_step_limit};

/// The kind.
pub(super) const KIND: Kind = Kind {
    name: "chain-limit",
    summary: "the largest stable Δt of a chain of N springs (k = 1) against N, from its 2N × 2N amplification matrix, with the theory Ω_stable/ω_max",
    options: &["method", "tolerance"],
    build,
};

/// Chain lengths drawn.
pub const SIZES: [usize; 8] = [1, 2, 3, 4, 6, 8, 12, 16];

/// The theory's marker: an open ring would hide under the line, so a larger disc.
fn theory_marker(series: usize) -> Marker {
    Marker {
        shape: Shape::Circle,
        size: 6.0,
        ..Marker::series(series)
    }
}

/// The single-oscillator limit `omega` at the highest mode of a chain of `n`.
fn theory(omega: f64, n: usize) -> f64 {
    omega / Chain::new(n, 1.0, 0.0).force.highest_mode(n)
}

/// A method with a finite, positive Ω_stable and its series.
type Finite<'a> = (&'a Method, f64, usize);

/// The largest stable Δt of each chain of [`SIZES`] under `method`, against N.
fn chain_limits(method: &Method, options: &LimitOptions) -> Vec<(f64, f64)> {
    SIZES
        .iter()
        .map(|&n| {
            let dt = chain_step_limit(method, &Chain::new(n, 1.0, 0.0), options)
                .value()
                .unwrap_or(f64::NAN);
            (n as f64, dt)
        })
        .collect()
}

/// The panel of each method's measured limits (lines) and the theory (dots),
/// and the legend of the lines.
fn chart(finite: &[Finite<'_>], measured: &[Vec<(f64, f64)>]) -> (Panel, Legend) {
    let mut panel = Panel::chart(
        Axis::linear("N particles").from(0.0),
        Axis::linear("Δt limit").from(0.0),
    );
    let mut legend = Legend::titled("Method");
    let ys: Vec<Vec<f64>> = measured
        .iter()
        .map(|pts| pts.iter().map(|p| p.1).collect())
        .collect();
    let same = twins(&ys, |a, b| same_values(a, b));
    for (((m, w, s), points), twin) in finite.iter().zip(measured).zip(&same) {
        let (stroke, label) = twin_style(
            Stroke::series(*s),
            &m.name(),
            twin.map(|t| finite[t].0.name()).as_deref(),
        );
        panel = panel
            .with(Layer::Points {
                points: SIZES.iter().map(|&n| (n as f64, theory(*w, n))).collect(),
                marker: theory_marker(*s),
                label: format!("{} theory", m.name()),
            })
            .with(Layer::line_with_markers(
                points.clone(),
                stroke,
                Marker {
                    size: 2.5,
                    ..Marker::series(*s)
                },
                m.name(),
            ));
        legend = legend.entry(label, Swatch::Line(stroke, None));
    }
    if !finite.is_empty() {
        legend = legend.entry(
            "Ω_stable / ω_max (theory)",
            Swatch::Marker(Marker::of(Shape::Circle)),
        );
    }
    (panel, legend)
}

/// The largest relative gap between the measured limits and the theory.
fn worst_gap(finite: &[Finite<'_>], measured: &[Vec<(f64, f64)>]) -> f64 {
    finite
        .iter()
        .zip(measured)
        .flat_map(|((_, w, _), pts)| {
            SIZES
                .iter()
                .zip(pts)
                .map(move |(&n, (_, dt))| ((dt - theory(*w, n)) / theory(*w, n)).abs())
        })
        .fold(0.0, f64::max)
}

/// The caption: what the lines and dots are, how well they agree (`worst`),
/// and the methods left out as stable or unstable for every Δt.
fn caption(drawn: &[String], worst: f64, unconditional: &[String], unstable: &[String]) -> String {
    let mut caption = if drawn.is_empty() {
        "No method drawn has a finite, positive oscillation limit, so no chain has one either."
            .to_string()
    } else {
        format!(
            "Lines: the largest stable Δt of the whole chain of N unit masses and springs k = 1, from the eigenvalues \
             (QR iteration) of its 2N × 2N amplification matrix, for {}. Dots: the single-oscillator limit at the chain's \
             highest mode, Ω_stable/ω_max with ω_max = 2√k·sin(Nπ/(2(N+1))). They agree to a relative {worst:.1e}: a \
             coupled system is as stable as its stiffest mode.",
            phrase(drawn)
        )
    };
    if !unconditional.is_empty() {
        caption.push_str(&format!(
            " Not drawn, stable for every Δt: {}.",
            phrase(unconditional)
        ));
    }
    if !unstable.is_empty() {
        caption.push_str(&format!(
            " Not drawn, unstable for every Δt: {}.",
            phrase(unstable)
        ));
    }
    caption
}

/// `legend` with the methods drawn without a line: those stable and those
/// unstable for every Δt.
fn unlined(mut legend: Legend, unconditional: &[String], unstable: &[String]) -> Legend {
    for (names, why) in [
        (unconditional, "No line, stable for every Δt:"),
        (unstable, "No line, unstable for every Δt:"),
    ] {
        if !names.is_empty() {
            legend = legend.entry(why, Swatch::Blank);
        }
        for n in names {
            legend = legend.entry(format!("  {n}"), Swatch::Blank);
        }
    }
    legend
}

fn build(request: &Request) -> Result<Plot, PlotError> {
    let methods = request.methods_or(Method::seed);
    // A coarser scan than the default: each point is a 2N × 2N eigenproblem,
    // and the explicit methods drawn are stable on one interval [0, Ω_stable)
    // of the imaginary axis, so no band can be stepped over.
    let options = LimitOptions {
        max: 10.0,
        ladder_start: 1e-2,
        ladder_ratio: 1.25,
        tolerance: request.tolerance,
    };
    let single = LimitOptions {
        tolerance: request.tolerance,
        ..LimitOptions::default()
    };
    let limits: Vec<Limit> = methods
        .par_iter()
        .map(|m| omega_stable(m, &single))
        .collect();
    let series = method_series(&methods);
    let finite: Vec<Finite<'_>> = methods
        .iter()
        .zip(&limits)
        .zip(&series)
        .filter_map(|((m, l), s)| l.value().filter(|w| *w > 0.0).map(|w| (m, w, *s)))
        .collect();
    let measured: Vec<Vec<(f64, f64)>> = finite
        .par_iter()
        .map(|(m, _, _)| chain_limits(m, &options))
        .collect();
    let (panel, legend) = chart(&finite, &measured);
    let drawn: Vec<String> = finite.iter().map(|(m, _, _)| m.name()).collect();
    let left_out = |pick: fn(&Limit) -> bool| -> Vec<String> {
        methods
            .iter()
            .zip(&limits)
            .filter(|(_, l)| pick(l))
            .map(|(m, _)| m.name())
            .collect()
    };
    let unconditional = left_out(|l| *l == Limit::Unbounded);
    let unstable = left_out(|l| *l == Limit::Finite(0.0));
    // Named in the legend too, so that the caption names nothing the legend lacks.
    let legend = unlined(legend, &unconditional, &unstable);
    let caption = caption(
        &drawn,
        worst_gap(&finite, &measured),
        &unconditional,
        &unstable,
    );
    let figure =
        Figure::single("Chain of N springs (k = 1): largest stable Δt", panel).legend(legend);
    Ok(Plot {
        title: "Chain: stability limit against N".into(),
        caption,
        figure,
        size: (1000, 680),
    })
}
