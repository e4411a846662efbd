//! Wall time of the whole default report (every figure and the index, in
//! memory, not written): `cargo bench --bench report`.

use std::time::Instant;

use steplab::report::{ReportOptions, render};

const RUNS: usize = 5;

fn main() {
    let mut secs: Vec<f64> = (0..RUNS)
        .map(|_| {
            let start = Instant::now();
            let files = render(ReportOptions::default(), &|| {}).expect("report renders");
            std::hint::black_box(files);
            start.elapsed().as_secs_f64()
        })
        .collect();
    secs.sort_by(f64::total_cmp);
    println!(
        "default report on {} threads: median {:.3} s, fastest {:.3} s, slowest {:.3} s ({RUNS} runs)",
        rayon::current_num_threads(),
        secs[RUNS / 2],
        secs[0],
        secs[RUNS - 1]
    );
}
