//! Methods as series: one colour per method in every figure, lines that
//! coincide said to coincide, and curves marked where their method is past
//! its stability limit.

use crate::analysis::Limit;
use crate::figure::{Dash, Ink, Layer, Legend, Marker, Shape, Stroke, Swatch};
use crate::math;
use crate::method::Method;

/// The methods of the built-in `specs`, in order: a kind's own set.
pub(crate) fn builtin_methods(specs: &[&str]) -> Vec<Method> {
    specs
        .iter()
        .map(|s| s.parse().expect("a built-in spec"))
        .collect()
}

/// The series index of each of `methods` (its colour, and in print its dash):
/// a built-in method's place among the built-ins, so that it looks the same in
/// every figure; other methods (files, members off the catalogue) from
/// [`OTHERS_FROM`] on, in their order. Where two of `methods` would share
/// a colour (more methods than a palette has), their place in `methods` instead.
pub fn method_series(methods: &[Method]) -> Vec<usize> {
    const PALETTE: usize = 12;
    let builtin = Method::builtin();
    let mut others = 0;
    let global: Vec<usize> = methods
        .iter()
        .map(|m| {
            builtin.iter().position(|b| b == m).unwrap_or_else(|| {
                others += 1;
                OTHERS_FROM + others - 1
            })
        })
        .collect();
    let mut colours: Vec<usize> = global.iter().map(|g| g % PALETTE).collect();
    colours.sort_unstable();
    colours.dedup();
    if colours.len() == methods.len() {
        global
    } else {
        (0..methods.len()).collect()
    }
}

/// The first series index of a method that is not built in: fixed, not the
/// catalogue's length, so that a built-in added at the catalogue's end
/// recolours no figure of other methods. 34 puts the first such method on
/// the palette's eleventh colour, the twelfth the second.
const OTHERS_FROM: usize = 34;

/// The dash of a curve past its method's stability limit (captions name it from here).
pub(crate) const PAST_LIMIT_DASH: Dash = Dash::Dotted;

/// A method's curve: its points and what marks it.
pub(crate) struct Curve {
    /// Legend text.
    pub label: String,
    /// Appended to the label in the legend, not where a twin names it
    /// (`"  (slope 5)"`); empty for none.
    pub note: String,
    /// Series index ([`method_series`]).
    pub series: usize,
    /// The points, in x order.
    pub points: Vec<(f64, f64)>,
    /// Where the method stops being stable along x (`None`: nowhere in the range).
    pub limit: Option<f64>,
}

/// Curves that lie on an earlier one (every point within `1e-9` relative)
/// are drawn dashed on top and labelled "= NAME" in the legend, so that no
/// legend entry names a line that cannot be seen.
pub(crate) fn curve_layers(curves: &[Curve], legend: Legend) -> (Vec<Layer>, Legend) {
    let mut layers = Vec::new();
    let mut legend = legend;
    let mut past_limit = false;
    let twins = twins(curves, |a, b| coincide(&a.points, &b.points));
    for (c, twin) in curves.iter().zip(&twins) {
        let twin = twin.map(|t| &curves[t]);
        let (stroke, label) = twin_style(
            Stroke::series(c.series),
            &format!("{}{}", c.label, c.note),
            twin.map(|t| t.label.as_str()),
        );
        let [inside, outside] = split_at_limit(&c.points, c.limit);
        layers.push(Layer::line(inside, stroke, &c.label));
        if !outside.is_empty() {
            past_limit = true;
            layers.push(Layer::line(
                outside,
                Stroke::series(c.series).dashed(PAST_LIMIT_DASH).width(2.0),
                format!("{} past its stability limit", c.label),
            ));
        }
        legend = legend.entry(label, Swatch::Line(stroke, None));
    }
    for c in curves {
        if let (Some(limit), Some(y)) = (c.limit, value_at(&c.points, c.limit)) {
            layers.push(Layer::Mark {
                at: (limit, y),
                marker: Marker {
                    shape: Shape::Diamond,
                    size: 5.0,
                    ink: Ink::Series(c.series),
                },
                text: String::new(),
            });
        }
    }
    if past_limit {
        legend = legend.entry(
            "past the stability limit (◆)",
            Swatch::Line(
                Stroke {
                    ink: Ink::Muted,
                    width: 2.0,
                    dash: PAST_LIMIT_DASH,
                },
                None,
            ),
        );
    }
    (layers, legend)
}

/// For each item, the first earlier item it is the same as (`same`).
pub(crate) fn twins<T>(items: &[T], same: impl Fn(&T, &T) -> bool) -> Vec<Option<usize>> {
    items
        .iter()
        .enumerate()
        .map(|(k, item)| items[..k].iter().position(|e| same(e, item)))
        .collect()
}

/// The stroke and legend label of a series that lies on `twin` (dashed,
/// wider, "= twin"), or as given when it has none.
pub(crate) fn twin_style(stroke: Stroke, label: &str, twin: Option<&str>) -> (Stroke, String) {
    match twin {
        Some(t) => (
            stroke.dashed(Dash::Dashed).width(2.5),
            format!("{label} (= {t})"),
        ),
        None => (stroke, label.to_string()),
    }
}

/// True when every value of `b` is within `1e-9` of `a`'s (relative to the
/// larger; equal infinities and NaNs count as equal).
pub(crate) fn same_values(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(p, q)| {
            p == q || (p.is_nan() && q.is_nan()) || (p - q).abs() <= 1e-9 * p.abs().max(q.abs())
        })
}

/// True when `b` lies on `a`: same x, every y within 1e-9 of the larger.
fn coincide(a: &[(f64, f64)], b: &[(f64, f64)]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(p, q)| {
            p.0 == q.0
                && (p.1 == q.1
                    || (p.1.is_finite()
                        && q.1.is_finite()
                        && (p.1 - q.1).abs() <= 1e-9 * p.1.abs().max(q.1.abs())))
                || (p.1.is_nan() && q.1.is_nan())
        })
}

/// The points up to `limit` (with the limit itself, interpolated) and those past it.
fn split_at_limit(points: &[(f64, f64)], limit: Option<f64>) -> [Vec<(f64, f64)>; 2] {
    let Some(limit) = limit else {
        return [points.to_vec(), Vec::new()];
    };
    let mut inside: Vec<(f64, f64)> = points.iter().copied().filter(|p| p.0 <= limit).collect();
    let mut outside: Vec<(f64, f64)> = points.iter().copied().filter(|p| p.0 > limit).collect();
    if let Some(y) = value_at(points, Some(limit))
        && !outside.is_empty()
    {
        inside.push((limit, y));
        outside.insert(0, (limit, y));
    }
    [inside, outside]
}

/// The curve's value at `x`, by linear interpolation between its samples.
pub(crate) fn value_at(points: &[(f64, f64)], x: Option<f64>) -> Option<f64> {
    let x = x?;
    let w = points.windows(2).find(|w| w[0].0 <= x && x <= w[1].0)?;
    let ((x0, y0), (x1, y1)) = (w[0], w[1]);
    let y = if x1 > x0 {
        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    } else {
        y0
    };
    y.is_finite().then_some(y)
}

/// A limit as a position on an axis of `scale` times Ω (`None` when unbounded
/// or 0: nothing to mark).
pub(crate) fn limit_along(limit: Limit, scale: f64) -> Option<f64> {
    limit.value().filter(|v| *v > 0.0).map(|v| v * scale)
}

/// `count` values from `lo` to `hi`, evenly spaced (or geometric when `log`).
pub(crate) fn samples(lo: f64, hi: f64, count: usize, log: bool) -> Vec<f64> {
    (0..=count)
        .map(|i| {
            let f = i as f64 / count as f64;
            if log {
                lo * math::powf(hi / lo, f)
            } else {
                lo + (hi - lo) * f
            }
        })
        .collect()
}

/// A dash pattern as a caption names it.
pub(crate) fn dash_name(dash: Dash) -> &'static str {
    match dash {
        Dash::Solid => "solid",
        Dash::Dashed => "dashed",
        Dash::Dotted => "dotted",
        Dash::DashDot => "dash-dotted",
    }
}

/// A marker shape as a caption names it, in the plural.
pub(crate) fn shape_name(shape: Shape) -> &'static str {
    match shape {
        Shape::Circle => "dots",
        Shape::Square => "squares",
        Shape::Triangle => "triangles",
        Shape::Diamond => "diamonds",
        Shape::ArrowUp => "arrows",
    }
}

/// A long series reduced to the largest value in each run of `per`
/// consecutive samples, drawn at the last sample's x: the envelope of an
/// oscillating error survives a reduction to a point per pixel, where every
/// `per`-th sample could land on its troughs. Non-finite values are left
/// out (they end a run that diverges, which is said elsewhere); a stretch
/// with no positive value gives no point on a log axis.
pub(crate) struct Envelope {
    per: usize,
    count: usize,
    worst: f64,
    last_x: f64,
    points: Vec<(f64, f64)>,
}

impl Envelope {
    /// Runs of `per` samples (at least 1).
    pub fn new(per: usize) -> Self {
        Envelope {
            per: per.max(1),
            count: 0,
            worst: f64::NEG_INFINITY,
            last_x: f64::NAN,
            points: Vec::new(),
        }
    }

    /// Takes one sample.
    pub fn push(&mut self, x: f64, y: f64) {
        if y.is_finite() {
            self.worst = self.worst.max(y);
        }
        self.last_x = x;
        self.count += 1;
        if self.count == self.per {
            self.flush();
        }
    }

    fn flush(&mut self) {
        if self.count > 0 && self.worst.is_finite() {
            self.points.push((self.last_x, self.worst));
        }
        self.count = 0;
        self.worst = f64::NEG_INFINITY;
    }

    /// The points, the last (shorter) run included.
    pub fn finish(mut self) -> Vec<(f64, f64)> {
        self.flush();
        self.points
    }
}

/// A number for a title or caption: at most `digits` significant digits,
/// no trailing zeros (`0.1`, `1.9`, `100`, `2.5e-5`).
pub(crate) fn short(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = math::log10(x.abs()).floor() as i32;
    if !(-4..6).contains(&magnitude) {
        let s = format!("{:.*e}", digits.saturating_sub(1), x);
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = if mantissa.contains('.') {
            mantissa.trim_end_matches('0').trim_end_matches('.')
        } else {
            mantissa
        };
        return format!("{mantissa}e{exponent}");
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Cell edges centred on increasing `samples`: halfway between neighbours,
/// the first and last cells half cells ending on the first and last sample.
pub(crate) fn cell_edges(samples: &[f64]) -> Vec<f64> {
    let n = samples.len();
    (0..=n)
        .map(|k| match k {
            0 => samples[0],
            k if k == n => samples[n - 1],
            k => 0.5 * (samples[k - 1] + samples[k]),
        })
        .collect()
}

/// A number as a label: at most four decimals, no trailing zeros, `−` for negatives.
pub(crate) fn decimals4(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    match s {
        "-0" => "0".into(),
        s => s.replace('-', "−"),
    }
}
