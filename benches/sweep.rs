//! Points of the (Ω, δ) plane classified per second, per method, on one thread
//! and on all cores: `cargo bench --bench sweep`.
//!
//! Each point is the real analysis path: two steps of the method's own code on
//! a scalar spring, closed-form 2×2 eigenvalues, classification.

use std::hint::black_box;
use std::time::Instant;

use steplab::analysis::{BuiltinSweep, DEFAULT_TOLERANCE, Grid, Interval};
use steplab::method::Method;

const RESOLUTION: usize = 2000;
const RUNS: usize = 5;

/// Median points per second of `RUNS` sweeps of the grid.
fn rate(method: &Method, grid: &Grid) -> f64 {
    let mut secs: Vec<f64> = (0..RUNS)
        .map(|_| {
            let start = Instant::now();
            black_box(
                BuiltinSweep {
                    grid,
                    tol: DEFAULT_TOLERANCE,
                    row_done: &|| {},
                }
                .counts(black_box(method)),
            );
            start.elapsed().as_secs_f64()
        })
        .collect();
    secs.sort_by(f64::total_cmp);
    (grid.resolution * grid.resolution) as f64 / secs[RUNS / 2]
}

fn main() {
    let grid = Grid {
        omega: Interval { lo: 0.0, hi: 4.0 },
        delta: Interval { lo: 0.0, hi: 4.0 },
        resolution: RESOLUTION,
    };
    let single = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let threads = rayon::current_num_threads();
    println!("grid {RESOLUTION}×{RESOLUTION}, median of {RUNS} runs, million points per second");
    println!(
        "{:<30} {:>12} {:>12}",
        "method",
        "1 thread",
        format!("{threads} threads")
    );
    for method in Method::builtin() {
        let one = single.install(|| rate(&method, &grid));
        let all = rate(&method, &grid);
        println!(
            "{:<30} {:>12.1} {:>12.1}",
            method.name(),
            one / 1e6,
            all / 1e6
        );
    }
}
