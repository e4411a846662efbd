//! What methods declare of themselves holds on nonlinear problems, and a
//! user's own integrator is checked like a built-in one.

use steplab::Limit;
use steplab::check::{CheckOptions, Expect, check, nonlinear_order, symplectic_defect};
use steplab::method::{Integrator, Method, MethodInfo, Solve, State};
use steplab::model::{Force, StepError, Vector};

#[test]
fn every_builtin_methods_declared_order_and_symplecticity_hold() {
    let mut failures = Vec::new();
    for m in Method::builtin() {
        for o in check(&m, &Expect::declared(&m), &CheckOptions::default()) {
            if !o.pass {
                failures.push(format!(
                    "{}: {:?} measured {:?}",
                    o.method, o.expect, o.measured
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Symplectic Euler, written as a user would, with what it claims to be as parameters.
struct Mine {
    order: u32,
    symplectic: bool,
    /// Scales the kick: 1 is symplectic Euler, anything else is not consistent.
    kick: f64,
}

impl Integrator for Mine {
    fn info(&self) -> MethodInfo {
        MethodInfo {
            name: "mine".into(),
            family: "user",
            solve: Solve::Explicit,
            symplectic: self.symplectic,
            order: Some(self.order),
            description: "a user's symplectic Euler".into(),
        }
    }
    fn step<V: Vector, F: Force<V>>(
        &self,
        force: &F,
        s: &mut State<V>,
        dt: f64,
    ) -> Result<(), StepError> {
        let a = force.accel(&s.x, &s.v, s.t);
        let v = s.v.plus(&[(self.kick * dt, &a)]);
        let x = s.x.plus(&[(dt, &v)]);
        s.set(x, v, None, dt);
        Ok(())
    }
}

#[test]
fn a_users_integrator_is_checked_like_a_builtin() {
    let honest = Mine {
        order: 1,
        symplectic: true,
        kick: 1.0,
    };
    let mut expects = vec![
        Expect::OmegaStable(Limit::Finite(2.0)),
        Expect::DeltaMonotone(Limit::Finite(1.0)),
    ];
    expects.extend(Expect::declared(&honest));
    let outcomes = check(&honest, &expects, &CheckOptions::default());
    assert!(outcomes.iter().all(|o| o.pass), "{outcomes:?}");
    assert_eq!(outcomes.len(), 4);
}

#[test]
fn a_declared_order_or_symplecticity_it_does_not_have_is_refused() {
    let options = CheckOptions::default();
    // Claims second order: it is first.
    let boastful = Mine {
        order: 2,
        symplectic: true,
        kick: 1.0,
    };
    let o = check(&boastful, &Expect::declared(&boastful), &options);
    assert!(!o[0].pass && o[1].pass, "{o:?}");
    // Claims not to be symplectic: it is.
    let modest = Mine {
        order: 1,
        symplectic: false,
        kick: 1.0,
    };
    let o = check(&modest, &Expect::declared(&modest), &options);
    assert!(o[0].pass && !o[1].pass, "{o:?}");
    // Inconsistent (kick scaled by 1/2): no order at all, whatever it claims.
    let broken = Mine {
        order: 1,
        symplectic: true,
        kick: 0.5,
    };
    assert!(nonlinear_order(&broken).is_none_or(|p| p < 0.5));
    let o = check(&broken, &Expect::declared(&broken), &options);
    assert!(!o[0].pass, "{o:?}");
}

#[test]
fn the_area_test_separates_the_symplectic_from_the_merely_accurate() {
    // The symplectic methods to round-off; the others by orders of magnitude.
    for (spec, symplectic) in [
        ("symplectic-euler", true),
        ("leapfrog", true),
        ("implicit-midpoint", true),
        ("gauss-legendre-2", true),
        ("stormer-verlet", true),
        ("trapezoidal", false),
        ("rk4", false),
        ("dopri5", false),
        ("backward-euler", false),
    ] {
        let m: Method = spec.parse().unwrap();
        let d = symplectic_defect(&m);
        if symplectic {
            assert!(d < 1e-9, "{spec}: {d}");
        } else {
            assert!(d > 1e-5, "{spec}: {d}");
            assert!(d > 100.0 * steplab::check::SYMPLECTIC_DEFECT, "{spec}: {d}");
        }
    }
}

#[test]
fn nonlinear_orders_are_the_textbooks() {
    for (spec, p) in [
        ("forward-euler", 1.0),
        ("symplectic-euler", 1.0),
        ("leapfrog", 2.0),
        ("rk3", 3.0),
        ("rk4", 4.0),
        ("dopri5", 5.0),
        ("gauss-legendre-2", 4.0),
        ("forest-ruth", 4.0),
        ("pefrl", 4.0),
        ("yoshida6", 6.0),
        ("bdf2", 2.0),
    ] {
        let m: Method = spec.parse().unwrap();
        let observed = nonlinear_order(&m).unwrap_or(f64::NAN);
        assert!((observed - p).abs() < 0.2, "{spec}: {observed}");
    }
}

/// Blanes–Moan SRKN6b is fourth order (its Nyström trees), with a leading
/// error constant so small that down to round-off the orbit shows the sixth
/// order behind it: the declared 4 holds (a method of order p errs by
/// O(Δtᵖ), and so by less), a declared 6 on RK4 does not.
#[test]
fn a_higher_observed_order_does_not_refute_a_lower_claim() {
    let bm: Method = "blanes-moan-srkn6b".parse().unwrap();
    let observed = nonlinear_order(&bm).unwrap();
    assert!(observed > 4.5, "{observed}");
    assert!(
        check(
            &bm,
            &[Expect::NonlinearOrder(4.0)],
            &CheckOptions::default()
        )[0]
        .pass
    );
    let rk4: Method = "rk4".parse().unwrap();
    assert!(
        !check(
            &rk4,
            &[Expect::NonlinearOrder(6.0)],
            &CheckOptions::default()
        )[0]
        .pass
    );
}
