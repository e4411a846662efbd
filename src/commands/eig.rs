//! `steplab eig`.

use std::io::Write;

use steplab::analysis::{Eigenvalue, spectrum};

use super::Failure;
use crate::cli::{EigArgs, Format};
use crate::output::{Table, exact, num, opt, write_json};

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

pub fn run(a: EigArgs, out: &mut impl Write) -> Result<(), Failure> {
    let s = spectrum(&a.method, a.omega, a.delta).map_err(|e| {
        Failure::input(format!(
            "{} cannot step at Ω = {}, δ = {}: {e} (give a smaller --omega or --delta)",
            a.method,
            num(a.omega),
            num(a.delta)
        ))
    })?;
    let m = s.state.len();
    match a.format {
        Format::Json => write_json(out, &s)?,
        Format::Csv => {
            let mut header = vec!["method".to_string(), "omega".into(), "delta".into()];
            let mut row = vec![s.method.clone(), exact(s.omega), exact(s.delta)];
            for i in 0..m {
                for j in 0..m {
                    header.push(format!("g{i}{j}"));
                    row.push(exact(s.matrix[i][j]));
                }
            }
            for (k, l) in s.eigenvalues.iter().enumerate() {
                header.push(format!("eig{}_re", k + 1));
                header.push(format!("eig{}_im", k + 1));
                row.push(exact(l.re));
                row.push(exact(l.im));
            }
            let o = |x: Option<f64>| x.map_or_else(String::new, exact);
            for (key, value) in [
                ("spectral_radius", exact(s.spectral_radius)),
                ("spurious_radius", o(s.spurious_radius)),
                ("det", exact(s.det)),
                ("period_error", o(s.period_error)),
                ("damping_ratio", o(s.damping_ratio)),
                ("class", s.class.name().to_string()),
            ] {
                header.push(key.into());
                row.push(value);
            }
            let mut t = Table::new(header);
            t.push(row);
            t.write_csv(out)?;
        }
        Format::Table => {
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
            let mut rows = vec![
                ("method", s.method.clone()),
                ("omega", num(s.omega)),
                ("delta", num(s.delta)),
                ("state", s.state.join(", ")),
                ("matrix", format!("[{matrix}]")),
                ("eigenvalues", list(principal)),
            ];
            if !s.spurious.is_empty() {
                rows.push(("spurious", list(&s.spurious)));
            }
            rows.push(("spectral_radius", num(s.spectral_radius)));
            if let Some(r) = s.spurious_radius {
                rows.push(("spurious_radius", num(r)));
            }
            rows.extend([
                ("det", num(s.det)),
                ("period_error", opt(s.period_error)),
                ("damping_ratio", opt(s.damping_ratio)),
                ("class", s.class.name().into()),
            ]);
            let mut t = Table::new(vec!["quantity", "value"]);
            for (k, v) in rows {
                t.push(vec![k.into(), v]);
            }
            t.write_table(out)?;
        }
    }
    Ok(())
}
