//! Particle steps per second of the fireworks particle manager's stepping
//! (`step_particles`: the method's own step on every particle, in parallel),
//! at 10⁵ and 10⁶ live particles, against the memory-bound floor: a pass that
//! reads and writes the same arrays with the cheapest possible update.
//! `cargo bench --bench fireworks`.

use std::hint::black_box;
use std::time::Instant;

use rayon::prelude::*;
use steplab::method::Method;
use steplab::scene::{Particles, SplitMix64, step_particles};

const RUNS: usize = 7;

fn particles(n: usize) -> Particles {
    let mut rng = SplitMix64::new(1);
    let mut p = Particles::default();
    for i in 0..n {
        p.x.push([rng.uniform(-50.0, 50.0), rng.uniform(0.0, 80.0)]);
        p.v.push([rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0)]);
        p.age.push(0.0);
        p.life.push(f64::INFINITY);
        p.hue.push(0.5);
        p.rocket.push(false);
        p.id.push(i as u32);
    }
    p
}

fn median_rate(n: usize, mut pass: impl FnMut()) -> f64 {
    pass(); // warm the caches and the thread pool
    let mut secs: Vec<f64> = (0..RUNS)
        .map(|_| {
            let start = Instant::now();
            pass();
            start.elapsed().as_secs_f64()
        })
        .collect();
    secs.sort_by(f64::total_cmp);
    n as f64 / secs[RUNS / 2]
}

fn main() {
    let dt = 0.01;
    println!(
        "{} threads, median of {RUNS} passes, million particle-steps per second",
        rayon::current_num_threads()
    );
    for n in [100_000, 1_000_000] {
        let mut p = particles(n);
        // The floor: read and write x, v and age once, as every step must.
        let floor = median_rate(n, || {
            (p.x.par_iter_mut(), p.v.par_iter_mut(), p.age.par_iter_mut())
                .into_par_iter()
                .for_each(|(x, v, age)| {
                    x[0] += dt * v[0];
                    x[1] += dt * v[1];
                    v[1] -= dt * 9.81;
                    *age += dt;
                });
            black_box(&p.x);
        });
        println!("{n:>9} particles: memory-bound floor {:8.1}", floor / 1e6);
        for spec in [
            "forward-euler",
            "symplectic-euler",
            "leapfrog",
            "central-difference",
            "rk4",
            "trapezoidal",
        ] {
            let method: Method = spec.parse().unwrap();
            let rate = median_rate(n, || {
                step_particles(&method, &mut p, 0.8, 0.0, dt).unwrap();
                black_box(&p.x);
            });
            println!(
                "{n:>9} particles: {spec:<20} {:8.1}  ({:.2} of the floor)",
                rate / 1e6,
                rate / floor
            );
        }
    }
}
