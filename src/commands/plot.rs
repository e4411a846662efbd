//! `steplab plot`.

use std::io::Write;
use std::path::PathBuf;

use crate::figure::{RenderOptions, to_svg};
use crate::method::catalogue;
use crate::plot::{KINDS, Request, Values, kind};

use super::Failure;
use crate::cli::PlotArgs;
use crate::outfile::{self, Rules};

/// The plot request the options make for the kind called `kind`.
fn request(a: &PlotArgs, kind: &str) -> Result<Request, Failure> {
    let scene = match &a.scene {
        Some(name) => Some(super::simulate::builtin_scene(name, &a.params)?),
        None => None,
    };
    let family_values = a.values.parsed().map_err(Failure::input)?;
    let mut methods = a.method.clone();
    if kind != "family" {
        methods.extend(family_members(a, &family_values)?);
    }
    let show = crate::scene::FireworksOptions::default();
    Ok(Request {
        methods,
        omega_max: a.axes.omega_max,
        delta_max: a.axes.delta_max,
        resolution: a.axes.resolution as usize,
        tolerance: a.tolerance.tolerance,
        x: a.x,
        overlay: a.overlay,
        order_star: a.order_star,
        x_range: a.x_range,
        y_range: a.y_range,
        scene,
        dt: a.dt,
        t_end: a.t_end,
        study: super::study::study_options(&a.work)?,
        family: a.family.clone(),
        family_values,
        points: a.points.map(|p| p as usize),
        omega: a.family_kind.omega,
        plane: a.family_kind.plane,
        fireworks: Some(crate::scene::FireworksOptions {
            seed: a.params.seed,
            rockets: a.params.particles.map_or(show.rockets, |p| p as usize),
            ..show
        }),
    })
}

pub fn run(a: PlotArgs, out: &mut impl Write) -> Result<(), Failure> {
    if a.list {
        return list(out);
    }
    let name = a.kind.as_deref().unwrap_or_default();
    let kind = kind(name).map_err(|e| Failure::input(e.0))?;
    let request = request(&a, kind.name)?;
    if kind.options.contains(&"delta-max") {
        for m in &request.methods {
            super::steps_with_damping(m, &format!("plot {}", kind.name))?;
        }
    }
    let plot = (kind.build)(&request).map_err(|e| Failure::input(e.0))?;
    let (width, height) = a.size.unwrap_or(plot.size);
    let options = RenderOptions {
        width,
        height,
        theme: a.theme.into(),
        title: a.title,
        x_range: a.x_range,
        y_range: a.y_range,
    };
    let svg = to_svg(&plot.figure, &options);
    let path = a
        .out
        .unwrap_or_else(|| PathBuf::from(format!("{}.svg", kind.name)));
    let png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    let bytes = if png {
        crate::figure::png::png_from_svg(&svg, 1.0)
            .map_err(|e| Failure::input(format!("cannot draw the PNG: {e}")))?
    } else {
        svg.into_bytes()
    };
    let inputs: Vec<PathBuf> = a.work.peer.iter().cloned().collect();
    let rules = Rules {
        flag: "--out",
        force: a.force,
        inputs: &inputs,
    };
    outfile::write(&path, &bytes, &rules)?;
    if path.as_os_str() != "-" {
        writeln!(
            out,
            "wrote {} ({width}×{height}): {}",
            path.display(),
            plot.title
        )?;
    }
    Ok(())
}

fn list(out: &mut impl Write) -> Result<(), Failure> {
    let rows: Vec<Vec<String>> = KINDS
        .iter()
        .map(|k| vec![k.name.into(), k.options.join(", "), k.summary.into()])
        .collect();
    let header = ["kind", "options", "draws"].map(String::from);
    crate::export::text::aligned(out, &header, &rows)?;
    writeln!(
        out,
        "every kind also takes --out, --force, --size, --title, --theme, --x-range and --y-range"
    )?;
    Ok(())
}

/// Values per range of `--family` members when `--points` is not given.
const MEMBER_POINTS: usize = 5;

/// The members `--family F` names: one per combination of its parameters'
/// values (a parameter not given keeps its default).
fn family_members(
    a: &PlotArgs,
    given_values: &[(String, Values)],
) -> Result<Vec<crate::Method>, Failure> {
    let given: Vec<&str> = a.values.0.iter().map(|(k, _)| *k).collect();
    let Some(name) = &a.family else {
        if let Some(k) = given.first() {
            return Err(Failure::input(format!(
                "--{k} gives values of a family parameter: name the family with --family"
            )));
        }
        return Ok(Vec::new());
    };
    let entry = catalogue::entry(name).expect("clap restricts --family");
    if let Some(k) = given
        .iter()
        .find(|k| !entry.parameters.iter().any(|p| p.key == **k))
    {
        let keys: Vec<&str> = entry.parameters.iter().map(|p| p.key).collect();
        return Err(Failure::input(format!(
            "--{k} is not a parameter of {name}: its parameters are {}",
            keys.join(", ")
        )));
    }
    let mut combos: Vec<Vec<f64>> = vec![Vec::new()];
    for p in entry.parameters {
        let values = match given_values.iter().find(|(k, _)| k == p.key) {
            Some((_, v)) => v.expand(a.points.map_or(MEMBER_POINTS, |n| n as usize)),
            None => vec![p.default],
        };
        if let Some(v) = values.iter().find(|v| !p.admits(**v)) {
            return Err(Failure::input(format!(
                "--{} {} is out of range for {name}: {}",
                p.key,
                catalogue::value_text(*v),
                p.meaning
            )));
        }
        combos = combos
            .into_iter()
            .flat_map(|c| {
                values.iter().map(move |v| {
                    let mut c = c.clone();
                    c.push(*v);
                    c
                })
            })
            .collect();
    }
    if combos.len() > 24 {
        return Err(Failure::input(format!(
            "--family {name} names {} members, more than a figure can tell apart: give at most 24 (fewer values or a smaller --points)",
            combos.len()
        )));
    }
    Ok(combos.iter().map(|c| (entry.build)(c)).collect())
}
