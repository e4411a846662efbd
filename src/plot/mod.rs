//! Plot kinds: each computes one [`Figure`] for the methods a user names,
//! with a caption written from what it drew. `steplab plot KIND` draws one;
//! the report is a fixed set of them ([`crate::report`]).
//!
//! [`KINDS`] is the one registry: the command line, `plot --list` and the
//! report take the kinds from it.
//!
//! ```
//! use steplab::plot::{Request, kind};
//!
//! let request = Request {
//!     methods: vec!["symplectic-euler".parse().unwrap(), "rk4".parse().unwrap()],
//!     resolution: 60,
//!     overlay: true,
//!     ..Request::default()
//! };
//! let plot = (kind("stability").unwrap().build)(&request).unwrap();
//! assert_eq!(plot.figure.legend_labels()[..2], ["symplectic-euler", "rk4"]);
//! ```

mod chain_limit;
mod contour;
mod controller;
mod decay;
mod energy;
mod family;
mod fireworks;
mod phase_area;
mod region;
mod response;
mod series;
mod stability;
mod study;
mod trajectory;

use std::fmt;

use crate::analysis::DEFAULT_TOLERANCE;
use crate::figure::Figure;
use crate::method::Method;
use crate::scene::{BuiltinScene, FireworksOptions};

pub use chain_limit::SIZES as CHAIN_SIZES;
pub use controller::default_methods as controller_methods;
pub use energy::{BOUND_DASH, PERIODS};
pub use family::{
    DEFAULT_OMEGA, Family, Member, SWEEP_POINTS, chart as family_chart, families, family,
    family_names, members as family_members,
};
pub use fireworks::{Busiest, Trail, busiest};
pub use phase_area::{area_ratios, area_ratios_at, ensemble, shoelace, snapshots};
pub use series::method_series;
pub use stability::stability_map_of;
pub use study::{ELSEWHERE, Peers, StudyOptions, WorkSeries, WorkStudy, convergence_plot};

/// A plot kind: its name, what it draws, the options it reads, and how it is built.
#[derive(Debug)]
pub struct Kind {
    /// The name `steplab plot` takes.
    pub name: &'static str,
    /// One line for `plot --list`.
    pub summary: &'static str,
    /// The [`Request`] options it reads, as the command line spells them.
    pub options: &'static [&'static str],
    /// Computes the figure.
    pub build: fn(&Request) -> Result<Plot, PlotError>,
}

/// Every plot kind, in the order `plot --list` names them.
pub const KINDS: &[Kind] = &[
    stability::KIND,
    region::KIND,
    response::SPECTRAL_RADIUS,
    response::PERIOD_ERROR,
    response::PHASE_LAG,
    response::DAMPING,
    study::WORK_PRECISION,
    study::CONVERGENCE,
    controller::KIND,
    decay::KIND,
    phase_area::KIND,
    energy::KIND,
    trajectory::KIND,
    chain_limit::KIND,
    fireworks::KIND,
    family::KIND,
];

/// The kind called `name`.
pub fn kind(name: &str) -> Result<&'static Kind, PlotError> {
    KINDS.iter().find(|k| k.name == name).ok_or_else(|| {
        PlotError(format!(
            "unknown plot kind '{name}': the kinds are {} (see `steplab plot --list`)",
            KINDS.iter().map(|k| k.name).collect::<Vec<_>>().join(", ")
        ))
    })
}

/// A drawn figure with what the report's index says of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Plot {
    /// A heading.
    pub title: String,
    /// What to see, naming only what is drawn.
    pub caption: String,
    /// The figure.
    pub figure: Figure,
    /// The size it reads best at, in pixels.
    pub size: (u32, u32),
}

impl Plot {
    /// The figure as SVG at its own size, light theme.
    pub fn svg(&self) -> String {
        let (width, height) = self.size;
        crate::figure::to_svg(
            &self.figure,
            &crate::figure::RenderOptions {
                width,
                height,
                ..crate::figure::RenderOptions::default()
            },
        )
    }
}

/// Why a plot cannot be drawn: a one-line message that says what to do.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotError(pub String);

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PlotError {}

/// The horizontal quantity of the response charts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum XQuantity {
    /// `Ω = Δt·√K`.
    Omega,
    /// `Δt/T = Ω/2π`, the step in periods (structural dynamics' convention).
    PeriodRatio,
}

/// What a plot is asked for. Every kind reads the fields its
/// [`Kind::options`] name and ignores the rest.
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    /// The methods drawn; empty: the kind's own default set.
    pub methods: Vec<Method>,
    /// Upper end of `Ω = Δt·√K` (`--omega-max`); `None`: the kind's default.
    pub omega_max: Option<f64>,
    /// Upper end of `δ = Δt·D` (`--delta-max`); `None`: the kind's default.
    pub delta_max: Option<f64>,
    /// Samples per axis of maps and regions (`--resolution`).
    pub resolution: usize,
    /// Round-off tolerance of the analysis (`--tolerance`).
    pub tolerance: f64,
    /// The horizontal quantity of the response charts (`--x`).
    pub x: XQuantity,
    /// Stability: every method's boundaries as lines in one plane (`--overlay`).
    pub overlay: bool,
    /// Region: shade the order star `|R(z)| > |e^z|` (`--order-star`).
    pub order_star: bool,
    /// The horizontal range of a plane the kind samples (`--x-range`).
    pub x_range: Option<(f64, f64)>,
    /// The vertical range of a plane the kind samples (`--y-range`).
    pub y_range: Option<(f64, f64)>,
    /// The scene a kind runs (`--scene` and its parameters); `None`: the kind's default.
    pub scene: Option<BuiltinScene>,
    /// The time step of a run (`--dt`); `None`: the kind's default.
    pub dt: Option<f64>,
    /// How long a run lasts (`--t-end`); `None`: the kind's default.
    pub t_end: Option<f64>,
    /// Work–precision: adaptive methods, tolerances, error, cost and peers.
    pub study: StudyOptions,
    /// Family: the family drawn (`--family`); `None`: newmark.
    pub family: Option<String>,
    /// Family: the values of each parameter given (`--rho`, `--alpha`,
    /// `--theta`, `--beta`, `--gamma`), by its key; the others sweep their
    /// catalogue ranges.
    pub family_values: Vec<(String, Values)>,
    /// Family: values per parameter range (`--points`); `None`: the kind's default.
    pub points: Option<usize>,
    /// Family: the Ω of the period error and damping ratio (`--omega`); `None`: 0.5.
    pub omega: Option<f64>,
    /// Family: Ω_stable over the plane of a two-parameter family (`--plane`).
    pub plane: bool,
    /// Fireworks: the show (`--seed`, `--particles` rockets); `None`: the default show.
    pub fireworks: Option<FireworksOptions>,
}

/// The values a family parameter takes: a list, or a range spanned by
/// `--points` evenly spaced values (its ends included).
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// These values.
    List(Vec<f64>),
    /// From the first to the second.
    Range(f64, f64),
}

impl Values {
    /// The values, `points` of them for a range (one when its ends are equal).
    ///
    /// ```
    /// use steplab::plot::Values;
    /// assert_eq!(Values::Range(0.0, 1.0).expand(3), vec![0.0, 0.5, 1.0]);
    /// assert_eq!(Values::Range(0.5, 0.5).expand(3), vec![0.5]);
    /// assert_eq!(Values::List(vec![0.1, 0.3]).expand(9), vec![0.1, 0.3]);
    /// ```
    pub fn expand(&self, points: usize) -> Vec<f64> {
        match self {
            Values::List(v) => v.clone(),
            Values::Range(a, b) if a == b => vec![*a],
            Values::Range(a, b) => {
                let n = points.max(2);
                (0..n)
                    .map(|i| match i {
                        0 => *a,
                        i if i == n - 1 => *b,
                        i => a + (b - a) * i as f64 / (n - 1) as f64,
                    })
                    .collect()
            }
        }
    }
}

impl Default for Request {
    fn default() -> Self {
        Request {
            methods: Vec::new(),
            omega_max: None,
            delta_max: None,
            resolution: 400,
            tolerance: DEFAULT_TOLERANCE,
            x: XQuantity::Omega,
            overlay: false,
            order_star: false,
            x_range: None,
            y_range: None,
            scene: None,
            dt: None,
            t_end: None,
            study: StudyOptions::default(),
            family: None,
            family_values: Vec::new(),
            points: None,
            omega: None,
            plane: false,
            fireworks: None,
        }
    }
}

impl Request {
    /// The methods asked for, or `default` when none were.
    pub(crate) fn methods_or(&self, default: impl FnOnce() -> Vec<Method>) -> Vec<Method> {
        if self.methods.is_empty() {
            default()
        } else {
            self.methods.clone()
        }
    }
}

/// `s` with its first letter in upper case.
pub(crate) fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

/// `names` as one phrase: `a`, `a and b`, `a, b and c`.
pub(crate) fn phrase(names: &[String]) -> String {
    match names {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}
