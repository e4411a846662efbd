//! A method's state size, declared on its type (`Integrator::LAYOUT`) or
//! only by its `layout`, gives the same sweep: the kernels of the declared
//! size where the two agree, the point-by-point path where they do not.

use steplab::analysis::{BuiltinSweep, Grid, Interval, sweep_counts};
use steplab::method::{Component, Integrator, Method, MethodInfo, Solve, State, XVA};
use steplab::model::{Force, StepError, Vector};

/// Symplectic Euler (kick, then drift) carrying `a_n = a(x_n, v_n)` as a
/// third component. `CONSISTENT`: the type declares `LAYOUT = XVA`;
/// otherwise it keeps the default `LAYOUT` (`(x, v)`) and only its
/// `layout` says `XVA`.
struct CarriedKick<const CONSISTENT: bool>;

impl<const CONSISTENT: bool> Integrator for CarriedKick<CONSISTENT> {
    const LAYOUT: Option<&'static [Component]> = if CONSISTENT {
        Some(XVA)
    } else {
        Some(steplab::method::XV)
    };

    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: "carried-kick".into(),
            family: "user",
            solve: Solve::Explicit,
            symplectic: true,
            order: Some(1),
            description: "symplectic Euler carrying its acceleration".into(),
        }
    }

    fn layout(&self) -> &'static [Component] {
        XVA
    }

    fn start<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        x0: V,
        v0: V,
        t0: f64,
        _dt: f64,
    ) -> State<V> {
        State::with_consistent_acceleration(force, x0, v0, t0)
    }

    fn step<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        s: &mut State<V>,
        dt: f64,
    ) -> Result<(), StepError> {
        let v = s.v.clone() + s.carried[0].clone() * dt;
        let x = s.x.clone() + v.clone() * dt;
        let a = force.accel(&x, &v, s.t + dt);
        s.carried[0] = a.clone();
        s.set(x, v, Some(a), dt);
        Ok(())
    }
}

/// Ω from 0.05 to 3.05 by 0.2, δ from 0 to 1.5 by 0.1: no point lies on
/// the boundary Ω² = 4 − 2δ (Ω² always has a part 0.0025 off the multiples
/// of 0.2 that 4 − 2δ takes).
fn grid() -> Grid {
    Grid {
        omega: Interval { lo: 0.05, hi: 3.05 },
        delta: Interval { lo: 0.0, hi: 1.5 },
        resolution: 16,
    }
}

/// Kick–drift on a = −Ω²x − δv (Δt = 1): G = [[1 − Ω², 1 − δ], [−Ω², 1 − δ]],
/// tr G = 2 − Ω² − δ, det G = 1 − δ; Jury's conditions for δ ∈ [0, 2] leave
/// unstable exactly the points with Ω² > 4 − 2δ. Carrying a(x, v) adds the
/// eigenvalue 0 (the third row of G is −Ω²·row 1 − δ·row 2), which changes
/// neither stability nor whether every eigenvalue is real and non-negative.
fn unstable_in_closed_form() -> u64 {
    let g = grid();
    let n = g.resolution;
    let mut unstable = 0;
    for i in 0..n {
        for j in 0..n {
            let (omega, delta) = (g.omega.point(i, n), g.delta.point(j, n));
            if omega * omega > 4.0 - 2.0 * delta {
                unstable += 1;
            }
        }
    }
    unstable
}

#[test]
fn a_carried_acceleration_sweeps_as_its_theory_says_whether_declared_or_not() {
    let expected = unstable_in_closed_form();
    // Premise: the count is neither empty nor the whole grid.
    assert!(expected > 20 && expected < 200, "{expected}");
    let builtin: Method = "symplectic-euler".parse().unwrap();
    let reference = BuiltinSweep {
        grid: &grid(),
        tol: 1e-9,
        row_done: &|| {},
    }
    .counts(&builtin);
    assert_eq!(reference.unstable, expected);
    let declared = sweep_counts(&CarriedKick::<true>, &grid(), 1e-9);
    let undeclared = sweep_counts(&CarriedKick::<false>, &grid(), 1e-9);
    // The third eigenvalue, 0, leaves every class as it is.
    assert_eq!(declared, reference);
    assert_eq!(undeclared, reference);
    assert_eq!(declared.failed, 0);
}
