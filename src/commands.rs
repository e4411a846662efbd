//! One function per subcommand: compute with the library, write with `output`.

use std::fs;
use std::io::{self, BufWriter, Write};

use serde::Serialize;
use serde_json::json;
use steplab::analysis::{
    self, BuiltinSweep, Grid, Interval, LimitOptions, SweepPoint, advise, limits, spectrum,
};
use steplab::check::{self, Expected, Measured, Outcome};
use steplab::method::{Integrator, Method};
use steplab::report::ReportOptions;
use steplab::scene::{
    BuiltinScene, Chain, Fireworks, FireworksOptions, Orbit, Oscillator, Projectile,
};

use crate::cli::{
    AdviseArgs, CheckArgs, Command, EigArgs, Format, LimitsArgs, MethodsArgs, ReportArgs,
    SceneArgs, SimulateArgs, StudyArgs, SweepArgs, SweepFormat,
};
use crate::output::{Table, exact, limit, num, opt, write_json};

/// Bytes a stored sweep may take (CSV and JSON keep the grid in memory).
const MAX_GRID_BYTES: usize = 4 << 30;
/// Points a summary sweep may classify (about three minutes at 50 M points/s).
const MAX_SUMMARY_POINTS: usize = 10_000_000_000;

/// Why a command did not succeed, with the exit code it maps to.
pub struct Failure {
    pub code: u8,
    pub message: String,
}

impl Failure {
    /// Bad input: exit 2.
    pub fn input(message: impl Into<String>) -> Self {
        Failure {
            code: 2,
            message: message.into(),
        }
    }
}

impl From<io::Error> for Failure {
    fn from(e: io::Error) -> Self {
        Failure::input(format!("cannot write the output: {e}"))
    }
}

/// Runs a command; `Ok` carries the exit code (0, or 1 when `check` finds a failure).
pub fn run(command: Command) -> Result<u8, Failure> {
    let stdout = io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let code = match command {
        Command::Methods(a) => methods(a, &mut out).map(|_| 0),
        Command::Eig(a) => eig(a, &mut out).map(|_| 0),
        Command::Limits(a) => limits_cmd(a, &mut out).map(|_| 0),
        Command::Sweep(a) => sweep_cmd(a, &mut out).map(|_| 0),
        Command::Check(a) => check_cmd(a, &mut out),
        Command::Advise(a) => advise_cmd(a, &mut out).map(|_| 0),
        Command::Report(a) => report(a, &mut out).map(|_| 0),
        Command::Simulate(a) => simulate(a, &mut out).map(|_| 0),
        Command::WorkPrecision(a) => work_precision_cmd(a, &mut out).map(|_| 0),
        Command::Converge(a) => converge_cmd(a, &mut out).map(|_| 0),
    };
    let flushed = out.flush().map_err(Failure::from);
    match (code, flushed) {
        (Err(f), _) | (Ok(_), Err(f)) if !f.message.contains("Broken pipe") => Err(f),
        (Ok(code), _) => Ok(code),
        // A reader that closed the pipe (`| head`) wanted no more: not an error.
        (Err(_), _) => Ok(0),
    }
}

fn write_table_or_csv(table: &Table, format: Format, out: &mut impl Write) -> io::Result<()> {
    match format {
        Format::Csv => table.write_csv(out),
        _ => table.write_table(out),
    }
}

fn methods(a: MethodsArgs, out: &mut impl Write) -> Result<(), Failure> {
    let infos: Vec<_> = Method::builtin().iter().map(Integrator::info).collect();
    if a.format == Format::Json {
        return Ok(write_json(out, &infos)?);
    }
    let mut t = Table::new(vec![
        "name",
        "family",
        "solve",
        "symplectic",
        "order",
        "description",
    ]);
    for i in infos {
        t.push(vec![
            i.name,
            i.family.into(),
            i.solve.to_string(),
            if i.symplectic { "yes" } else { "no" }.into(),
            i.order.to_string(),
            i.description,
        ]);
    }
    Ok(write_table_or_csv(&t, a.format, out)?)
}

fn eig(a: EigArgs, out: &mut impl Write) -> Result<(), Failure> {
    let s = spectrum(&a.method, a.omega, a.delta).map_err(|e| {
        Failure::input(format!(
            "{} cannot step at Ω = {}, δ = {}: {e} (at Ω beyond 1e154, K = Ω² overflows: give a smaller --omega)",
            a.method,
            num(a.omega),
            num(a.delta)
        ))
    })?;
    let g = s.matrix;
    match a.format {
        Format::Json => write_json(out, &s)?,
        Format::Csv => {
            let mut t = Table::new(vec![
                "method",
                "omega",
                "delta",
                "g00",
                "g01",
                "g10",
                "g11",
                "eig1_re",
                "eig1_im",
                "eig2_re",
                "eig2_im",
                "spectral_radius",
                "det",
                "period_error",
                "damping_ratio",
            ]);
            let o = |x: Option<f64>| x.map_or_else(String::new, exact);
            t.push(vec![
                s.method.clone(),
                exact(s.omega),
                exact(s.delta),
                exact(g[0][0]),
                exact(g[0][1]),
                exact(g[1][0]),
                exact(g[1][1]),
                exact(s.eigenvalues[0].re),
                exact(s.eigenvalues[0].im),
                exact(s.eigenvalues[1].re),
                exact(s.eigenvalues[1].im),
                exact(s.spectral_radius),
                exact(s.det),
                o(s.period_error),
                o(s.damping_ratio),
            ]);
            t.write_csv(out)?;
        }
        Format::Table => {
            let eigs: Vec<String> = s
                .eigenvalues
                .iter()
                .map(|l| {
                    if l.im == 0.0 {
                        num(l.re)
                    } else {
                        format!(
                            "{} {} {}i",
                            num(l.re),
                            if l.im < 0.0 { "-" } else { "+" },
                            num(l.im.abs())
                        )
                    }
                })
                .collect();
            let mut t = Table::new(vec!["quantity", "value"]);
            for (k, v) in [
                ("method", s.method.clone()),
                ("omega", num(s.omega)),
                ("delta", num(s.delta)),
                (
                    "matrix",
                    format!(
                        "[[{}, {}], [{}, {}]]",
                        num(g[0][0]),
                        num(g[0][1]),
                        num(g[1][0]),
                        num(g[1][1])
                    ),
                ),
                ("eigenvalues", eigs.join(", ")),
                ("spectral_radius", num(s.spectral_radius)),
                ("det", num(s.det)),
                ("period_error", opt(s.period_error)),
                ("damping_ratio", opt(s.damping_ratio)),
                ("class", s.class(analysis::DEFAULT_TOLERANCE).name().into()),
            ] {
                t.push(vec![k.into(), v]);
            }
            t.write_table(out)?;
        }
    }
    Ok(())
}

fn all_if_empty(methods: Vec<Method>) -> Vec<Method> {
    if methods.is_empty() {
        Method::builtin()
    } else {
        methods
    }
}

fn limits_table(
    methods: &[Method],
    options: &LimitOptions,
    format: Format,
    out: &mut impl Write,
) -> Result<(), Failure> {
    let rows: Vec<_> = methods.iter().map(|m| limits(m, options)).collect();
    if format == Format::Json {
        return Ok(write_json(out, &rows)?);
    }
    let mut t = Table::new(vec![
        "method",
        "omega_stable",
        "delta_stable",
        "delta_monotone",
    ]);
    for l in rows {
        t.push(vec![
            l.method,
            limit(l.omega_stable),
            limit(l.delta_stable),
            limit(l.delta_monotone),
        ]);
    }
    Ok(write_table_or_csv(&t, format, out)?)
}

fn limits_cmd(a: LimitsArgs, out: &mut impl Write) -> Result<(), Failure> {
    let options = LimitOptions {
        max: a.max,
        tolerance: a.tolerance.tolerance,
        ..LimitOptions::default()
    };
    limits_table(&all_if_empty(a.method), &options, a.format, out)
}

fn sweep_cmd(a: SweepArgs, out: &mut impl Write) -> Result<(), Failure> {
    let n = a.resolution;
    if n == 0 {
        return Err(Failure::input(
            "--resolution must be at least 1 (e.g. --resolution 400)",
        ));
    }
    let points = n.saturating_mul(n);
    let stored = a.format != SweepFormat::Summary;
    let bytes = points.saturating_mul(size_of::<SweepPoint>());
    if stored && bytes > MAX_GRID_BYTES {
        let largest = ((MAX_GRID_BYTES / size_of::<SweepPoint>()) as f64).sqrt() as usize;
        return Err(Failure::input(format!(
            "--resolution {n} would hold {} GiB of points in memory: use --resolution ≤ {largest}, or --format summary",
            bytes / (1 << 30)
        )));
    }
    if !stored && points > MAX_SUMMARY_POINTS {
        let largest = (MAX_SUMMARY_POINTS as f64).sqrt() as usize;
        return Err(Failure::input(format!(
            "--resolution {n} means {points} points, more than a sweep classifies in minutes: use --resolution ≤ {largest}"
        )));
    }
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
    let sweeper = BuiltinSweep {
        grid: &grid,
        tol: a.tolerance.tolerance,
    };
    match a.format {
        SweepFormat::Summary => {
            let mut t = Table::new(vec![
                "method",
                "points",
                "unstable",
                "stable_oscillating",
                "stable_monotone",
            ]);
            for m in &a.method {
                let c = sweeper.counts(m);
                t.push(vec![
                    m.name(),
                    points.to_string(),
                    c.unstable.to_string(),
                    c.stable_oscillating.to_string(),
                    c.stable_monotone.to_string(),
                ]);
            }
            t.write_table(out)?;
        }
        SweepFormat::Csv => {
            writeln!(out, "method,omega,delta,class,spectral_radius,det")?;
            for m in &a.method {
                let name = m.name();
                for p in sweeper.points(m) {
                    writeln!(
                        out,
                        "{name},{},{},{},{},{}",
                        exact(p.omega),
                        exact(p.delta),
                        p.class.name(),
                        exact(p.spectral_radius),
                        exact(p.det)
                    )?;
                }
            }
        }
        SweepFormat::Json => {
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
                    resolution: n,
                    omega: [a.omega.0, a.omega.1],
                    delta: [a.delta.0, a.delta.1],
                    counts: sweeper.counts(m),
                    points: sweeper.points(m),
                })
                .collect();
            write_json(out, &sweeps)?;
        }
    }
    Ok(())
}

fn expected_text(e: &Expected) -> String {
    match e {
        Expected::Limit(l) => limit(*l),
        Expected::Holds(h) => h.to_string(),
    }
}

fn measured_text(m: &Measured) -> String {
    match m {
        Measured::Limit(l) => limit(*l),
        Measured::Holds { holds, defect } => {
            format!("{holds} (max |det G − 1| = {})", num(*defect))
        }
    }
}

fn check_cmd(a: CheckArgs, out: &mut impl Write) -> Result<u8, Failure> {
    let file = a.spec.display().to_string();
    let text = fs::read_to_string(&a.spec).map_err(|e| {
        Failure::input(format!("cannot read the spec file '{file}': {e} (give the path of a TOML spec, e.g. examples/seed-limits.toml)"))
    })?;
    let spec = check::parse_spec(&text, &file).map_err(|e| Failure::input(e.to_string()))?;
    let outcomes: Vec<Outcome> = check::run(&spec);
    let failed = outcomes.iter().filter(|o| !o.pass).count();
    match a.format {
        Format::Json => {
            let rows: Vec<_> = outcomes
                .iter()
                .map(|o| {
                    let value = |m: &Measured| match m {
                        Measured::Limit(l) => json!(l.value()),
                        Measured::Holds { holds, defect } => {
                            json!({"holds": holds, "defect": defect})
                        }
                    };
                    json!({
                        "method": o.expectation.method.name(),
                        "quantity": o.expectation.quantity.key(),
                        "expected": match o.expectation.expected {
                            Expected::Limit(l) => json!(l.value()),
                            Expected::Holds(h) => json!(h),
                        },
                        "measured": value(&o.measured),
                        "pass": o.pass,
                    })
                })
                .collect();
            write_json(
                out,
                &json!({"tolerance": spec.tolerance, "failed": failed, "outcomes": rows}),
            )?;
        }
        _ => {
            let mut t = Table::new(vec!["method", "quantity", "expected", "measured", "result"]);
            for o in &outcomes {
                t.push(vec![
                    o.expectation.method.name(),
                    o.expectation.quantity.key().into(),
                    expected_text(&o.expectation.expected),
                    measured_text(&o.measured),
                    if o.pass { "ok" } else { "FAIL" }.into(),
                ]);
            }
            t.write_table(out)?;
            writeln!(
                out,
                "{} of {} expectations hold (relative tolerance {:e}){}",
                outcomes.len() - failed,
                outcomes.len(),
                spec.tolerance,
                if failed > 0 {
                    format!("; {failed} FAIL")
                } else {
                    String::new()
                }
            )?;
        }
    }
    Ok(if failed > 0 { 1 } else { 0 })
}

fn advise_cmd(a: AdviseArgs, out: &mut impl Write) -> Result<(), Failure> {
    let omega = a.dt * a.k.sqrt();
    let delta = a.dt * a.d;
    let advice = advise(&all_if_empty(a.method), omega, delta, a.tolerance.tolerance);
    if a.format == Format::Json {
        return Ok(write_json(out, &advice)?);
    }
    let mut t = Table::new(vec![
        "rank",
        "method",
        "class",
        "like_exact",
        "period_error",
        "damping_ratio",
        "step_error",
        "evals",
        "solves",
        "solve",
    ]);
    for (i, v) in advice.verdicts.iter().enumerate() {
        t.push(vec![
            (i + 1).to_string(),
            v.method.clone(),
            v.class.name().into(),
            if v.qualitatively_right { "yes" } else { "no" }.into(),
            opt(v.period_error),
            opt(v.damping_ratio),
            num(v.step_error),
            v.force_evaluations.to_string(),
            v.linear_solves.to_string(),
            v.solve.to_string(),
        ]);
    }
    if a.format == Format::Csv {
        return Ok(t.write_csv(out)?);
    }
    writeln!(
        out,
        "Ω = Δt·√K = {}, δ = Δt·D = {}: the exact motion {}.",
        num(omega),
        num(delta),
        if advice.exact_oscillates {
            "oscillates (δ < 2Ω)"
        } else {
            "decays without oscillating (δ ≥ 2Ω)"
        }
    )?;
    t.write_table(out)?;
    let best = &advice.verdicts[0];
    if best.qualitatively_right {
        writeln!(
            out,
            "recommended: {} (stable, {} like the exact motion, smallest one-step error |G − e^(AΔt)| = {} at {} force evaluations per step)",
            best.method,
            if advice.exact_oscillates {
                "oscillates"
            } else {
                "decays monotonically"
            },
            num(best.step_error),
            best.force_evaluations
        )?;
    } else {
        writeln!(
            out,
            "no method is stable and behaves like the exact motion at this Δt: reduce --dt (or see `steplab limits`)"
        )?;
    }
    Ok(())
}

fn report(a: ReportArgs, out: &mut impl Write) -> Result<(), Failure> {
    use std::io::IsTerminal;
    let options = ReportOptions {
        methods: all_if_empty(a.method),
        omega_max: a.omega_max,
        delta_max: a.delta_max,
        resolution: a.resolution as usize,
        tolerance: a.tolerance.tolerance,
    };
    // A progress bar only for a person watching; scripts and CI get silence.
    let bar = if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(steplab::report::progress_steps());
        bar.set_message("rendering figures");
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let files = steplab::report::render(options, &|| bar.inc(1)).map_err(Failure::input)?;
    bar.finish_and_clear();
    steplab::report::write_atomically(&a.out, &files).map_err(|e| {
        Failure::input(format!(
            "cannot write the report into '{}': {e} (choose a writable folder with --out)",
            a.out.display()
        ))
    })?;
    writeln!(out, "wrote {} files to {}", files.len(), a.out.display())?;
    Ok(())
}

/// What `--scene` chose.
enum SceneChoice {
    Builtin(BuiltinScene),
    Fireworks(FireworksOptions),
}

fn scene_of(a: &SceneArgs) -> Result<SceneChoice, Failure> {
    let no_damping = |name: &str| match a.d {
        Some(d) if d != 0.0 => Err(Failure::input(format!(
            "--scene {name} has no damping: use --scene damped (or leave out --d)"
        ))),
        _ => Ok(()),
    };
    Ok(match a.scene.as_str() {
        "projectile" => SceneChoice::Builtin(BuiltinScene::Projectile(Projectile::default())),
        "oscillator" => {
            no_damping("oscillator")?;
            SceneChoice::Builtin(BuiltinScene::Oscillator(Oscillator::new(a.k, 0.0)))
        }
        "damped" => SceneChoice::Builtin(BuiltinScene::Oscillator(Oscillator::new(
            a.k,
            a.d.unwrap_or(0.5),
        ))),
        "orbit" => SceneChoice::Builtin(BuiltinScene::Orbit(Orbit::new(a.eccentricity))),
        "chain" => SceneChoice::Builtin(BuiltinScene::Chain(Chain::new(
            a.particles.unwrap_or(10) as usize,
            a.k,
            a.d.unwrap_or(0.0),
        ))),
        _ => SceneChoice::Fireworks(FireworksOptions {
            seed: a.seed,
            rockets: a.particles.unwrap_or(12) as usize,
            ..FireworksOptions::default()
        }),
    })
}

fn studied_scene(a: &SceneArgs) -> Result<BuiltinScene, Failure> {
    match scene_of(a)? {
        SceneChoice::Builtin(BuiltinScene::Chain(_)) | SceneChoice::Fireworks(_) => {
            Err(Failure::input(format!(
                "--scene {} has no exact solution to measure errors against: choose projectile, oscillator, damped or orbit",
                a.scene
            )))
        }
        SceneChoice::Builtin(s) => Ok(s),
    }
}

fn opt_exact(x: Option<f64>) -> String {
    x.map_or_else(String::new, exact)
}

fn simulate(a: SimulateArgs, out: &mut impl Write) -> Result<(), Failure> {
    let (key_values, json) = match scene_of(&a.scene)? {
        SceneChoice::Builtin(scene) => {
            let dt = a.dt.unwrap_or_else(|| scene.default_dt());
            let steps = a.steps.map_or_else(
                || steplab::scene::steps_to(scene.study_time(), dt),
                |s| s as usize,
            );
            let r = scene.run(&a.method, dt, steps);
            let list = |v: &[f64]| v.iter().map(|c| num(*c)).collect::<Vec<_>>().join(" ");
            let rows: Vec<(&str, String)> = vec![
                ("scene", scene.name().into()),
                ("method", r.method.clone()),
                ("dt", num(r.dt)),
                ("steps", format!("{} of {}", r.steps_taken, r.steps)),
                ("t", num(r.t)),
                ("final x", list(&r.final_state.x)),
                ("final v", list(&r.final_state.v)),
                ("max_position_error", opt(r.max_position_error)),
                ("final_position_error", opt(r.final_position_error)),
                ("max_energy_error", opt(r.max_energy_error)),
                ("final_energy_error", opt(r.final_energy_error)),
                (
                    "max_angular_momentum_error",
                    opt(r.max_angular_momentum_error),
                ),
                ("diverged", r.diverged.to_string()),
                ("force_evaluations", r.force_evaluations.to_string()),
                ("linear_solves", r.linear_solves.to_string()),
                ("wall_seconds", num(r.wall_seconds)),
            ];
            let mut value = serde_json::to_value(&r).map_err(|e| Failure::input(e.to_string()))?;
            value["scene"] = json!(scene.name());
            (rows, value)
        }
        SceneChoice::Fireworks(options) => {
            let dt = a.dt.unwrap_or(0.01);
            let steps = a.steps.unwrap_or(1000);
            let mut show = Fireworks::new(options);
            let start = std::time::Instant::now();
            let mut max_live = 0;
            let mut error = None;
            for _ in 0..steps {
                if let Err(e) = show.step(&a.method, dt) {
                    error = Some(e.to_string());
                    break;
                }
                max_live = max_live.max(show.particles.len());
            }
            let wall = start.elapsed().as_secs_f64();
            let diverged = !show
                .particles
                .x
                .iter()
                .chain(&show.particles.v)
                .all(|p| p[0].is_finite() && p[1].is_finite());
            let value = json!({
                "scene": "fireworks",
                "method": a.method.name(),
                "dt": dt,
                "steps": steps,
                "t": show.t,
                "final": {"live_particles": show.particles.len(), "max_live_particles": max_live},
                "particle_steps": show.particle_steps,
                "diverged": diverged,
                "step_error": error,
                "wall_seconds": wall,
            });
            let rows = vec![
                ("scene", "fireworks".to_string()),
                ("method", a.method.name()),
                ("dt", num(dt)),
                ("steps", steps.to_string()),
                ("t", num(show.t)),
                ("live_particles", show.particles.len().to_string()),
                ("max_live_particles", max_live.to_string()),
                ("particle_steps", show.particle_steps.to_string()),
                ("diverged", diverged.to_string()),
                ("wall_seconds", num(wall)),
            ];
            (rows, value)
        }
    };
    match a.format {
        Format::Json => write_json(out, &json)?,
        Format::Table => {
            let mut t = Table::new(vec!["quantity", "value"]);
            for (k, v) in key_values {
                t.push(vec![k.into(), v]);
            }
            t.write_table(out)?;
        }
        Format::Csv => {
            let mut t = Table::new(key_values.iter().map(|(k, _)| *k).collect());
            t.push(key_values.into_iter().map(|(_, v)| v).collect());
            t.write_csv(out)?;
        }
    }
    Ok(())
}

fn write_svg(path: &std::path::Path, svg: &str) -> Result<(), Failure> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "figure.svg".into());
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    steplab::report::write_atomically(dir, &[(name, svg.to_string())]).map_err(|e| {
        Failure::input(format!(
            "cannot write '{}': {e} (choose another --svg path)",
            path.display()
        ))
    })
}

fn work_precision_cmd(a: StudyArgs, out: &mut impl Write) -> Result<(), Failure> {
    let scene = studied_scene(&a.scene)?;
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

fn converge_cmd(a: StudyArgs, out: &mut impl Write) -> Result<(), Failure> {
    let scene = studied_scene(&a.scene)?;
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
