//! `steplab check`.

use std::io::Write;

use crate::check::{self, Expect, Measured, Outcome};
use serde::Serialize;

use super::Failure;
use crate::cli::CheckArgs;
use crate::export::{self, Cell, Table, Tabular, num};

/// The outcome of a spec.
#[derive(Serialize)]
struct Checked {
    tolerance: f64,
    failed: usize,
    outcomes: Vec<Outcome>,
}

impl Checked {
    fn summary(&self) -> String {
        format!(
            "{} of {} expectations hold (relative tolerance {:e}){}",
            self.outcomes.len() - self.failed,
            self.outcomes.len(),
            self.tolerance,
            if self.failed > 0 {
                format!("; {} FAIL", self.failed)
            } else {
                String::new()
            }
        )
    }
}

/// A dissipation order that does not exist: `ρ = 1` at every small `H`.
const NO_DISSIPATION: &str = "none";

fn expected_cell(e: &Expect) -> Cell {
    match *e {
        Expect::AreaPreserving(h) | Expect::UnconditionallyStable(h) | Expect::Symplectic(h) => {
            Cell::Flag(h)
        }
        Expect::OmegaStable(l)
        | Expect::DeltaStable(l)
        | Expect::DeltaMonotone(l)
        | Expect::PeriodicityInterval(l) => Cell::Limit(l),
        Expect::RhoInfinity(v)
        | Expect::SpectralRadius { value: v, .. }
        | Expect::Order(v)
        | Expect::NonlinearOrder(v)
        | Expect::DispersionConstant(v)
        | Expect::DissipationConstant(v) => Cell::Number(v),
        Expect::DispersionOrder(q) | Expect::DissipationOrder(Some(q)) => Cell::Count(q.into()),
        Expect::DissipationOrder(None) => Cell::text(NO_DISSIPATION),
    }
}

fn measured_cell(m: &Measured) -> Cell {
    match *m {
        Measured::Limit(l) => Cell::Limit(l),
        Measured::Value(v) => Cell::opt(v),
        Measured::Holds { holds, .. } => Cell::Flag(holds),
    }
}

/// The quantity, with the point of a spectral radius (`spectral_radius at Ω = 1, δ = 0`).
fn quantity(e: &Expect) -> String {
    match e {
        Expect::SpectralRadius { omega, delta, .. } => {
            format!(
                "spectral_radius at Ω = {}, δ = {}",
                num(*omega),
                num(*delta)
            )
        }
        e => e.key().into(),
    }
}

fn verdict(pass: bool) -> Cell {
    Cell::text(if pass { "ok" } else { "FAIL" })
}

impl Tabular for Checked {
    fn table(&self) -> Table {
        let mut t = Table::rows([
            "method", "quantity", "expected", "measured", "defect", "result",
        ]);
        for o in &self.outcomes {
            let defect = match o.measured {
                Measured::Holds { defect, .. } => Cell::Number(defect),
                _ => Cell::Missing,
            };
            t.push(vec![
                Cell::text(&o.method),
                Cell::Text(quantity(&o.expect)),
                expected_cell(&o.expect),
                measured_cell(&o.measured),
                defect,
                verdict(o.pass),
            ]);
        }
        t.after.push(self.summary());
        t
    }

    /// The defect beside the verdict it explains: `true (max |det G − 1| = 0)`.
    fn terminal(&self) -> Table {
        let mut t = Table::rows(["method", "quantity", "expected", "measured", "result"]);
        for o in &self.outcomes {
            let measured = match o.measured {
                Measured::Holds { holds, defect } => Cell::Text(format!(
                    "{holds} ({} = {})",
                    match o.expect {
                        Expect::UnconditionallyStable(_) => "max ρ − 1",
                        Expect::Symplectic(_) => "max |det J − 1|",
                        _ => "max |det G − 1|",
                    },
                    num(defect)
                )),
                Measured::Value(None)
                    if o.pass && matches!(o.expect, Expect::DissipationOrder(_)) =>
                {
                    Cell::text(NO_DISSIPATION)
                }
                Measured::Value(None) => Cell::text("no order fits"),
                m => measured_cell(&m),
            };
            let expected = match expected_cell(&o.expect) {
                Cell::Flag(h) => Cell::Text(h.to_string()),
                e => e,
            };
            t.push(vec![
                Cell::text(&o.method),
                Cell::text(o.expect.key()),
                expected,
                measured,
                verdict(o.pass),
            ]);
        }
        t.after.push(self.summary());
        t
    }
}

pub fn run(a: CheckArgs, out: &mut impl Write) -> Result<u8, Failure> {
    let file = a.spec.display().to_string();
    let text = crate::input::read_capped(&a.spec).map_err(|e| {
        Failure::input(format!("cannot read the spec file '{file}': {e} (give the path of a TOML spec, e.g. examples/seed-limits.toml)"))
    })?;
    let spec = check::parse_spec(&text, &file).map_err(|e| Failure::input(e.to_string()))?;
    let outcomes = check::run(&spec);
    let checked = Checked {
        tolerance: spec.options.tolerance,
        failed: outcomes.iter().filter(|o| !o.pass).count(),
        outcomes,
    };
    export::write(&checked, a.format, out)?;
    Ok(if checked.failed > 0 { 1 } else { 0 })
}
