//! Points measured by other solvers (scipy's `solve_ivp`, the ode_solvers
//! crate) on the same scene, read from the CSV that `benches/peer/` writes,
//! to draw beside steplab's own in a work–precision chart.

use super::WorkPoint;
use crate::math;

/// The columns of a peer file, in order.
pub const PEER_COLUMNS: [&str; 12] = [
    "solver",
    "method",
    "scene",
    "eccentricity",
    "t_end",
    "rtol",
    "atol",
    "force_evaluations",
    "wall_seconds",
    "final_position_error",
    "machine",
    "date",
];

/// One peer run.
#[derive(Clone, Debug, PartialEq)]
pub struct PeerPoint {
    /// `scipy` or `ode_solvers`.
    pub solver: String,
    /// The solver's method name (`RK45`, `DOP853`, `Dopri5`).
    pub method: String,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Evaluations of the first-order right-hand side (one acceleration each).
    pub force_evaluations: u64,
    /// Median wall time, measured on `machine`.
    pub wall_seconds: f64,
    /// `|x − x_exact|∞` at `t_end`.
    pub final_position_error: f64,
}

impl PeerPoint {
    /// `solver method`, the series a point belongs to.
    pub fn series(&self) -> String {
        format!("{} {}", self.solver, self.method)
    }
}

/// A peer file: one scene, one span, one machine and date for every row.
#[derive(Clone, Debug, PartialEq)]
pub struct PeerSet {
    /// Scene name (`orbit`).
    pub scene: String,
    /// The orbit's eccentricity.
    pub eccentricity: f64,
    /// The span every run covered.
    pub t_end: f64,
    /// Where they were measured.
    pub machine: String,
    /// When.
    pub date: String,
    /// The runs, in file order.
    pub points: Vec<PeerPoint>,
}

impl PeerSet {
    /// The series, each once, in the order they first appear.
    pub fn series(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for p in &self.points {
            if !out.contains(&p.series()) {
                out.push(p.series());
            }
        }
        out
    }

    /// The points of one series as [`WorkPoint`]s (final error and both costs;
    /// what a peer does not report is `None`).
    pub fn work_points(&self, series: &str) -> Vec<WorkPoint> {
        self.points
            .iter()
            .filter(|p| p.series() == series)
            .map(|p| WorkPoint {
                method: p.series(),
                dt: None,
                rtol: Some(p.rtol),
                atol: Some(p.atol),
                steps: 0,
                rejected_steps: 0,
                final_position_error: Some(p.final_position_error),
                max_position_error: None,
                max_energy_error: None,
                force_evaluations: p.force_evaluations,
                linear_solves: 0,
                wall_seconds: p.wall_seconds,
                wall_seconds_min: p.wall_seconds,
                wall_seconds_max: p.wall_seconds,
                diverged: false,
            })
            .collect()
    }
}

impl PeerSet {
    /// What every row of a peer file repeats: scene, eccentricity, span,
    /// machine and date.
    fn setting(&self) -> (&str, f64, f64, &str, &str) {
        (
            self.scene.as_str(),
            self.eccentricity,
            self.t_end,
            self.machine.as_str(),
            self.date.as_str(),
        )
    }
}

/// The row `r` of a peer file, at `line` of it, as a set of its one point.
fn peer_row(r: &csv::StringRecord, line: usize) -> Result<PeerSet, String> {
    let number = |k: usize| -> Result<f64, String> {
        r[k].parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| {
                format!(
                    "line {line}: {} = '{}' is not a number ≥ 0",
                    PEER_COLUMNS[k], &r[k]
                )
            })
    };
    let evaluations = r[7].parse::<u64>().map_err(|_| {
        format!(
            "line {line}: force_evaluations = '{}' is not a whole number",
            &r[7]
        )
    })?;
    let point = PeerPoint {
        solver: r[0].to_string(),
        method: r[1].to_string(),
        rtol: number(5)?,
        atol: number(6)?,
        force_evaluations: evaluations,
        wall_seconds: number(8)?,
        final_position_error: number(9)?,
    };
    Ok(PeerSet {
        scene: r[2].to_string(),
        eccentricity: number(3)?,
        t_end: number(4)?,
        machine: r[10].to_string(),
        date: r[11].to_string(),
        points: vec![point],
    })
}

/// Reads a peer file (columns [`PEER_COLUMNS`]); the message names the line and the field.
pub fn parse_peers(text: &str) -> Result<PeerSet, String> {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| format!("cannot read the header: {e}"))?
        .clone();
    if headers.iter().ne(PEER_COLUMNS) {
        return Err(format!(
            "the header is '{}', expected '{}'",
            headers.iter().collect::<Vec<_>>().join(","),
            PEER_COLUMNS.join(",")
        ));
    }
    let mut set: Option<PeerSet> = None;
    for (i, record) in reader.records().enumerate() {
        let line = i + 2;
        let r = record.map_err(|e| format!("line {line}: {e}"))?;
        let row = peer_row(&r, line)?;
        match &mut set {
            None => set = Some(row),
            Some(s) => {
                if s.setting() != row.setting() {
                    return Err(format!(
                        "line {line}: scene, eccentricity, t_end, machine and date must be the same on every row (the first row says {}, {}, {}, {}, {})",
                        s.scene, s.eccentricity, s.t_end, s.machine, s.date
                    ));
                }
                s.points.extend(row.points);
            }
        }
    }
    set.ok_or_else(|| "no rows after the header".into())
}

/// `cost` at `error` on a work–precision curve, by linear interpolation of
/// `ln cost` against `ln error` between the two points that bracket it (the
/// points need not be sorted); `None` when no two points do.
pub fn cost_at_error(points: &[(f64, f64)], error: f64) -> Option<f64> {
    let mut c: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(cost, e)| *cost > 0.0 && *e > 0.0 && cost.is_finite() && e.is_finite())
        .collect();
    c.sort_by(|a, b| a.1.total_cmp(&b.1));
    c.windows(2)
        .find(|w| w[0].1 <= error && error <= w[1].1)
        .map(|w| {
            let f = if w[1].1 == w[0].1 {
                0.0
            } else {
                (math::ln(error) - math::ln(w[0].1)) / (math::ln(w[1].1) - math::ln(w[0].1))
            };
            math::exp(math::ln(w[0].0) + f * (math::ln(w[1].0) - math::ln(w[0].0)))
        })
}
