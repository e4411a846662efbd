//! Figure 1: one stability map per method in the (Δt·√K, Δt·D) plane.

use plotters::prelude::*;

use super::style::*;
use super::{Context, Figure};
use crate::analysis::{BuiltinSweep, Class, Grid, Interval, Limit, Limits};
use crate::method::Method;

pub const UNSTABLE: RGBColor = RGBColor(244, 190, 186);
pub const OSCILLATING: RGBColor = RGBColor(178, 208, 236);
pub const MONOTONE: RGBColor = RGBColor(186, 228, 179);

pub fn figures(ctx: &Context) -> Draw<Vec<Figure>> {
    ctx.methods().map(|(m, l)| map(ctx, m, l)).collect()
}

/// The text of a limit marker; tests read the value back.
pub fn marker_label(symbol: &str, value: f64) -> String {
    format!("{symbol} = {value:.4}")
}

/// `Ω < 2`, `every Ω` or `no Ω > 0`, for captions.
fn below(symbol: &str, l: Limit) -> String {
    match l {
        Limit::Unbounded => format!("every {symbol}"),
        Limit::Finite(0.0) => format!("no {symbol} > 0"),
        Limit::Finite(v) => format!("{symbol} < {v:.4}"),
    }
}

fn limit_text(l: Limit) -> String {
    l.value()
        .map_or_else(|| "unbounded".into(), |v| format!("{v:.4}"))
}

fn map(ctx: &Context, method: &Method, limits: &Limits) -> Draw<Figure> {
    let o = &ctx.options;
    let n = o.resolution.max(2);
    let grid = Grid {
        omega: Interval {
            lo: 0.0,
            hi: o.omega_max,
        },
        delta: Interval {
            lo: 0.0,
            hi: o.delta_max,
        },
        resolution: n,
    };
    let points = BuiltinSweep {
        grid: &grid,
        tol: o.tolerance,
        row_done: &|| {},
    }
    .points(method);
    let name = method.name();
    let svg = render_svg(SIZE, &WHITE, |root| {
        let (plot, legend) = with_legend(root);
        let mut chart = plane(
            &plot,
            Frame::Figure,
            &format!("{name}: where it is stable and monotone"),
            ((0.0, o.omega_max), "Ω = Δt·√K"),
            ((0.0, o.delta_max), "δ = Δt·D"),
        )?;
        chart.draw_series([Rectangle::new(
            [(0.0, 0.0), (o.omega_max, o.delta_max)],
            UNSTABLE.filled(),
        )])?;
        // Cells centred on the samples; equal neighbours in a row merge into one rectangle.
        let (hw, hd) = (
            0.5 * o.omega_max / (n - 1) as f64,
            0.5 * o.delta_max / (n - 1) as f64,
        );
        let mut cells = Vec::new();
        for (j, row) in points.chunks(n).enumerate() {
            let delta = grid.delta.point(j, n);
            for (first, last, class) in runs(row, |p| p.class) {
                let colour = match class {
                    Class::Unstable => continue,
                    Class::StableOscillating => OSCILLATING,
                    Class::StableMonotone => MONOTONE,
                };
                let x0 = (grid.omega.point(first, n) - hw).max(0.0);
                let x1 = (grid.omega.point(last, n) + hw).min(o.omega_max);
                let y0 = (delta - hd).max(0.0);
                let y1 = (delta + hd).min(o.delta_max);
                cells.push(Rectangle::new([(x0, y0), (x1, y1)], colour.filled()));
            }
        }
        chart.draw_series(cells)?;
        // The exact solution is overdamped above δ = 2Ω.
        let end = o.omega_max.min(o.delta_max / 2.0);
        chart.draw_series(DashedLineSeries::new(
            vec![(0.0, 0.0), (end, 2.0 * end)],
            10,
            7,
            BLACK.stroke_width(2),
        ))?;
        // Limits on the axes: ▲ on the Ω axis, ◆ and ● on the δ axis.
        let marker_font = font(LABEL);
        if let Some(w) = limits.omega_stable.value().filter(|w| *w <= o.omega_max) {
            chart.draw_series([TriangleMarker::new((w, 0.0), 9, BLACK.filled())])?;
            chart.draw_series([Text::new(
                marker_label("Ω_stable", w),
                (w, 0.04 * o.delta_max),
                marker_font.clone(),
            )])?;
        }
        for (label, limit, dy) in [
            ("δ_stable", limits.delta_stable, 0.02),
            ("δ_monotone", limits.delta_monotone, -0.05),
        ] {
            if let Some(d) = limit.value().filter(|d| *d <= o.delta_max) {
                chart.draw_series([Circle::new((0.0, d), 6, BLACK.filled())])?;
                chart.draw_series([Text::new(
                    marker_label(label, d),
                    (0.03 * o.omega_max, d + dy * o.delta_max),
                    marker_font.clone(),
                )])?;
            }
        }
        let entries = [
            Entry {
                label: "unstable".into(),
                colour: UNSTABLE,
                line: false,
                dashed: false,
            },
            Entry {
                label: "stable, oscillating".into(),
                colour: OSCILLATING,
                line: false,
                dashed: false,
            },
            Entry {
                label: "stable, monotone".into(),
                colour: MONOTONE,
                line: false,
                dashed: false,
            },
            Entry {
                label: "δ = 2Ω: exact motion".into(),
                colour: BLACK,
                line: true,
                dashed: true,
            },
            Entry {
                label: "  overdamped above".into(),
                colour: WHITE,
                line: false,
                dashed: false,
            },
        ];
        draw_legend(&legend, "Motion under the method", &entries, 60)?;
        let facts = [
            format!("Ω_stable ▲ {}", limit_text(limits.omega_stable)),
            format!("δ_stable ● {}", limit_text(limits.delta_stable)),
            format!("δ_monotone ● {}", limit_text(limits.delta_monotone)),
        ];
        for (i, f) in facts.iter().enumerate() {
            legend.draw(&Text::new(
                f.clone(),
                (10, 260 + 28 * i as i32),
                font(LABEL),
            ))?;
        }
        Ok(())
    })?;
    Ok(Figure {
        file: format!("stability-{}.svg", file_stem(method)),
        title: format!("Stability map: {name}"),
        caption: format!(
            "Red: amplitudes grow; blue: stable but the numerical motion oscillates; green: stable, monotone decay. \
             On the axes {name} is stable for {} (oscillation) and {} (damping), monotone for {}; above the dashed \
             line the exact motion is overdamped, so blue there is a qualitative error.",
            below("Ω", limits.omega_stable),
            below("δ", limits.delta_stable),
            below("δ", limits.delta_monotone)
        ),
        svg,
    })
}
