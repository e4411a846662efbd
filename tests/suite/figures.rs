//! The figure layer and the plot kinds: what every figure must show, read
//! back from the SVG.

use steplab::figure::{
    Axis, Figure, Layer, Panel, RenderOptions, Scale, Stroke, Theme, ticks, to_svg,
};
use steplab::plot::{KINDS, Request, XQuantity, kind};

fn doc(svg: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(svg).unwrap()
}

/// The texts of every `<text class=…>`.
fn texts(svg: &str, class: &str) -> Vec<String> {
    doc(svg)
        .descendants()
        .filter(|n| n.has_tag_name("text") && n.attribute("class") == Some(class))
        .filter_map(|n| n.text().map(str::to_string))
        .collect()
}

/// The pixel points of every polyline of the series labelled `label`.
fn series_points(svg: &str, label: &str) -> Vec<(f64, f64)> {
    let d = doc(svg);
    d.descendants()
        .filter(|n| n.attribute("data-label") == Some(label))
        .flat_map(|g| g.descendants().filter(|n| n.has_tag_name("polyline")))
        .flat_map(|p| {
            p.attribute("points")
                .unwrap()
                .split_whitespace()
                .map(|xy| {
                    let (x, y) = xy.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect::<Vec<_>>()
        })
        .collect()
}

fn extent(points: &[(f64, f64)]) -> (f64, f64) {
    let (x0, x1) = points
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (y0, y1) = points
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
    (x1 - x0, y1 - y0)
}

fn build(name: &str, request: &Request) -> (steplab::plot::Plot, String) {
    let plot = (kind(name).unwrap().build)(request).unwrap();
    let (w, h) = plot.size;
    let svg = to_svg(
        &plot.figure,
        &RenderOptions {
            width: w,
            height: h,
            ..RenderOptions::default()
        },
    );
    (plot, svg)
}

fn methods(specs: &[&str]) -> Vec<steplab::Method> {
    specs.iter().map(|s| s.parse().unwrap()).collect()
}

#[test]
fn tick_labels_are_distinct_increasing_and_exact() {
    let mut ranges = vec![
        (0.0, 0.0021),
        (-0.05, 0.4),
        (0.0, 1e-7),
        (1e5, 1.0002e5),
        (-3.0, 3.0),
    ];
    for k in 0..200 {
        let lo = ((k * 37) % 101) as f64 / 7.0 - 7.0;
        let span = 10f64.powi((k % 13) - 6) * (1.0 + (k % 7) as f64);
        ranges.push((lo, lo + span));
    }
    for (lo, hi) in ranges {
        let (major, _) = ticks(lo, hi, Scale::Linear, 6);
        assert!(
            (2..=13).contains(&major.len()),
            "{lo}..{hi}: {} ticks",
            major.len()
        );
        for w in major.windows(2) {
            assert!(w[0].value < w[1].value);
            assert_ne!(w[0].label, w[1].label, "{lo}..{hi}: repeated label");
        }
        for t in &major {
            assert!(t.value >= lo - 1e-9 * (hi - lo) && t.value <= hi + 1e-9 * (hi - lo));
            // The label is the value: parsing it gives the tick to 12 digits.
            let parsed: f64 = t.label.replace('−', "-").parse().unwrap();
            assert!(
                (parsed - t.value).abs() <= 1e-12 * t.value.abs().max(hi - lo),
                "{t:?}"
            );
        }
    }
    // A log axis over many decades labels decades only.
    let (major, minor) = ticks(1e-14, 1.0, Scale::Log, 8);
    assert!(major.iter().all(|t| t.value.log10().fract().abs() < 1e-12));
    assert!(major.len() <= 8 && !minor.is_empty());
}

#[test]
fn equal_scale_draws_a_circle_round() {
    // Forward Euler's region is the disc |1 + z| ≤ 1: its boundary, drawn
    // with equal scale, is as wide as it is tall, whatever the figure's shape.
    for size in [(1000, 680), (640, 900), (1600, 500)] {
        let (plot, _) = build(
            "region",
            &Request {
                methods: methods(&["forward-euler"]),
                resolution: 200,
                ..Request::default()
            },
        );
        let svg = to_svg(
            &plot.figure,
            &RenderOptions {
                width: size.0,
                height: size.1,
                ..RenderOptions::default()
            },
        );
        let (w, h) = extent(&series_points(&svg, "forward-euler"));
        assert!(w > 50.0, "{size:?}: the circle is drawn ({w} px)");
        assert!((w - h).abs() <= 0.02 * w + 1.0, "{size:?}: {w} × {h} px");
    }
    // And a circle in the figure layer itself.
    let circle: Vec<(f64, f64)> = (0..=90)
        .map(|i| (i as f64 / 90.0 * std::f64::consts::TAU).sin_cos())
        .map(|(s, c)| (3.0 + 2.0 * c, -1.0 + 2.0 * s))
        .collect();
    let panel = Panel::chart(Axis::linear("x"), Axis::linear("y"))
        .equal_scale()
        .with(Layer::line(circle, Stroke::series(0), "c"));
    let svg = to_svg(
        &Figure::single("", panel),
        &RenderOptions {
            width: 1200,
            height: 400,
            ..RenderOptions::default()
        },
    );
    let (w, h) = extent(&series_points(&svg, "c"));
    assert!((w - h).abs() <= 1.0, "{w} × {h}");
}

#[test]
fn captions_name_only_what_the_legend_shows() {
    let all = steplab::method::Method::builtin();
    let names: Vec<String> = all.iter().map(|m| m.name()).collect();
    let cases: Vec<(&str, Request)> = vec![
        (
            "stability",
            Request {
                methods: methods(&["rk4"]),
                resolution: 60,
                ..Request::default()
            },
        ),
        (
            "stability",
            Request {
                methods: methods(&["symplectic-euler", "rk4", "bdf2"]),
                resolution: 60,
                overlay: true,
                ..Request::default()
            },
        ),
        (
            "region",
            Request {
                methods: methods(&["rk3", "rk4"]),
                resolution: 80,
                ..Request::default()
            },
        ),
        (
            "region",
            Request {
                methods: methods(&["rk4"]),
                resolution: 80,
                order_star: true,
                ..Request::default()
            },
        ),
        (
            "spectral-radius",
            Request {
                methods: methods(&["rk4", "leapfrog"]),
                ..Request::default()
            },
        ),
        (
            "period-error",
            Request {
                methods: methods(&["trapezoidal", "fox-goodwin"]),
                ..Request::default()
            },
        ),
        (
            "damping",
            Request {
                methods: methods(&["bathe", "hht-alpha"]),
                x: XQuantity::PeriodRatio,
                ..Request::default()
            },
        ),
    ];
    for (name, request) in cases {
        let (plot, svg) = build(name, &request);
        let legend = texts(&svg, "legend-label").join(" ");
        let panel_titles = texts(&svg, "panel-title").join(" ");
        let title = texts(&svg, "title").join(" ");
        for n in &names {
            // A name inside a longer one (rk3 in rk3-…) is not a mention.
            let mentioned = plot
                .caption
                .split(|c: char| !(c.is_alphanumeric() || "-:=.,".contains(c)))
                .any(|w| w.trim_end_matches([',', '.']) == n);
            if mentioned {
                assert!(
                    legend.contains(n.as_str())
                        || panel_titles.contains(n.as_str())
                        || title.contains(n.as_str()),
                    "{name}: the caption names {n}, the figure does not draw it: {}",
                    plot.caption
                );
            }
        }
    }
}

#[test]
fn every_kind_is_listed_with_its_options() {
    for k in KINDS {
        assert!(!k.summary.is_empty() && !k.options.is_empty(), "{}", k.name);
        assert!(kind(k.name).is_ok());
    }
    assert!(kind("no-such-kind").unwrap_err().0.contains("stability"));
}

#[test]
fn map_cells_share_whole_pixel_edges() {
    let (_, svg) = build(
        "stability",
        &Request {
            methods: methods(&["rk4"]),
            resolution: 97,
            ..Request::default()
        },
    );
    let d = doc(&svg);
    let cells: Vec<(f64, f64, f64, f64)> = d
        .descendants()
        .filter(|n| n.attribute("class") == Some("cell"))
        .map(|n| {
            let f = |a: &str| n.attribute(a).unwrap().parse::<f64>().unwrap();
            (f("x"), f("y"), f("width"), f("height"))
        })
        .collect();
    assert!(cells.len() > 97);
    for c in &cells {
        for v in [c.0, c.1, c.2, c.3] {
            assert_eq!(v, v.round(), "{c:?}: not on whole pixels");
        }
    }
    // Rows tile: each row's top is the next row's bottom.
    let mut tops: Vec<f64> = cells.iter().map(|c| c.1).collect();
    tops.sort_by(f64::total_cmp);
    tops.dedup();
    let bottoms: std::collections::BTreeSet<i64> =
        cells.iter().map(|c| (c.1 + c.3) as i64).collect();
    for t in &tops[1..] {
        assert!(bottoms.contains(&(*t as i64)), "a gap above y = {t}");
    }
}

#[test]
fn print_gives_each_series_its_own_dash() {
    let (plot, _) = build(
        "spectral-radius",
        &Request {
            methods: methods(&["rk3", "rk4", "bathe", "bdf2"]),
            ..Request::default()
        },
    );
    let svg = to_svg(
        &plot.figure,
        &RenderOptions {
            theme: Theme::Print,
            ..RenderOptions::default()
        },
    );
    let d = doc(&svg);
    let mut styles = std::collections::BTreeSet::new();
    for g in d
        .descendants()
        .filter(|n| n.attribute("class") == Some("series"))
    {
        let label = g.attribute("data-label").unwrap();
        if label.contains("past") {
            continue;
        }
        let line = g
            .descendants()
            .find(|n| n.has_tag_name("polyline"))
            .unwrap();
        styles.insert((
            line.attribute("stroke").unwrap().to_string(),
            line.attribute("stroke-dasharray")
                .unwrap_or("solid")
                .to_string(),
        ));
    }
    assert_eq!(styles.len(), 4, "{styles:?}");
}

#[test]
fn lines_never_leave_their_plot() {
    // ρ of forward Euler grows without bound; every drawn point stays in the frame.
    let (_, svg) = build(
        "spectral-radius",
        &Request {
            methods: methods(&["forward-euler"]),
            omega_max: Some(1e3),
            ..Request::default()
        },
    );
    let pts = series_points(&svg, "forward-euler");
    assert!(!pts.is_empty());
    assert!(
        pts.iter()
            .all(|p| (0.0..=1000.0).contains(&p.0) && (0.0..=680.0).contains(&p.1))
    );
}

#[test]
fn a_second_order_form_has_no_complex_plane_region_and_says_what_to_draw() {
    let err = (kind("region").unwrap().build)(&Request {
        methods: methods(&["symplectic-euler"]),
        ..Request::default()
    })
    .unwrap_err();
    assert!(
        err.0.contains("plot stability -m symplectic-euler"),
        "{}",
        err.0
    );
}

#[test]
fn phase_lag_slopes_are_labelled_and_drawn() {
    // On log–log axes a lag c·Ω^(q+1) is a line of slope q + 1: the ratio
    // of two curves' pixel slopes is the ratio of their exponents whatever
    // the axes' scales. Leapfrog lags as Ω³/24 (slope 3), RK4 as Ω⁵/120
    // (slope 5), Yoshida's sixth order as Ω⁷ (slope 7).
    let request = Request {
        methods: methods(&["leapfrog", "rk4", "yoshida6"]),
        ..Request::default()
    };
    let (plot, svg) = build("phase-lag", &request);
    let legend = texts(&svg, "legend-label");
    for label in ["leapfrog · slope 3", "rk4 · slope 5", "yoshida6 · slope 7"] {
        assert!(
            legend.iter().any(|t| t == label),
            "{label} not in {legend:?}"
        );
    }
    assert!(plot.caption.contains("slope q + 1"), "{}", plot.caption);
    let reference = series_points(&svg, "leapfrog");
    let (x_lo, x_hi) = reference
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let window = (x_lo + 0.3 * (x_hi - x_lo), x_lo + 0.55 * (x_hi - x_lo));
    let slope = |label: &str| {
        let p: Vec<(f64, f64)> = series_points(&svg, label)
            .into_iter()
            .filter(|p| p.0 >= window.0 && p.0 <= window.1)
            .collect();
        let (a, b) = (p[0], p[p.len() - 1]);
        (b.1 - a.1) / (b.0 - a.0)
    };
    let base = slope("leapfrog");
    for (label, exponent) in [("rk4", 5.0), ("yoshida6", 7.0)] {
        let ratio = slope(label) / base;
        assert!(
            (ratio - exponent / 3.0).abs() < 0.05 * exponent / 3.0,
            "{label}: drawn slope ratio {ratio} against {}",
            exponent / 3.0
        );
    }
}
