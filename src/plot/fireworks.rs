//! `fireworks`: the particle scene as a picture — the trails of every live
//! particle at the busiest moment of the show, each ending in a bright head.

use rayon::prelude::*;

use super::{Kind, Plot, PlotError, Request, phrase};
use crate::figure::{Axis, Figure, Ink, Layer, Legend, Marker, Panel, Shape, Stroke, Swatch};
use crate::method::{Integrator, Method, XV};
use crate::scene::{Fireworks, FireworksOptions};

/// The kind.
pub(super) const KIND: Kind = Kind {
    name: "fireworks",
    summary: "the fireworks show (rockets bursting into sparks under gravity and drag) at its busiest moment, a panel per method",
    options: &["method", "dt", "seed", "particles"],
    build,
};

/// The sky every panel shows, in metres: the same for every method, so that
/// shows compare; it holds every apex of the default show and its sparks.
const VIEW: ((f64, f64), (f64, f64)) = ((-60.0, 60.0), (-5.0, 75.0));
/// The frame step when none is asked for.
const DT: f64 = 0.01;
/// Positions are recorded every this many steps.
const RECORD_EVERY: usize = 3;
/// A trail shows the last this many recorded positions.
const TRAIL: usize = 18;
/// Colours the sparks are drawn in (series inks), by hue.
const COLOURS: usize = 10;

/// A particle's recent positions and its hue.
pub type Trail = (Vec<(f64, f64)>, f64);

/// The busiest moment of a show: every live particle's trail, the time and the live count.
pub struct Busiest {
    /// The trails.
    pub trails: Vec<Trail>,
    /// When.
    pub t: f64,
    /// How many particles were alive.
    pub live: usize,
    /// A step failed before the show ended.
    pub failed: Option<String>,
}

/// Runs the show with `method` and returns its busiest moment.
pub fn busiest(method: &Method, options: FireworksOptions, dt: f64) -> Busiest {
    let mut show = Fireworks::new(options);
    let mut history: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut best = Busiest {
        trails: Vec::new(),
        t: 0.0,
        live: 0,
        failed: None,
    };
    let mut n = 0;
    while !show.finished() && show.t < 4.0 * options.duration {
        if let Err(e) = show.step(method, dt) {
            best.failed = Some(format!("a step failed at t = {:.2}: {e}", show.t));
            break;
        }
        n += 1;
        if n % RECORD_EVERY != 0 {
            continue;
        }
        let p = &show.particles;
        for i in 0..p.len() {
            let id = p.id[i] as usize;
            if history.len() <= id {
                history.resize(id + 1, Vec::new());
            }
            history[id].push((p.x[i][0], p.x[i][1]));
        }
        if p.len() > best.live {
            best.trails = (0..p.len())
                .map(|i| {
                    let h = &history[p.id[i] as usize];
                    (h[h.len().saturating_sub(TRAIL)..].to_vec(), p.hue[i])
                })
                .collect();
            best.t = show.t;
            best.live = p.len();
        }
    }
    best
}

/// The series ink of a hue in [0, 1).
fn colour(hue: f64) -> usize {
    ((hue * COLOURS as f64) as usize).min(COLOURS - 1)
}

/// A particle's head, in series ink `c`.
fn head(c: usize) -> Marker {
    Marker {
        shape: Shape::Circle,
        size: 2.0,
        ink: Ink::Series(c),
    }
}

/// A particle's trail, in series ink `c`.
fn trail(c: usize) -> Stroke {
    Stroke::solid(Ink::Series(c), 1.0)
}

/// An error naming the first of `methods` that carries more than (x, v).
fn check_layout(methods: &[Method]) -> Result<(), PlotError> {
    match methods.iter().find(|m| m.layout() != XV) {
        Some(m) => Err(PlotError(format!(
            "the fireworks store (x, v) per particle, and {m} carries more ({}): choose methods on (x, v) from `steplab methods`",
            m.layout()
                .iter()
                .map(|c| c.name)
                .collect::<Vec<_>>()
                .join(", ")
        ))),
        None => Ok(()),
    }
}

/// The panel of `method`'s show at its busiest moment.
fn panel(method: &Method, show: &Busiest) -> Panel {
    // One line and one set of heads per colour: a trail ends where a NaN breaks the line.
    let mut lines: Vec<Vec<(f64, f64)>> = vec![Vec::new(); COLOURS];
    let mut heads: Vec<Vec<(f64, f64)>> = vec![Vec::new(); COLOURS];
    for (points, hue) in &show.trails {
        let c = colour(*hue);
        if let Some(last) = points.last() {
            heads[c].push(*last);
        }
        lines[c].extend(points.iter().copied());
        lines[c].push((f64::NAN, f64::NAN));
    }
    let mut panel = Panel::chart(
        Axis::linear("x (m)").range(VIEW.0.0, VIEW.0.1),
        Axis::linear("height (m)").range(VIEW.1.0, VIEW.1.1),
    )
    .equal_scale()
    .titled(format!(
        "{}: t = {:.2} s, {} particles alive",
        method.name(),
        show.t,
        show.live
    ));
    for (c, (line, points)) in lines.into_iter().zip(heads).enumerate() {
        if points.is_empty() {
            continue;
        }
        panel = panel
            .with(Layer::line(line, trail(c), format!("trails, colour {c}")))
            .with(Layer::Points {
                points,
                marker: head(c),
                label: format!("particles, colour {c}"),
            });
    }
    panel
}

/// The legend: the methods, then what a head and a trail are.
fn legend(names: &[String], dt: f64) -> Legend {
    let mut legend = Legend::titled("Stepped with");
    for n in names {
        legend = legend.entry(n.clone(), Swatch::Blank);
    }
    legend
        .entry("a particle", Swatch::Marker(head(0)))
        .entry(
            format!("its last {TRAIL} positions"),
            Swatch::Line(trail(0), None),
        )
        .entry(
            format!("every {} s", RECORD_EVERY as f64 * dt),
            Swatch::Blank,
        )
}

/// The caption: the show, the step, and each method's busiest moment and failure.
fn caption(options: &FireworksOptions, names: &[String], shows: &[Busiest], dt: f64) -> String {
    let moments: Vec<String> = names
        .iter()
        .zip(shows)
        .map(|(n, s)| format!("{n} at t = {:.2} s with {} alive", s.t, s.live))
        .collect();
    let failed: Vec<String> = names
        .iter()
        .zip(shows)
        .filter_map(|(n, s)| s.failed.as_ref().map(|f| format!("{n}: {f}")))
        .collect();
    format!(
        "The notes' closing exercise: {} rockets launched at random times and angles from seed {}, each bursting at its \
         apex into {} sparks under gravity and air drag, fading with age and removed when they die; stepped with Δt = \
         {dt}. Shown at the busiest moment, {}: each particle's last {TRAIL} recorded positions (one every {} steps), \
         coloured by its rocket's hue.{}",
        options.rockets,
        options.seed,
        options.sparks,
        phrase(&moments),
        RECORD_EVERY,
        if failed.is_empty() {
            String::new()
        } else {
            format!(" {}.", failed.join("; "))
        }
    )
}

fn build(request: &Request) -> Result<Plot, PlotError> {
    let methods = request.methods_or(|| vec![Method::SymplecticEuler]);
    check_layout(&methods)?;
    let options = request.fireworks.unwrap_or_default();
    let dt = request.dt.unwrap_or(DT);
    let shows: Vec<Busiest> = methods
        .par_iter()
        .map(|m| busiest(m, options, dt))
        .collect();
    let panels: Vec<Panel> = methods
        .iter()
        .zip(&shows)
        .map(|(m, show)| panel(m, show))
        .collect();
    let names: Vec<String> = methods.iter().map(Method::name).collect();
    let caption = caption(&options, &names, &shows, dt);
    let columns = methods.len().clamp(1, 3);
    let rows = methods.len().div_ceil(columns);
    let title = if methods.len() == 1 {
        format!("Fireworks ({}, Δt = {dt})", names[0])
    } else {
        format!("Fireworks, Δt = {dt}")
    };
    Ok(Plot {
        title: "Fireworks".into(),
        caption,
        figure: Figure::grid(title, panels, columns).legend(legend(&names, dt)),
        size: (760 * columns as u32 + 240, 560 * rows as u32 + 60),
    })
}
