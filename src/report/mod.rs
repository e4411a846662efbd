//! `steplab report`: the default set of `steplab plot` calls ([`entries`]),
//! each written as SVG, and an index, `README.md`, that embeds them with
//! their captions and the limits tables.
//!
//! Output is deterministic (no timestamps, fixed order, fixed number
//! formatting) and written atomically ([`write_atomically`]).

mod index;

use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use rayon::prelude::*;

use crate::analysis::{LimitOptions, Limits, is_first_order, limits};
use crate::method::{Integrator, Method, Tableau, XV, parse_nystrom};
use crate::plot::{self, Kind, Peers, Request, StudyOptions, XQuantity};
use crate::scene::{BuiltinScene, ErrorKind, Orbit, Oscillator, PeerSet, Pendulum, parse_peers};

/// What the report covers.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportOptions {
    /// Methods drawn (the notes' methods, [`Method::seed`], by default); with
    /// methods named, every figure that draws methods draws these.
    pub methods: Vec<Method>,
    /// True when `methods` were named by the user (not the default set).
    pub methods_named: bool,
    /// Upper end of `Ω = Δt·√K` on the plots.
    pub omega_max: f64,
    /// Upper end of `δ = Δt·D` on the plots.
    pub delta_max: f64,
    /// Samples per axis of the stability maps.
    pub resolution: usize,
    /// Round-off tolerance of the analysis.
    pub tolerance: f64,
    /// Only the figures of these plot kinds (empty: every figure).
    pub only: Vec<String>,
}

impl Default for ReportOptions {
    fn default() -> Self {
        ReportOptions {
            methods: Method::seed(),
            methods_named: false,
            omega_max: 4.0,
            delta_max: 4.0,
            resolution: 400,
            tolerance: crate::analysis::DEFAULT_TOLERANCE,
            only: Vec::new(),
        }
    }
}

/// Everything figures share: the options and each method's limits.
pub struct Context {
    /// The options.
    pub options: ReportOptions,
    /// `limits[i]` belongs to `options.methods[i]`.
    pub limits: Vec<Limits>,
}

impl Context {
    /// Computes the limits of every method (in parallel).
    pub fn new(options: ReportOptions) -> Self {
        let lo = LimitOptions {
            tolerance: options.tolerance,
            ..LimitOptions::default()
        };
        let limits = options.methods.par_iter().map(|m| limits(m, &lo)).collect();
        Context { options, limits }
    }

    /// The methods with their limits.
    pub fn methods(&self) -> impl Iterator<Item = (&Method, &Limits)> {
        self.options.methods.iter().zip(&self.limits)
    }

    /// Those of `names` that the report covers, in the report's order.
    pub fn selected(&self, names: &[&str]) -> Vec<Method> {
        self.options
            .methods
            .iter()
            .filter(|m| names.contains(&m.name().as_str()))
            .cloned()
            .collect()
    }
}

/// A file-name stem for a method, with only letters, digits, `.`, `_` and
/// `-`: `newmark:beta=0.3,gamma=0.6` → `newmark-beta-0.3-gamma-0.6`.
pub fn file_stem(method: &Method) -> String {
    method
        .name()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._-".contains(c) {
                c
            } else {
                '-'
            }
        })
        .collect()
}

/// One rendered figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// File name in the report folder.
    pub file: String,
    /// Heading in the index.
    pub title: String,
    /// One or two sentences: what to see.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

/// One figure of the report: the file it is written to and the plot call that draws it.
pub struct Entry {
    /// File name in the report folder.
    pub file: String,
    /// The plot kind.
    pub kind: &'static Kind,
    /// What it is asked for.
    pub request: Request,
}

impl Entry {
    /// The figure `file`, drawn by the plot kind called `kind` with `request`.
    fn new(file: impl Into<String>, kind: &str, request: Request) -> Entry {
        Entry {
            file: file.into(),
            kind: plot::kind(kind).expect("a registered kind"),
            request,
        }
    }
}

/// The methods named, when they are; else `default` (empty: the kind's own).
fn named_or(options: &ReportOptions, default: Vec<Method>) -> Vec<Method> {
    if options.methods_named {
        options.methods.clone()
    } else {
        default
    }
}

/// The report's figures drawn by plot kinds, in index order: a map per
/// method, then the response charts against Ω, the complex-plane regions and
/// the structural-dynamics charts against Δt/T. With methods named, every
/// one of them draws those methods.
pub fn entries(options: &ReportOptions) -> Vec<Entry> {
    let base = Request {
        methods: options.methods.clone(),
        omega_max: Some(options.omega_max),
        delta_max: Some(options.delta_max),
        resolution: options.resolution,
        tolerance: options.tolerance,
        ..Request::default()
    };
    let mut entries = response_entries(options, &base);
    entries.extend(study_entries(options, &base));
    entries.extend(energy_entries(options, &base));
    entries.extend(scene_entries(options, &base));
    entries
        .into_iter()
        .filter(|e| options.only.is_empty() || options.only.iter().any(|k| k == e.kind.name))
        .collect()
}

/// What one step does to the test equations: a stability map per method,
/// the response charts against Ω, the first-order methods' complex-plane
/// region, and the structural-dynamics charts against Δt/T.
fn response_entries(options: &ReportOptions, base: &Request) -> Vec<Entry> {
    let mut entries: Vec<Entry> = options
        .methods
        .iter()
        .map(|m| {
            let request = Request {
                methods: vec![m.clone()],
                ..base.clone()
            };
            Entry::new(
                format!("stability-{}.svg", file_stem(m)),
                "stability",
                request,
            )
        })
        .collect();
    entries.push(Entry::new(
        "spectral-radius.svg",
        "spectral-radius",
        base.clone(),
    ));
    for (file, name) in [
        ("period-error.svg", "period-error"),
        ("damping-ratio.svg", "damping"),
    ] {
        let request = Request {
            omega_max: Some(options.omega_max.clamp(0.1, 3.0)),
            ..base.clone()
        };
        entries.push(Entry::new(file, name, request));
    }
    entries.push(Entry::new(
        "phase-lag.svg",
        "phase-lag",
        Request {
            methods: named_or(options, Method::builtin()),
            omega_max: Some(options.omega_max.clamp(0.1, 3.0)),
            ..base.clone()
        },
    ));
    let first_order: Vec<Method> = options
        .methods
        .iter()
        .filter(|m| is_first_order(*m))
        .cloned()
        .collect();
    if !first_order.is_empty() {
        let request = Request {
            methods: first_order,
            resolution: options.resolution.min(300),
            ..base.clone()
        };
        entries.push(Entry::new("first-order-stability.svg", "region", request));
    }
    let structural = Request {
        methods: named_or(options, Vec::new()),
        omega_max: None,
        x: XQuantity::PeriodRatio,
        ..base.clone()
    };
    for (file, name) in [
        ("structural-spectral-radius.svg", "spectral-radius"),
        ("structural-period-elongation.svg", "period-error"),
        ("structural-damping.svg", "damping"),
    ] {
        entries.push(Entry::new(file, name, structural.clone()));
    }
    entries
}

/// The decay under damping, the phase-space area, and the energy error on
/// the oscillator (at Ω = 0.1 and near symplectic Euler's limit) and on the
/// pendulum.
fn energy_entries(options: &ReportOptions, base: &Request) -> Vec<Entry> {
    let mut entries = vec![
        Entry::new("damping-decay.svg", "decay", base.clone()),
        Entry::new(
            "phase-space-area.svg",
            "phase-area",
            Request {
                methods: named_or(options, Vec::new()),
                ..base.clone()
            },
        ),
    ];
    // The oscillator x'' = −x over 100 periods at Ω = 0.1 (the kind's
    // default), and over 200 periods at Ω = 1.9, near symplectic Euler's limit 2.
    let near_limit = 1.9;
    for (file, dt, t_end) in [
        ("energy-drift.svg", None, None),
        (
            "energy-drift-near-limit.svg",
            Some(near_limit),
            Some(200.0 * std::f64::consts::TAU),
        ),
    ] {
        let request = Request {
            dt,
            t_end,
            ..base.clone()
        };
        entries.push(Entry::new(file, "energy", request));
    }
    // The nonlinear scene every course uses: the pendulum let go at
    // θ₀ = 2.5 rad, far from its linearisation.
    let pendulum = Request {
        scene: Some(BuiltinScene::Pendulum(
            Pendulum::new(1.0, 2.5, 0.0).expect("a pendulum that swings"),
        )),
        ..base.clone()
    };
    entries.push(Entry::new("energy-drift-pendulum.svg", "energy", pendulum));
    entries
}

/// Newmark's family over (β, γ), the orbit's trajectories, the chain's
/// limit and the fireworks.
fn scene_entries(options: &ReportOptions, base: &Request) -> Vec<Entry> {
    let family = Request {
        family: Some("newmark".into()),
        plane: true,
        methods: named_or(options, Vec::new()),
        ..base.clone()
    };
    let orbit = Request {
        scene: Some(BuiltinScene::Orbit(Orbit::default())),
        ..base.clone()
    };
    let mut entries = vec![
        Entry::new("newmark-family.svg", "family", family),
        Entry::new("orbit-trajectories.svg", "trajectory", orbit),
        Entry::new("chain-limit.svg", "chain-limit", base.clone()),
    ];
    // The show stores (x, v) per particle: drawn with the named methods that
    // carry no more, and not at all when none of them can run it.
    let show: Vec<Method> = options
        .methods
        .iter()
        .filter(|m| m.layout() == XV)
        .cloned()
        .collect();
    if !options.methods_named || !show.is_empty() {
        let request = Request {
            methods: if options.methods_named {
                show
            } else {
                Vec::new()
            },
            ..base.clone()
        };
        entries.push(Entry::new("fireworks.svg", "fireworks", request));
    }
    entries
}

/// The peers' points on the orbit, as `benches/peer/orbit_peers.py` wrote them.
const PEERS: &str = include_str!("../../data/peers/orbit.csv");

/// The committed peer file, data/peers/orbit.csv.
pub fn orbit_peers() -> Result<PeerSet, String> {
    parse_peers(PEERS).map_err(|e| format!("data/peers/orbit.csv: {e}"))
}

/// The splittings and compositions of the energy-against-cost figure, and RK4 for scale.
pub const COMPOSITIONS: [&str; 9] = [
    "symplectic-euler",
    "symplectic-euler-b",
    "leapfrog",
    "velocity-verlet",
    "position-verlet",
    "stormer-verlet",
    "forest-ruth",
    "yoshida4",
    "rk4",
];

/// The scene studies: work–precision on the oscillator and the orbit,
/// convergence on the oscillator and the projectile, fixed and adaptive steps
/// on the orbit beside the committed peers, the controller on a stiff damper,
/// and the compositions' energy error against cost on the orbit. Every cost
/// is force evaluations, never wall time, so that the report is the same on
/// every machine. With methods named, each draws those (the adaptive figures
/// those with an embedded pair, and none when no named method has one).
fn study_entries(options: &ReportOptions, base: &Request) -> Vec<Entry> {
    let oscillator = BuiltinScene::Oscillator(Oscillator::new(1.0, 0.0));
    let orbit = BuiltinScene::Orbit(Orbit::default());
    let scene = |s: &BuiltinScene| Request {
        scene: Some(s.clone()),
        ..base.clone()
    };
    let mut entries = Vec::new();
    for s in [&oscillator, &orbit] {
        let file = format!("work-precision-{}.svg", s.name());
        entries.push(Entry::new(file, "work-precision", scene(s)));
    }
    for s in [&oscillator, &BuiltinScene::Projectile(Default::default())] {
        let file = format!("convergence-{}.svg", s.name());
        entries.push(Entry::new(file, "convergence", scene(s)));
    }
    entries.push(adaptive_orbit_entry(options, base));
    let controlled = embedded(named_or(options, plot::controller_methods()));
    if !controlled.is_empty() {
        let request = Request {
            methods: controlled,
            ..base.clone()
        };
        entries.push(Entry::new(
            "controller-stability-limit.svg",
            "controller",
            request,
        ));
    }
    entries.push(compositions_entry(options, base));
    entries
}

/// The methods of `methods` with an embedded pair, which can step adaptively.
fn embedded(methods: Vec<Method>) -> Vec<Method> {
    methods
        .into_iter()
        .filter(|m| m.embedded_order().is_some())
        .collect()
}

/// DPRKN8 as `examples/methods/dprkn8.toml` gives it: the orbit's
/// work–precision figure draws it beside DOP853. It is no built-in: a
/// special-form RKN method cannot step a velocity-dependent force, so it has
/// no damped limits for the figures that draw every method.
const DPRKN8: &str = include_str!("../../examples/methods/dprkn8.toml");

/// The RKN pair of [`DPRKN8`].
fn dprkn8() -> Method {
    let method = parse_nystrom(DPRKN8, "examples/methods/dprkn8.toml")
        .expect("the committed example parses");
    Method::Nystrom(Arc::new(method))
}

/// Fixed and adaptive steps on the orbit beside the committed peers, at
/// their eccentricity and span.
fn adaptive_orbit_entry(options: &ReportOptions, base: &Request) -> Entry {
    let peers = orbit_peers().expect("the committed peer file parses");
    let request = Request {
        methods: named_or(options, vec![Method::Rk4, Method::Dopri5]),
        scene: Some(BuiltinScene::Orbit(Orbit::new(peers.eccentricity))),
        t_end: Some(peers.t_end),
        study: StudyOptions {
            adaptive: embedded(named_or(
                options,
                vec![
                    Method::Dopri5,
                    Method::Tableau(Arc::new(Tableau::dop853())),
                    dprkn8(),
                    Method::Bs3,
                ],
            )),
            peers: Some(Peers {
                file: "data/peers/orbit.csv".into(),
                set: peers,
            }),
            ..StudyOptions::default()
        },
        ..base.clone()
    };
    Entry::new(
        "work-precision-orbit-adaptive.svg",
        "work-precision",
        request,
    )
}

/// The compositions' energy error against cost over ten orbits of e = 0.6.
fn compositions_entry(options: &ReportOptions, base: &Request) -> Entry {
    let orbits = 10.0;
    let request = Request {
        methods: named_or(
            options,
            COMPOSITIONS
                .iter()
                .map(|s| s.parse().expect("a built-in spec"))
                .collect(),
        ),
        scene: Some(BuiltinScene::Orbit(Orbit::new(0.6))),
        t_end: Some(orbits * std::f64::consts::TAU),
        dt: Some(0.05),
        study: StudyOptions {
            error: ErrorKind::Energy,
            ..StudyOptions::default()
        },
        ..base.clone()
    };
    Entry::new("compositions-energy.svg", "work-precision", request)
}

/// How many progress steps [`render`] reports.
pub fn progress_steps() -> u64 {
    2
}

/// Renders every figure and the index; `tick` is called once per finished
/// step (from any thread). Returns `(file name, contents)` in a fixed order.
pub fn render(
    options: ReportOptions,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<(String, String)>, String> {
    let entries = entries(&options);
    let ctx = Context::new(options);
    tick();
    let figures: Vec<Figure> = entries
        .par_iter()
        .map(|e| {
            let plot = (e.kind.build)(&e.request).map_err(|err| format!("{}: {err}", e.file))?;
            let svg = plot.svg();
            Ok(Figure {
                file: e.file.clone(),
                title: plot.title,
                caption: plot.caption,
                svg,
            })
        })
        .collect::<Result<_, String>>()?;
    tick();
    // A partial report (`only`) leaves the folder's index as it is: an
    // index of a few figures would replace the whole report's.
    let mut files = Vec::new();
    if ctx.options.only.is_empty() {
        files.push(("README.md".to_string(), index::index(&ctx, &figures)));
    }
    files.extend(figures.into_iter().map(|f| (f.file, f.svg)));
    Ok(files)
}

/// The first line of the index, by which a folder is known as a report.
const INDEX_HEADING: &str = "# steplab report";

/// Checks before any work that `out` can take a report: not an existing
/// file; a new or empty folder, or one that holds a report already (its
/// index's first line is `INDEX_HEADING`), so that a report never mixes
/// its files into a folder of other things; and a folder beside which the
/// staging folder can be made.
pub fn check_target(out: &Path) -> io::Result<()> {
    if out.exists() && !out.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::AlreadyExists,
            "it exists and is not a folder",
        ));
    }
    if out.is_dir() && fs::read_dir(out)?.next().is_some() {
        let index = fs::read_to_string(out.join("README.md")).unwrap_or_default();
        if !index.starts_with(INDEX_HEADING) {
            return Err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                "it holds files and no report (its README.md is not a steplab report's index): give a new or empty folder",
            ));
        }
    }
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&parent)?;
    let probe = parent.join(format!(".steplab-probe-{}", std::process::id()));
    fs::create_dir(&probe)?;
    fs::remove_dir(&probe)
}

/// Writes `files` into `out` so that an interrupted run leaves the previous
/// report whole: everything goes into a temporary folder beside `out` first,
/// then each file is renamed into place (atomic per file on one file system).
/// Files in `out` that are not in `files` are left alone.
pub fn write_atomically(out: &Path, files: &[(String, String)]) -> io::Result<()> {
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "report".into());
    let staging = parent.join(format!(".{name}.steplab-{}", std::process::id()));
    fs::create_dir_all(&staging)?;
    let result = (|| {
        for (file, contents) in files {
            fs::write(staging.join(file), contents)?;
        }
        fs::create_dir_all(out)?;
        for (file, _) in files {
            fs::rename(staging.join(file), out.join(file))?;
        }
        Ok(())
    })();
    let _ = fs::remove_dir_all(&staging);
    result
}
