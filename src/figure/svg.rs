//! The renderer: a [`Figure`] as an SVG document.
//!
//! Written directly, not through a plotting backend, for four reasons the
//! figures need: coordinates keep their fractions (cells of a map share their
//! edges exactly), dashes are `stroke-dasharray` (one element per line, not
//! one per dash), groups carry class names (tests find the legend, the axes
//! and each series by them), and text is placed by its baseline (it renders
//! the same in browsers and in resvg).
//!
//! Output is deterministic: fixed element order, numbers with two decimals.

use std::fmt::Write;

use super::axis::{Scale, Tick, range_of, ticks};
use super::layout::*;
use super::theme::{Rgb, Theme};
use super::{
    Anchor, Axis, Dash, Figure, Ink, Layer, Legend, Marker, Panel, RenderOptions, SIZE_RANGE,
    Shape, Stroke, Swatch,
};

/// The figure as an SVG document, `options.width` × `options.height` pixels
/// (clamped to [`SIZE_RANGE`]).
pub fn to_svg(figure: &Figure, options: &RenderOptions) -> String {
    let clamp = |v: u32| f64::from(v.clamp(SIZE_RANGE.0, SIZE_RANGE.1));
    let (w, h) = (clamp(options.width), clamp(options.height));
    let theme = options.theme;
    let mut svg = Svg::new(w, h, theme);
    let title = options.title.as_deref().unwrap_or(&figure.title);
    let mut top = 8.0;
    if !title.is_empty() {
        svg.text(
            (w / 2.0, top + TITLE_PX),
            title,
            TITLE_PX,
            Anchor::Middle,
            Ink::Foreground,
            "title",
        );
        top += TITLE_PX + 16.0;
    }
    let legend_width = legend_width(&figure.legend, w);
    if legend_width > 0.0 {
        let area = Rect {
            x: w - legend_width,
            y: top,
            w: legend_width,
            h: h - top,
        };
        draw_legend(&mut svg, &figure.legend, area);
    }
    let n = figure.panels.len().max(1);
    let columns = figure.columns.clamp(1, n);
    let rows = n.div_ceil(columns);
    let (cell_w, cell_h) = ((w - legend_width) / columns as f64, (h - top) / rows as f64);
    for (k, panel) in figure.panels.iter().enumerate() {
        let cell = Rect {
            x: (k % columns) as f64 * cell_w,
            y: top + (k / columns) as f64 * cell_h,
            w: cell_w,
            h: cell_h,
        };
        draw_panel(&mut svg, panel, cell, options, k);
    }
    svg.finish()
}

/// The legend column's width: its longest text plus a swatch, within
/// [150, 40 % of the figure]; 0 without a legend.
fn legend_width(legend: &Legend, w: f64) -> f64 {
    if legend.is_empty() {
        return 0.0;
    }
    let widest = legend
        .entries
        .iter()
        .map(|e| text_width(&e.label, LEGEND_PX) + SWATCH + 14.0)
        .chain([text_width(&legend.title, LEGEND_PX)])
        .chain(legend.notes.iter().map(|n| text_width(n, LEGEND_PX)))
        .fold(0.0, f64::max);
    (widest + 28.0).clamp(150.0, 0.4 * w)
}

/// A legend entry's swatch from `x`, centred on the height `mid`.
fn draw_swatch(svg: &mut Svg, swatch: Swatch, x: f64, mid: f64) {
    match swatch {
        Swatch::Line(stroke, marker) => {
            svg.polyline(&[(x, mid), (x + SWATCH, mid)], &stroke, "swatch");
            if let Some(m) = marker {
                svg.marker((x + SWATCH / 2.0, mid), &m);
            }
        }
        Swatch::Fill(ink) => svg.rect(
            Rect {
                x,
                y: mid - 7.0,
                w: SWATCH,
                h: 14.0,
            },
            ink,
            "swatch",
        ),
        Swatch::Marker(m) => svg.marker((x + SWATCH / 2.0, mid), &m),
        Swatch::Blank => {}
    }
}

/// How many of a legend's `entries` fit in `room`, and the height of a row.
fn legend_rows(entries: usize, room: f64) -> (usize, f64) {
    let row = if entries == 0 {
        LEGEND_ROW
    } else {
        (room / entries as f64).clamp(LEGEND_ROW_MIN, LEGEND_ROW)
    };
    let fits = if entries as f64 * row <= room {
        entries
    } else {
        // Keep a row to say how many were left out.
        ((room / row) as usize).saturating_sub(1)
    };
    (fits, row)
}

fn draw_legend(svg: &mut Svg, legend: &Legend, area: Rect) {
    svg.open("legend");
    let x = area.x + 8.0;
    let mut y = area.y + 24.0;
    if !legend.title.is_empty() {
        svg.text(
            (x, y),
            &legend.title,
            LEGEND_PX,
            Anchor::Start,
            Ink::Foreground,
            "legend-title",
        );
        y += 10.0;
    }
    let notes = legend.notes.len() as f64 * 20.0 + if legend.notes.is_empty() { 0.0 } else { 14.0 };
    let room = (area.bottom() - y - notes - 8.0).max(0.0);
    let entries = legend.entries.len();
    let (fits, row) = legend_rows(entries, room);
    for e in &legend.entries[..fits] {
        y += row;
        draw_swatch(svg, e.swatch, x, y - 0.35 * LEGEND_PX);
        svg.text(
            (x + SWATCH + 8.0, y),
            &e.label,
            LEGEND_PX,
            Anchor::Start,
            Ink::Foreground,
            "legend-label",
        );
    }
    if fits < entries {
        y += row;
        svg.text(
            (x, y),
            &format!("… and {} more", entries - fits),
            LEGEND_PX,
            Anchor::Start,
            Ink::Muted,
            "legend-more",
        );
    }
    y += 14.0;
    for note in &legend.notes {
        y += 20.0;
        svg.text(
            (x, y),
            note,
            LEGEND_PX,
            Anchor::Start,
            Ink::Foreground,
            "legend-note",
        );
    }
    svg.close();
}

/// An axis as drawn: its range in axis coordinates (log₁₀ for a log axis) and its ticks.
struct Drawn {
    scale: Scale,
    lo: f64,
    hi: f64,
    major: Vec<Tick>,
    minor: Vec<f64>,
}

impl Drawn {
    fn new(scale: Scale, (lo, hi): (f64, f64), target: usize) -> Self {
        let (major, minor) = ticks(lo, hi, scale, target);
        Drawn {
            scale,
            lo: scale.coordinate(lo),
            hi: scale.coordinate(hi),
            major,
            minor,
        }
    }

    /// Where `v` falls, as a fraction of the axis (0 at `lo`).
    fn fraction(&self, v: f64) -> f64 {
        (self.scale.coordinate(v) - self.lo) / (self.hi - self.lo)
    }
}

/// The data of a panel along one axis (`pick` chooses x or y), for its range.
fn extent(panel: &Panel, pick: impl Fn((f64, f64)) -> f64 + Copy, horizontal: bool) -> Vec<f64> {
    let mut values = Vec::new();
    for layer in &panel.layers {
        match layer {
            Layer::Line { points, .. } | Layer::Points { points, .. } => {
                values.extend(points.iter().map(|p| pick(*p)))
            }
            Layer::Cells {
                x_edges, y_edges, ..
            } => {
                let edges = if horizontal { x_edges } else { y_edges };
                values.extend(edges.first().into_iter().chain(edges.last()).copied());
            }
            Layer::Band { x, y, .. } => {
                if let Some((a, b)) = if horizontal { x } else { y } {
                    values.extend([*a, *b]);
                }
            }
            Layer::HLine { y, .. } if !horizontal => values.push(*y),
            Layer::VLine { x, .. } if horizontal => values.push(*x),
            Layer::Mark { at, .. } | Layer::Text { at, .. } => values.push(pick(*at)),
            _ => {}
        }
    }
    values
}

fn axis_range(axis: &Axis, over: Option<(f64, f64)>, data: Vec<f64>) -> ((f64, f64), bool) {
    let (min, max) = match over {
        Some((a, b)) => (Some(a), Some(b)),
        None => (axis.min, axis.max),
    };
    let fixed = min.is_some() && max.is_some();
    (range_of(axis.scale, min, max, data.into_iter()), fixed)
}

/// The lines of a panel without axes, from `top` down the cell.
fn draw_text_lines(svg: &mut Svg, lines: &[String], cell: Rect, top: f64) {
    for (i, line) in lines.iter().enumerate() {
        svg.text(
            (cell.x + 24.0, top + 30.0 + 22.0 * i as f64),
            line,
            LEGEND_PX,
            Anchor::Start,
            Ink::Foreground,
            "note",
        );
    }
}

/// The plot area of a chart in `cell` below `top`, and the ranges of its
/// axes; with equal scale the free range widens (or, both ranges fixed, the
/// plot area shrinks) so that a unit is as long on both axes.
fn plot_area(
    panel: &Panel,
    cell: Rect,
    top: f64,
    options: &RenderOptions,
) -> (Rect, (f64, f64), (f64, f64)) {
    let (x_range, x_fixed) = axis_range(&panel.x, options.x_range, extent(panel, |p| p.0, true));
    let (y_range, y_fixed) = axis_range(&panel.y, options.y_range, extent(panel, |p| p.1, false));
    // The plot's height does not depend on the tick labels' width: the
    // labels measured are those drawn (the same number of ticks).
    let h = (cell.bottom() - top - 4.0 - (TICK_PX + AXIS_PX + 26.0)).max(20.0);
    let y_first = Drawn::new(panel.y.scale, y_range, y_tick_target(h));
    let label_w = y_first
        .major
        .iter()
        .map(|t| text_width(&t.label, TICK_PX))
        .fold(0.0, f64::max);
    let left = cell.x + AXIS_PX + 18.0 + label_w;
    let mut plot = Rect {
        x: left,
        y: top + 4.0,
        w: (cell.right() - 28.0 - left).max(20.0),
        h,
    };
    let (mut x_range, mut y_range) = (x_range, y_range);
    if panel.equal_scale && panel.x.scale == Scale::Linear && panel.y.scale == Scale::Linear {
        let ux = (x_range.1 - x_range.0) / plot.w;
        let uy = (y_range.1 - y_range.0) / plot.h;
        let widen = |(lo, hi): (f64, f64), span: f64| {
            let mid = 0.5 * (lo + hi);
            (mid - 0.5 * span, mid + 0.5 * span)
        };
        match (x_fixed, y_fixed) {
            (true, true) => {
                // Both ranges are the user's: the plot shrinks instead.
                let u = ux.max(uy);
                let (w, h) = ((x_range.1 - x_range.0) / u, (y_range.1 - y_range.0) / u);
                plot.x += 0.5 * (plot.w - w);
                plot.y += 0.5 * (plot.h - h);
                plot.w = w;
                plot.h = h;
            }
            _ if ux > uy && !y_fixed || x_fixed => y_range = widen(y_range, ux * plot.h),
            _ => x_range = widen(x_range, uy * plot.w),
        }
    }
    (plot, x_range, y_range)
}

/// The panel's notes in a faded box at the plot's lower left.
fn draw_notes(svg: &mut Svg, notes: &[String], plot: Rect) {
    let lines = notes.len() as f64;
    let widest = notes
        .iter()
        .map(|n| text_width(n, TICK_PX))
        .fold(0.0, f64::max);
    let boxed = Rect {
        x: plot.x + 6.0,
        y: plot.bottom() - 6.0 - 18.0 * lines - 6.0,
        w: widest + 12.0,
        h: 18.0 * lines + 6.0,
    };
    svg.rect_faded(boxed);
    for (i, note) in notes.iter().enumerate() {
        svg.text(
            (boxed.x + 6.0, boxed.y + 17.0 + 18.0 * i as f64),
            note,
            TICK_PX,
            Anchor::Start,
            Ink::Foreground,
            "note",
        );
    }
}

fn draw_panel(svg: &mut Svg, panel: &Panel, cell: Rect, options: &RenderOptions, k: usize) {
    svg.open("panel");
    let mut top = cell.y + 6.0;
    if !panel.title.is_empty() {
        svg.text(
            (cell.x + cell.w / 2.0, top + PANEL_TITLE_PX),
            &panel.title,
            PANEL_TITLE_PX,
            Anchor::Middle,
            Ink::Foreground,
            "panel-title",
        );
        top += PANEL_TITLE_PX + 8.0;
    }
    if !panel.axes {
        draw_text_lines(svg, &panel.notes, cell, top);
        svg.close();
        return;
    }
    let (plot, x_range, y_range) = plot_area(panel, cell, top, options);
    let x_axis = x_axis(panel.x.scale, x_range, plot.w);
    let y_axis = Drawn::new(panel.y.scale, y_range, y_tick_target(plot.h));
    let map = Map {
        plot,
        x: &x_axis,
        y: &y_axis,
    };
    draw_grid(svg, &map, options.theme);
    let clip = format!("clip{k}");
    svg.clip_path(&clip, plot);
    // Marks sit on the axes (limits), so they are not clipped with the rest.
    let is_mark = |l: &&Layer| matches!(l, Layer::Mark { .. });
    svg.open_clipped("layers", &clip);
    for layer in panel.layers.iter().filter(|l| !is_mark(l)) {
        draw_layer(svg, &map, layer);
    }
    svg.close();
    svg.open("marks");
    for layer in panel.layers.iter().filter(is_mark) {
        draw_layer(svg, &map, layer);
    }
    svg.close();
    draw_axes(svg, &map, panel);
    if !panel.notes.is_empty() {
        draw_notes(svg, &panel.notes, plot);
    }
    svg.close();
}

/// About one labelled tick per 55 px of height, 3 to 10.
/// The x axis over `width` pixels: about a tick per 90 px, fewer where
/// the widest label and a gap of half an em do not fit between two ticks.
fn x_axis(scale: Scale, range: (f64, f64), width: f64) -> Drawn {
    let mut target = (width / 90.0).clamp(2.0, 10.0) as usize;
    loop {
        let axis = Drawn::new(scale, range, target);
        let spacing = axis
            .major
            .windows(2)
            .map(|t| (axis.fraction(t[1].value) - axis.fraction(t[0].value)).abs() * width)
            .fold(f64::INFINITY, f64::min);
        let widest = axis
            .major
            .iter()
            .map(|t| text_width(&t.label, TICK_PX))
            .fold(0.0, f64::max);
        if target <= 1 || widest + 0.5 * TICK_PX <= spacing {
            return axis;
        }
        target -= 1;
    }
}

fn y_tick_target(height: f64) -> usize {
    (height / 55.0).clamp(3.0, 10.0) as usize
}

/// Data to pixels in one panel.
struct Map<'a> {
    plot: Rect,
    x: &'a Drawn,
    y: &'a Drawn,
}

impl Map<'_> {
    fn px(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (
            self.plot.x + self.x.fraction(x) * self.plot.w,
            self.plot.bottom() - self.y.fraction(y) * self.plot.h,
        )
    }
    fn px_x(&self, x: f64) -> f64 {
        self.plot.x + self.x.fraction(x) * self.plot.w
    }
    fn px_y(&self, y: f64) -> f64 {
        self.plot.bottom() - self.y.fraction(y) * self.plot.h
    }
}

fn draw_grid(svg: &mut Svg, map: &Map<'_>, theme: Theme) {
    let (major, minor) = theme.grid();
    let p = map.plot;
    svg.open("grid");
    for (values, colour) in [
        (map.x.minor.clone(), minor),
        (map.x.major.iter().map(|t| t.value).collect(), major),
    ] {
        for v in values {
            let x = map.px_x(v);
            if x >= p.x - 0.01 && x <= p.right() + 0.01 {
                svg.raw_line((x, p.y), (x, p.bottom()), colour, 1.0);
            }
        }
    }
    for (values, colour) in [
        (map.y.minor.clone(), minor),
        (map.y.major.iter().map(|t| t.value).collect(), major),
    ] {
        for v in values {
            let y = map.px_y(v);
            if y >= p.y - 0.01 && y <= p.bottom() + 0.01 {
                svg.raw_line((p.x, y), (p.right(), y), colour, 1.0);
            }
        }
    }
    svg.close();
}

fn draw_axes(svg: &mut Svg, map: &Map<'_>, panel: &Panel) {
    let p = map.plot;
    let fg = svg.colour(Ink::Foreground);
    svg.open("x-axis");
    svg.raw_line((p.x, p.bottom()), (p.right(), p.bottom()), fg, 1.0);
    for t in &map.x.major {
        let x = map.px_x(t.value);
        if x < p.x - 0.01 || x > p.right() + 0.01 {
            continue;
        }
        svg.raw_line((x, p.bottom()), (x, p.bottom() + 5.0), fg, 1.0);
        svg.text(
            (x, p.bottom() + 8.0 + TICK_PX),
            &t.label,
            TICK_PX,
            Anchor::Middle,
            Ink::Foreground,
            "tick",
        );
    }
    svg.text(
        (p.x + p.w / 2.0, p.bottom() + 16.0 + TICK_PX + AXIS_PX),
        &panel.x.label,
        AXIS_PX,
        Anchor::Middle,
        Ink::Foreground,
        "axis-label",
    );
    svg.close();
    svg.open("y-axis");
    svg.raw_line((p.x, p.y), (p.x, p.bottom()), fg, 1.0);
    let mut widest: f64 = 0.0;
    for t in &map.y.major {
        let y = map.px_y(t.value);
        if y < p.y - 0.01 || y > p.bottom() + 0.01 {
            continue;
        }
        svg.raw_line((p.x - 5.0, y), (p.x, y), fg, 1.0);
        svg.text(
            (p.x - 8.0, y + 0.35 * TICK_PX),
            &t.label,
            TICK_PX,
            Anchor::End,
            Ink::Foreground,
            "tick",
        );
        widest = widest.max(text_width(&t.label, TICK_PX));
    }
    svg.vertical_text(
        (p.x - 14.0 - widest - 0.3 * AXIS_PX, p.y + p.h / 2.0),
        &panel.y.label,
        AXIS_PX,
    );
    svg.close();
}

/// A line through `points`, clipped to the plot, with `marker` on each
/// point inside it.
fn draw_line(
    svg: &mut Svg,
    map: &Map<'_>,
    points: &[(f64, f64)],
    stroke: &Stroke,
    marker: Option<&Marker>,
    label: &str,
) {
    let p = map.plot;
    svg.open_labelled("series", label);
    let pixels: Vec<(f64, f64)> = points.iter().map(|q| map.px(*q)).collect();
    for piece in clip_polyline(&pixels, p) {
        svg.polyline(&piece, stroke, "line");
    }
    if let Some(m) = marker {
        for q in &pixels {
            if q.0.is_finite() && q.1.is_finite() && p.contains(*q) {
                svg.marker(*q, m);
            }
        }
    }
    svg.close();
}

/// Cells between the edges, filled by class; a run of equal cells in a row
/// is one rectangle.
fn draw_cells(
    svg: &mut Svg,
    map: &Map<'_>,
    x_edges: &[f64],
    y_edges: &[f64],
    classes: &[u8],
    fills: &[Option<Ink>],
) {
    let p = map.plot;
    // Edges on whole pixels: neighbours share an edge exactly, and
    // drawn without anti-aliasing no seam shows between them.
    let nx = x_edges.len().saturating_sub(1);
    let xs: Vec<f64> = x_edges.iter().map(|x| map.px_x(*x).round()).collect();
    let plot = Rect {
        x: p.x.round(),
        y: p.y.round(),
        w: p.right().round() - p.x.round(),
        h: p.bottom().round() - p.y.round(),
    };
    svg.open_crisp("cells");
    for (j, row) in classes.chunks(nx.max(1)).enumerate() {
        let (Some(y0), Some(y1)) = (y_edges.get(j), y_edges.get(j + 1)) else {
            break;
        };
        let (top, bottom) = (map.px_y(*y1).round(), map.px_y(*y0).round());
        let mut i = 0;
        while i < row.len() {
            let class = row[i];
            let mut end = i + 1;
            while end < row.len() && row[end] == class {
                end += 1;
            }
            if let Some(Some(ink)) = fills.get(class as usize)
                && bottom > top
            {
                let cell = Rect {
                    x: xs[i],
                    y: top,
                    w: xs[end] - xs[i],
                    h: bottom - top,
                };
                if let Some(cell) = intersect(cell, plot) {
                    svg.rect(cell, *ink, "cell");
                }
            }
            i = end;
        }
    }
    svg.close();
}

/// A marker at `at` (an arrow on the top edge where `at` is above the
/// plot), with its text beside it.
fn draw_mark(svg: &mut Svg, map: &Map<'_>, at: (f64, f64), marker: &Marker, text: &str) {
    let p = map.plot;
    let above = at.1 == f64::INFINITY;
    let (x, y) = if above {
        (map.px_x(at.0), p.y + marker.size + 2.0)
    } else {
        map.px(at)
    };
    if !(x.is_finite() && y.is_finite() && p.contains((x, y))) {
        return;
    }
    let marker = if above {
        Marker {
            shape: Shape::ArrowUp,
            ..*marker
        }
    } else {
        *marker
    };
    svg.marker((x, y), &marker);
    if !text.is_empty() {
        // Right of and above the marker, moved left where it would leave the plot.
        let width = text_width(text, TICK_PX);
        let tx = if x + 8.0 + width > p.right() {
            (x - 8.0 - width).max(p.x + 2.0)
        } else {
            x + 8.0
        };
        let ty = (y - 8.0).max(p.y + TICK_PX);
        svg.text_boxed((tx, ty), text, TICK_PX);
    }
}

fn draw_layer(svg: &mut Svg, map: &Map<'_>, layer: &Layer) {
    let p = map.plot;
    let inside = |q: (f64, f64)| q.0.is_finite() && q.1.is_finite() && p.contains(q);
    match layer {
        Layer::Line {
            points,
            stroke,
            marker,
            label,
        } => draw_line(svg, map, points, stroke, marker.as_ref(), label),
        Layer::Points {
            points,
            marker,
            label,
        } => {
            svg.open_labelled("points", label);
            for q in points {
                let q = map.px(*q);
                if inside(q) {
                    svg.marker(q, marker);
                }
            }
            svg.close();
        }
        Layer::Cells {
            x_edges,
            y_edges,
            classes,
            fills,
        } => draw_cells(svg, map, x_edges, y_edges, classes, fills),
        Layer::Band { x, y, fill } => {
            let (x0, x1) = x.map_or((p.x, p.right()), |(a, b)| (map.px_x(a), map.px_x(b)));
            let (y1, y0) = y.map_or((p.y, p.bottom()), |(a, b)| (map.px_y(b), map.px_y(a)));
            let band = Rect {
                x: x0.min(x1),
                y: y1.min(y0),
                w: (x1 - x0).abs(),
                h: (y0 - y1).abs(),
            };
            if let Some(band) = intersect(band, p) {
                svg.rect(band, *fill, "band");
            }
        }
        Layer::HLine { y, stroke } => {
            let y = map.px_y(*y);
            if y.is_finite() && y >= p.y - 0.01 && y <= p.bottom() + 0.01 {
                svg.polyline(&[(p.x, y), (p.right(), y)], stroke, "reference");
            }
        }
        Layer::VLine { x, stroke } => {
            let x = map.px_x(*x);
            if x.is_finite() && x >= p.x - 0.01 && x <= p.right() + 0.01 {
                svg.polyline(&[(x, p.y), (x, p.bottom())], stroke, "reference");
            }
        }
        Layer::Mark { at, marker, text } => draw_mark(svg, map, *at, marker, text),
        Layer::Text { at, text, anchor } => {
            let q = map.px(*at);
            if inside(q) {
                svg.text(q, text, TICK_PX, *anchor, Ink::Foreground, "label");
            }
        }
    }
}

fn intersect(a: Rect, b: Rect) -> Option<Rect> {
    let (x0, y0) = (a.x.max(b.x), a.y.max(b.y));
    let (x1, y1) = (a.right().min(b.right()), a.bottom().min(b.bottom()));
    (x1 > x0 && y1 > y0 && x0.is_finite() && y0.is_finite()).then_some(Rect {
        x: x0,
        y: y0,
        w: x1 - x0,
        h: y1 - y0,
    })
}

/// A polyline in pixels cut to the pieces inside `r`, each segment clipped
/// (Liang–Barsky) so that lines leave the plot at its edge; a non-finite
/// point breaks the line.
fn clip_polyline(points: &[(f64, f64)], r: Rect) -> Vec<Vec<(f64, f64)>> {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let flush = |current: &mut Vec<(f64, f64)>, pieces: &mut Vec<Vec<(f64, f64)>>| {
        if current.len() > 1 {
            pieces.push(std::mem::take(current));
        }
        current.clear();
    };
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let finite = a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite();
        let Some((a2, b2)) = finite.then(|| clip_segment(a, b, r)).flatten() else {
            flush(&mut current, &mut pieces);
            continue;
        };
        if current.last() != Some(&a2) {
            flush(&mut current, &mut pieces);
            current.push(a2);
        }
        current.push(b2);
        if b2 != b {
            flush(&mut current, &mut pieces);
        }
    }
    flush(&mut current, &mut pieces);
    if pieces.is_empty() && points.len() == 1 && r.contains(points[0]) {
        pieces.push(vec![points[0], points[0]]);
    }
    pieces
}

/// The part of the segment `a`–`b` inside `r`.
fn clip_segment(a: (f64, f64), b: (f64, f64), r: Rect) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.x),
        (dx, r.right() - a.0),
        (-dy, a.1 - r.y),
        (dy, r.bottom() - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

/// An SVG document being written.
struct Svg {
    out: String,
    theme: Theme,
}

/// A pixel coordinate: two decimals, no trailing zeros.
fn n(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The font every text names: the face PNGs are drawn with (every family
/// maps to it there), then faces of the same widths a browser may have.
pub(crate) const FONT_FAMILY: &str =
    "DejaVu Sans Condensed, Liberation Sans, Arial, Helvetica, sans-serif";

impl Svg {
    fn new(w: f64, h: f64, theme: Theme) -> Self {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" font-family=\"{FONT_FAMILY}\">",
            n(w),
            n(h),
            n(w),
            n(h)
        );
        let _ = writeln!(
            out,
            "<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"{}\"/>",
            n(w),
            n(h),
            theme.background().hex()
        );
        Svg { out, theme }
    }

    fn finish(mut self) -> String {
        self.out.push_str("</svg>\n");
        self.out
    }

    fn colour(&self, ink: Ink) -> Rgb {
        self.theme.colour(ink)
    }

    fn open(&mut self, class: &str) {
        let _ = writeln!(self.out, "<g class=\"{class}\">");
    }

    fn open_labelled(&mut self, class: &str, label: &str) {
        let _ = writeln!(
            self.out,
            "<g class=\"{class}\" data-label=\"{}\">",
            escape(label)
        );
    }

    fn open_clipped(&mut self, class: &str, clip: &str) {
        let _ = writeln!(self.out, "<g class=\"{class}\" clip-path=\"url(#{clip})\">");
    }

    /// A group drawn without anti-aliasing, so that abutting cells show no seam.
    fn open_crisp(&mut self, class: &str) {
        let _ = writeln!(
            self.out,
            "<g class=\"{class}\" shape-rendering=\"crispEdges\">"
        );
    }

    fn close(&mut self) {
        self.out.push_str("</g>\n");
    }

    fn clip_path(&mut self, id: &str, r: Rect) {
        let _ = writeln!(
            self.out,
            "<defs><clipPath id=\"{id}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath></defs>",
            n(r.x),
            n(r.y),
            n(r.w),
            n(r.h)
        );
    }

    fn raw_line(&mut self, a: (f64, f64), b: (f64, f64), colour: Rgb, width: f64) {
        let _ = writeln!(
            self.out,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{}\"/>",
            n(a.0),
            n(a.1),
            n(b.0),
            n(b.1),
            colour.hex(),
            n(width)
        );
    }

    fn polyline(&mut self, points: &[(f64, f64)], stroke: &Stroke, class: &str) {
        let dash = match self.theme.dash(stroke.ink, stroke.dash) {
            Dash::Solid => String::new(),
            Dash::Dashed => format!(
                " stroke-dasharray=\"{} {}\"",
                n(5.0 * stroke.width + 2.0),
                n(3.0 * stroke.width + 1.0)
            ),
            Dash::Dotted => format!(
                " stroke-dasharray=\"{} {}\" stroke-linecap=\"round\"",
                n(0.1),
                n(2.5 * stroke.width + 1.0)
            ),
            Dash::DashDot => format!(
                " stroke-dasharray=\"{} {} {} {}\"",
                n(5.0 * stroke.width + 2.0),
                n(2.0 * stroke.width + 1.0),
                n(stroke.width),
                n(2.0 * stroke.width + 1.0)
            ),
        };
        let mut list = String::new();
        for (i, p) in points.iter().enumerate() {
            if i > 0 {
                list.push(' ');
            }
            let _ = write!(list, "{},{}", n(p.0), n(p.1));
        }
        let _ = writeln!(
            self.out,
            "<polyline class=\"{class}\" points=\"{list}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"{dash}/>",
            self.colour(stroke.ink).hex(),
            n(stroke.width)
        );
    }

    fn rect(&mut self, r: Rect, ink: Ink, class: &str) {
        let _ = writeln!(
            self.out,
            "<rect class=\"{class}\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"/>",
            n(r.x),
            n(r.y),
            n(r.w),
            n(r.h),
            self.colour(ink).hex()
        );
    }

    /// A background box that lets text over a chart be read.
    fn rect_faded(&mut self, r: Rect) {
        let _ = writeln!(
            self.out,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" fill-opacity=\"0.8\"/>",
            n(r.x),
            n(r.y),
            n(r.w),
            n(r.h),
            self.theme.background().hex()
        );
    }

    fn marker(&mut self, (x, y): (f64, f64), m: &Marker) {
        let colour = self.colour(m.ink).hex();
        let s = m.size;
        let points = |pts: &[(f64, f64)]| {
            pts.iter()
                .map(|(dx, dy)| format!("{},{}", n(x + dx), n(y + dy)))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let _ = match self.theme.shape(m.ink, m.shape) {
            Shape::Circle => writeln!(
                self.out,
                "<circle class=\"marker\" cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{colour}\"/>",
                n(x),
                n(y),
                n(s)
            ),
            Shape::Square => writeln!(
                self.out,
                "<rect class=\"marker\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{colour}\"/>",
                n(x - 0.85 * s),
                n(y - 0.85 * s),
                n(1.7 * s),
                n(1.7 * s)
            ),
            Shape::Triangle => writeln!(
                self.out,
                "<polygon class=\"marker\" points=\"{}\" fill=\"{colour}\"/>",
                points(&[(0.0, -1.15 * s), (s, 0.75 * s), (-s, 0.75 * s)])
            ),
            Shape::Diamond => writeln!(
                self.out,
                "<polygon class=\"marker\" points=\"{}\" fill=\"{colour}\"/>",
                points(&[
                    (0.0, -1.2 * s),
                    (1.2 * s, 0.0),
                    (0.0, 1.2 * s),
                    (-1.2 * s, 0.0)
                ])
            ),
            Shape::ArrowUp => writeln!(
                self.out,
                "<polygon class=\"marker arrow\" points=\"{}\" fill=\"{colour}\"/>",
                points(&[
                    (0.0, -s),
                    (s, 0.2 * s),
                    (0.35 * s, 0.2 * s),
                    (0.35 * s, 1.4 * s),
                    (-0.35 * s, 1.4 * s),
                    (-0.35 * s, 0.2 * s),
                    (-s, 0.2 * s),
                ])
            ),
        };
    }

    fn text(
        &mut self,
        (x, y): (f64, f64),
        text: &str,
        px: f64,
        anchor: Anchor,
        ink: Ink,
        class: &str,
    ) {
        if text.is_empty() {
            return;
        }
        let anchor = match anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        let _ = writeln!(
            self.out,
            "<text class=\"{class}\" x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{anchor}\" fill=\"{}\">{}</text>",
            n(x),
            n(y),
            n(px),
            self.colour(ink).hex(),
            escape(text)
        );
    }

    /// Text on a faded box, for labels over a chart.
    fn text_boxed(&mut self, (x, y): (f64, f64), text: &str, px: f64) {
        self.rect_faded(Rect {
            x: x - 2.0,
            y: y - px,
            w: text_width(text, px) + 4.0,
            h: px + 4.0,
        });
        self.text(
            (x, y),
            text,
            px,
            Anchor::Start,
            Ink::Foreground,
            "mark-label",
        );
    }

    /// An axis title read from below: rotated a quarter turn counter-clockwise about `(x, y)`.
    fn vertical_text(&mut self, (x, y): (f64, f64), text: &str, px: f64) {
        if text.is_empty() {
            return;
        }
        let _ = writeln!(
            self.out,
            "<text class=\"axis-label\" x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"middle\" fill=\"{}\" transform=\"rotate(-90 {} {})\">{}</text>",
            n(x),
            n(y),
            n(px),
            self.colour(Ink::Foreground).hex(),
            n(x),
            n(y),
            escape(text)
        );
    }
}
