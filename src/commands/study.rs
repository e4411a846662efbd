//! `steplab work-precision` and `steplab converge`.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::method::{Integrator, Method};
use crate::plot::{Peers, StudyOptions, WorkStudy, convergence_plot};
use crate::scene::{CostKind, ErrorKind, PeerSet, ROUND_OFF, WorkPoint, parse_peers};

use super::simulate::studied_scene;
use super::{Failure, all_if_empty};
use crate::cli::{CostArg, ErrorArg, StudyArgs, WorkArgs, WorkPrecisionArgs};
use crate::export::{self, Cell, Laid, Table};

pub fn work_precision(a: WorkPrecisionArgs, out: &mut impl Write) -> Result<(), Failure> {
    let scene = studied_scene(&a.studied.scene, &a.studied.params)?;
    let t_end = a.t_end.unwrap_or_else(|| scene.study_time());
    let mut options = study_options(&a.work)?;
    let fixed = if a.method.is_empty() && options.adaptive.is_empty() {
        options.adaptive = Method::builtin()
            .into_iter()
            .filter(|m| m.embedded_order().is_some())
            .collect();
        Method::builtin()
    } else {
        a.method.clone()
    };
    let study = WorkStudy {
        dts: scene.work_precision_steps(),
        scene,
        t_end,
        fixed,
        options,
    };
    study.check().map_err(|e| Failure::input(e.0))?;
    let series = study.run().map_err(|e| Failure::input(e.0))?;
    if let Some(path) = &a.figure.svg {
        let inputs: Vec<PathBuf> = a.work.peer.iter().cloned().collect();
        super::write_plot(&study.plot(&series), path, a.figure.force, &inputs)?;
    }
    let flat: Vec<&WorkPoint> = series.iter().flat_map(|s| &s.points).collect();
    let mut table = Table::rows([
        "method",
        "dt",
        "rtol",
        "steps",
        "rejected",
        "final_position_error",
        "max_position_error",
        "max_energy_error",
        "force_evaluations",
        "linear_solves",
        "wall_seconds",
        "wall_min",
        "wall_max",
    ]);
    for p in &flat {
        table.push(vec![
            Cell::text(p.method.clone()),
            Cell::opt(p.dt),
            Cell::opt(p.rtol),
            Cell::Count(p.steps as u64),
            Cell::Count(p.rejected_steps as u64),
            Cell::opt(p.final_position_error),
            Cell::opt(p.max_position_error),
            Cell::opt(p.max_energy_error),
            Cell::Count(p.force_evaluations),
            Cell::Count(p.linear_solves),
            Cell::Number(p.wall_seconds),
            Cell::Number(p.wall_seconds_min),
            Cell::Number(p.wall_seconds_max),
        ]);
    }
    let result = Laid {
        value: &flat,
        table,
        terminal: None,
    };
    Ok(export::write(&result, a.format, out)?)
}

fn error_kind(e: ErrorArg) -> ErrorKind {
    match e {
        ErrorArg::Final => ErrorKind::Final,
        ErrorArg::Max => ErrorKind::Max,
        ErrorArg::Energy => ErrorKind::Energy,
    }
}

fn cost_kind(c: CostArg) -> CostKind {
    match c {
        CostArg::Evaluations => CostKind::Evaluations,
        CostArg::Seconds => CostKind::Seconds,
    }
}

/// The study options of `--adaptive`, `--rtol`, `--error`, `--cost`,
/// `--repeats` and `--peer` (read and parsed here).
pub(crate) fn study_options(w: &WorkArgs) -> Result<StudyOptions, Failure> {
    Ok(StudyOptions {
        adaptive: w.adaptive.clone(),
        rtol: w.rtol.0.clone(),
        atol_ratio: w.atol_ratio,
        error: error_kind(w.error),
        cost: cost_kind(w.cost),
        repeats: w.repeats as usize,
        max_steps: w.max_steps,
        peers: match &w.peer {
            Some(path) => Some(Peers {
                file: path.display().to_string(),
                set: read_peer_file(path)?,
            }),
            None => None,
        },
    })
}

fn read_peer_file(path: &Path) -> Result<PeerSet, Failure> {
    let text = crate::input::read_capped(path).map_err(|e| {
        Failure::input(format!(
            "--peer {}: cannot read it: {e} (the committed one is data/peers/orbit.csv)",
            path.display()
        ))
    })?;
    parse_peers(&text).map_err(|e| Failure::input(format!("--peer {}: {e}", path.display())))
}

pub fn converge(a: StudyArgs, out: &mut impl Write) -> Result<(), Failure> {
    let scene = studied_scene(&a.studied.scene, &a.studied.params)?;
    crate::scene::check_study_steps(scene.study_time(), &scene.convergence_steps(), a.max_steps)
        .map_err(Failure::input)?;
    let methods = all_if_empty(a.method);
    let results: Vec<crate::scene::Convergence> =
        methods.iter().map(|m| scene.convergence(m)).collect();
    if let Some(path) = &a.figure.svg {
        super::write_plot(
            &convergence_plot(&scene, &methods, &results),
            path,
            a.figure.force,
            &[],
        )?;
    }
    let mut table = Table::rows(["method", "order"]);
    let mut terminal = Table::rows(["method", "order"]);
    for r in &results {
        let name = Cell::text(r.method.clone());
        // No order where a run diverged, where the method is exact on the
        // scene (every error below ROUND_OFF), or where too few runs are
        // above round-off to fit one.
        let none = if r.diverged > 0 {
            format!("diverged ({} of {} runs)", r.diverged, r.points.len())
        } else if r.points.iter().all(|p| p.1 < ROUND_OFF) {
            "exact".into()
        } else {
            format!("round-off ({} of {} runs)", r.round_off, r.points.len())
        };
        let order = r
            .order
            .map_or_else(|| Cell::text(none.clone()), Cell::Number);
        let shown = r.order.map_or(none, |o| format!("{o:.3}"));
        table.push(vec![name.clone(), order]);
        terminal.push(vec![name, Cell::text(shown)]);
    }
    let result = Laid {
        value: &results,
        table,
        terminal: Some(terminal),
    };
    Ok(export::write(&result, a.format, out)?)
}
