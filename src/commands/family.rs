//! `steplab family`: a parameterised family across its parameter, as a table
//! and (`--svg`) as the plot kind `family`.

use std::io::Write;

use crate::plot::{Request, family_chart, family_members};

use super::Failure;
use crate::cli::FamilyArgs;
use crate::export::{self, Cell, Laid, Table};

pub fn run(a: FamilyArgs, out: &mut impl Write) -> Result<(), Failure> {
    let request = Request {
        family: Some(a.family.clone()),
        family_values: a.values.parsed().map_err(Failure::input)?,
        points: Some(a.points as usize),
        omega: Some(a.omega),
        ..Request::default()
    };
    let (family, members) = family_members(&request).map_err(|e| Failure::input(e.0))?;
    if let Some(path) = &a.figure.svg {
        super::write_plot(
            &family_chart(&family, a.omega, &members),
            path,
            a.figure.force,
            &[],
        )?;
    }
    let mut columns: Vec<&str> = family.parameters.iter().map(|p| p.key).collect();
    columns.extend([
        "rho_infinity",
        "omega_stable",
        "period_error",
        "damping_ratio",
    ]);
    let mut table = Table::rows(columns);
    for m in &members {
        let parameters = m.parameters.iter().map(|(_, v)| Cell::Number(*v));
        table.push(
            parameters
                .chain([
                    Cell::opt(m.rho_infinity),
                    Cell::Limit(m.omega_stable),
                    Cell::opt(m.period_error),
                    Cell::opt(m.damping_ratio),
                ])
                .collect(),
        );
    }
    let result = Laid {
        value: &members,
        table,
        terminal: None,
    };
    Ok(export::write(&result, a.format, out)?)
}
