//! Orbit trajectories per method: forward Euler spirals out, backward Euler
//! spirals in, symplectic Euler closes.

use plotters::prelude::*;

use super::style::*;
use super::{Context, Figure};
use crate::method::Integrator;
use crate::scene::{Orbit, Scene};

const DT: f64 = 0.02;
const ORBITS: f64 = 5.0;
const POINTS: usize = 500;
const RANGE: f64 = 2.2;

pub fn figures(ctx: &Context) -> Draw<Vec<Figure>> {
    let orbit = Orbit::default();
    let steps = (ORBITS * std::f64::consts::TAU / DT).round() as usize;
    let every = steps.div_ceil(POINTS);
    let methods = &ctx.options.methods;
    let columns = 4;
    let rows = methods.len().div_ceil(columns).max(1);
    let svg = render_svg((1500, 380 * rows as u32 + 60), &WHITE, |root| {
        let root = root.titled(
            &format!(
                "Kepler orbit, e = 0.6, Δt = {DT}, {ORBITS} orbits: the exact ellipse in grey"
            ),
            font(TITLE),
        )?;
        let exact: Vec<(f64, f64)> = (0..=400)
            .filter_map(|i| orbit.exact(std::f64::consts::TAU * i as f64 / 400.0))
            .map(|(x, _)| (x.0[0], x.0[1]))
            .collect();
        for (panel, method) in root.split_evenly((rows, columns)).iter().zip(methods) {
            let mut chart = plane(
                panel,
                Frame::Panel,
                &method.name(),
                ((-RANGE, RANGE * 0.6), "x"),
                ((-RANGE * 0.7, RANGE * 0.7), "y"),
            )?;
            chart.draw_series(LineSeries::new(
                exact.clone(),
                RGBColor(180, 180, 180).stroke_width(2),
            ))?;
            let force = orbit.force();
            let (x0, v0) = orbit.initial();
            let mut s = method.start(force, x0, v0, 0.0, DT);
            let mut path = vec![(x0.0[0], x0.0[1])];
            for n in 1..=steps {
                if method.step(force, &mut s, DT).is_err() || !s.x.0.iter().all(|c| c.is_finite()) {
                    break;
                }
                if n % every == 0 {
                    path.push((s.x.0[0], s.x.0[1]));
                }
            }
            // Drawn until it leaves the panel (forward Euler spirals out of it).
            let inside: Vec<(f64, f64)> = path
                .into_iter()
                .take_while(|(x, y)| (-RANGE..=RANGE * 0.6).contains(x) && y.abs() <= RANGE * 0.7)
                .collect();
            chart.draw_series(LineSeries::new(
                inside,
                method_colour(method, methods).stroke_width(1),
            ))?;
            chart.draw_series([Circle::new((0.0, 0.0), 5, RGBColor(230, 160, 0).filled())])?;
        }
        Ok(())
    })?;
    Ok(vec![Figure {
        file: "orbit-trajectories.svg".into(),
        title: "Orbit trajectories".into(),
        caption: "The notes' example with full inverse-square gravity, five orbits per method. Forward Euler gains energy and \
                  spirals out, backward Euler loses it and spirals in; symplectic Euler, leapfrog and central difference stay on a \
                  closed ellipse that slowly precesses (their energy error is bounded and their angular momentum exact)."
            .into(),
        svg,
    }])
}
