//! The notes' closing exercise: a particle manager for fireworks.
//!
//! Rockets are launched at random times and angles, burst into sparks at
//! their apex, feel gravity and linear air drag, age and die; everything from
//! a fixed seed. Particles live in a structure of arrays and dead ones are
//! compacted away (order kept, so runs are reproducible). Each particle is
//! stepped by the method's own step on a [`Vec2`] state. Only `(x, v)` is
//! stored per particle, so methods that carry more (the α family, BDF2,
//! Störmer's `x_{n−1}`) are for the other scenes; the command line refuses them here.

use crate::math;
use rayon::prelude::*;
use serde::Serialize;

mod lanes;

use super::{GravityDrag, Vec2};
use crate::method::{Integrator, Method, MethodVisitor, State};
use crate::model::{StepError, shared_force};

/// SplitMix64: a tiny, well-mixed generator; the same seed gives the same show.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// The show's parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FireworksOptions {
    /// Random seed.
    pub seed: u64,
    /// Rockets launched.
    pub rockets: usize,
    /// Sparks per burst.
    pub sparks: usize,
    /// Rockets are launched during the first 60 % of this time.
    pub duration: f64,
    /// Drag coefficient of sparks (rockets have a tenth of it).
    pub drag: f64,
}

impl Default for FireworksOptions {
    fn default() -> Self {
        FireworksOptions {
            seed: 7,
            rockets: 12,
            sparks: 60,
            duration: 8.0,
            drag: 0.8,
        }
    }
}

/// Particles as a structure of arrays: index `i` of every array is one particle.
/// Positions and velocities are the method's own variables (staggered for leapfrog).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Particles {
    /// Positions.
    pub x: Vec<[f64; 2]>,
    /// Velocities (the method's variable).
    pub v: Vec<[f64; 2]>,
    /// Time since launch or burst.
    pub age: Vec<f64>,
    /// Age at which the particle dies (rockets: never; they burst at their apex).
    pub life: Vec<f64>,
    /// Hue in turns, `[0, 1)`.
    pub hue: Vec<f64>,
    /// Rockets (burst at the apex) or sparks (die of age).
    pub rocket: Vec<bool>,
    /// Stable identity, for trails.
    pub id: Vec<u32>,
}

impl Particles {
    /// Live particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// True when none are alive.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    fn push(&mut self, x: [f64; 2], v: [f64; 2], life: f64, hue: f64, rocket: bool, id: u32) {
        self.x.push(x);
        self.v.push(v);
        self.age.push(0.0);
        self.life.push(life);
        self.hue.push(hue);
        self.rocket.push(rocket);
        self.id.push(id);
    }
    /// Keeps the particles for which `keep[i]`, in order.
    fn compact(&mut self, keep: &[bool]) {
        fn retain<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
            let mut w = 0;
            for r in 0..v.len() {
                if keep[r] {
                    v[w] = v[r];
                    w += 1;
                }
            }
            v.truncate(w);
        }
        retain(&mut self.x, keep);
        retain(&mut self.v, keep);
        retain(&mut self.age, keep);
        retain(&mut self.life, keep);
        retain(&mut self.hue, keep);
        retain(&mut self.rocket, keep);
        retain(&mut self.id, keep);
    }
}

/// Gravity of the show.
pub const GRAVITY: [f64; 2] = [0.0, -9.81];

/// Particles per parallel task: large enough to amortise the task, small
/// enough to balance two cores.
const CHUNK: usize = 4096;

/// Steps every particle once: the method's step on each particle's (x, v).
/// The family is dispatched once ([`Method::visit`]); then, in parallel over
/// chunks of particles, the step runs on several particles at once (side by
/// side over the structure of arrays, with the widest instruction set the
/// CPU has) and on the last few one at a time. Every particle's result is
/// bit for bit its own step on a [`Vec2`]. Nothing is allocated. Each
/// particle's age grows by `dt` with its step; on `Err` (a singular implicit
/// step) the particles are left partly stepped, and the show stops there.
pub fn step_particles(
    method: &Method,
    p: &mut Particles,
    drag: f64,
    t: f64,
    dt: f64,
) -> Result<(), StepError> {
    struct Step<'a> {
        particles: &'a mut Particles,
        drag: f64,
        t: f64,
        dt: f64,
    }
    impl MethodVisitor for Step<'_> {
        type Output = Result<(), StepError>;
        fn visit<M: Integrator>(self, method: &M) -> Result<(), StepError> {
            let (drag, t, dt) = (self.drag, self.t, self.dt);
            for_each_chunk(self.particles, &|x, v, age, rocket| {
                lanes::ParticleChunk {
                    method,
                    x,
                    v,
                    age,
                    rocket,
                    drag,
                    t,
                    dt,
                }
                .step()
            })
        }
    }
    method.visit(Step {
        particles: p,
        drag,
        t,
        dt,
    })
}

/// A chunk of [`CHUNK`] particles' positions, velocities, ages and rocket flags.
type ChunkStep<'a> = dyn Fn(&mut [[f64; 2]], &mut [[f64; 2]], &mut [f64], &[bool]) -> Result<(), StepError>
    + Sync
    + 'a;

/// Runs `step` on the particles chunk by chunk, in parallel, until one fails.
/// Not generic: rayon's machinery is compiled once here, not once per method
/// family (the chunk's kernel inside `step` is what each family needs).
fn for_each_chunk(p: &mut Particles, step: &ChunkStep<'_>) -> Result<(), StepError> {
    p.x.par_chunks_mut(CHUNK)
        .zip(p.v.par_chunks_mut(CHUNK))
        .zip(p.age.par_chunks_mut(CHUNK))
        .zip(p.rocket.par_chunks(CHUNK))
        .try_for_each(|(((x, v), age), rocket)| step(x, v, age, rocket))
}

/// A fireworks show in progress.
pub struct Fireworks {
    /// The show's parameters.
    pub options: FireworksOptions,
    /// Everything alive.
    pub particles: Particles,
    /// Time of the show.
    pub t: f64,
    rng: SplitMix64,
    /// Launch times still to come, latest first.
    launches: Vec<f64>,
    next_id: u32,
    /// The step of the current advance (needed to start new particles).
    dt: f64,
    /// Particle steps taken so far.
    pub particle_steps: u64,
}

impl Fireworks {
    /// A show that has not started.
    pub fn new(options: FireworksOptions) -> Self {
        let mut rng = SplitMix64::new(options.seed);
        let mut launches: Vec<f64> = (0..options.rockets)
            .map(|_| rng.uniform(0.0, 0.6 * options.duration))
            .collect();
        launches.sort_by(|a, b| b.total_cmp(a));
        Fireworks {
            options,
            particles: Particles::default(),
            t: 0.0,
            rng,
            launches,
            next_id: 0,
            dt: 0.0,
            particle_steps: 0,
        }
    }

    fn spawn<M: Integrator>(
        &mut self,
        method: &M,
        x: [f64; 2],
        v: [f64; 2],
        life: f64,
        hue: f64,
        rocket: bool,
    ) {
        let c = if rocket { 0.1 } else { 1.0 } * self.options.drag;
        let dt = self.dt;
        let force = GravityDrag { g: GRAVITY, c };
        let s = method.start(&shared_force(&force), Vec2(x), Vec2(v), self.t, dt);
        self.particles
            .push(s.x.0, s.v.0, life, hue, rocket, self.next_id);
        self.next_id += 1;
    }

    /// Advances the show by `dt`: launches, steps, bursts at apex, deaths.
    pub fn step(&mut self, method: &Method, dt: f64) -> Result<(), StepError> {
        self.dt = dt;
        while self.launches.last().is_some_and(|l| *l <= self.t) {
            self.launches.pop();
            let angle = self.rng.uniform(-0.26, 0.26);
            let speed = self.rng.uniform(28.0, 38.0);
            let x0 = self.rng.uniform(-25.0, 25.0);
            let hue = self.rng.uniform(0.0, 1.0);
            self.spawn(
                method,
                [x0, 0.0],
                [speed * math::sin(angle), speed * math::cos(angle)],
                f64::INFINITY,
                hue,
                true,
            );
        }
        step_particles(method, &mut self.particles, self.options.drag, self.t, dt)?;
        self.particle_steps += self.particles.len() as u64;
        self.t += dt;
        // Bursts (rockets past their apex) and deaths, in particle order.
        let n = self.particles.len();
        let mut keep = vec![true; n];
        let mut bursts = Vec::new();
        for (i, kept) in keep.iter_mut().enumerate() {
            let p = &self.particles;
            if p.rocket[i] {
                let c = 0.1 * self.options.drag;
                let (_, v) = method.observe(
                    &shared_force(&GravityDrag { g: GRAVITY, c }),
                    &State::new(Vec2(p.x[i]), Vec2(p.v[i]), self.t),
                    dt,
                );
                if v.0[1] <= 0.0 {
                    *kept = false;
                    bursts.push((p.x[i], v.0, p.hue[i]));
                }
            } else if p.age[i] >= p.life[i] {
                *kept = false;
            }
        }
        if keep.iter().any(|k| !k) {
            self.particles.compact(&keep);
        }
        for (x, v, hue) in bursts {
            for _ in 0..self.options.sparks {
                let a = self.rng.uniform(0.0, std::f64::consts::TAU);
                let s = self.rng.uniform(4.0, 14.0);
                let life = self.rng.uniform(1.2, 2.6);
                let h = (hue + self.rng.uniform(-0.05, 0.05)).rem_euclid(1.0);
                self.spawn(
                    method,
                    x,
                    [v[0] + s * math::cos(a), v[1] + s * math::sin(a)],
                    life,
                    h,
                    false,
                );
            }
        }
        Ok(())
    }

    /// True when every rocket has been launched and every particle has died.
    pub fn finished(&self) -> bool {
        self.launches.is_empty() && self.particles.is_empty()
    }
}
