//! `steplab family --svg`: a parameterised family's ρ∞, oscillation limit,
//! period error and damping ratio against its parameter, one curve per value
//! of a second parameter (Newmark's γ).

use plotters::prelude::*;

use super::style::{Draw, Frame, PALETTE, TITLE, draw_curve, font, plane, render_svg};

/// One member of a family, as the chart needs it.
#[derive(Clone, Debug, PartialEq)]
pub struct FamilyPoint {
    /// Parameter names and values, the first on the x axis.
    pub parameters: Vec<(&'static str, f64)>,
    /// `ρ∞`.
    pub rho_infinity: f64,
    /// `omega_stable`, `None` when unbounded.
    pub omega_stable: Option<f64>,
    /// Period error at the chosen Ω.
    pub period_error: Option<f64>,
    /// Damping ratio at the chosen Ω.
    pub damping_ratio: Option<f64>,
}

/// Where an unbounded `omega_stable` is drawn, and the panel's top.
const OMEGA_TOP: f64 = 10.0;

/// The four panels; curves grouped by every parameter after the first.
pub fn family_svg(family: &str, omega: f64, points: &[FamilyPoint]) -> Draw<String> {
    let key = points.first().map_or("parameter", |p| p.parameters[0].0);
    let mut groups: Vec<(String, Vec<&FamilyPoint>)> = Vec::new();
    for p in points {
        let label = p.parameters[1..]
            .iter()
            .map(|(k, v)| format!("{k} = {v:.4}"))
            .collect::<Vec<_>>()
            .join(", ");
        match groups.iter_mut().find(|(l, _)| *l == label) {
            Some((_, g)) => g.push(p),
            None => groups.push((label, vec![p])),
        }
    }
    let x_range = points
        .iter()
        .map(|p| p.parameters[0].1)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    let x_range = if x_range.0 < x_range.1 {
        x_range
    } else {
        (x_range.0 - 0.5, x_range.0 + 0.5)
    };
    type Quantity = fn(&FamilyPoint) -> Option<f64>;
    let panels: [(&str, Quantity); 4] = [
        ("ρ∞", |p| Some(p.rho_infinity.min(2.0))),
        ("Ω_stable (top: unbounded)", |p| {
            Some(p.omega_stable.map_or(OMEGA_TOP, |w| w.min(OMEGA_TOP)))
        }),
        ("period error at Ω", |p| p.period_error),
        ("damping ratio at Ω", |p| p.damping_ratio),
    ];
    render_svg((1200, 900), &WHITE, |root| {
        let root = root.titled(
            &format!("{family} across {key} (period error and damping at Ω = {omega})"),
            font(TITLE),
        )?;
        for (area, (title, value)) in root.split_evenly((2, 2)).iter().zip(panels) {
            let ys: Vec<f64> = points
                .iter()
                .filter_map(value)
                .filter(|y| y.is_finite())
                .collect();
            let (lo, hi) = ys.iter().fold((0.0_f64, f64::NEG_INFINITY), |(lo, hi), y| {
                (lo.min(*y), hi.max(*y))
            });
            let hi = if hi > lo {
                hi + 0.05 * (hi - lo)
            } else {
                lo + 1.0
            };
            let mut chart = plane(area, Frame::Panel, title, (x_range, key), ((lo, hi), title))?;
            for (i, (_, group)) in groups.iter().enumerate() {
                let line: Vec<(f64, f64)> = group
                    .iter()
                    .filter_map(|p| value(p).map(|y| (p.parameters[0].1, y)))
                    .filter(|(_, y)| y.is_finite())
                    .collect();
                draw_curve(&mut chart, line, PALETTE[i % PALETTE.len()], false)?;
            }
        }
        if groups.len() > 1 {
            let labels = groups
                .iter()
                .map(|(l, _)| l.as_str())
                .collect::<Vec<_>>()
                .join("; ");
            root.draw(&Text::new(
                format!("curves: {labels}"),
                (20, 880),
                font(super::style::LABEL),
            ))?;
        }
        Ok(())
    })
}
