//! The chain's stability limit against N, from its 2N × 2N amplification
//! matrix, beside the single-oscillator limit at the highest mode.

use plotters::prelude::*;
use rayon::prelude::*;

use super::style::*;
use super::{Context, Figure};
use crate::analysis::LimitOptions;
use crate::method::Method;
use crate::scene::{Chain, chain_step_limit};

/// Chain lengths drawn.
pub const SIZES: [usize; 8] = [1, 2, 3, 4, 6, 8, 12, 16];

pub fn figures(ctx: &Context) -> Draw<Vec<Figure>> {
    // A coarser scan than the default: each point is a 2N × 2N eigenproblem,
    // and the explicit methods drawn are stable on one interval [0, Ω_stable)
    // of the imaginary axis, so no band can be stepped over.
    let options = LimitOptions {
        max: 10.0,
        ladder_start: 1e-2,
        ladder_ratio: 1.25,
        tolerance: ctx.options.tolerance,
    };
    let finite: Vec<(Method, f64)> = ctx
        .methods()
        .filter_map(|(m, l)| {
            l.omega_stable
                .value()
                .filter(|w| *w > 0.0)
                .map(|w| (m.clone(), w))
        })
        .collect();
    let measured: Vec<Vec<(f64, f64)>> = finite
        .par_iter()
        .map(|(m, _)| {
            SIZES
                .iter()
                .map(|&n| {
                    let dt = chain_step_limit(m, &Chain::new(n, 1.0, 0.0), &options)
                        .value()
                        .unwrap_or(f64::NAN);
                    (n as f64, dt)
                })
                .collect()
        })
        .collect();
    let theory = |omega: f64, n: f64| {
        omega
            / Chain::new(n as usize, 1.0, 0.0)
                .force
                .highest_mode(n as usize)
    };
    let curves: Vec<Curve> = finite
        .iter()
        .zip(&measured)
        .map(|((m, _), pts)| Curve {
            method: m.clone(),
            points: pts.clone(),
            label: None,
        })
        .collect();
    let worst = finite
        .iter()
        .zip(&measured)
        .flat_map(|((_, w), pts)| {
            pts.iter()
                .map(move |(n, dt)| ((dt - theory(*w, *n)) / theory(*w, *n)).abs())
        })
        .fold(0.0, f64::max);
    let methods = &ctx.options.methods;
    let svg =
        line_chart(
            &LineChart {
                title: "Chain of N springs (k = 1): largest stable Δt",
                x_desc: "N particles",
                y_desc: "Δt limit",
                y_clip: (0.0, 2.6),
                legend_title: "Method",
                curves,
                methods,
                extra_legend: vec![Entry {
                    label: "Ω_stable / ω_max (theory)".into(),
                    colour: BLACK,
                    line: false,
                    dashed: false,
                }],
            },
            0.0..17.0,
            0.0..2.6,
            &|_| Ok(()),
            &|chart| {
                for (m, w) in &finite {
                    let colour = method_colour(m, methods);
                    chart.draw_series(SIZES.iter().map(|&n| {
                        Circle::new((n as f64, theory(*w, n as f64)), 5, colour.filled())
                    }))?;
                }
                Ok(())
            },
        )?;
    Ok(vec![Figure {
        file: "chain-limit.svg".into(),
        title: "Chain: stability limit against N".into(),
        caption: format!(
            "Lines: the largest stable Δt of the whole chain, from the eigenvalues (faer) of its 2N × 2N amplification matrix. \
             Dots: the single-oscillator limit at the chain's highest mode, Ω_stable/ω_max with ω_max = 2√k·sin(Nπ/(2(N+1))). \
             They agree to a relative {worst:.1e}: a coupled system is as stable as its stiffest mode."
        ),
        svg,
    }])
}
