//! The fireworks show as a picture: trails of every live particle at the
//! busiest moment, fading towards their tails.

use plotters::prelude::*;

use super::style::*;
use super::{Context, Figure};
use crate::method::Method;
use crate::scene::{Fireworks, FireworksOptions};

const DT: f64 = 0.01;
/// Positions are recorded every this many steps; a trail shows the last `TRAIL` of them.
const RECORD_EVERY: usize = 3;
const TRAIL: usize = 18;
const VIEW: ((f64, f64), (f64, f64)) = ((-60.0, 60.0), (-5.0, 75.0));

/// A saturated colour of hue `h` (turns).
fn hue(h: f64) -> RGBColor {
    let k = |n: f64| {
        let k = (n + h * 6.0) % 6.0;
        (255.0 * (1.0 - k.min(4.0 - k).clamp(0.0, 1.0))) as u8
    };
    RGBColor(k(5.0), k(3.0), k(1.0))
}

/// A particle's recent positions and its hue.
pub type Trail = (Vec<(f64, f64)>, f64);

/// Runs the show and returns the trails of the busiest moment, the moment,
/// and the largest live count.
pub fn busiest_trails(method: &Method, options: FireworksOptions) -> (Vec<Trail>, f64, usize) {
    let mut show = Fireworks::new(options);
    let mut history: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut best: (usize, f64, Vec<Trail>) = (0, 0.0, Vec::new());
    let mut n = 0;
    while !show.finished() && show.t < 4.0 * options.duration {
        if show.step(method, DT).is_err() {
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
        if p.len() > best.0 {
            let trails = (0..p.len())
                .map(|i| {
                    let h = &history[p.id[i] as usize];
                    (h[h.len().saturating_sub(TRAIL)..].to_vec(), p.hue[i])
                })
                .collect();
            best = (p.len(), show.t, trails);
        }
    }
    (best.2, best.1, best.0)
}

pub fn figures(_ctx: &Context) -> Draw<Vec<Figure>> {
    let method = Method::SymplecticEuler;
    let options = FireworksOptions::default();
    let (trails, t, live) = busiest_trails(&method, options);
    let svg = render_svg((1200, 820), &RGBColor(8, 10, 28), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!(
                    "Fireworks at t = {t:.2} s: {live} live particles (symplectic Euler, Δt = {DT})"
                ),
                font(TITLE).color(&WHITE),
            )
            .margin(20)
            .build_cartesian_2d(VIEW.0.0..VIEW.0.1, VIEW.1.0..VIEW.1.1)?;
        // Each trail in three pieces, dimmer towards the tail.
        for (trail, h) in &trails {
            let colour = hue(*h);
            let third = (trail.len() / 3).max(1);
            for (k, opacity) in [(0, 0.2), (1, 0.5), (2, 1.0)] {
                let from = (k * third).min(trail.len().saturating_sub(1));
                let to = if k == 2 {
                    trail.len()
                } else {
                    ((k + 1) * third + 1).min(trail.len())
                };
                if to > from + 1 {
                    chart.draw_series([PathElement::new(
                        trail[from..to].to_vec(),
                        colour.mix(opacity).stroke_width(2),
                    )])?;
                }
            }
        }
        Ok(())
    })?;
    Ok(vec![Figure {
        file: "fireworks.svg".into(),
        title: "Fireworks".into(),
        caption: format!(
            "The notes' closing exercise: {} rockets launched at random times and angles from seed {}, each bursting at its apex \
             into {} sparks under gravity and air drag, fading with age and removed when they die. Shown at the busiest moment, \
             t = {t:.2} s, with {live} particles alive.",
            options.rockets, options.seed, options.sparks
        ),
        svg,
    }])
}
