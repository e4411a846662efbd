//! `advise`'s ranking where the right answer is known from theory: stability
//! limits in closed form, the order of accuracy at small Ω, and monotone
//! decay of an overdamped motion.

use steplab::analysis::{Advice, DEFAULT_TOLERANCE, advise};
use steplab::method::{Integrator, Method};

fn rank(advice: &Advice, name: &str) -> usize {
    advice
        .verdicts
        .iter()
        .position(|v| v.method == name)
        .unwrap_or_else(|| panic!("{name} not judged"))
}

fn order(name: &str) -> u32 {
    let m: Method = name.parse().unwrap();
    m.info().order.unwrap_or(0)
}

#[test]
fn past_a_stability_limit_a_method_is_unstable_and_ranks_below_every_stable_one() {
    // Ω = 2.5, δ = 0: the closed-form limits Ω < 2 (symplectic Euler, leapfrog,
    // central difference, Störmer–Verlet), √3 (rk3), √6 (Fox–Goodwin), 0
    // (forward Euler) are passed; 2√2 (rk4), 2√3 (linear acceleration) and the
    // unconditionally stable methods are not.
    let advice = advise(&Method::builtin(), 2.5, 0.0, DEFAULT_TOLERANCE);
    let unstable = [
        "forward-euler",
        "symplectic-euler",
        "leapfrog",
        "central-difference",
        "stormer-verlet",
        "velocity-verlet",
        "rk3",
        "fox-goodwin",
    ];
    let stable = [
        "rk4",
        "linear-acceleration",
        "backward-euler",
        "trapezoidal",
        "newmark-average-acceleration",
        "implicit-midpoint",
        "gauss-legendre-2",
        "bdf2",
        "bathe",
    ];
    for name in unstable {
        assert!(
            !advice.verdicts[rank(&advice, name)].stable,
            "{name} at Ω = 2.5"
        );
    }
    for name in stable {
        assert!(
            advice.verdicts[rank(&advice, name)].stable,
            "{name} at Ω = 2.5"
        );
    }
    let last_stable = stable.iter().map(|n| rank(&advice, n)).max().unwrap();
    let first_unstable = unstable.iter().map(|n| rank(&advice, n)).min().unwrap();
    assert!(last_stable < first_unstable);
}

#[test]
fn at_small_omega_the_fourth_order_methods_come_first() {
    // Ω = 0.05: every method but forward Euler is stable, and the one-step error
    // is O(Ω^{p+1}): fourth-order methods must lead, first-order ones trail.
    let advice = advise(&Method::builtin(), 0.05, 0.0, DEFAULT_TOLERANCE);
    let top = &advice.verdicts[0];
    assert!(order(&top.method) >= 4, "recommended {}", top.method);
    let fourth: Vec<usize> = ["rk4", "gauss-legendre-2", "forest-ruth", "yoshida4"]
        .iter()
        .map(|n| rank(&advice, n))
        .collect();
    let first: Vec<usize> = ["backward-euler", "symplectic-euler", "symplectic-euler-b"]
        .iter()
        .map(|n| rank(&advice, n))
        .collect();
    assert!(
        fourth.iter().max() < first.iter().min(),
        "{fourth:?} vs {first:?}"
    );
    // Forward Euler: ρ = √(1 + Ω²) > 1, so last.
    assert_eq!(rank(&advice, "forward-euler"), advice.verdicts.len() - 1);
}

#[test]
fn overdamped_motion_recommends_a_monotone_method_over_the_trapezoidal_rule() {
    // Ω = 1, δ = 10: the exact motion decays without oscillating (δ > 2Ω).
    // Backward Euler maps the real roots μ of μ² + 10μ + 1 to 1/(1 − μ) ∈ (0, 1):
    // monotone. The trapezoidal rule maps μ ≈ −9.9 to (1 + μ/2)/(1 − μ/2) < 0:
    // stable but oscillating, so wrong in kind. Explicit methods need δ < 2.
    let advice = advise(&Method::builtin(), 1.0, 10.0, DEFAULT_TOLERANCE);
    assert!(!advice.exact_oscillates);
    let top = &advice.verdicts[0];
    assert!(
        top.stable && top.monotone && top.qualitatively_right,
        "{}",
        top.method
    );
    let be = &advice.verdicts[rank(&advice, "backward-euler")];
    assert!(be.monotone && be.qualitatively_right);
    let tr = &advice.verdicts[rank(&advice, "trapezoidal")];
    assert!(tr.stable && !tr.monotone && !tr.qualitatively_right);
    assert!(rank(&advice, "backward-euler") < rank(&advice, "trapezoidal"));
    for name in ["forward-euler", "symplectic-euler", "leapfrog", "rk4"] {
        let v = &advice.verdicts[rank(&advice, name)];
        assert!(!v.stable, "{name} at δ = 10");
        assert!(rank(&advice, name) > rank(&advice, "trapezoidal"));
    }
}

#[test]
fn the_exact_motion_oscillates_below_critical_damping_only() {
    // x'' = −Kx − Dx' oscillates when D² < 4K: δ < 2Ω, on both sides of
    // the critical line at small, unit and large Ω.
    let methods: Vec<Method> = vec!["rk4".parse().unwrap()];
    for omega in [0.1, 1.0, 3.0] {
        for (factor, oscillates) in [(1.99, true), (2.01, false)] {
            let a = advise(&methods, omega, factor * omega, DEFAULT_TOLERANCE);
            assert_eq!(a.exact_oscillates, oscillates, "Ω = {omega}, δ = {factor}Ω");
        }
    }
}

#[test]
fn hht_alpha_zero_errs_over_a_step_exactly_as_the_newmark_rule_it_reduces_to() {
    // HHT-α at α = 0 is Newmark's average acceleration: the same map of
    // (x, v) over a step, read once through its carried acceleration and once
    // as a 2×2 G, so the same one-step error at every (Ω, δ).
    let methods: Vec<Method> = ["hht-alpha:alpha=0", "newmark-average-acceleration"]
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
    for (omega, delta) in [(0.1, 0.0), (0.5, 0.2), (2.0, 0.3), (7.0, 3.0)] {
        let advice = advise(&methods, omega, delta, DEFAULT_TOLERANCE);
        let (hht, newmark) = (&advice.verdicts[0], &advice.verdicts[1]);
        assert!(
            (hht.step_error - newmark.step_error).abs() <= 1e-12 * newmark.step_error,
            "at ({omega}, {delta}): {} against {}",
            hht.step_error,
            newmark.step_error
        );
    }
}
