//! The fireworks' lane kernel: a chunk of particles stepped `L/2` at a time,
//! side by side in the lanes of [`Lanes`], by the method's own step on the
//! lane force [`LaneGravityDrag`]; the last few one at a time on [`Vec2`].

use crate::linalg::Matrix;

use super::GRAVITY;
use crate::method::{Integrator, State};
use crate::model::{Force, StepError, shared_force};
use crate::scene::{GravityDrag, Vec2};
use crate::simd::{self, LaneKernel, Lanes};

/// One parallel task of [`step_particles`](super::step_particles): its
/// particles' `(x, v)`, ages and kinds, stepped once by [`ParticleChunk::step`].
pub(super) struct ParticleChunk<'a, M> {
    pub method: &'a M,
    pub x: &'a mut [[f64; 2]],
    pub v: &'a mut [[f64; 2]],
    pub age: &'a mut [f64],
    pub rocket: &'a [bool],
    pub drag: f64,
    pub t: f64,
    pub dt: f64,
}

impl<M: Integrator> ParticleChunk<'_, M> {
    /// Steps every particle of the chunk once, with the instruction set of
    /// [`simd::isa`]; the age of each grows by `dt` with its step.
    #[inline]
    pub(super) fn step(self) -> Result<(), StepError> {
        simd::dispatch(self)
    }
}

impl<M: Integrator> LaneKernel for ParticleChunk<'_, M> {
    type Output = Result<(), StepError>;

    /// `L` lanes hold `L/2` particles, `(x₀, y₀, x₁, y₁, …)`: exactly the
    /// memory of `L/2` consecutive `[f64; 2]`, so loads and stores are whole vectors.
    #[inline(always)]
    fn run<const L: usize>(self) -> Result<(), StepError> {
        let ParticleChunk {
            method,
            x,
            v,
            age,
            rocket,
            drag,
            t,
            dt,
        } = self;
        let per = L / 2;
        // Rockets have a tenth of the sparks' drag (as `GravityDrag` below).
        let (rocket_c, spark_c) = (0.1 * drag, drag);
        let g: [f64; L] = std::array::from_fn(|l| GRAVITY[l % 2]);
        let lane_drag = |rockets: &[bool]| -> [f64; L] {
            std::array::from_fn(|l| if rockets[l / 2] { rocket_c } else { spark_c })
        };
        // Each group's drag is chosen one group ahead: chosen in its own
        // group, the choice (byte loads, a blend, a permute) would head every
        // stage's dependency chain.
        let mut rocket_groups = rocket.chunks_exact(per);
        let mut c_next = rocket_groups.next().map_or([0.0; L], lane_drag);
        let lanes = x.as_flattened_mut().chunks_exact_mut(L);
        let groups = lanes
            .zip(v.as_flattened_mut().chunks_exact_mut(L))
            .zip(age.chunks_exact_mut(per));
        for ((xs, vs), ages) in groups {
            simd::keep_lanes_in_registers();
            let c = c_next;
            if let Some(rockets) = rocket_groups.next() {
                c_next = lane_drag(rockets);
            }
            let force = LaneGravityDrag::<L> { g, c };
            let xs: &mut [f64; L] = xs.try_into().expect("chunks of L");
            let vs: &mut [f64; L] = vs.try_into().expect("chunks of L");
            let mut s = State::new(Lanes(*xs), Lanes(*vs), t);
            method.step(&force, &mut s, dt)?;
            *xs = s.x.0;
            *vs = s.v.0;
            // Aged here, not in a pass of its own, so that the age array's
            // traffic overlaps the step's arithmetic.
            for a in ages {
                *a += dt;
            }
        }
        let whole = x.len() / per * per;
        for i in whole..x.len() {
            let c = if rocket[i] { rocket_c } else { spark_c };
            let mut s = State::new(Vec2(x[i]), Vec2(v[i]), t);
            method.step(&shared_force(&GravityDrag { g: GRAVITY, c }), &mut s, dt)?;
            x[i] = s.x.0;
            v[i] = s.v.0;
            age[i] += dt;
        }
        Ok(())
    }
}

/// [`GravityDrag`] on `L/2` particles side by side: `a_l = g_l − c_l·v_l`,
/// the same expressions lane by lane, so each particle's step is bit for bit
/// its own.
#[derive(Clone, Copy, Debug)]
struct LaneGravityDrag<const L: usize> {
    g: [f64; L],
    c: [f64; L],
}

impl<const L: usize> Force<Lanes<L>> for LaneGravityDrag<L> {
    #[inline(always)]
    fn accel(&self, _x: &Lanes<L>, v: &Lanes<L>, _t: f64) -> Lanes<L> {
        Lanes(std::array::from_fn(|l| self.g[l] - self.c[l] * v.0[l]))
    }
    #[inline(always)]
    fn solve_linearised(
        &self,
        _x: &Lanes<L>,
        _v: &Lanes<L>,
        _t: f64,
        _cx: f64,
        cv: f64,
        r: &Lanes<L>,
    ) -> Result<Lanes<L>, StepError> {
        Ok(Lanes(std::array::from_fn(|l| {
            r.0[l] / (1.0 + cv * self.c[l])
        })))
    }
    fn jacobians(&self, _x: &Lanes<L>, _v: &Lanes<L>, _t: f64) -> Option<(Matrix, Matrix)> {
        Some((
            Matrix::zeros(L, L),
            Matrix::from_fn(L, L, |i, j| if i == j { -self.c[i] } else { 0.0 }),
        ))
    }
    fn is_linear(&self) -> bool {
        true
    }
    fn is_velocity_free(&self) -> bool {
        self.c.iter().all(|c| *c == 0.0)
    }
}
