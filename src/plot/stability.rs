//! `stability`: where a method is stable and monotone in the (Ω, δ) plane —
//! a map per method, or every method's boundaries overlaid in one plane.

use rayon::prelude::*;

use super::contour::boundary;
use super::series::{method_series, twins};
use super::{Kind, Plot, PlotError, Request, phrase};
use crate::analysis::{
    BuiltinSweep, Class, Grid, Interval, Limit, LimitOptions, Limits, SweepPoint, limits, sweep,
};
use crate::figure::{Axis, Dash, Figure, Ink, Layer, Legend, Marker, Panel, Shape, Stroke, Swatch};
use crate::method::{Integrator, Method};

/// The kind.
pub(super) const KIND: Kind = Kind {
    name: "stability",
    summary: "the (Ω, δ) plane: unstable, oscillating and monotone regions per method, or with --overlay every method's boundaries in one plane",
    options: &[
        "method",
        "omega-max",
        "delta-max",
        "resolution",
        "tolerance",
        "overlay",
    ],
    build,
};

/// The plane drawn when no range is asked for.
const DEFAULT_MAX: f64 = 4.0;

/// The classes of the map, as indices into its fills.
const UNSTABLE: u8 = 0;
const OSCILLATING: u8 = 1;
const MONOTONE: u8 = 2;
/// A point where the step itself fails (a singular implicit system).
const FAILED: u8 = 3;

fn build(request: &Request) -> Result<Plot, PlotError> {
    let methods = request.methods_or(Method::seed);
    let plane = Plane::of(request);
    let options = LimitOptions {
        tolerance: request.tolerance,
        ..LimitOptions::default()
    };
    let limits: Vec<Limits> = methods.par_iter().map(|m| limits(m, &options)).collect();
    let maps: Vec<Map> = methods
        .par_iter()
        .map(|m| plane.classes(m, request.tolerance))
        .collect();
    if request.overlay {
        Ok(overlay(&methods, &limits, &maps, &plane, request.tolerance))
    } else {
        let names: Vec<String> = methods.iter().map(Method::name).collect();
        Ok(maps_of(&names, &limits, &maps, &plane))
    }
}

/// The stability map of any [`Integrator`], your own included: the figure
/// `steplab plot stability` draws for one method, over the plane, resolution
/// and tolerance of `request` (its `methods` and `overlay` are not read).
///
/// The built-in methods' maps go through [`kind`](super::kind)`("stability")`,
/// which dispatches a [`Method`] to its family's step once; here the step is
/// `M`'s own, already a concrete type.
///
/// ```
/// use steplab::method::Leapfrog;
/// use steplab::plot::{Request, stability_map_of};
///
/// let request = Request { resolution: 40, ..Request::default() };
/// let plot = stability_map_of(&Leapfrog, &request);
/// assert_eq!(plot.title, "Stability map: leapfrog");
/// // Leapfrog is stable for Ω < 2 on the spring alone.
/// assert!(plot.caption.contains("Ω < 2.0000"), "{}", plot.caption);
/// ```
pub fn stability_map_of<M: Integrator>(method: &M, request: &Request) -> Plot {
    let plane = Plane::of(request);
    let options = LimitOptions {
        tolerance: request.tolerance,
        ..LimitOptions::default()
    };
    let limits = limits(method, &options);
    let map = Map::of(&sweep(method, &plane.grid(), request.tolerance));
    maps_of(&[method.info().name], &[limits], &[map], &plane)
}

/// A method's sampled plane.
struct Map {
    classes: Vec<u8>,
    rho: Vec<f64>,
}

impl Map {
    /// The classes and spectral radii of a sweep's points.
    fn of(points: &[SweepPoint]) -> Self {
        Map {
            classes: points
                .iter()
                .map(|p| match p.class {
                    Err(_) => FAILED,
                    Ok(Class::Unstable) => UNSTABLE,
                    Ok(Class::StableOscillating) => OSCILLATING,
                    Ok(Class::StableMonotone) => MONOTONE,
                })
                .collect(),
            rho: points.iter().map(|p| p.spectral_radius).collect(),
        }
    }

    fn is_stable(class: u8) -> bool {
        class == OSCILLATING || class == MONOTONE
    }

    /// Negative where stable, positive elsewhere: `ρ − 1 − tol` where its sign
    /// agrees with the class (so boundaries interpolate between samples),
    /// ±1 where it does not (the rigid-body root at Ω = 0 is deflated).
    fn stable_field(&self, tol: f64) -> Vec<f64> {
        self.classes
            .iter()
            .zip(&self.rho)
            .map(|(c, r)| {
                let f = r - 1.0 - tol;
                match (Map::is_stable(*c), f.is_finite()) {
                    (true, true) if f <= 0.0 => f,
                    (false, true) if f > 0.0 => f,
                    (true, _) => -1e-300,
                    (false, _) => 1e-300,
                }
            })
            .collect()
    }

    /// −1 where monotone, +1 elsewhere.
    fn monotone_field(&self) -> Vec<f64> {
        self.classes
            .iter()
            .map(|c| if *c == MONOTONE { -1.0 } else { 1.0 })
            .collect()
    }
}

/// The sampled plane.
struct Plane {
    omega_max: f64,
    delta_max: f64,
    n: usize,
}

impl Plane {
    fn of(request: &Request) -> Self {
        Plane {
            omega_max: request.omega_max.unwrap_or(DEFAULT_MAX),
            delta_max: request.delta_max.unwrap_or(DEFAULT_MAX),
            n: request.resolution.max(2),
        }
    }

    fn grid(&self) -> Grid {
        Grid {
            omega: Interval {
                lo: 0.0,
                hi: self.omega_max,
            },
            delta: Interval {
                lo: 0.0,
                hi: self.delta_max,
            },
            resolution: self.n,
        }
    }

    /// The class and the spectral radius of every sample, row by row from δ = 0.
    fn classes(&self, method: &Method, tol: f64) -> Map {
        let grid = self.grid();
        let points = BuiltinSweep {
            grid: &grid,
            tol,
            row_done: &|| {},
        }
        .points(method);
        Map::of(&points)
    }

    /// The samples along one axis.
    fn axis(&self, max: f64) -> Vec<f64> {
        let grid = Interval { lo: 0.0, hi: max };
        (0..self.n).map(|i| grid.point(i, self.n)).collect()
    }

    /// Cell edges centred on the samples: the first and last cells are half cells.
    fn edges(&self, max: f64) -> Vec<f64> {
        let h = max / (self.n - 1) as f64;
        (0..=self.n)
            .map(|k| match k {
                0 => 0.0,
                k if k == self.n => max,
                k => (k as f64 - 0.5) * h,
            })
            .collect()
    }

    fn axes(&self) -> (Axis, Axis) {
        (
            Axis::linear("Ω = Δt·√K").range(0.0, self.omega_max),
            Axis::linear("δ = Δt·D").range(0.0, self.delta_max),
        )
    }

    /// The line above which the exact motion is overdamped, δ = 2Ω.
    fn critical_line(&self) -> Layer {
        let end = self.omega_max.min(self.delta_max / 2.0);
        Layer::line(
            vec![(0.0, 0.0), (end, 2.0 * end)],
            Stroke::reference(),
            "δ = 2Ω",
        )
    }
}

fn value(l: Limit) -> String {
    match l {
        Limit::Unbounded => "unbounded".into(),
        Limit::Finite(v) => format!("{v:.4}"),
    }
}

/// The limit markers on the axes: ▲ Ω_stable, ● δ_stable, ◆ δ_monotone
/// (none for a limit of 0 or beyond the plane).
fn limit_marks(l: &Limits, plane: &Plane, ink: Ink, with_text: bool) -> Vec<Layer> {
    let mut marks = Vec::new();
    let mark = |at, shape, symbol: &str, v: f64| Layer::Mark {
        at,
        marker: Marker {
            shape,
            size: 7.0,
            ink,
        },
        text: if with_text {
            format!("{symbol} = {v:.4}")
        } else {
            String::new()
        },
    };
    if let Some(w) = l
        .omega_stable
        .value()
        .filter(|w| *w > 0.0 && *w <= plane.omega_max)
    {
        marks.push(mark((w, 0.0), Shape::Triangle, "Ω_stable", w));
    }
    for (limit, shape, symbol) in [
        (l.delta_stable, Shape::Circle, "δ_stable"),
        (l.delta_monotone, Shape::Diamond, "δ_monotone"),
    ] {
        if let Some(d) = limit.value().filter(|d| *d > 0.0 && *d <= plane.delta_max) {
            marks.push(mark((0.0, d), shape, symbol, d));
        }
    }
    // Two markers at one point: only the first keeps its text.
    if marks.len() == 3
        && let (Layer::Mark { at: a, .. }, Layer::Mark { at: b, text, .. }) = {
            let (x, y) = marks.split_at_mut(2);
            (&x[1], &mut y[0])
        }
        && (a.1 - b.1).abs() < 0.02 * plane.delta_max
    {
        text.clear();
    }
    marks
}

fn limit_notes(l: &Limits) -> Vec<String> {
    vec![
        format!("Ω_stable ▲ {}", value(l.omega_stable)),
        format!("δ_stable ● {}", value(l.delta_stable)),
        format!("δ_monotone ◆ {}", value(l.delta_monotone)),
    ]
}

fn maps_of(names: &[String], limits: &[Limits], maps: &[Map], plane: &Plane) -> Plot {
    let (x, y) = plane.axes();
    let single = names.len() == 1;
    let fills = vec![
        Some(Ink::Unstable),
        Some(Ink::Oscillating),
        Some(Ink::Monotone),
        Some(Ink::Muted),
    ];
    let panels: Vec<Panel> = names
        .iter()
        .zip(limits)
        .zip(maps)
        .map(|((name, l), classes)| {
            let mut panel = Panel::chart(x.clone(), y.clone())
                .with(Layer::Cells {
                    x_edges: plane.edges(plane.omega_max),
                    y_edges: plane.edges(plane.delta_max),
                    classes: classes.classes.clone(),
                    fills: fills.clone(),
                })
                .with(plane.critical_line())
                .with_all(limit_marks(l, plane, Ink::Foreground, single));
            if !single {
                panel = panel.titled(name.as_str()).noted(limit_notes(l));
            }
            panel
        })
        .collect();
    let failed = maps.iter().any(|m| m.classes.contains(&FAILED));
    let mut legend = classes_legend(failed);
    if single {
        legend = legend.noted(limit_notes(&limits[0]));
    }
    let title = if single {
        format!("{}: where it is stable and monotone", names[0])
    } else {
        "Where each method is stable and monotone".into()
    };
    let columns = (names.len() as f64).sqrt().ceil() as usize;
    let rows = names.len().div_ceil(columns.max(1));
    let figure = Figure::grid(title, panels, columns).legend(legend);
    let caption = maps_caption(names, limits, failed);
    Plot {
        title: if single {
            format!("Stability map: {}", names[0])
        } else {
            "Stability maps".into()
        },
        caption,
        figure,
        size: (
            1000.max(330 * columns as u32 + 290),
            680.max(300 * rows as u32 + 80),
        ),
    }
}

/// The legend of the maps' classes (the failed step's when `failed`) and
/// of the line δ = 2Ω.
fn classes_legend(failed: bool) -> Legend {
    let mut legend = Legend::titled("Motion under the method")
        .entry("unstable", Swatch::Fill(Ink::Unstable))
        .entry("stable, oscillating", Swatch::Fill(Ink::Oscillating))
        .entry("stable, monotone", Swatch::Fill(Ink::Monotone));
    if failed {
        legend = legend.entry("the step fails (singular)", Swatch::Fill(Ink::Muted));
    }
    legend
        .entry(
            "δ = 2Ω: exact motion",
            Swatch::Line(Stroke::reference(), None),
        )
        .entry("overdamped above", Swatch::Blank)
}

/// `fact` of each method and its limits, joined by semicolons.
fn each_method(
    names: &[String],
    limits: &[Limits],
    fact: impl Fn(&str, &Limits) -> String,
) -> String {
    let facts: Vec<String> = names.iter().zip(limits).map(|(n, l)| fact(n, l)).collect();
    facts.join("; ")
}

/// The maps' caption: what the classes are and each method's limits, with
/// a note on the grey cells when a step `failed`.
fn maps_caption(names: &[String], limits: &[Limits], failed: bool) -> String {
    let facts = each_method(names, limits, |name, l| {
        format!(
            "{name} is stable for {} (oscillation) and {} (damping), monotone for {}",
            below("Ω", l.omega_stable),
            below("δ", l.delta_stable),
            below("δ", l.delta_monotone)
        )
    });
    format!(
        "The (Ω, δ) = (Δt·√K, Δt·D) plane{}, each point classed by the eigenvalues of G: unstable (amplitudes grow), \
         stable and oscillating, or stable with monotone decay. On the axes {}. Above the dashed line δ = 2Ω the exact \
         motion is overdamped, so an oscillating method there is qualitatively wrong.{}",
        if names.len() == 1 {
            String::new()
        } else {
            format!(" for {}", phrase(names))
        },
        facts,
        if failed {
            " Grey: the implicit step is singular there."
        } else {
            ""
        }
    )
}

/// `legend` with the key to the overlay's lines and marks.
fn overlay_key(legend: Legend) -> Legend {
    let muted = |dash| Stroke {
        ink: Ink::Muted,
        width: 2.0,
        dash,
    };
    legend
        .entry(
            "solid: edge of the stable region",
            Swatch::Line(muted(Dash::Solid), None),
        )
        .entry(
            "dashed: edge of the monotone region",
            Swatch::Line(muted(Dash::Dashed), None),
        )
        .entry(
            "δ = 2Ω: exact motion",
            Swatch::Line(Stroke::reference(), None),
        )
        .entry("overdamped above", Swatch::Blank)
        .noted(vec![
            "on the axes: ▲ Ω_stable,".into(),
            "● δ_stable, ◆ δ_monotone".into(),
        ])
}

/// The overlay's caption: what its lines are and each method's limits.
fn overlay_caption(names: &[String], limits: &[Limits]) -> String {
    let facts = each_method(names, limits, |name, l| {
        format!(
            "{name}: Ω_stable {}, δ_stable {}, δ_monotone {}",
            value(l.omega_stable),
            value(l.delta_stable),
            value(l.delta_monotone)
        )
    });
    format!(
        "The boundaries of the stable region (solid) and of the monotone region (dashed) of {} in the (Ω, δ) = \
         (Δt·√K, Δt·D) plane; each line separates where the method is stable (or monotone) from where it is not, and its limits are \
         marked on the axes. {}.",
        phrase(names),
        facts
    )
}

/// `Ω < 2`, `every Ω` or `no Ω > 0`.
fn below(symbol: &str, l: Limit) -> String {
    match l {
        Limit::Unbounded => format!("every {symbol}"),
        Limit::Finite(0.0) => format!("no {symbol} > 0"),
        Limit::Finite(v) => format!("{symbol} < {v:.4}"),
    }
}

fn overlay(methods: &[Method], limits: &[Limits], maps: &[Map], plane: &Plane, tol: f64) -> Plot {
    let (x, y) = plane.axes();
    let (omegas, deltas) = (plane.axis(plane.omega_max), plane.axis(plane.delta_max));
    let series = method_series(methods);
    let mut panel = Panel::chart(x, y).with(plane.critical_line());
    let mut legend = Legend::titled("Boundary of each method");
    let mut marks = Vec::new();
    let names: Vec<String> = methods.iter().map(Method::name).collect();
    let same = twins(maps, |a, b| a.classes == b.classes);
    for ((((m, l), map), s), twin) in methods.iter().zip(limits).zip(maps).zip(&series).zip(&same) {
        if let Some(t) = twin {
            // Its lines would lie exactly on its twin's: said, not drawn.
            legend = legend.entry(
                format!("{}: same as {}", m.name(), names[*t]),
                Swatch::Blank,
            );
            continue;
        }
        let solid = Stroke::series(*s).width(2.5);
        for line in boundary(&omegas, &deltas, &map.stable_field(tol)) {
            panel = panel.with(Layer::line(line, solid, format!("{} stable", m.name())));
        }
        for line in boundary(&omegas, &deltas, &map.monotone_field()) {
            panel = panel.with(Layer::line(
                line,
                Stroke::series(*s).dashed(Dash::Dashed),
                format!("{} monotone", m.name()),
            ));
        }
        marks.extend(limit_marks(l, plane, Ink::Series(*s), false));
        legend = legend.entry(m.name(), Swatch::Line(solid, None));
    }
    panel = panel.with_all(marks);
    Plot {
        title: "Stability boundaries".into(),
        caption: overlay_caption(&names, limits),
        figure: Figure::single("Stability boundaries in the (Ω, δ) plane", panel)
            .legend(overlay_key(legend)),
        size: (1000, 680),
    }
}
