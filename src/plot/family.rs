//! `family`: a parameterised family across its parameters — ρ∞, the
//! oscillation limit Ω_stable, and the period error and damping ratio at one
//! Ω against the first parameter (one curve per value of the others), or,
//! with `--plane`, Ω_stable over the plane of a two-parameter family
//! (Newmark's (β, γ), Hughes 1987, *The Finite Element Method*, §9.1.2).

use rayon::prelude::*;
use serde::Serialize;

use super::contour::boundary;
use super::series::{cell_edges, decimals4, method_series};
use super::{Kind, Plot, PlotError, Request, Values, phrase};
use crate::analysis::{Limit, LimitOptions, omega_stable, rho_infinity, spectrum};
use crate::figure::{
    Anchor, Axis, Figure, Ink, Layer, Legend, Marker, Panel, Shape, Stroke, Swatch,
};
use crate::method::Method;
use crate::method::catalogue::{self, Parameter};

/// The kind.
pub(super) const KIND: Kind = Kind {
    name: "family",
    summary: "a parameterised family against its parameter: ρ∞, Ω_stable (unbounded: an arrow on the top edge), period error and damping ratio at --omega; --plane: Ω_stable over Newmark's (β, γ)",
    options: &[
        "family",
        "rho",
        "alpha",
        "theta",
        "beta",
        "gamma",
        "points",
        "omega",
        "plane",
        "method",
        "tolerance",
    ],
    build,
};

/// A parameterised family of methods: a family entry of the catalogue.
#[derive(Clone, Copy, Debug)]
pub struct Family {
    /// Its name, the head of its members' specs (`newmark`).
    pub name: &'static str,
    /// Its parameters, in spec order, with their ranges.
    pub parameters: &'static [Parameter],
}

impl Family {
    /// The spec of the member with these parameter values, in order.
    fn spec(&self, values: &[f64]) -> String {
        catalogue::member_name(self.name, values)
    }
}

/// Every parameterised family, in catalogue order.
pub fn families() -> Vec<Family> {
    catalogue::families()
        .map(|e| Family {
            name: e.name,
            parameters: e.parameters,
        })
        .collect()
}

/// The names of [`families`].
pub fn family_names() -> Vec<&'static str> {
    families().iter().map(|f| f.name).collect()
}

/// The family called `name`.
pub fn family(name: &str) -> Result<Family, PlotError> {
    families()
        .into_iter()
        .find(|f| f.name == name)
        .ok_or_else(|| {
            PlotError(format!(
                "unknown family '{name}': the families are {}",
                family_names().join(", ")
            ))
        })
}

/// The family drawn when none is named.
const DEFAULT_FAMILY: &str = "newmark";

/// The most members a family grid holds: a 223 × 223 plane, seconds of work.
const MAX_MEMBERS: usize = 50_000;

/// Values per swept range when `--points` is not given.
pub const SWEEP_POINTS: usize = 11;

/// Samples per axis of the plane when `--points` is not given.
const PLANE_POINTS: usize = 97;

/// The Ω of the period error and damping ratio when `--omega` is not given.
pub const DEFAULT_OMEGA: f64 = 0.5;

/// One member of a family, with what `steplab family` tabulates.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Member {
    /// Its spec name.
    pub method: String,
    /// Parameter key and value, in the family's order.
    pub parameters: Vec<(&'static str, f64)>,
    /// `lim ρ(G(Ω, 0))` as Ω → ∞ ([`rho_infinity`]); `None` for a
    /// conditionally stable member, which is unstable there.
    pub rho_infinity: Option<f64>,
    /// Largest stable Ω on the undamped oscillator.
    pub omega_stable: Limit,
    /// Period error at the chosen Ω.
    pub period_error: Option<f64>,
    /// Damping ratio at the chosen Ω.
    pub damping_ratio: Option<f64>,
}

/// The family asked for and the values of each of its parameters: the
/// values given, the others' catalogue ranges (the plane's with `plane`).
fn grid(request: &Request, plane: bool) -> Result<(Family, Vec<Vec<f64>>), PlotError> {
    let family = family(request.family.as_deref().unwrap_or(DEFAULT_FAMILY))?;
    for (key, _) in &request.family_values {
        if !family.parameters.iter().any(|p| p.key == key) {
            return Err(PlotError(format!(
                "--{key} is not a parameter of {}: give {}",
                family.name,
                family
                    .parameters
                    .iter()
                    .map(|p| format!("--{}", p.key))
                    .collect::<Vec<_>>()
                    .join(" and ")
            )));
        }
    }
    let n = request
        .points
        .unwrap_or(if plane { PLANE_POINTS } else { SWEEP_POINTS });
    let mut axes = Vec::new();
    for p in family.parameters {
        let given = request.family_values.iter().find(|(k, _)| k == p.key);
        let values = match given {
            Some((_, v)) => v.expand(n),
            None => {
                let (lo, hi) = if plane { p.plane } else { p.sweep };
                Values::Range(lo, hi).expand(n)
            }
        };
        if let Some(v) = values.iter().find(|v| !p.admits(**v)) {
            return Err(PlotError(format!(
                "--{} {} is out of range for {}: {}",
                p.key,
                catalogue::value_text(*v),
                family.name,
                p.meaning
            )));
        }
        axes.push(values);
    }
    let members: usize = axes.iter().map(Vec::len).product();
    if members > MAX_MEMBERS {
        let sizes: Vec<String> = axes.iter().map(|a| a.len().to_string()).collect();
        return Err(PlotError(format!(
            "{} members of {} ({}) are more than the {MAX_MEMBERS} a family takes: give fewer values or a smaller --points",
            members,
            family.name,
            sizes.join(" × ")
        )));
    }
    Ok((family, axes))
}

/// Every member of the grid, the last parameter varying fastest.
fn specs(family: &Family, axes: &[Vec<f64>]) -> Vec<Vec<f64>> {
    axes.iter()
        .fold(vec![Vec::new()], |acc, vals| {
            acc.iter()
                .flat_map(|prefix| {
                    vals.iter().map(move |v| {
                        let mut p = prefix.clone();
                        p.push(*v);
                        p
                    })
                })
                .collect()
        })
        .into_iter()
        .filter(|p| p.len() == family.parameters.len())
        .collect()
}

/// The members `steplab family` tabulates and the `family` kind draws: the
/// family's parameters over their ranges (`--points` values each), with ρ∞,
/// Ω_stable and the period error and damping ratio at `--omega`.
pub fn members(request: &Request) -> Result<(Family, Vec<Member>), PlotError> {
    let (family, axes) = grid(request, false)?;
    let omega = request.omega.unwrap_or(DEFAULT_OMEGA);
    let options = LimitOptions {
        tolerance: request.tolerance,
        ..LimitOptions::default()
    };
    let methods: Vec<(Vec<f64>, Method)> = specs(&family, &axes)
        .into_iter()
        .map(|p| {
            let spec = family.spec(&p);
            spec.parse()
                .map(|m| (p, m))
                .map_err(|e: crate::method::SpecError| PlotError(e.0))
        })
        .collect::<Result<_, _>>()?;
    let members = methods
        .par_iter()
        .map(|(p, method)| {
            let s = spectrum(method, omega, 0.0)
                .map_err(|e| PlotError(format!("{method} cannot step at Ω = {omega}: {e}")))?;
            let omega_stable = omega_stable(method, &options);
            Ok(Member {
                method: method.name(),
                parameters: family
                    .parameters
                    .iter()
                    .zip(p)
                    .map(|(q, v)| (q.key, *v))
                    .collect(),
                rho_infinity: (omega_stable == Limit::Unbounded).then(|| rho_infinity(method)),
                omega_stable,
                period_error: s.period_error,
                damping_ratio: s.damping_ratio,
            })
        })
        .collect::<Result<Vec<_>, PlotError>>()?;
    Ok((family, members))
}

fn build(request: &Request) -> Result<Plot, PlotError> {
    if request.plane {
        return plane(request);
    }
    let (family, members) = members(request)?;
    Ok(chart(
        &family,
        request.omega.unwrap_or(DEFAULT_OMEGA),
        &members,
    ))
}

/// The marker of an unbounded Ω_stable: an arrow on the panel's top edge.
fn unbounded_marker(ink: Ink) -> Marker {
    Marker {
        shape: Shape::ArrowUp,
        size: 6.0,
        ink,
    }
}

/// A member's value of one charted quantity.
type Value = fn(&Member) -> f64;

/// The charted quantities: panel title, axis label and value.
const QUANTITIES: [(&str, &str, Value); 4] = [
    ("ρ∞", "ρ∞", |m| m.rho_infinity.unwrap_or(f64::NAN)),
    (
        "Ω_stable (an arrow on the top edge: unbounded)",
        "Ω_stable",
        |m| m.omega_stable.value().unwrap_or(f64::NAN),
    ),
    ("period error at Ω", "(T̄ − T) / T", |m| {
        m.period_error.unwrap_or(f64::NAN)
    }),
    ("damping ratio at Ω", "ξ̄ = −ln ρ / θ", |m| {
        m.damping_ratio.unwrap_or(f64::NAN)
    }),
];

/// A member's first parameter: the charts' horizontal axis.
fn first_value(m: &Member) -> f64 {
    m.parameters[0].1
}

/// Members grouped by the values of all but the first parameter, each group
/// labelled by them, in the order they first appear.
fn groups<'a>(family: &Family, members: &'a [Member]) -> Vec<(String, Vec<&'a Member>)> {
    let mut groups: Vec<(String, Vec<&Member>)> = Vec::new();
    for m in members {
        let label = family.parameters[1..]
            .iter()
            .zip(&m.parameters[1..])
            .map(|(p, (_, v))| format!("{} = {}", p.symbol, decimals4(*v)))
            .collect::<Vec<_>>()
            .join(", ");
        match groups.iter_mut().find(|(l, _)| *l == label) {
            Some((_, g)) => g.push(m),
            None => groups.push((label, vec![m])),
        }
    }
    groups
}

/// The charts of one family: its members grouped into curves.
struct Charts<'a> {
    family: &'a Family,
    /// The Ω of the period error and the damping ratio.
    omega: f64,
    members: &'a [Member],
    /// The members of each curve, under its label.
    groups: Vec<(String, Vec<&'a Member>)>,
    /// How many members have an unbounded Ω_stable.
    unbounded: usize,
}

impl Charts<'_> {
    /// The panel of quantity `q` of [`QUANTITIES`], a curve per group.
    fn panel(&self, q: usize) -> Panel {
        let (title, label, value) = QUANTITIES[q];
        let title = if q >= 2 {
            format!("{title} = {}", decimals4(self.omega))
        } else {
            title.to_string()
        };
        let y = if q == 1 && self.unbounded > 0 && self.unbounded < self.members.len() {
            // Room above the highest finite limit for the arrows of the unbounded.
            let top = self
                .members
                .iter()
                .filter_map(|m| m.omega_stable.value())
                .fold(0.0, f64::max);
            Axis::linear(label).range(0.0, 1.25 * top)
        } else if q < 2 {
            Axis::linear(label).from(0.0)
        } else {
            Axis::linear(label)
        };
        let mut panel =
            Panel::chart(Axis::linear(self.family.parameters[0].symbol), y).titled(title);
        if q >= 2 {
            panel = panel.with(Layer::HLine {
                y: 0.0,
                stroke: Stroke::reference(),
            });
        }
        for (i, (group, ms)) in self.groups.iter().enumerate() {
            let points = ms.iter().map(|m| (first_value(m), value(m))).collect();
            panel = panel.with(Layer::line_with_markers(
                points,
                Stroke::series(i),
                Marker::series(i),
                group.clone(),
            ));
            if q == 1 {
                for m in ms.iter().filter(|m| m.omega_stable == Limit::Unbounded) {
                    panel = panel.with(Layer::mark(
                        (first_value(m), f64::INFINITY),
                        unbounded_marker(Ink::Series(i)),
                        "",
                    ));
                }
            }
        }
        if q == 1 && self.unbounded == self.members.len() {
            panel = panel.noted(vec!["unbounded for every member".into()]);
        }
        panel
    }

    /// The legend: a line per group, the arrow of an unbounded Ω_stable and a
    /// note on where ρ∞ is drawn.
    fn legend(&self) -> Legend {
        let many = self.groups.len() > 1;
        let mut legend = Legend::titled(if many { self.family.name } else { "" });
        for (i, (group, _)) in self.groups.iter().enumerate() {
            legend = legend.entry(
                group.clone(),
                Swatch::Line(Stroke::series(i), Some(Marker::series(i))),
            );
        }
        if self.unbounded > 0 {
            legend = legend
                .entry(
                    "Ω_stable unbounded:",
                    Swatch::Marker(unbounded_marker(Ink::Foreground)),
                )
                .entry("an arrow on the top edge", Swatch::Blank);
        }
        if self.members.iter().any(|m| m.rho_infinity.is_none()) {
            legend = legend.noted(vec![
                "ρ∞ only where the member".into(),
                "is stable for every Δt".into(),
            ]);
        }
        legend
    }

    /// The caption: the family's range, what the panels show, and how the
    /// unbounded limits and the missing ρ∞ are drawn.
    fn caption(&self) -> String {
        let (family, members) = (self.family, self.members);
        let (lo, hi) = members
            .iter()
            .map(first_value)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        let mut facts = Vec::new();
        if self.unbounded > 0 {
            facts.push(format!(
                "Ω_stable is unbounded for {} of the {} members, drawn as arrows on the top edge of its panel, not as values",
                self.unbounded,
                members.len()
            ));
        }
        if members.iter().any(|m| m.rho_infinity.is_none()) {
            facts.push(
                "ρ∞ is drawn only for members stable for every Δt (the others are unstable as Ω → ∞)"
                    .into(),
            );
        }
        let curves = if self.groups.len() > 1 {
            format!(
                ", one curve per {}",
                family.parameters[1..]
                    .iter()
                    .map(|p| p.symbol)
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        } else {
            String::new()
        };
        format!(
            "The {} family across {} from {} to {} ({} members{curves}): ρ∞, the spectral radius as Ω → ∞; the oscillation \
             limit Ω_stable on x'' = −Kx; and the period error and algorithmic damping ratio of the principal pair at \
             Ω = Δt·√K = {}.{}",
            family.name,
            family.parameters[0].symbol,
            decimals4(lo),
            decimals4(hi),
            members.len(),
            decimals4(self.omega),
            if facts.is_empty() {
                String::new()
            } else {
                format!(" {}.", capitalised(&facts.join("; ")))
            }
        )
    }
}

/// The four panels against the first parameter, one curve per value of the others.
pub fn chart(family: &Family, omega: f64, members: &[Member]) -> Plot {
    let mut groups = groups(family, members);
    // One curve: it is the family; the values the others keep go in the title.
    let fixed = if groups.len() == 1 {
        std::mem::replace(&mut groups[0].0, family.name.to_string())
    } else {
        String::new()
    };
    let charts = Charts {
        family,
        omega,
        members,
        groups,
        unbounded: members
            .iter()
            .filter(|m| m.omega_stable == Limit::Unbounded)
            .count(),
    };
    let panels: Vec<Panel> = (0..QUANTITIES.len()).map(|q| charts.panel(q)).collect();
    let first = family.parameters[0].symbol;
    let title = if fixed.is_empty() {
        format!("{} across {first}", family.name)
    } else {
        format!("{} across {first} ({fixed})", family.name)
    };
    Plot {
        title: title.clone(),
        caption: charts.caption(),
        figure: Figure::grid(title, panels, 2).legend(charts.legend()),
        size: (1200, 900),
    }
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

/// Lines of constant Ω_crit drawn over the plane.
const LEVELS: [f64; 5] = [2.0, 2.5, 3.0, 4.0, 6.0];

/// Search Ω up to this; beyond, Ω_crit counts as unbounded.
const PLANE_MAX: f64 = 100.0;

/// The plane's classes, as indices into its fills.
const UNSTABLE: u8 = 0;
const CONDITIONAL: u8 = 1;
const UNCONDITIONAL: u8 = 2;

/// The stroke of the lines of constant Ω_crit.
const ISO: Stroke = Stroke::solid(Ink::Foreground, 1.5);

/// The stroke of the edges of Newmark's unconditionally stable wedge.
const EDGE: Stroke = Stroke::solid(Ink::Foreground, 3.0).dashed(crate::figure::Dash::Dashed);

/// Each marked member its own shape, in turn.
const SHAPES: [Shape; 4] = [
    Shape::Circle,
    Shape::Square,
    Shape::Triangle,
    Shape::Diamond,
];

/// A two-parameter family's Ω_stable sampled over the plane of its parameters.
struct PlaneGrid {
    family: Family,
    /// The first parameter's values (columns).
    xs: Vec<f64>,
    /// The second parameter's values (rows).
    ys: Vec<f64>,
    /// Ω_stable at every node, row by row.
    limits: Vec<Limit>,
}

impl PlaneGrid {
    /// The family asked for, its plane's values and Ω_stable at each node;
    /// an error unless it has two parameters, each over a range.
    fn of(request: &Request) -> Result<PlaneGrid, PlotError> {
        let (family, mut axes) = grid(request, true)?;
        if family.parameters.len() != 2 {
            return Err(PlotError(format!(
                "--plane draws a two-parameter family over both parameters, and {} has one ({}): leave out --plane, or give --family newmark",
                family.name, family.parameters[0].key
            )));
        }
        let (ys, xs) = (axes.pop().expect("two axes"), axes.pop().expect("two axes"));
        if xs.len() < 2 || ys.len() < 2 {
            return Err(PlotError(format!(
                "--plane needs a range of both {} and {}: give A:B with A < B",
                family.parameters[0].key, family.parameters[1].key
            )));
        }
        // A coarser scan than the default (1e-8 by 2 %): Newmark's stable set on
        // the undamped oscillator is one interval [0, Ω_crit) (closed form,
        // 1/√(γ/2 − β)), so no band can be stepped over.
        let options = LimitOptions {
            max: PLANE_MAX,
            tolerance: request.tolerance,
            ladder_start: 1e-3,
            ladder_ratio: 1.05,
        };
        let nodes: Vec<Method> = ys
            .iter()
            .flat_map(|y| {
                xs.iter()
                    .map(|x| family.spec(&[*x, *y]))
                    .collect::<Vec<_>>()
            })
            .map(|spec| {
                spec.parse()
                    .map_err(|e: crate::method::SpecError| PlotError(e.0))
            })
            .collect::<Result<_, _>>()?;
        let limits: Vec<Limit> = nodes
            .par_iter()
            .map(|m| omega_stable(m, &options))
            .collect();
        Ok(PlaneGrid {
            family,
            xs,
            ys,
            limits,
        })
    }

    /// The upper ends of both ranges.
    fn highs(&self) -> (f64, f64) {
        (self.xs[self.xs.len() - 1], self.ys[self.ys.len() - 1])
    }

    /// The cells of the plane, classed unstable, conditionally or
    /// unconditionally stable.
    fn cells(&self) -> Layer {
        let classes: Vec<u8> = self
            .limits
            .iter()
            .map(|l| match l {
                Limit::Unbounded => UNCONDITIONAL,
                Limit::Finite(0.0) => UNSTABLE,
                Limit::Finite(_) => CONDITIONAL,
            })
            .collect();
        Layer::Cells {
            x_edges: cell_edges(&self.xs),
            y_edges: cell_edges(&self.ys),
            classes,
            fills: vec![
                Some(Ink::Unstable),
                Some(Ink::Oscillating),
                Some(Ink::Monotone),
            ],
        }
    }

    /// The line of Ω_crit = `level`, cut (NaN) where it leaves the stable part of the plane.
    fn level_lines(&self, level: f64) -> Vec<Vec<(f64, f64)>> {
        let (xs, ys) = (&self.xs, &self.ys);
        // The lowest stable sample of each column: level lines end there (below,
        // the field is continued upwards only to keep the lines off the region's edge).
        let lowest: Vec<Option<f64>> = (0..xs.len())
            .map(|i| {
                (0..ys.len())
                    .find(|j| self.limits[j * xs.len() + i] != Limit::Finite(0.0))
                    .map(|j| ys[j])
            })
            .collect();
        let dx = (xs[xs.len() - 1] - xs[0]) / (xs.len() - 1) as f64;
        let in_stable = |(x, y): (f64, f64)| {
            let i = (((x - xs[0]) / dx).round() as usize).min(xs.len() - 1);
            lowest[i].is_some_and(|g| y >= g - 1e-9 * (1.0 + g.abs()))
        };
        let field = level_field(&self.limits, xs.len(), level);
        boundary(xs, ys, &field)
            .into_iter()
            .map(|line| {
                line.into_iter()
                    .map(|p| {
                        if in_stable(p) {
                            p
                        } else {
                            (f64::NAN, f64::NAN)
                        }
                    })
                    .collect::<Vec<_>>()
            })
            .filter(|line| line.iter().filter(|p| p.0.is_finite()).count() > 1)
            .collect()
    }

    /// The labelled lines of each of [`LEVELS`] that crosses the stable
    /// part of the plane, and those levels.
    fn level_layers(&self) -> (Vec<Layer>, Vec<f64>) {
        let mut layers = Vec::new();
        let mut drawn = Vec::new();
        let width = self.highs().0 - self.xs[0];
        for level in LEVELS {
            let lines = self.level_lines(level);
            if lines.is_empty() {
                continue;
            }
            drawn.push(level);
            let label = format!("Ω_crit = {}", decimals4(level));
            for line in &lines {
                // The label three quarters along the line, where the lines are apart.
                let finite: Vec<(f64, f64)> =
                    line.iter().copied().filter(|p| p.0.is_finite()).collect();
                let at = finite[finite.len() * 3 / 4];
                layers.push(Layer::line(line.clone(), ISO, label.clone()));
                layers.push(Layer::Text {
                    at: (at.0 + 0.01 * width, at.1),
                    text: decimals4(level),
                    anchor: Anchor::Start,
                });
            }
        }
        (layers, drawn)
    }

    /// The edges γ = 1/2 and γ = 2β of the unconditionally stable wedge
    /// 2β ≥ γ ≥ 1/2, inside the plane.
    fn wedge(&self) -> [Layer; 2] {
        let (x_hi, y_hi) = self.highs();
        let corner = (0.25, 0.5);
        let end = x_hi.min(0.5 * y_hi);
        [
            Layer::line(vec![corner, (x_hi.max(0.25), 0.5)], EDGE, "γ = 1/2"),
            Layer::line(vec![corner, (end, 2.0 * end)], EDGE, "γ = 2β"),
        ]
    }

    /// The Newmark members of `methods` inside the plane, each with its
    /// (β, γ) and its own marker.
    fn marked(&self, methods: Vec<Method>) -> Vec<(String, (f64, f64), Marker)> {
        let (x_hi, y_hi) = self.highs();
        let named: Vec<Method> = methods
            .into_iter()
            .filter(|m| match m {
                Method::Newmark(n) => {
                    (self.xs[0]..=x_hi).contains(&n.beta) && (self.ys[0]..=y_hi).contains(&n.gamma)
                }
                _ => false,
            })
            .collect();
        named
            .iter()
            .zip(method_series(&named))
            .enumerate()
            .filter_map(|(k, (m, s))| match m {
                Method::Newmark(n) => Some((
                    m.name(),
                    (n.beta, n.gamma),
                    Marker::new(SHAPES[k % SHAPES.len()], 6.0, Ink::Series(s)),
                )),
                _ => None,
            })
            .collect()
    }

    /// The caption: the plane and its sampling, the levels `drawn`, Newmark's
    /// theory (when `newmark`) and the members marked (`names`).
    fn caption(&self, drawn: &[f64], newmark: bool, names: &[String]) -> String {
        let (bx, gy) = (&self.family.parameters[0], &self.family.parameters[1]);
        let (x_hi, y_hi) = self.highs();
        let theory = if newmark {
            " Below γ = 1/2 every member amplifies; inside the dashed wedge 2β ≥ γ ≥ 1/2 every member is stable for \
             every Δt; between them Ω_crit = 1/√(γ/2 − β) (Hughes 1987, §9.1), so the lines of constant Ω_crit are the \
             straight lines γ = 2β + 2/Ω_crit², and on γ = 1/2 the limit is 1/√(1/4 − β)."
        } else {
            ""
        };
        format!(
            "The oscillation limit Ω_crit of every {} member over {} ∈ [{}, {}] and {} ∈ [{}, {}], found by the limit search \
             at {} × {} points (above {} counted as unbounded); the lines of constant Ω_crit are drawn at {}.{theory}{}",
            self.family.name,
            bx.symbol,
            decimals4(self.xs[0]),
            decimals4(x_hi),
            gy.symbol,
            decimals4(self.ys[0]),
            decimals4(y_hi),
            self.xs.len(),
            self.ys.len(),
            decimals4(PLANE_MAX),
            phrase(&drawn.iter().map(|l| decimals4(*l)).collect::<Vec<_>>()),
            if names.is_empty() {
                String::new()
            } else {
                format!(" Marked: {}.", phrase(names))
            }
        )
    }
}

/// The plane's legend: its classes, the levels (when any are `drawn`), the
/// wedge (when `newmark`) and the marked members.
fn plane_legend(drawn: bool, newmark: bool, members: &[(String, (f64, f64), Marker)]) -> Legend {
    let mut legend = Legend::titled("Ω_crit = Δt·√K limit")
        .entry("unstable for every Δt", Swatch::Fill(Ink::Unstable))
        .entry("stable for Ω < Ω_crit", Swatch::Fill(Ink::Oscillating))
        .entry("stable for every Δt", Swatch::Fill(Ink::Monotone));
    if drawn {
        legend = legend.entry("Ω_crit = const (labelled)", Swatch::Line(ISO, None));
    }
    if newmark {
        legend = legend.entry("2β ≥ γ ≥ 1/2 (theory)", Swatch::Line(EDGE, None));
    }
    for (name, _, marker) in members {
        legend = legend.entry(name.clone(), Swatch::Marker(*marker));
    }
    legend
}

/// Ω_stable over the plane of a two-parameter family's parameters.
fn plane(request: &Request) -> Result<Plot, PlotError> {
    let grid = PlaneGrid::of(request)?;
    let (xs, ys) = (&grid.xs, &grid.ys);
    let (bx, gy) = (&grid.family.parameters[0], &grid.family.parameters[1]);
    let (x_hi, y_hi) = grid.highs();
    let x_axis = Axis::linear(bx.symbol).range(xs[0], x_hi);
    let y_axis = Axis::linear(gy.symbol).range(ys[0], y_hi);
    let (levels, drawn_levels) = grid.level_layers();
    let mut panel = Panel::chart(x_axis, y_axis)
        .with(grid.cells())
        .with_all(levels);
    let newmark = grid.family.name == "newmark";
    let members = if newmark {
        panel = panel.with_all(grid.wedge());
        grid.marked(request.methods_or(Method::seed))
    } else {
        Vec::new()
    };
    // Marks, not points: not clipped, so a member on the frame shows whole.
    for (_, at, marker) in &members {
        panel = panel.with(Layer::mark(*at, *marker, ""));
    }
    let legend = plane_legend(!drawn_levels.is_empty(), newmark, &members);
    let names: Vec<String> = members.iter().map(|m| m.0.clone()).collect();
    let caption = grid.caption(&drawn_levels, newmark, &names);
    let title = format!(
        "{}: Ω_crit = Δt·√K limit over ({}, {})",
        grid.family.name, bx.symbol, gy.symbol
    );
    Ok(Plot {
        title: format!("The {} family", grid.family.name),
        caption,
        figure: Figure::single(title, panel).legend(legend),
        size: (1000, 760),
    })
}

/// `Ω_crit − level` at every node, row by row: unbounded is +∞ (outside);
/// an unstable node takes the value of the lowest stable node above it in
/// its column, so that the edge of the unstable region is no level line.
fn level_field(limits: &[Limit], nx: usize, level: f64) -> Vec<f64> {
    let value = |l: &Limit| match l {
        Limit::Unbounded => f64::INFINITY,
        Limit::Finite(w) => w - level,
    };
    let ny = limits.len() / nx;
    let mut field: Vec<f64> = limits.iter().map(value).collect();
    for i in 0..nx {
        let stable = (0..ny).find(|j| limits[j * nx + i] != Limit::Finite(0.0));
        for j in 0..ny {
            if limits[j * nx + i] == Limit::Finite(0.0) {
                field[j * nx + i] = match stable {
                    Some(s) if s > j => field[s * nx + i],
                    _ => f64::NAN,
                };
            }
        }
    }
    field
}
