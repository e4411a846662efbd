//! Figure 2: spectral radius against Δt·√K without damping.

use plotters::prelude::*;

use super::style::*;
use super::{Context, Figure};
use crate::analysis::spectral_radius_at;

/// Samples along Ω.
const SAMPLES: usize = 600;
/// The ρ axis.
const RHO_MAX: f64 = 2.0;

pub fn figures(ctx: &Context) -> Draw<Vec<Figure>> {
    let w_max = ctx.options.omega_max;
    let curves = sample_curves(&ctx.options.methods, w_max, SAMPLES, |m, w| {
        spectral_radius_at(m, w, 0.0)
    });
    let spec = LineChart {
        title: "Spectral radius on the oscillator a = −Kx",
        x_desc: "Ω = Δt·√K",
        y_desc: "ρ(G)",
        y_clip: (0.0, RHO_MAX),
        legend_title: "Method",
        curves,
        methods: &ctx.options.methods,
        extra_legend: vec![Entry {
            label: "ρ = 1".into(),
            colour: BLACK,
            line: true,
            dashed: true,
        }],
    };
    let svg = line_chart(
        &spec,
        0.0..w_max,
        0.0..RHO_MAX,
        &|chart| {
            chart.draw_series(DashedLineSeries::new(
                vec![(0.0, 1.0), (w_max, 1.0)],
                10,
                7,
                BLACK.stroke_width(2),
            ))?;
            Ok(())
        },
        &|_| Ok(()),
    )?;
    Ok(vec![Figure {
        file: "spectral-radius.svg".into(),
        title: "Spectral radius without damping".into(),
        caption: "ρ(G) per step on x'' = −Kx: above the dashed line amplitudes grow. Forward Euler is above 1 from the start \
                  (ρ = √(1 + Ω²)), backward Euler damps (ρ = 1/√(1 + Ω²)), the trapezoidal rule and symplectic Euler stay \
                  exactly on 1, symplectic Euler only until Ω = 2."
            .into(),
        svg,
    }])
}
