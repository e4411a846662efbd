//! `spectral-radius`, `period-error`, `phase-lag`, `damping`: what one step does to an
//! undamped oscillation x'' = −Kx, against Ω = Δt·√K or against the step in
//! periods Δt/T = Ω/2π (the structural-dynamics charts of Hilber, Hughes and
//! Taylor 1977 and Chung and Hulbert 1993), each curve drawn dotted past its
//! method's stability limit.

use rayon::prelude::*;

use super::series::{Curve, builtin_methods, curve_layers, limit_along, method_series, samples};
use super::{Kind, Plot, PlotError, Request, XQuantity, capitalised, phrase};
use crate::analysis::{Limit, LimitOptions, dispersion, omega_stable, rho_infinity, spectrum};
use crate::figure::{Axis, Figure, Ink, Layer, Legend, Marker, Panel, Shape, Stroke, Swatch};
use crate::method::Method;

/// The options the three kinds read.
const OPTIONS: &[&str] = &["method", "x", "omega-max", "tolerance"];

/// `spectral-radius`.
pub(super) const SPECTRAL_RADIUS: Kind = Kind {
    name: "spectral-radius",
    summary: "ρ(G) on x'' = −Kx against Ω (or --x dt/T on a log axis, with ρ∞ marked)",
    options: OPTIONS,
    build: |r| build(r, Quantity::SpectralRadius),
};

/// `period-error`.
pub(super) const PERIOD_ERROR: Kind = Kind {
    name: "period-error",
    summary: "relative period error of the principal pair against Ω (log–log, magnitudes) or Δt/T (period elongation, signed)",
    options: OPTIONS,
    build: |r| build(r, Quantity::PeriodError),
};

/// `phase-lag`.
pub(super) const PHASE_LAG: Kind = Kind {
    name: "phase-lag",
    summary: "phase lag Ω − θ of the principal pair per step against Ω (log–log, magnitudes), each curve labelled with its slope q + 1 (dispersion order q); every built-in by default",
    options: OPTIONS,
    build: |r| build(r, Quantity::PhaseLag),
};

/// `damping`.
pub(super) const DAMPING: Kind = Kind {
    name: "damping",
    summary: "algorithmic damping ratio −ln ρ/θ of the principal pair against Ω (log–log, magnitudes) or Δt/T (signed)",
    options: OPTIONS,
    build: |r| build(r, Quantity::Damping),
};

/// The structural-dynamics members drawn against Δt/T when no methods are named.
pub const STRUCTURAL_MEMBERS: [&str; 9] = [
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

#[derive(Clone, Copy, PartialEq)]
enum Quantity {
    SpectralRadius,
    PeriodError,
    PhaseLag,
    Damping,
}

/// Samples per curve.
const SAMPLES: usize = 400;

/// How a chart's horizontal axis is laid out.
struct Layout {
    /// From, to, log.
    x: (f64, f64, bool),
    /// The vertical axis is logarithmic (magnitudes are drawn).
    log_y: bool,
}

fn layout(quantity: Quantity, x: XQuantity, omega_max: Option<f64>) -> Layout {
    let period = |omega: f64| omega / std::f64::consts::TAU;
    match (quantity, x) {
        (Quantity::SpectralRadius, XQuantity::Omega) => Layout {
            x: (0.0, omega_max.unwrap_or(4.0), false),
            log_y: false,
        },
        (Quantity::SpectralRadius, XQuantity::PeriodRatio) => Layout {
            x: (0.01, omega_max.map_or(100.0, period), true),
            log_y: false,
        },
        (_, XQuantity::Omega) => Layout {
            x: (0.01, omega_max.unwrap_or(3.0), true),
            log_y: true,
        },
        (_, XQuantity::PeriodRatio) => Layout {
            x: (0.0, omega_max.map_or(0.4, period), false),
            log_y: false,
        },
    }
}

/// A method's stability limit in Ω and its curve against the horizontal axis.
type Computed = (Limit, Vec<(f64, f64)>);

/// The largest finite value of the curves that `pick` keeps.
fn data_max(computed: &[Computed], pick: impl Fn(f64) -> bool) -> f64 {
    computed
        .iter()
        .flat_map(|(_, p)| p.iter().map(|q| q.1))
        .filter(|v| v.is_finite() && pick(*v))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The horizontal axis over `layout.x`, labelled by what it measures.
fn x_axis(x: XQuantity, layout: &Layout) -> Axis {
    let (lo, hi, log_x) = layout.x;
    let x_label = match x {
        XQuantity::Omega => "Ω = Δt·√K",
        XQuantity::PeriodRatio => "Δt / T  (T = 2π/√K)",
    };
    if log_x {
        Axis::log(x_label).range(lo, hi)
    } else {
        Axis::linear(x_label).range(lo.max(0.0), hi)
    }
}

/// The spectral radius' axis, with the line ρ = 1 and, against Δt/T, each
/// method's ρ∞ marked at the right edge `hi`; `legend` gains their entries.
fn radius_axis(
    request: &Request,
    methods: &[Method],
    series: &[usize],
    computed: &[Computed],
    hi: f64,
    legend: Legend,
) -> (Axis, Vec<Layer>, Legend) {
    let top = data_max(computed, |_| true).clamp(1.05, 2.0);
    let mut extra = vec![Layer::HLine {
        y: 1.0,
        stroke: Stroke::reference(),
    }];
    let mut legend = legend.entry("ρ = 1", Swatch::Line(Stroke::reference(), None));
    if request.x == XQuantity::PeriodRatio {
        for (m, s) in methods.iter().zip(series) {
            extra.push(Layer::Mark {
                at: (hi, rho_infinity(m)),
                marker: Marker {
                    shape: Shape::Circle,
                    size: 6.0,
                    ink: Ink::Series(*s),
                },
                text: String::new(),
            });
        }
        legend = legend.entry(
            "ρ∞ at the right edge",
            Swatch::Marker(Marker::of(Shape::Circle)),
        );
    }
    (Axis::linear("ρ(G)").range(0.0, top), extra, legend)
}

/// The vertical axis of the period error or the damping ratio, with a
/// reference line at 0 when the values are signed.
fn error_axis(quantity: Quantity, log_y: bool, computed: &[Computed]) -> (Axis, Vec<Layer>) {
    let period = quantity == Quantity::PeriodError;
    let lag = quantity == Quantity::PhaseLag;
    if log_y {
        let label = match quantity {
            Quantity::PeriodError => "|T̄/T − 1|",
            Quantity::PhaseLag => "|Ω − θ|  (radians per step)",
            _ => "|ξ̄| = |ln ρ| / θ",
        };
        // Down to where the smallest curve starts, at most 14 decades.
        let top = data_max(computed, |v| v > 0.0).min(10.0);
        let bottom = computed
            .iter()
            .flat_map(|(_, p)| p.iter().take(3).map(|q| q.1))
            .filter(|v| v.is_finite() && *v > 0.0)
            .fold(f64::INFINITY, f64::min)
            .max(top * 1e-14);
        (Axis::log(label).range(bottom, top), Vec::new())
    } else {
        let label = if period {
            "(T̄ − T) / T"
        } else if lag {
            "Ω − θ  (radians per step)"
        } else {
            "ξ̄ = −ln ρ / θ"
        };
        let zero = Layer::HLine {
            y: 0.0,
            stroke: Stroke::reference(),
        };
        (Axis::linear(label), vec![zero])
    }
}

/// The chart's title and what its curves show, for the caption.
fn title_and_what(quantity: Quantity, x: XQuantity) -> (&'static str, &'static str) {
    match (quantity, x) {
        (Quantity::SpectralRadius, XQuantity::Omega) => (
            "Spectral radius on the oscillator a = −Kx",
            "ρ(G), the growth of an undamped oscillation per step: above ρ = 1 amplitudes grow",
        ),
        (Quantity::SpectralRadius, XQuantity::PeriodRatio) => (
            "Spectral radius against Δt/T (x'' = −Kx)",
            "ρ(G) against the step in periods: resolved modes (Δt/T ≪ 1) keep ρ ≈ 1, unresolved ones are damped towards \
             ρ∞ (dots at the right edge)",
        ),
        (Quantity::PeriodError, XQuantity::Omega) => (
            "Relative period error |T̄/T − 1|",
            "how much the numerical period 2πΔt/θ of the principal pair ρe^(±iθ) differs from 2π/√K (magnitude, \
             log–log: the slope is the order of the phase error)",
        ),
        (Quantity::PeriodError, XQuantity::PeriodRatio) => (
            "Period elongation against Δt/T (x'' = −Kx)",
            "the relative period error Ω/θ − 1 of the principal pair, signed: positive where the numerical period is longer",
        ),
        (Quantity::PhaseLag, XQuantity::Omega) => (
            "Phase lag per step |Ω − θ|",
            "how far the principal pair ρe^(±iθ) turns short of the exact angle Ω per step (magnitude, log–log); \
             a lag c·Ω^(q+1) has slope q + 1, the dispersion order q plus one, shown beside each name",
        ),
        (Quantity::PhaseLag, XQuantity::PeriodRatio) => (
            "Phase lag per step against Δt/T (x'' = −Kx)",
            "the angle Ω − θ by which the principal pair turns short of the exact motion each step, signed \
             (negative: it runs ahead); each name carries its dispersion slope q + 1",
        ),
        (Quantity::Damping, XQuantity::Omega) => (
            "Algorithmic damping ratio |ξ̄| = |ln ρ| / θ",
            "the damping the method adds to an undamped oscillation (magnitude, log–log; a method that damps nothing has no curve)",
        ),
        (Quantity::Damping, XQuantity::PeriodRatio) => (
            "Algorithmic damping ratio against Δt/T (x'' = −Kx)",
            "the damping ratio −ln ρ/θ the method adds at each step size, signed (negative: it amplifies)",
        ),
    }
}

/// The caption's facts: the stability limits, the methods unstable for
/// every Ω and, for the damping ratio's magnitude, those without a curve.
fn facts(names: &[String], computed: &[Computed], undamped_shown: bool) -> Vec<String> {
    let unstable: Vec<String> = names
        .iter()
        .zip(computed)
        .filter(|(_, (l, _))| *l == Limit::Finite(0.0))
        .map(|(n, _)| n.clone())
        .collect();
    let limited: Vec<String> = names
        .iter()
        .zip(computed)
        .filter_map(|(n, (l, _))| match l {
            Limit::Finite(v) if *v > 0.0 => Some(format!("{n} at Ω = {v:.4}")),
            _ => None,
        })
        .collect();
    let mut facts = Vec::new();
    if !limited.is_empty() {
        facts.push(format!(
            "Stability limits, where the curves turn dotted: {}",
            phrase(&limited)
        ));
    }
    if !unstable.is_empty() {
        facts.push(format!("unstable for every Ω > 0: {}", phrase(&unstable)));
    }
    let undamped: Vec<String> = if undamped_shown {
        names
            .iter()
            .zip(computed)
            .filter(|(_, (_, p))| p.iter().all(|q| !q.1.is_finite()))
            .map(|(n, _)| n.clone())
            .collect()
    } else {
        Vec::new()
    };
    if !undamped.is_empty() {
        facts.push(format!(
            "no curve because they damp nothing: {}",
            phrase(&undamped)
        ));
    }
    facts
}

/// The methods drawn when none are named: the seed methods against Ω, the
/// structural-dynamics members against Δt/T.
fn default_methods(quantity: Quantity, x: XQuantity) -> Vec<Method> {
    match (quantity, x) {
        (Quantity::PhaseLag, _) => Method::builtin(),
        (_, XQuantity::Omega) => Method::seed(),
        (_, XQuantity::PeriodRatio) => builtin_methods(&STRUCTURAL_MEMBERS),
    }
}

/// On the phase-lag chart, a curve's dispersion slope `q + 1` for the legend.
fn slope_note(method: &Method, quantity: Quantity) -> String {
    let slope = (quantity == Quantity::PhaseLag)
        .then(|| dispersion(method).ok().and_then(|d| d.dispersion_order))
        .flatten();
    slope.map_or_else(String::new, |q| format!(" · slope {}", q + 1))
}

/// Ω per unit of the horizontal axis.
fn omega_per_x(x: XQuantity) -> f64 {
    match x {
        XQuantity::Omega => 1.0,
        XQuantity::PeriodRatio => std::f64::consts::TAU,
    }
}

/// Each method's stability limit and its curve of `quantity` sampled over
/// the horizontal axis of `layout`.
fn compute(
    request: &Request,
    methods: &[Method],
    quantity: Quantity,
    layout: &Layout,
) -> Vec<Computed> {
    let (lo, hi, log_x) = layout.x;
    let xs = samples(if log_x { lo } else { lo.max(0.0) }, hi, SAMPLES, log_x);
    let options = LimitOptions {
        tolerance: request.tolerance,
        ..LimitOptions::default()
    };
    let omega_per_x = omega_per_x(request.x);
    methods
        .par_iter()
        .map(|m| {
            let limit = omega_stable(m, &options);
            let points = xs
                .iter()
                .map(|&x| (x, value(m, x * omega_per_x, quantity, layout.log_y)))
                .collect();
            (limit, points)
        })
        .collect()
}

fn build(request: &Request, quantity: Quantity) -> Result<Plot, PlotError> {
    let methods = request.methods_or(|| default_methods(quantity, request.x));
    let layout = layout(quantity, request.x, request.omega_max);
    let hi = layout.x.1;
    let series = method_series(&methods);
    let computed = compute(request, &methods, quantity, &layout);
    let names: Vec<String> = methods.iter().map(Method::name).collect();
    let curves: Vec<Curve> = methods
        .iter()
        .zip(&computed)
        .zip(&series)
        .map(|((m, (limit, points)), s)| Curve {
            label: m.name(),
            note: slope_note(m, quantity),
            series: *s,
            points: points.clone(),
            limit: limit_along(*limit, 1.0 / omega_per_x(request.x)).filter(|x| *x < hi),
        })
        .collect();
    let (layers, legend) = curve_layers(&curves, Legend::titled("Method"));
    let (y_axis, extra, legend) = match quantity {
        Quantity::SpectralRadius => radius_axis(request, &methods, &series, &computed, hi, legend),
        Quantity::PeriodError | Quantity::PhaseLag | Quantity::Damping => {
            let (axis, extra) = error_axis(quantity, layout.log_y, &computed);
            (axis, extra, legend)
        }
    };
    let panel = Panel::chart(x_axis(request.x, &layout), y_axis)
        .with_all(extra)
        .with_all(layers);
    let (title, what) = title_and_what(quantity, request.x);
    let facts = facts(
        &names,
        &computed,
        quantity == Quantity::Damping && layout.log_y,
    );
    let caption = format!(
        "{} for {}.{}",
        capitalised(what),
        phrase(&names),
        if facts.is_empty() {
            String::new()
        } else {
            format!(" {}.", facts.join("; "))
        }
    );
    Ok(Plot {
        title: title.into(),
        caption,
        figure: Figure::single(title, panel).legend(legend),
        size: if quantity == Quantity::PhaseLag {
            (1120, 760)
        } else {
            (1000, 680)
        },
    })
}

/// The quantity at Ω (NaN where it is not defined: a failed step, no complex
/// principal pair); its magnitude when drawn on a log axis (0 drawn as a gap).
fn value(method: &Method, omega: f64, quantity: Quantity, magnitude: bool) -> f64 {
    let Ok(s) = spectrum(method, omega, 0.0) else {
        return f64::NAN;
    };
    let v = match quantity {
        Quantity::SpectralRadius => Some(s.spectral_radius),
        Quantity::PeriodError => s.period_error,
        // θ = Ω/(1 + period error) at δ = 0.
        Quantity::PhaseLag => s.period_error.map(|e| omega - omega / (1.0 + e)),
        Quantity::Damping => s.damping_ratio,
    }
    .unwrap_or(f64::NAN);
    if magnitude {
        let a = v.abs();
        // Round-off-level values are zero: no point on a log axis.
        if a > 1e-13 { a } else { f64::NAN }
    } else {
        v
    }
}
