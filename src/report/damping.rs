//! Figure 3: the damping test equation a = −Dv, r(δ) against Δt·D.

use plotters::prelude::*;

use super::style::*;
use super::{Context, Figure};
use crate::analysis::velocity_decay;

const SAMPLES: usize = 600;
const R_RANGE: (f64, f64) = (-1.5, 1.5);
const STABLE_BAND: RGBColor = RGBColor(232, 232, 232);
const MONOTONE_BAND: RGBColor = RGBColor(206, 236, 200);

pub fn figures(ctx: &Context) -> Draw<Vec<Figure>> {
    let d_max = ctx.options.delta_max;
    let curves = sample_curves(&ctx.options.methods, d_max, SAMPLES, |m, d| {
        velocity_decay(m, d)
    });
    let spec = LineChart {
        title: "Velocity decay on a = −Dv: v₊ = r·v",
        x_desc: "δ = Δt·D",
        y_desc: "r(δ)",
        y_clip: R_RANGE,
        legend_title: "Method",
        curves,
        methods: &ctx.options.methods,
        extra_legend: vec![
            Entry {
                label: "|r| ≤ 1: stable".into(),
                colour: STABLE_BAND,
                line: false,
                dashed: false,
            },
            Entry {
                label: "0 ≤ r ≤ 1: monotone".into(),
                colour: MONOTONE_BAND,
                line: false,
                dashed: false,
            },
        ],
    };
    let svg = line_chart(
        &spec,
        0.0..d_max,
        R_RANGE.0..R_RANGE.1,
        &|chart| {
            chart.draw_series([
                Rectangle::new([(0.0, -1.0), (d_max, 1.0)], STABLE_BAND.filled()),
                Rectangle::new([(0.0, 0.0), (d_max, 1.0)], MONOTONE_BAND.filled()),
            ])?;
            Ok(())
        },
        &|_| Ok(()),
    )?;
    Ok(vec![Figure {
        file: "damping-decay.svg".into(),
        title: "Damping test equation".into(),
        caption: "The factor r by which one step multiplies the velocity under pure damping (the exact factor is e^(−δ)). \
                  Inside the green band the decay is monotone, inside the grey band it is stable but flips sign each step: \
                  forward and symplectic Euler leave the green band at δ = 1 and the grey one at δ = 2, backward Euler never leaves it."
            .into(),
        svg,
    }])
}
