//! `steplab sweep`.

use std::io::Write;

use crate::analysis::{self, BuiltinSweep, Class, Grid, Interval, SweepPoint};
use serde::Serialize;

use super::{Failure, progress_bar};
use crate::cli::{Format, SweepArgs, SweepFormat};
use crate::export::{self, Cell, Table, Tabular, exact};

/// Points per class, per method.
#[derive(Serialize)]
struct Summary {
    points: usize,
    methods: Vec<(String, analysis::ClassCounts)>,
}

impl Tabular for Summary {
    fn table(&self) -> Table {
        let mut t = Table::rows([
            "method",
            "points",
            "unstable",
            "stable_oscillating",
            "stable_monotone",
            "failed",
        ]);
        for (name, c) in &self.methods {
            t.push(vec![
                Cell::text(name),
                Cell::Count(self.points as u64),
                Cell::Count(c.unstable),
                Cell::Count(c.stable_oscillating),
                Cell::Count(c.stable_monotone),
                Cell::Count(c.failed),
            ]);
        }
        t
    }
}

const MAX_GRID_BYTES: usize = 4 << 30;
/// Points a summary sweep may classify (about three minutes at 50 M points/s).
const MAX_SUMMARY_POINTS: usize = 10_000_000_000;

/// The points of an `n` × `n` sweep; an error when `n` is 0, or when the
/// sweep would hold more than [`MAX_GRID_BYTES`] (`stored`) or classify more
/// than [`MAX_SUMMARY_POINTS`].
fn checked_points(n: usize, stored: bool) -> Result<usize, Failure> {
    if n == 0 {
        return Err(Failure::input(
            "--resolution must be at least 1 (e.g. --resolution 400)",
        ));
    }
    let points = n.saturating_mul(n);
    let bytes = points.saturating_mul(size_of::<SweepPoint>());
    if stored && bytes > MAX_GRID_BYTES {
        let largest = ((MAX_GRID_BYTES / size_of::<SweepPoint>()) as f64).sqrt() as usize;
        return Err(Failure::input(format!(
            "--resolution {n} would hold {} GiB of points in memory: use --resolution ≤ {largest}, or --format csv (streamed) or summary",
            bytes / (1 << 30)
        )));
    }
    if !stored && points > MAX_SUMMARY_POINTS {
        let largest = (MAX_SUMMARY_POINTS as f64).sqrt() as usize;
        return Err(Failure::input(format!(
            "--resolution {n} means {points} points, more than a sweep classifies in minutes: use --resolution ≤ {largest}"
        )));
    }
    Ok(points)
}

/// Every point of every method as CSV, streamed a block of rows at a time:
/// memory does not grow with N².
fn write_csv(
    a: &SweepArgs,
    sweeper: &BuiltinSweep<'_>,
    out: &mut impl Write,
) -> Result<(), Failure> {
    let mut w = export::csv::writer(&mut *out);
    w.write_record([
        "method",
        "omega",
        "delta",
        "status",
        "class",
        "spectral_radius",
        "det",
    ])?;
    for m in &a.method {
        let name = m.name();
        sweeper.blocks(m, &mut |block| -> Result<(), csv::Error> {
            for p in block {
                w.write_record([
                    name.as_str(),
                    &exact(p.omega),
                    &exact(p.delta),
                    p.status(),
                    p.class.as_ref().map_or("", Class::name),
                    &exact(p.spectral_radius),
                    &exact(p.det),
                ])?;
            }
            Ok(())
        })?;
    }
    w.flush()?;
    Ok(())
}

/// Every point of every method, with its grid and counts, as one JSON array.
fn write_json(
    a: &SweepArgs,
    sweeper: &BuiltinSweep<'_>,
    out: &mut impl Write,
) -> Result<(), Failure> {
    #[derive(Serialize)]
    struct MethodSweep {
        method: String,
        resolution: usize,
        omega: [f64; 2],
        delta: [f64; 2],
        counts: analysis::ClassCounts,
        points: Vec<SweepPoint>,
    }
    let sweeps: Vec<MethodSweep> = a
        .method
        .iter()
        .map(|m| MethodSweep {
            method: m.name(),
            resolution: a.resolution,
            omega: [a.omega.0, a.omega.1],
            delta: [a.delta.0, a.delta.1],
            counts: sweeper.counts(m),
            points: sweeper.points(m),
        })
        .collect();
    export::json::write(out, &sweeps)?;
    Ok(())
}

pub fn run(a: SweepArgs, out: &mut impl Write) -> Result<(), Failure> {
    let n = a.resolution;
    // JSON holds every point; CSV streams them.
    let points = checked_points(n, a.format == SweepFormat::Json)?;
    let grid = Grid {
        omega: Interval {
            lo: a.omega.0,
            hi: a.omega.1,
        },
        delta: Interval {
            lo: a.delta.0,
            hi: a.delta.1,
        },
        resolution: n,
    };
    // Rows of all methods; worth a bar from a few seconds of work.
    let work = points.saturating_mul(a.method.len());
    let bar = progress_bar((n * a.method.len()) as u64, work >= 100_000_000, "sweeping");
    let row_done = || bar.inc(1);
    let sweeper = BuiltinSweep {
        grid: &grid,
        tol: a.tolerance.tolerance,
        row_done: &row_done,
    };
    match a.format {
        SweepFormat::Summary | SweepFormat::Markdown | SweepFormat::Latex => {
            let summary = Summary {
                points,
                methods: a
                    .method
                    .iter()
                    .map(|m| (m.name(), sweeper.counts(m)))
                    .collect(),
            };
            let format = match a.format {
                SweepFormat::Markdown => Format::Markdown,
                SweepFormat::Latex => Format::Latex,
                _ => Format::Table,
            };
            export::write(&summary, format, out)?;
        }
        SweepFormat::Csv => write_csv(&a, &sweeper, out)?,
        SweepFormat::Json => write_json(&a, &sweeper, out)?,
    }
    bar.finish_and_clear();
    Ok(())
}
