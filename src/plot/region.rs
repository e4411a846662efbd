//! `region`: the classical stability region `{z = Δt·λ : |R(z)| ≤ 1}` of
//! first-order methods in the complex plane, equal scale, and their order
//! stars `{z : |R(z)| > |e^z|}` (Wanner, Hairer and Nørsett 1978).

use crate::math;
use rayon::prelude::*;

use super::contour::boundary;
use super::series::{builtin_methods, method_series, same_values, samples, twin_style, twins};
use super::{Kind, Plot, PlotError, Request, phrase};
use crate::analysis::{Limit, LimitOptions, is_first_order, limits, stability_modulus};
use crate::figure::{Axis, Figure, Ink, Layer, Legend, Marker, Panel, Shape, Stroke, Swatch};
use crate::method::Method;

/// The kind.
pub(super) const KIND: Kind = Kind {
    name: "region",
    summary: "the stability region |R(z)| ≤ 1 of first-order methods (Runge–Kutta, BDF) in the complex z = Δt·λ plane, equal scale; --order-star shades |R(z)| > |e^z|",
    options: &[
        "method",
        "resolution",
        "tolerance",
        "order-star",
        "x-range",
        "y-range",
    ],
    build,
};

/// The methods drawn when none are named: the notes' first-order rules.
const DEFAULT_METHODS: [&str; 5] = [
    "forward-euler",
    "backward-euler",
    "trapezoidal",
    "rk3",
    "rk4",
];

/// An error naming the first of `methods` without a stability function.
fn check_first_order(methods: &[Method]) -> Result<(), PlotError> {
    match methods.iter().find(|m| !is_first_order(*m)) {
        Some(m) => Err(PlotError(format!(
            "{m} has no stability function R(z): its step on q' = Aq is not a function of A (a second-order form), \
             so the complex-plane region is not defined for it; its (Ω, δ) map is the analogue: steplab plot stability -m {m}"
        ))),
        None => Ok(()),
    }
}

/// The thin muted lines of the real and imaginary axes.
fn axes_lines() -> [Layer; 2] {
    let stroke = Stroke::solid(Ink::Muted, 1.0);
    [
        Layer::HLine { y: 0.0, stroke },
        Layer::VLine { x: 0.0, stroke },
    ]
}

/// Marks at a method's real limit (●, on the negative real axis) and its
/// imaginary limit (▲, at ±i·Ω), where they are positive and finite.
fn limit_marks((real, imag): (Limit, Limit), ink: Ink) -> Vec<Layer> {
    let mut out = Vec::new();
    if let Some(d) = real.value().filter(|d| *d > 0.0) {
        out.push(Layer::mark(
            (-d, 0.0),
            Marker {
                shape: Shape::Circle,
                size: 5.0,
                ink,
            },
            "",
        ));
    }
    if let Some(w) = imag.value().filter(|w| *w > 0.0) {
        for y in [w, -w] {
            out.push(Layer::mark(
                (0.0, y),
                Marker {
                    shape: Shape::Triangle,
                    size: 6.0,
                    ink,
                },
                "",
            ));
        }
    }
    out
}

/// What both pictures draw from: the methods, their limits and their
/// moduli |R(z)| sampled over the window.
struct Regions {
    methods: Vec<Method>,
    names: Vec<String>,
    /// Each method's real (δ_stable) and imaginary (Ω_stable) limit.
    limits: Vec<(Limit, Limit)>,
    /// The part of the complex plane drawn, and its nodes.
    window: Window,
    /// |R(z)| at each of the window's nodes, per method.
    moduli: Vec<Vec<f64>>,
    /// Round-off tolerance of |R(z)| ≤ 1.
    tol: f64,
    /// Each method's stability intervals on the axes, for the caption.
    intervals: Vec<String>,
}

impl Regions {
    /// The methods asked for (or the default ones) and what they draw.
    fn of(request: &Request) -> Result<Regions, PlotError> {
        let methods = request.methods_or(|| builtin_methods(&DEFAULT_METHODS));
        check_first_order(&methods)?;
        let options = LimitOptions {
            tolerance: request.tolerance,
            ..LimitOptions::default()
        };
        let limits: Vec<(Limit, Limit)> = methods
            .par_iter()
            .map(|m| {
                let l = limits(m, &options);
                (l.delta_stable, l.omega_stable)
            })
            .collect();
        let window = Window::of(request, &limits);
        let moduli: Vec<Vec<f64>> = methods.par_iter().map(|m| window.moduli(m)).collect();
        let names: Vec<String> = methods.iter().map(Method::name).collect();
        let intervals: Vec<String> = names
            .iter()
            .zip(&limits)
            .map(|(n, (real, imag))| {
                format!(
                    "{n}: real [−{}, 0], imaginary ±{}i",
                    text(*real),
                    text(*imag)
                )
            })
            .collect();
        Ok(Regions {
            methods,
            names,
            limits,
            window,
            moduli,
            tol: request.tolerance,
            intervals,
        })
    }

    /// The chart over the window, equal scale.
    fn chart(&self) -> Panel {
        Panel::chart(
            Axis::linear("Re z = Re Δt·λ").range(self.window.re.0, self.window.re.1),
            Axis::linear("Im z").range(self.window.im.0, self.window.im.1),
        )
        .equal_scale()
    }

    /// The boundary |R(z)| = 1 of the moduli `r`, as lines.
    fn stable_boundary(&self, r: &[f64]) -> Vec<Vec<(f64, f64)>> {
        let field: Vec<f64> = r.iter().map(|r| r - (1.0 + self.tol)).collect();
        boundary(&self.window.xs, &self.window.ys, &field)
    }

    /// A panel per method of its order star, with the stability boundary.
    fn order_stars(&self) -> Plot {
        let stability = Stroke::solid(Ink::Foreground, 2.5);
        let panels: Vec<Panel> = self
            .methods
            .iter()
            .zip(&self.moduli)
            .map(|(m, r)| {
                let star: Vec<u8> = self
                    .window
                    .nodes()
                    .zip(r)
                    .map(|((re, _), r)| u8::from(!(r.is_finite() && *r <= math::exp(re))))
                    .collect();
                let star_field: Vec<f64> = self
                    .window
                    .nodes()
                    .zip(r)
                    .map(|((re, _), r)| math::exp(re) - r)
                    .collect();
                let mut panel = self
                    .chart()
                    .titled(m.name())
                    .with(self.window.cells(&star, vec![None, Some(Ink::Oscillating)]))
                    .with_all(axes_lines());
                for line in boundary(&self.window.xs, &self.window.ys, &star_field) {
                    panel = panel.with(Layer::line(
                        line,
                        Stroke::reference().width(1.5),
                        "|R(z)| = |e^z|",
                    ));
                }
                for line in self.stable_boundary(r) {
                    panel = panel.with(Layer::line(line, stability, "|R(z)| = 1"));
                }
                panel
            })
            .collect();
        let columns = (self.methods.len() as f64).sqrt().ceil() as usize;
        let rows = self.methods.len().div_ceil(columns);
        let legend = Legend::titled("Order star")
            .entry("|R(z)| > |e^z|", Swatch::Fill(Ink::Oscillating))
            .entry(
                "|R(z)| = |e^z|",
                Swatch::Line(Stroke::reference().width(1.5), None),
            )
            .entry("|R(z)| = 1 (stability)", Swatch::Line(stability, None));
        Plot {
            title: "Order stars".into(),
            caption: format!(
                "The order star of {}: shaded where |R(z)| > |e^z|, the step amplifies more than the exact flow of \
                 y' = λy. A method of order p has p + 1 sectors of each kind meeting at the origin; the solid line is the \
                 boundary of the stability region |R(z)| ≤ 1. Stability intervals: {}.",
                phrase(&self.names),
                self.intervals.join("; ")
            ),
            figure: Figure::grid("Order stars: where |R(z)| > |e^z|", panels, columns)
                .legend(legend),
            size: (
                1000.max(360 * columns as u32 + 290),
                680.max(340 * rows as u32 + 60),
            ),
        }
    }

    /// One panel of every method's stability boundary (a lone method's
    /// region shaded), with the limits marked on the axes.
    fn regions(&self) -> Plot {
        let mut panel = self.chart();
        if let [r] = &self.moduli[..] {
            let inside: Vec<u8> = r
                .iter()
                .map(|r| u8::from(r.is_finite() && *r <= 1.0 + self.tol))
                .collect();
            panel = panel.with(
                self.window
                    .cells(&inside, vec![None, Some(Ink::Oscillating)]),
            );
        }
        panel = panel.with_all(axes_lines());
        let mut legend = Legend::titled("|R(z)| = 1");
        let series = method_series(&self.methods);
        let same = twins(&self.moduli, |a, b| same_values(a, b));
        for (((m, r), s), twin) in self
            .methods
            .iter()
            .zip(&self.moduli)
            .zip(&series)
            .zip(&same)
        {
            let (stroke, label) = twin_style(
                Stroke::series(*s).width(2.5),
                &m.name(),
                twin.map(|t| self.names[t].as_str()),
            );
            for line in self.stable_boundary(r) {
                panel = panel.with(Layer::line(line, stroke, m.name()));
            }
            legend = legend.entry(label, Swatch::Line(stroke, None));
        }
        for (l, s) in self.limits.iter().zip(&series) {
            panel = panel.with_all(limit_marks(*l, Ink::Series(*s)));
        }
        if self.moduli.len() == 1 {
            legend = legend.entry("stable: |R(z)| ≤ 1", Swatch::Fill(Ink::Oscillating));
        }
        legend = legend.noted(vec![
            "on the axes: ● the real limit".into(),
            "(δ_stable), ▲ the imaginary".into(),
            "limit (Ω_stable)".into(),
        ]);
        Plot {
            title: "Stability regions in the complex plane".into(),
            caption: format!(
                "Where the step does not amplify y' = λy: the boundary |R(z)| = 1 of each method's stability region in the \
                 plane of z = Δt·λ, equal scale on both axes, from the same step code the (Ω, δ) maps use (|R(z)| = \
                 ρ(G(|z|, −2 Re z))). On the axes the limits: {}.",
                self.intervals.join("; ")
            ),
            figure: Figure::single("Stability regions |R(z)| ≤ 1", panel).legend(legend),
            size: self.window.size(1, 1),
        }
    }
}

fn build(request: &Request) -> Result<Plot, PlotError> {
    let regions = Regions::of(request)?;
    Ok(if request.order_star {
        regions.order_stars()
    } else {
        regions.regions()
    })
}

fn text(l: Limit) -> String {
    l.value().map_or_else(|| "∞".into(), |v| format!("{v:.4}"))
}

/// The sampled window of the complex plane.
struct Window {
    re: (f64, f64),
    im: (f64, f64),
    xs: Vec<f64>,
    ys: Vec<f64>,
}

impl Window {
    /// The asked ranges, or a window around the largest finite interval on
    /// the axes (at least 3): from −1.25 R to 0.5 R, ±1.25 R; as many
    /// samples per unit on both axes.
    fn of(request: &Request, limits: &[(Limit, Limit)]) -> Self {
        let reach = limits
            .iter()
            .flat_map(|(a, b)| [a.value(), b.value()])
            .flatten()
            .fold(3.0f64, f64::max)
            .min(20.0);
        let re = request.x_range.unwrap_or((-1.25 * reach, 0.5 * reach));
        let im = request.y_range.unwrap_or((-1.25 * reach, 1.25 * reach));
        let n = request.resolution.max(8);
        let ny = ((n as f64) * (im.1 - im.0) / (re.1 - re.0))
            .round()
            .clamp(8.0, 4.0 * n as f64) as usize;
        Window {
            re,
            im,
            xs: samples(re.0, re.1, n - 1, false),
            ys: samples(im.0, im.1, ny - 1, false),
        }
    }

    /// A figure size whose panels fit the window at equal scale: panels
    /// about 560 px tall (less in a grid), as wide as the window's shape
    /// asks, plus the axes' margins and the legend.
    fn size(&self, columns: usize, rows: usize) -> (u32, u32) {
        let panel_h: f64 = if rows > 1 { 380.0 } else { 560.0 };
        let panel_w = panel_h * (self.re.1 - self.re.0) / (self.im.1 - self.im.0);
        let w = columns as f64 * (panel_w + 130.0) + 300.0;
        let h = rows as f64 * (panel_h + 90.0) + 50.0;
        (
            w.round().clamp(640.0, 2400.0) as u32,
            h.round().clamp(480.0, 1800.0) as u32,
        )
    }

    /// The sample points, row by row from the lowest Im z.
    fn nodes(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.ys
            .iter()
            .flat_map(move |&im| self.xs.iter().map(move |&re| (re, im)))
    }

    /// `|R(z)|` at every sample (∞ where the step fails).
    fn moduli(&self, method: &Method) -> Vec<f64> {
        self.ys
            .par_iter()
            .flat_map_iter(|&im| {
                self.xs
                    .iter()
                    .map(move |&re| stability_modulus(method, re, im).unwrap_or(f64::INFINITY))
            })
            .collect()
    }

    /// Cells centred on the samples, coloured by `classes`.
    fn cells(&self, classes: &[u8], fills: Vec<Option<Ink>>) -> Layer {
        let edges = |v: &[f64]| -> Vec<f64> {
            let mut e = vec![v[0]];
            e.extend(v.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            e.push(v[v.len() - 1]);
            e
        };
        Layer::Cells {
            x_edges: edges(&self.xs),
            y_edges: edges(&self.ys),
            classes: classes.to_vec(),
            fills,
        }
    }
}
