//! Scenes against exact solutions and invariants, and methods run where they fail.

use steplab::analysis::{Limit, LimitOptions, limits};

fn omega_stable(method: &Method, options: &LimitOptions) -> Limit {
    limits(method, options).omega_stable
}
use steplab::method::Method;
use steplab::scene::{BuiltinScene, Chain, Orbit, Oscillator, Projectile, chain_step_limit, run};

fn m(spec: &str) -> Method {
    spec.parse().unwrap()
}

#[test]
fn observed_orders_on_the_oscillator() {
    // The oscillator starts at (x₀, v₀) = (1, 1), which excites every error term.
    let scene = BuiltinScene::Oscillator(Oscillator::new(1.0, 0.0));
    for (spec, order) in [
        ("forward-euler", 1.0),
        ("backward-euler", 1.0),
        ("symplectic-euler", 1.0),
        ("trapezoidal", 2.0),
        ("leapfrog", 2.0),
        ("newmark-average-acceleration", 2.0),
        ("central-difference", 2.0),
        ("rk3", 3.0),
        ("rk4", 4.0),
        // Second order globally: only its period error is fourth order (from (1, 0) the
        // second-order error term happens to vanish, which once showed 4).
        ("fox-goodwin", 2.0),
        ("linear-acceleration", 2.0),
    ] {
        let c = scene.convergence(&m(spec));
        let observed = c.order.expect("not exact on the oscillator");
        assert!(
            (observed - order).abs() <= 0.2,
            "{spec}: observed order {observed}, theory {order}"
        );
    }
}

#[test]
fn projectile_positions_are_exact_or_off_by_a_dt_t_over_2() {
    let scene = Projectile::default();
    let (dt, steps) = (0.01, 200);
    let t = dt * steps as f64;
    for spec in ["leapfrog", "trapezoidal", "rk3", "rk4"] {
        let r = run(&scene, &m(spec), dt, steps);
        assert!(
            r.max_position_error.unwrap() < 1e-12,
            "{spec}: {:?}",
            r.max_position_error
        );
    }
    // Symplectic Euler: x_n = exact + g·Δt·t/2 (first order), the velocity exact.
    let r = run(&scene, &m("symplectic-euler"), dt, steps);
    let offset = 9.81 * dt * t / 2.0;
    assert!(
        (r.final_position_error.unwrap() - offset).abs() < 1e-12,
        "{:?} vs {offset}",
        r.final_position_error
    );
    let exact_vy = scene.v0[1] - 9.81 * t;
    assert!((r.final_state.v[1] - exact_vy).abs() < 1e-12);
    // Exactness does not depend on the step: a coarse step is just as exact.
    assert!(
        run(&scene, &m("leapfrog"), 0.5, 4)
            .final_position_error
            .unwrap()
            < 1e-13
    );
}

#[test]
fn orbit_energy_bounded_for_symplectic_euler_growing_for_forward_euler() {
    let orbit = Orbit::default();
    let dt = 0.05;
    let steps = (1000.0 * std::f64::consts::TAU / dt) as usize; // 1000 orbits
    let se = run(&orbit, &m("symplectic-euler"), dt, steps);
    assert!(!se.diverged && se.steps_taken == steps);
    // Bounded: the largest error over 1000 orbits is no larger than over the first ten.
    let first = run(&orbit, &m("symplectic-euler"), dt, steps / 100);
    assert!(
        se.max_energy_error.unwrap() <= 1.05 * first.max_energy_error.unwrap(),
        "{:?} vs {:?}",
        se.max_energy_error,
        first.max_energy_error
    );
    // Forward Euler gains energy orbit after orbit (secular drift, about linear
    // while small): ten orbits cost it well over five times the first one's error.
    let one = (std::f64::consts::TAU / 0.001) as usize;
    let fe_one = run(&orbit, &m("forward-euler"), 0.001, one);
    let fe_ten = run(&orbit, &m("forward-euler"), 0.001, 10 * one);
    assert!(fe_ten.max_energy_error.unwrap() > 5.0 * fe_one.max_energy_error.unwrap());
    let fe = run(&orbit, &m("forward-euler"), dt, steps / 10);
    // Angular momentum: conserved to round-off by the symplectic methods (a central force
    // kicks v parallel to x), not by forward Euler.
    for spec in ["symplectic-euler", "leapfrog", "central-difference"] {
        let r = run(&orbit, &m(spec), dt, steps / 10);
        assert!(
            r.max_angular_momentum_error.unwrap() < 1e-11,
            "{spec}: {:?}",
            r.max_angular_momentum_error
        );
    }
    assert!(fe.max_angular_momentum_error.unwrap() > 1e-3);
}

#[test]
fn orbit_implicit_methods_solve_the_nonlinear_step() {
    let orbit = Orbit::default();
    for spec in ["backward-euler", "trapezoidal", "fox-goodwin"] {
        let r = run(&orbit, &m(spec), 0.01, 628);
        assert!(
            r.step_error.is_none() && !r.diverged,
            "{spec}: {:?}",
            r.step_error
        );
        assert!(
            r.linear_solves > 628,
            "{spec}: Newton iterates on the nonlinear force"
        );
    }
    // The trapezoidal rule is second order on the orbit too.
    let e1 = run(&orbit, &m("trapezoidal"), 0.01, 628)
        .max_position_error
        .unwrap();
    let e2 = run(&orbit, &m("trapezoidal"), 0.005, 1256)
        .max_position_error
        .unwrap();
    assert!(((e1 / e2).log2() - 2.0).abs() < 0.2);
    // Gauss–Legendre 2 couples its stages through simplified Newton on the
    // nonlinear force: iterated to convergence it keeps its order 4.
    let gl2 = m("gauss-legendre-2");
    // Iterated, not stopped after one pass: more than 2 stages × 1 evaluation a step.
    let r = run(&orbit, &gl2, 0.01, 628);
    assert!(
        r.force_evaluations > 3 * 628,
        "GL2: {} evaluations",
        r.force_evaluations
    );
    let e1 = run(&orbit, &gl2, 0.02, 314).max_position_error.unwrap();
    let e2 = run(&orbit, &gl2, 0.01, 628).max_position_error.unwrap();
    let observed = (e1 / e2).log2();
    assert!(
        (observed - 4.0).abs() < 0.3,
        "GL2 on the orbit: order {observed}"
    );
}

#[test]
fn oscillator_just_inside_bounded_just_outside_diverges() {
    let scene = Oscillator::new(1.0, 0.0);
    let mut tested = 0;
    for method in Method::builtin() {
        let Limit::Finite(w) = omega_stable(&method, &LimitOptions::default()) else {
            continue;
        };
        if w == 0.0 {
            continue;
        }
        let inside = run(&scene, &method, 0.995 * w, 200_000);
        assert!(
            !inside.diverged && inside.steps_taken == 200_000,
            "{method}: diverged inside"
        );
        assert!(
            inside.max_energy_error.unwrap() < 1e3,
            "{method}: {:?}",
            inside.max_energy_error
        );
        // The energy grows as ρ^{2n}: enough steps for it to pass 10⁶ × its start
        // (Dormand–Prince's |R(iy)| leaves 1 tangentially: ρ − 1 = 2.5e-6 here).
        let rho = steplab::spectrum(&method, 1.005 * w, 0.0)
            .unwrap()
            .spectral_radius;
        let steps = ((7.0 * 10f64.ln() / (2.0 * rho.ln())).ceil() as usize).max(200_000);
        let outside = run(&scene, &method, 1.005 * w, steps);
        assert!(outside.diverged, "{method}: did not diverge at 1.005·limit");
        tested += 1;
    }
    // The notes' seven, the nine explicit splittings and compositions, the
    // three embedded pairs, Numerov and Störmer–Cowell.
    assert_eq!(tested, 22);
}

#[test]
fn chain_limit_is_the_single_oscillator_limit_at_the_highest_mode() {
    let options = LimitOptions {
        max: 10.0,
        ladder_start: 1e-3,
        ladder_ratio: 1.05,
        ..LimitOptions::default()
    };
    for n in [1, 3, 8] {
        let chain = Chain::new(n, 2.0, 0.0);
        let omega_max =
            2.0 * 2f64.sqrt() * (n as f64 * std::f64::consts::PI / (2.0 * (n as f64 + 1.0))).sin();
        for spec in ["symplectic-euler", "rk4", "fox-goodwin"] {
            let single = omega_stable(&m(spec), &LimitOptions::default())
                .value()
                .unwrap();
            let limit = chain_step_limit(&m(spec), &chain, &options)
                .value()
                .unwrap();
            assert!(
                (limit - single / omega_max).abs() < 1e-9 * limit,
                "{spec}, N = {n}: {limit} vs {}",
                single / omega_max
            );
            // The real step, just inside and just outside.
            let inside = run(&chain, &m(spec), 0.995 * single / omega_max, 20_000);
            assert!(!inside.diverged, "{spec}, N = {n}: diverged inside");
            let outside = run(&chain, &m(spec), 1.005 * single / omega_max, 20_000);
            assert!(outside.diverged, "{spec}, N = {n}: bounded outside");
        }
        // Implicit methods stay stable at any step: the coupled solve is exact.
        let be = chain_step_limit(&m("backward-euler"), &chain, &options);
        assert_eq!(be, Limit::Unbounded);
        let r = run(&chain, &m("trapezoidal"), 50.0, 100);
        assert!(
            !r.diverged && r.max_energy_error.unwrap() < 1e-10,
            "trapezoidal conserves the chain's energy at Δt = 50"
        );
    }
}

#[test]
fn damped_oscillator_exact_in_all_three_regimes() {
    // RK4 at a small step tracks e^{At} for under-, critically and over-damped motion.
    for d in [0.5, 2.0, 5.0] {
        let r = run(&Oscillator::new(1.0, d), &m("rk4"), 0.001, 5000);
        assert!(
            r.max_position_error.unwrap() < 1e-12,
            "D = {d}: {:?}",
            r.max_position_error
        );
    }
}

#[test]
fn chain_implicit_step_solves_its_equations_in_both_solver_branches() {
    use steplab::method::Integrator;
    use steplab::model::{DVector, Force};
    use steplab::scene::ChainForce;
    let n = 300;
    let force = ChainForce { k: 400.0, d: 0.3 };
    let x = DVector(
        (0..n)
            .map(|i| ((i * 7919) % 13) as f64 / 13.0 - 0.5)
            .collect(),
    );
    let v = DVector(
        (0..n)
            .map(|i| ((i * 104_729) % 11) as f64 / 11.0 - 0.5)
            .collect(),
    );
    // The tridiagonal system itself, by its definition y − cx·a_x(y) − cv·a_v(y) = r
    // (a linear force, so ∂a/∂x·y = a(y, 0) and ∂a/∂v·y = a(0, y)), for a
    // diagonally dominant (cx > 0: Thomas) and a non-dominant (cx < 0: dense LU) case.
    let zero = DVector(vec![0.0; n]);
    for (cx, cv) in [(0.01, 0.1), (-0.01, 0.0)] {
        let y = force.solve_linearised(&x, &v, 0.0, cx, cv, &v).unwrap();
        let (ax, av) = (force.accel(&y, &zero, 0.0), force.accel(&zero, &y, 0.0));
        let residual = (0..n)
            .map(|i| (y.0[i] - cx * ax.0[i] - cv * av.0[i] - v.0[i]).abs())
            .fold(0.0, f64::max);
        assert!(residual < 1e-12, "cx = {cx}: residual {residual}");
    }
    // One backward-Euler step satisfies x₊ = x + Δt·v₊, v₊ = v + Δt·a(x₊, v₊).
    let dt = 0.05;
    let be = m("backward-euler");
    let mut s = be.start(&force, x.clone(), v.clone(), 0.0, dt);
    be.step(&force, &mut s, dt).unwrap();
    let a = force.accel(&s.x, &s.v, dt);
    for i in 0..n {
        assert!((s.x.0[i] - x.0[i] - dt * s.v.0[i]).abs() < 1e-13);
        assert!((s.v.0[i] - v.0[i] - dt * a.0[i]).abs() < 1e-12);
    }
}

/// `a = cos t`: a force that depends on time only (exact x = 1 − cos t,
/// v = sin t from rest at 0), so that a stage or step evaluated at the wrong
/// time shows.
struct Forcing;

impl steplab::model::Force<f64> for Forcing {
    fn accel(&self, _x: &f64, _v: &f64, t: f64) -> f64 {
        t.cos()
    }
    fn solve_linearised(
        &self,
        _x: &f64,
        _v: &f64,
        _t: f64,
        _cx: f64,
        _cv: f64,
        r: &f64,
    ) -> Result<f64, steplab::model::StepError> {
        Ok(*r)
    }
    fn jacobians(
        &self,
        _x: &f64,
        _v: &f64,
        _t: f64,
    ) -> Option<(steplab::linalg::Matrix, steplab::linalg::Matrix)> {
        Some((
            steplab::linalg::Matrix::zeros(1, 1),
            steplab::linalg::Matrix::zeros(1, 1),
        ))
    }
    fn is_linear(&self) -> bool {
        true
    }
    fn is_velocity_free(&self) -> bool {
        true
    }
}

#[test]
fn every_method_keeps_its_order_under_a_time_dependent_force() {
    use steplab::method::Integrator;
    let error = |method: &Method, n: usize| {
        let dt = 1.0 / n as f64;
        let mut s = method.start(&Forcing, 0.0, 0.0, 0.0, dt);
        for _ in 0..n {
            method.step(&Forcing, &mut s, dt).unwrap();
        }
        let (x, v) = method.observe(&Forcing, &s, dt);
        (x - (1.0 - 1f64.cos())).abs().max((v - 1f64.sin()).abs())
    };
    for method in Method::builtin() {
        let Some(order) = method.info().order else {
            continue;
        };
        let (coarse, fine) = (error(&method, 40), error(&method, 80));
        // Below ~1e-13 round-off decides, not the order.
        if fine < 1e-12 {
            continue;
        }
        let observed = (coarse / fine).log2();
        assert!(
            observed > order as f64 - 0.3,
            "{}: observed order {observed:.2} under a = cos t, declared {order}",
            method.name()
        );
    }
}

/// The particle manager steps several particles per vector (lanes over the
/// structure of arrays): every particle must come out bit for bit as its own
/// step on a 2D state, for every method fireworks accepts, with rockets and
/// sparks mixed and a count that fills no whole number of lanes or chunks.
#[test]
fn fireworks_lanes_step_every_particle_exactly_as_alone() {
    use steplab::method::{Integrator, State};
    use steplab::scene::Vec2;
    use steplab::scene::{GRAVITY, GravityDrag, Particles, SplitMix64, step_particles};
    let mut rng = SplitMix64::new(3);
    let mut p = Particles::default();
    let n = 4096 + 4096 + 7;
    for i in 0..n {
        p.x.push([rng.uniform(-50.0, 50.0), rng.uniform(0.0, 80.0)]);
        p.v.push([rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0)]);
        p.age.push(rng.uniform(0.0, 1.0));
        p.life.push(2.0);
        p.hue.push(0.5);
        p.rocket.push(rng.uniform(0.0, 1.0) < 0.3);
        p.id.push(i as u32);
    }
    let (drag, t, dt) = (0.8, 1.5, 0.01);
    for method in Method::builtin()
        .into_iter()
        .filter(|m| m.state_size() == 2)
    {
        let mut lanes = p.clone();
        step_particles(&method, &mut lanes, drag, t, dt).unwrap();
        for i in 0..n {
            let c = if p.rocket[i] { 0.1 * drag } else { drag };
            let mut s = State::new(Vec2(p.x[i]), Vec2(p.v[i]), t);
            method
                .step(&GravityDrag { g: GRAVITY, c }, &mut s, dt)
                .unwrap();
            let name = method.name();
            assert_eq!(
                lanes.x[i].map(f64::to_bits),
                s.x.0.map(f64::to_bits),
                "{name} x[{i}]"
            );
            assert_eq!(
                lanes.v[i].map(f64::to_bits),
                s.v.0.map(f64::to_bits),
                "{name} v[{i}]"
            );
            assert_eq!(lanes.age[i], p.age[i] + dt);
        }
    }
}
