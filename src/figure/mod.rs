//! Figures as data: panels of layers over axes, a legend, a title — drawn by
//! one renderer ([`to_svg`]) in any size and theme, and rasterised from the
//! same SVG in pure Rust with a shipped typeface (`png::png_from_svg`,
//! feature `plot`).
//!
//! A figure kind (see [`crate::plot`]) computes its numbers and returns a
//! [`Figure`]; it never draws. Everything that is the same in every figure —
//! layout, ticks, legend, colours, dashes, clipping, equal scale — lives here,
//! once.
//!
//! ```
//! use steplab::figure::{Axis, Figure, Layer, Panel, RenderOptions, Stroke, to_svg};
//!
//! let circle: Vec<(f64, f64)> = (0..=64)
//!     .map(|i| (i as f64 / 64.0 * std::f64::consts::TAU).sin_cos())
//!     .collect();
//! let panel = Panel::chart(Axis::linear("x"), Axis::linear("y"))
//!     .equal_scale()
//!     .with(Layer::line(circle, Stroke::series(0), "unit circle"));
//! let figure = Figure::single("A circle", panel);
//! let svg = to_svg(&figure, &RenderOptions::default());
//! assert!(svg.starts_with("<svg") && svg.contains("unit circle"));
//! ```

mod axis;
pub mod font;
mod layout;
pub mod png;
mod svg;
mod theme;

pub use axis::{Scale, Tick, ticks};
pub use svg::to_svg;
pub use theme::Theme;

/// A whole figure: a title, one or more panels in a grid, and a legend beside them.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Drawn above the panels (empty: none).
    pub title: String,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
    /// Panels per row of the grid.
    pub columns: usize,
    /// The legend column right of the panels (no entries and no notes: none).
    pub legend: Legend,
}

impl Figure {
    /// A figure of one panel.
    pub fn single(title: impl Into<String>, panel: Panel) -> Self {
        Figure {
            title: title.into(),
            panels: vec![panel],
            columns: 1,
            legend: Legend::default(),
        }
    }

    /// A figure of `panels` in rows of `columns`.
    pub fn grid(title: impl Into<String>, panels: Vec<Panel>, columns: usize) -> Self {
        Figure {
            title: title.into(),
            panels,
            columns: columns.max(1),
            legend: Legend::default(),
        }
    }

    /// With this legend.
    pub fn legend(mut self, legend: Legend) -> Self {
        self.legend = legend;
        self
    }

    /// Every label the legend shows, in order (what a caption may name).
    pub fn legend_labels(&self) -> Vec<&str> {
        self.legend
            .entries
            .iter()
            .map(|e| e.label.as_str())
            .collect()
    }
}

/// One panel: a chart over two axes, or lines of text.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Drawn above the panel (empty: none).
    pub title: String,
    /// The horizontal axis.
    pub x: Axis,
    /// The vertical axis.
    pub y: Axis,
    /// One unit is as long on both axes (circles look round).
    pub equal_scale: bool,
    /// Drawn in order, the first at the bottom.
    pub layers: Vec<Layer>,
    /// Lines of text in the panel's lower left corner (over the chart), or
    /// the whole panel when it has no axes.
    pub notes: Vec<String>,
    /// False for a panel of text only.
    pub axes: bool,
}

impl Panel {
    /// An empty chart over `x` and `y`.
    pub fn chart(x: Axis, y: Axis) -> Self {
        Panel {
            title: String::new(),
            x,
            y,
            equal_scale: false,
            layers: Vec::new(),
            notes: Vec::new(),
            axes: true,
        }
    }

    /// A panel of text lines, no axes.
    pub fn text(lines: Vec<String>) -> Self {
        Panel {
            axes: false,
            notes: lines,
            ..Panel::chart(Axis::linear(""), Axis::linear(""))
        }
    }

    /// With a title.
    pub fn titled(mut self, title: impl Into<String>) -> Self {
        self.title = title.into();
        self
    }

    /// With equal scale on both axes.
    pub fn equal_scale(mut self) -> Self {
        self.equal_scale = true;
        self
    }

    /// With one more layer on top.
    pub fn with(mut self, layer: Layer) -> Self {
        self.layers.push(layer);
        self
    }

    /// With these layers on top.
    pub fn with_all(mut self, layers: impl IntoIterator<Item = Layer>) -> Self {
        self.layers.extend(layers);
        self
    }

    /// With notes in the corner.
    pub fn noted(mut self, notes: Vec<String>) -> Self {
        self.notes = notes;
        self
    }
}

/// An axis: its title, scale and range.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Title under (or beside) the axis.
    pub label: String,
    /// Linear or logarithmic.
    pub scale: Scale,
    /// Lower end; `None`: from the data.
    pub min: Option<f64>,
    /// Upper end; `None`: from the data.
    pub max: Option<f64>,
}

impl Axis {
    /// A linear axis with its range from the data.
    pub fn linear(label: impl Into<String>) -> Self {
        Axis {
            label: label.into(),
            scale: Scale::Linear,
            min: None,
            max: None,
        }
    }

    /// A logarithmic axis with its range from the data.
    pub fn log(label: impl Into<String>) -> Self {
        Axis {
            scale: Scale::Log,
            ..Axis::linear(label)
        }
    }

    /// With both ends fixed.
    pub fn range(mut self, min: f64, max: f64) -> Self {
        self.min = Some(min);
        self.max = Some(max);
        self
    }

    /// With the lower end fixed.
    pub fn from(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    /// With the upper end fixed.
    pub fn to(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }
}

/// What is drawn in a panel.
#[derive(Clone, Debug, PartialEq)]
pub enum Layer {
    /// A polyline through `points`; a non-finite point breaks it. Clipped to the panel.
    Line {
        /// In data coordinates, in drawing order.
        points: Vec<(f64, f64)>,
        /// How it is stroked.
        stroke: Stroke,
        /// Markers at every point (none: `None`).
        marker: Option<Marker>,
        /// What it is (the SVG carries it; legends are explicit).
        label: String,
    },
    /// Markers only.
    Points {
        /// In data coordinates.
        points: Vec<(f64, f64)>,
        /// Their shape.
        marker: Marker,
        /// What they are.
        label: String,
    },
    /// A grid of cells coloured by class (stability maps, regions): row `j`
    /// spans `y_edges[j]..y_edges[j + 1]`, column `i` `x_edges[i]..x_edges[i + 1]`,
    /// and `classes[j * nx + i]` indexes `fills` (`None`: not drawn).
    /// Neighbouring cells share their edges exactly, so no seam shows.
    Cells {
        /// `nx + 1` increasing edges.
        x_edges: Vec<f64>,
        /// `ny + 1` increasing edges.
        y_edges: Vec<f64>,
        /// `nx · ny` class indices, row by row from the lowest y.
        classes: Vec<u8>,
        /// The fill of each class.
        fills: Vec<Option<Ink>>,
    },
    /// A filled rectangle; a `None` side spans the whole panel.
    Band {
        /// Horizontal extent.
        x: Option<(f64, f64)>,
        /// Vertical extent.
        y: Option<(f64, f64)>,
        /// Its colour.
        fill: Ink,
    },
    /// A horizontal line across the panel.
    HLine {
        /// Where.
        y: f64,
        /// How it is stroked.
        stroke: Stroke,
    },
    /// A vertical line across the panel.
    VLine {
        /// Where.
        x: f64,
        /// How it is stroked.
        stroke: Stroke,
    },
    /// One marker with an optional text beside it. A `y` of +∞ puts it on the
    /// panel's top edge as an arrow pointing up: "above the frame".
    Mark {
        /// In data coordinates.
        at: (f64, f64),
        /// Its shape.
        marker: Marker,
        /// Text right of and above it (empty: none).
        text: String,
    },
    /// Text at a point.
    Text {
        /// In data coordinates.
        at: (f64, f64),
        /// The text.
        text: String,
        /// Which end of the text is at the point.
        anchor: Anchor,
    },
}

impl Layer {
    /// A line with no markers.
    pub fn line(points: Vec<(f64, f64)>, stroke: Stroke, label: impl Into<String>) -> Self {
        Layer::Line {
            points,
            stroke,
            marker: None,
            label: label.into(),
        }
    }

    /// A line with a marker at every point.
    pub fn line_with_markers(
        points: Vec<(f64, f64)>,
        stroke: Stroke,
        marker: Marker,
        label: impl Into<String>,
    ) -> Self {
        Layer::Line {
            points,
            stroke,
            marker: Some(marker),
            label: label.into(),
        }
    }

    /// A marker with a text.
    pub fn mark(at: (f64, f64), marker: Marker, text: impl Into<String>) -> Self {
        Layer::Mark {
            at,
            marker,
            text: text.into(),
        }
    }
}

/// Which end of a text sits at its point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// The text starts there.
    Start,
    /// The text is centred there.
    Middle,
    /// The text ends there.
    End,
}

/// A colour by its role; the [`Theme`] decides the actual colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ink {
    /// The `i`-th series colour (methods keep theirs across figures).
    Series(usize),
    /// Text and axes.
    Foreground,
    /// Reference lines, secondary marks.
    Muted,
    /// Stability maps: the method's amplitudes grow.
    Unstable,
    /// Stability maps: stable, the numerical motion oscillates.
    Oscillating,
    /// Stability maps: stable, monotone decay.
    Monotone,
    /// A light band behind curves (the first of two).
    BandLight,
    /// A second, distinct light band.
    BandAccent,
}

/// Dash patterns; the print theme gives each series its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dash {
    /// Unbroken.
    Solid,
    /// Long dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// Dash, dot.
    DashDot,
}

impl Dash {
    /// The pattern as a caption names it ("dashed lines"), so that a caption
    /// describes the dash it draws from the same constant.
    pub fn name(self) -> &'static str {
        match self {
            Dash::Solid => "solid",
            Dash::Dashed => "dashed",
            Dash::Dotted => "dotted",
            Dash::DashDot => "dash-dotted",
        }
    }
}

/// How a line is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stroke {
    /// Its colour.
    pub ink: Ink,
    /// Width in pixels.
    pub width: f64,
    /// Its dash pattern.
    pub dash: Dash,
}

impl Stroke {
    /// A solid line of this ink and width.
    pub const fn solid(ink: Ink, width: f64) -> Self {
        Stroke {
            ink,
            width,
            dash: Dash::Solid,
        }
    }

    /// Series `i`'s line: solid, 2 px (the print theme dashes it by `i`).
    pub fn series(i: usize) -> Self {
        Stroke {
            ink: Ink::Series(i),
            width: 2.0,
            dash: Dash::Solid,
        }
    }

    /// A reference line: 1.5 px in the foreground colour, dashed.
    pub fn reference() -> Self {
        Stroke {
            ink: Ink::Foreground,
            width: 1.5,
            dash: Dash::Dashed,
        }
    }

    /// With this dash pattern.
    pub const fn dashed(mut self, dash: Dash) -> Self {
        self.dash = dash;
        self
    }

    /// With this width.
    pub const fn width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }
}

/// Marker shapes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// A disc.
    Circle,
    /// A square.
    Square,
    /// A triangle pointing up.
    Triangle,
    /// A diamond.
    Diamond,
    /// An arrow pointing up (what is above the frame).
    ArrowUp,
}

/// A marker: shape, size and colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marker {
    /// Its shape.
    pub shape: Shape,
    /// Radius in pixels.
    pub size: f64,
    /// Its colour.
    pub ink: Ink,
}

impl Marker {
    /// A marker of this shape, radius and ink.
    pub const fn new(shape: Shape, size: f64, ink: Ink) -> Self {
        Marker { shape, size, ink }
    }

    /// A marker of series `i` (the print theme varies the shape by `i`).
    pub fn series(i: usize) -> Self {
        Marker {
            shape: Shape::Circle,
            size: 3.5,
            ink: Ink::Series(i),
        }
    }

    /// A foreground marker of this shape.
    pub fn of(shape: Shape) -> Self {
        Marker {
            shape,
            size: 6.0,
            ink: Ink::Foreground,
        }
    }
}

/// The legend: a heading, entries, and lines of notes under them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Legend {
    /// Heading (empty: none).
    pub title: String,
    /// The entries, top down.
    pub entries: Vec<LegendEntry>,
    /// Lines of text under the entries.
    pub notes: Vec<String>,
}

impl Legend {
    /// A legend with a heading and no entries.
    pub fn titled(title: impl Into<String>) -> Self {
        Legend {
            title: title.into(),
            ..Legend::default()
        }
    }

    /// With one more entry.
    pub fn entry(mut self, label: impl Into<String>, swatch: Swatch) -> Self {
        self.entries.push(LegendEntry {
            label: label.into(),
            swatch,
        });
        self
    }

    /// With notes.
    pub fn noted(mut self, notes: Vec<String>) -> Self {
        self.notes = notes;
        self
    }

    /// True when there is nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.title.is_empty() && self.entries.is_empty() && self.notes.is_empty()
    }
}

/// One legend entry.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    /// Its text.
    pub label: String,
    /// What it shows beside the text.
    pub swatch: Swatch,
}

/// What a legend entry shows beside its text.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Swatch {
    /// A stroke, with a marker on it.
    Line(Stroke, Option<Marker>),
    /// A filled box.
    Fill(Ink),
    /// A marker alone.
    Marker(Marker),
    /// Nothing: the text continues the entry above.
    Blank,
}

/// How a figure is drawn: size, theme, and overrides of its title and ranges.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Colours and dashes.
    pub theme: Theme,
    /// Replaces the figure's title.
    pub title: Option<String>,
    /// Replaces every panel's horizontal range.
    pub x_range: Option<(f64, f64)>,
    /// Replaces every panel's vertical range.
    pub y_range: Option<(f64, f64)>,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            width: 1000,
            height: 680,
            theme: Theme::Light,
            title: None,
            x_range: None,
            y_range: None,
        }
    }
}

/// The smallest and largest width and height [`to_svg`] draws.
pub const SIZE_RANGE: (u32, u32) = (240, 8000);
