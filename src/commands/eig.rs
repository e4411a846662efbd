//! `steplab eig`.

use std::io::Write;

use crate::analysis::{Dispersion, Eigenvalue, Spectrum, dispersion, spectrum};
use crate::model::StepError;
use serde::Serialize;

use super::Failure;
use crate::cli::EigArgs;
use crate::export::{self, Cell, Table, Tabular, num};

fn complex(l: &Eigenvalue) -> String {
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
}

fn list(ls: &[Eigenvalue]) -> String {
    ls.iter().map(complex).collect::<Vec<_>>().join(", ")
}

/// The spectrum at one point, and the method's dispersion and dissipation
/// (left out where a step at a small `H` fails).
#[derive(Serialize)]
struct Eig {
    #[serde(flatten)]
    spectrum: Spectrum,
    #[serde(flatten)]
    dispersion: Option<Dispersion>,
}

impl Eig {
    fn head(&self) -> Vec<(String, Cell)> {
        let s = &self.spectrum;
        vec![
            ("method".into(), Cell::text(&s.method)),
            ("omega".into(), Cell::Number(s.omega)),
            ("delta".into(), Cell::Number(s.delta)),
        ]
    }

    fn tail(&self) -> Vec<(String, Cell)> {
        let s = &self.spectrum;
        vec![
            ("det".into(), Cell::Number(s.det)),
            ("period_error".into(), Cell::opt(s.period_error)),
            ("damping_ratio".into(), Cell::opt(s.damping_ratio)),
            ("class".into(), Cell::text(s.class.name())),
        ]
        .into_iter()
        .chain(self.dispersion.iter().flat_map(super::dispersion_cells))
        .collect()
    }
}

impl Tabular for Eig {
    /// Every entry and eigenvalue in a column of its own: `g01`, `eig1_re`, `eig1_im`.
    fn table(&self) -> Table {
        let s = &self.spectrum;
        let m = s.state.len();
        let mut pairs = self.head();
        pairs.push(("state".into(), Cell::Text(s.state.join(" "))));
        for i in 0..m {
            for j in 0..m {
                pairs.push((format!("g{i}{j}"), Cell::Number(s.matrix[i][j])));
            }
        }
        for (k, l) in s.eigenvalues.iter().enumerate() {
            pairs.push((format!("eig{}_re", k + 1), Cell::Number(l.re)));
            pairs.push((format!("eig{}_im", k + 1), Cell::Number(l.im)));
        }
        pairs.push(("spectral_radius".into(), Cell::Number(s.spectral_radius)));
        pairs.push(("spurious_radius".into(), Cell::opt(s.spurious_radius)));
        pairs.extend(self.tail());
        Table::record(pairs)
    }

    /// The matrix on one line, the principal pair apart from the spurious roots.
    fn terminal(&self) -> Table {
        let s = &self.spectrum;
        let matrix = s
            .matrix
            .iter()
            .map(|r| {
                format!(
                    "[{}]",
                    r.iter().map(|g| num(*g)).collect::<Vec<_>>().join(", ")
                )
            })
            .collect::<Vec<_>>()
            .join(", ");
        let principal = &s.eigenvalues[..2.min(s.eigenvalues.len())];
        let mut pairs = self.head();
        pairs.extend([
            ("state".into(), Cell::Text(s.state.join(", "))),
            ("matrix".into(), Cell::Text(format!("[{matrix}]"))),
            ("eigenvalues".into(), Cell::Text(list(principal))),
        ]);
        if !s.spurious.is_empty() {
            pairs.push(("spurious".into(), Cell::Text(list(&s.spurious))));
        }
        pairs.push(("spectral_radius".into(), Cell::Number(s.spectral_radius)));
        if let Some(r) = s.spurious_radius {
            pairs.push(("spurious_radius".into(), Cell::Number(r)));
        }
        pairs.extend(self.tail());
        Table::record(pairs)
    }
}

pub fn run(a: EigArgs, out: &mut impl Write) -> Result<(), Failure> {
    let s = spectrum(&a.method, a.omega, a.delta).map_err(|e| {
        let advice = match e {
            StepError::VelocityDependent => "give --delta 0",
            _ => "give a smaller --omega or --delta",
        };
        Failure::input(format!(
            "{} cannot step at Ω = {}, δ = {}: {e} ({advice})",
            a.method,
            num(a.omega),
            num(a.delta)
        ))
    })?;
    let d = dispersion(&a.method).ok();
    Ok(export::write(
        &Eig {
            spectrum: s,
            dispersion: d,
        },
        a.format,
        out,
    )?)
}
