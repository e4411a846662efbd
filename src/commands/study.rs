//! `steplab work-precision` and `steplab converge`.

use std::io::Write;

use super::simulate::studied_scene;
use super::{Failure, all_if_empty, opt_exact, write_svg, write_table_or_csv};
use crate::cli::{Format, StudyArgs};
use crate::output::{Table, exact, num, opt, write_json};

pub fn work_precision(a: StudyArgs, out: &mut impl Write) -> Result<(), Failure> {
    let scene = studied_scene(&a.scene, &a.params)?;
    let methods = all_if_empty(a.method);
    let points: Vec<Vec<steplab::scene::WorkPoint>> = methods
        .iter()
        .map(|m| scene.work_precision(m, a.repeats as usize))
        .collect();
    if let Some(path) = &a.svg {
        let svg = steplab::report::work_precision_svg(&scene, &methods, &points)
            .map_err(|e| Failure::input(e.to_string()))?;
        write_svg(path, &svg)?;
    }
    let flat: Vec<&steplab::scene::WorkPoint> = points.iter().flatten().collect();
    if a.format == Format::Json {
        return Ok(write_json(out, &flat)?);
    }
    let mut t = Table::new(vec![
        "method",
        "dt",
        "steps",
        "final_position_error",
        "max_energy_error",
        "force_evaluations",
        "linear_solves",
        "wall_seconds",
    ]);
    let cell = |x: Option<f64>| {
        if a.format == Format::Csv {
            opt_exact(x)
        } else {
            opt(x)
        }
    };
    for p in flat {
        t.push(vec![
            p.method.clone(),
            if a.format == Format::Csv {
                exact(p.dt)
            } else {
                num(p.dt)
            },
            p.steps.to_string(),
            cell(p.final_position_error),
            cell(p.max_energy_error),
            p.force_evaluations.to_string(),
            p.linear_solves.to_string(),
            if a.format == Format::Csv {
                exact(p.wall_seconds)
            } else {
                num(p.wall_seconds)
            },
        ]);
    }
    Ok(write_table_or_csv(&t, a.format, out)?)
}

pub fn converge(a: StudyArgs, out: &mut impl Write) -> Result<(), Failure> {
    let scene = studied_scene(&a.scene, &a.params)?;
    let methods = all_if_empty(a.method);
    let results: Vec<steplab::scene::Convergence> =
        methods.iter().map(|m| scene.convergence(m)).collect();
    if let Some(path) = &a.svg {
        let svg = steplab::report::convergence_svg(&scene, &methods, &results)
            .map_err(|e| Failure::input(e.to_string()))?;
        write_svg(path, &svg)?;
    }
    if a.format == Format::Json {
        return Ok(write_json(out, &results)?);
    }
    let mut t = Table::new(vec!["method", "order"]);
    for r in &results {
        t.push(vec![
            r.method.clone(),
            r.order
                .map_or_else(|| "exact".into(), |o| format!("{o:.3}")),
        ]);
    }
    Ok(write_table_or_csv(&t, a.format, out)?)
}
