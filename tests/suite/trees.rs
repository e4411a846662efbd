//! Order conditions from trees (`steplab::method::trees`) against the theory:
//! tree counts and labelling identities, the published orders of Runge–Kutta,
//! Runge–Kutta–Nyström and splitting methods on both sides (each order is
//! the exact one, so the next condition fails), the tolerance on both sides,
//! nodepy's error coefficients of RK4, and the built-in methods' declared
//! orders.

pub mod tableaux;

use steplab::Integrator;
use steplab::method::trees::{
    ButcherTableau, COEFFICIENT_PRECISION, MAX_ORDER, NystromOrders, NystromTableau, RootedTrees,
    nystrom_conditions, splitting_order,
};
use steplab::method::{BS3, DOPRI5, ExplicitRk, FORWARD_EULER, Method, RK3, RK4};
use tableaux::*;

fn order((a, b, c): &Rk) -> u32 {
    ButcherTableau::new(a, b, c).unwrap().order()
}

fn tableau((a, b, c): &Rk) -> ButcherTableau {
    ButcherTableau::new(a, b, c).unwrap()
}

fn explicit<const S: usize>(m: &ExplicitRk<S>) -> ButcherTableau {
    ButcherTableau::new(&m.a, &m.b, &m.c).unwrap()
}

fn nystrom<R: AsRef<[f64]>>(c: &[f64], a: &[R], b_bar: &[f64], b: &[f64]) -> NystromOrders {
    NystromTableau::new(c, a, b_bar, b).unwrap().orders()
}

fn both(p: u32) -> NystromOrders {
    NystromOrders {
        position: p,
        velocity: p,
    }
}

fn factorial(n: u64) -> u64 {
    (1..=n).product()
}

/// The Euler transform of `b` (`b[k]` items of weight `k ≥ 1`): the number
/// of multisets of total weight `n`, for `n = 0…len`.
fn multisets(b: &[u64], len: usize) -> Vec<u64> {
    let mut count = vec![0u64; len + 1];
    count[0] = 1;
    for (k, &items) in b.iter().enumerate().skip(1) {
        // Multisets of `items` kinds of weight k, one kind at a time.
        for _ in 0..items {
            for n in k..=len {
                count[n] += count[n - k];
            }
        }
    }
    count
}

#[test]
fn rooted_trees_are_counted_by_a000081() {
    // OEIS A000081, and independently the Euler transform a(n + 1) =
    // #multisets of trees of total order n.
    let published = [
        1, 1, 2, 4, 9, 20, 48, 115, 286, 719, 1842, 4766, 12486, 32973,
    ];
    let trees = RootedTrees::new();
    let counts: Vec<u64> = (1..=MAX_ORDER).map(|n| trees.count(n) as u64).collect();
    assert_eq!(counts, published);
    let mut a = vec![0u64, 1];
    for n in 1..MAX_ORDER as usize {
        a.push(multisets(&a, n)[n]);
    }
    assert_eq!(&a[1..], &published[..]);
    assert_eq!(trees.count(0), 0);
    assert_eq!(trees.count(MAX_ORDER + 1), 0);
}

#[test]
fn densities_and_symmetries_count_the_labellings() {
    let trees = RootedTrees::new();
    for n in 1..=MAX_ORDER {
        let n64 = u64::from(n);
        let mut labelled = 0;
        let mut monotone = 0;
        for t in trees.of_order(n) {
            assert_eq!(t.order, n);
            // n!/σ(t) labellings of t; α(t) = n!/(σ(t)γ(t)) of them increase
            // away from the root (Butcher 2016, §30).
            assert_eq!(factorial(n64) % t.symmetry, 0, "{}", t.notation);
            assert_eq!(
                factorial(n64) % (t.symmetry * t.density),
                0,
                "{}",
                t.notation
            );
            labelled += factorial(n64) / t.symmetry;
            monotone += factorial(n64) / (t.symmetry * t.density);
        }
        // Cayley: n^{n−1} labelled rooted trees; (n − 1)! increasing ones.
        assert_eq!(labelled, n64.pow(n - 1), "order {n}");
        assert_eq!(monotone, factorial(n64 - 1), "order {n}");
    }
    // Hairer–Nørsett–Wanner I, Table II.2.1: the trees of order 4.
    let order4: Vec<(String, u64, u64)> = trees
        .of_order(4)
        .map(|t| (t.notation, t.density, t.symmetry))
        .collect();
    for (notation, density, symmetry) in [
        ("[τ,τ,τ]", 4, 6),
        ("[[τ],τ]", 8, 1),
        ("[[τ,τ]]", 12, 2),
        ("[[[τ]]]", 24, 1),
    ] {
        assert!(
            order4.contains(&(notation.to_string(), density, symmetry)),
            "{notation}: {order4:?}"
        );
    }
}

#[test]
fn explicit_tableaux_have_their_published_orders() {
    for (name, t, p) in [
        ("forward Euler", forward_euler(), 1),
        ("Heun", heun(), 2),
        ("midpoint", midpoint(), 2),
        ("Butcher's 7-stage order 6", butcher6(), 6),
    ] {
        assert_eq!(order(&t), p, "{name}");
    }
    assert_eq!(explicit(&FORWARD_EULER).order(), 1);
    assert_eq!(explicit(&RK3).order(), 3);
    let rk4 = explicit(&RK4);
    assert_eq!(rk4.order(), 4);
    // RK4 fails order-5 conditions (its error coefficients of order 5).
    assert!(rk4.error_coefficients(5).iter().any(|t| t.abs() > 1e-3));
    let dp = explicit(&DOPRI5);
    assert_eq!(dp.order(), 5);
    assert_eq!(dp.order_of_weights(&DOPRI5.embedded.unwrap().b), 4);
    let bs = explicit(&BS3);
    assert_eq!(bs.order(), 3);
    assert_eq!(bs.order_of_weights(&BS3.embedded.unwrap().b), 2);
    // DOP853: b of order 8; the two estimates scipy combines come from
    // b̂₅ = b − E5 (order 5) and b̂₃ (order 3).
    let dop = ButcherTableau::new(&DOP853_A, &DOP853_B, &DOP853_C).unwrap();
    assert_eq!(dop.order(), 8);
    let b5: Vec<f64> = DOP853_B.iter().zip(DOP853_E5).map(|(b, e)| b - e).collect();
    assert_eq!(dop.order_of_weights(&b5), 5);
    assert_eq!(dop.order_of_weights(&DOP853_B3), 3);
    assert_eq!(dop.estimate_order(&b5), Some(5));
    assert_eq!(dop.estimate_order(&DOP853_B3), Some(3));
}

#[test]
fn implicit_tableaux_have_their_published_orders() {
    for s in 1..=3 {
        assert_eq!(order(&gauss_closed_form(s)), 2 * s as u32, "GL{s}");
    }
    // Collocation at the Gauss points, built from the definition: order 2s,
    // up to the highest order generated.
    for s in 1..=7 {
        assert_eq!(
            order(&gauss_collocation(s)),
            (2 * s as u32).min(MAX_ORDER),
            "Gauss collocation, s = {s}"
        );
    }
    assert_eq!(2 * 7, MAX_ORDER, "s = 7 reaches the highest order");
    assert_eq!(order(&radau_iia3()), 5);
    assert_eq!(order(&lobatto_iiia3()), 4);
}

/// Every coefficient of `t` rounded to `digits` significant digits.
fn rounded((a, b, c): &Rk, digits: usize) -> Rk {
    let r = |x: &f64| format!("{:.*e}", digits - 1, x).parse::<f64>().unwrap();
    (
        a.iter().map(|row| row.iter().map(r).collect()).collect(),
        b.iter().map(r).collect(),
        c.iter().map(r).collect(),
    )
}

#[test]
fn the_tolerance_scales_with_the_coefficients_and_holds_on_both_sides() {
    // |Φ(τ) − 1| ≤ 1·η·|b₁| exactly at the rule: forward Euler with b₁ = 1 + δ.
    let euler = |delta: f64| {
        ButcherTableau::new(&[[0.0]], &[1.0 + delta], &[0.0])
            .unwrap()
            .order()
    };
    assert_eq!(euler(0.9 * COEFFICIENT_PRECISION), 1);
    assert_eq!(euler(1.1 * COEFFICIENT_PRECISION), 0);
    // One coefficient off by 1e-6 (its node with it): the order is lost.
    let (mut a, b, mut c) = rk(RK4.a.iter().map(|r| r.to_vec()).collect(), RK4.b.to_vec());
    a[2][1] += 1e-6;
    c[2] += 1e-6;
    assert!(order(&(a, b, c)) < 4);
    let (mut a, b, _) = rk(
        DOP853_A.iter().map(|r| r.to_vec()).collect(),
        DOP853_B.to_vec(),
    );
    a[8][5] *= 1.0 + 1e-6;
    let c = a.iter().map(|row| row.iter().sum()).collect();
    assert!(order(&(a, b, c)) < 8);
    // Gauss–Legendre 3 to 16 significant digits keeps order 6; to 11 digits
    // (c the row sums of the rounded a) it is lost.
    let gl3 = gauss_closed_form(3);
    assert_eq!(order(&rounded(&gl3, 16)), 6);
    assert_eq!(order(&rounded(&gl3, 13)), 6);
    let (a, b, _) = rounded(&gl3, 11);
    let c = a.iter().map(|row| row.iter().sum()).collect();
    assert!(order(&(a, b, c)) < 6);
    // Large cancelling weights: b = (1/3 − M, 2/3 + 2M, −M), c = (0, 3/4, 3/2)
    // is of order 2 exactly, but Σb misses 1 by round-off of ulp(M) far above
    // 1e-12; the tolerance, relative to Σ|b| ≈ 4M, accepts it.
    let m = 1e6;
    let b = vec![1.0 / 3.0 - m, 2.0 / 3.0 + 2.0 * m, -m];
    assert!((b.iter().sum::<f64>() - 1.0).abs() > 1e-11);
    let big = rk(
        vec![vec![0.0; 3], vec![0.75, 0.0, 0.0], vec![1.5, 0.0, 0.0]],
        b,
    );
    assert_eq!(order(&big), 2);
}

#[test]
fn rk4s_error_coefficients_are_nodepys() {
    let rk4 = explicit(&RK4);
    let trees: Vec<String> = RootedTrees::new().of_order(5).map(|t| t.notation).collect();
    let tau = rk4.error_coefficients(5);
    assert_eq!(tau.len(), 9);
    let of = |notation: &str| tau[trees.iter().position(|t| t == notation).unwrap()];
    // By hand, τ = (Φ − 1/γ)/σ with c = (0, 1/2, 1/2, 1), A·c = (0, 0, 1/4, 1/2):
    // [τ,τ,τ,τ]: Φ = Σ b_i c_i⁴ = 2·(1/3)(1/16) + 1/6 = 5/24, γ = 5, σ = 24;
    // [[[[τ]]]]: Φ = bᵀA³c = 0 (A²c = (0, 0, 0, 1/4), A·that = 0), γ = 120;
    // [[τ],[τ]]: Φ = Σ b_i (Ac)_i² = (1/3)(1/16) + (1/6)(1/4) = 1/16, γ = 20, σ = 2.
    let exact = [
        ("[τ,τ,τ,τ]", (5.0 / 24.0 - 1.0 / 5.0) / 24.0),
        ("[[[[τ]]]]", -1.0 / 120.0),
        ("[[τ],[τ]]", (1.0 / 16.0 - 1.0 / 20.0) / 2.0),
    ];
    for (notation, value) in exact {
        assert!(
            (of(notation) - value).abs() < 1e-15,
            "{notation}: {}",
            of(notation)
        );
    }
    assert!((of("[τ,τ,τ,τ]") - 1.0 / 2880.0).abs() < 1e-15);
    assert!((of("[[τ],[τ]]") - 1.0 / 160.0).abs() < 1e-15);
    // nodepy's `error_metrics` of RK44: (√1745/2880, 1/120, √8531/5760, 1/144, 1).
    let max = |q: u32| {
        rk4.error_coefficients(q)
            .iter()
            .fold(0.0f64, |m, t| m.max(t.abs()))
    };
    assert!((rk4.error_norm(5) - 1745f64.sqrt() / 2880.0).abs() < 1e-15);
    assert!((rk4.principal_error().unwrap() - 1745f64.sqrt() / 2880.0).abs() < 1e-15);
    assert!((max(5) - 1.0 / 120.0).abs() < 1e-15);
    assert!((rk4.error_norm(6) - 8531f64.sqrt() / 5760.0).abs() < 1e-15);
    assert!((max(6) - 1.0 / 144.0).abs() < 1e-15);
    // The conditions it satisfies have no error.
    assert!(rk4.error_norm(4) < 1e-15);
}

#[test]
fn nystrom_trees_are_counted_by_their_recursion() {
    // A fat vertex hangs any multiset of meagre children; a meagre child is a
    // leaf or sits over one fat tree. With F(n) the fat trees of order n:
    // F(n) = #multisets of meagre children of total order n − 1, with one
    // meagre kind of order 1 and F(k − 1) of order k ≥ 2.
    let mut fat = vec![0u64, 1];
    for n in 2..=MAX_ORDER as usize {
        let mut meagre = vec![0u64; n];
        meagre[1] = 1;
        meagre[2..].copy_from_slice(&fat[1..n - 1]);
        fat.push(multisets(&meagre, n - 1)[n - 1]);
    }
    // By hand to order 6: 1, 1, 2, 3, 6, 10.
    assert_eq!(&fat[1..7], &[1, 1, 2, 3, 6, 10]);
    for n in 1..=MAX_ORDER {
        let (position, velocity) = nystrom_conditions(n);
        assert_eq!(velocity as u64, fat[n as usize], "order {n}");
        let below = if n == 1 { 1 } else { fat[n as usize - 1] };
        assert_eq!(position as u64, below, "order {n}");
    }
}

#[test]
fn nystrom_methods_have_their_published_orders() {
    // Nyström's classical method: order 4 in both, not 5.
    let c = [0.0, 0.5, 1.0];
    let a = [[0.0, 0.0, 0.0], [0.125, 0.0, 0.0], [0.0, 0.5, 0.0]];
    let b = [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0];
    assert_eq!(nystrom(&c, &a, &[1.0 / 6.0, 1.0 / 3.0, 0.0], &b), both(4));
    // The two orders are separate: b̄ moved within Σb̄ = 1/2 keeps the
    // velocity's 4 and leaves the position 2.
    let moved = [1.0 / 6.0 + 0.01, 1.0 / 3.0 - 0.01, 0.0];
    assert_eq!(
        nystrom(&c, &a, &moved, &b),
        NystromOrders {
            position: 2,
            velocity: 4
        }
    );
    let (c, a, b_bar, b, b_bar_hat, b_hat) = dprkn6();
    assert_eq!(nystrom(&c, &a, &b_bar, &b), both(6));
    assert_eq!(nystrom(&c, &a, &b_bar_hat, &b_hat), both(4));
    assert_eq!(
        nystrom(&DPRKN8_C, &DPRKN8_A, &DPRKN8_B_BAR, &DPRKN8_B),
        both(8)
    );
    assert_eq!(
        nystrom(&DPRKN8_C, &DPRKN8_A, &DPRKN8_B_BAR_HAT, &DPRKN8_B_HAT),
        both(6)
    );
    assert_eq!(
        nystrom(&DPRKN12_C, &DPRKN12_A, &DPRKN12_B_BAR, &DPRKN12_B),
        both(12)
    );
    assert_eq!(
        nystrom(&DPRKN12_C, &DPRKN12_A, &DPRKN12_B_BAR_HAT, &DPRKN12_B_HAT),
        both(10)
    );
}

#[test]
fn a_runge_kutta_method_on_the_second_order_system_keeps_its_order() {
    // RK (A, b, c) on x' = v, v' = f(x) is the Nyström method (c, A², bᵀA, b):
    // the Nyström trees are a subset of the rooted ones, so both orders are at
    // least the Runge–Kutta order, and for these methods exactly it.
    let as_nystrom = |(a, b, c): &Rk| {
        let s = b.len();
        let a2: Vec<Vec<f64>> = (0..s)
            .map(|i| {
                (0..s)
                    .map(|j| (0..s).map(|k| a[i][k] * a[k][j]).sum())
                    .collect()
            })
            .collect();
        let b_bar: Vec<f64> = (0..s)
            .map(|j| (0..s).map(|i| b[i] * a[i][j]).sum())
            .collect();
        nystrom(c, &a2, &b_bar, b)
    };
    let dop853 = rk(
        DOP853_A.iter().map(|r| r.to_vec()).collect(),
        DOP853_B.to_vec(),
    );
    for (t, p) in [
        (
            rk(RK4.a.iter().map(|r| r.to_vec()).collect(), RK4.b.to_vec()),
            4,
        ),
        (butcher6(), 6),
        (gauss_closed_form(3), 6),
        (dop853, 8),
    ] {
        assert_eq!(order(&t), p);
        assert_eq!(as_nystrom(&t), both(p));
    }
}

/// Velocity-Verlet steps of `w_k·Δt` composed (kick w/2, drift w, kick w/2,
/// neighbouring half kicks merged) as drifts and kicks.
fn composed_verlet(w: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut drift = vec![0.0];
    let mut kick = vec![0.5 * w[0]];
    for (k, wk) in w.iter().enumerate() {
        drift.push(*wk);
        kick.push(0.5 * (wk + w.get(k + 1).copied().unwrap_or(0.0)));
    }
    (drift, kick)
}

#[test]
// The published digits, as published.
#[allow(clippy::excessive_precision)]
fn splittings_have_their_published_orders() {
    let order = |d: &[f64], k: &[f64]| splitting_order(d, k).unwrap();
    assert_eq!(order(&[0.0, 1.0], &[1.0, 0.0]), 1, "symplectic Euler");
    assert_eq!(order(&[1.0, 0.0], &[0.0, 1.0]), 1, "its adjoint");
    assert_eq!(order(&[0.0, 1.0], &[0.5, 0.5]), 2, "velocity Verlet");
    assert_eq!(order(&[0.5, 0.5], &[1.0, 0.0]), 2, "position Verlet");
    // Forest–Ruth (1990) and Yoshida's (1990) triple jump: 4, not 5.
    let theta = 1.0 / (2.0 - 2f64.cbrt());
    assert_eq!(
        order(
            &[
                0.5 * theta,
                0.5 * (1.0 - theta),
                0.5 * (1.0 - theta),
                0.5 * theta
            ],
            &[theta, 1.0 - 2.0 * theta, theta, 0.0]
        ),
        4
    );
    let (d, k) = composed_verlet(&[theta, 1.0 - 2.0 * theta, theta]);
    assert_eq!(order(&d, &k), 4);
    // Yoshida, Phys. Lett. A 150 (1990) 262, Table 1, solution A of order 6
    // (15 digits as published): w₃ w₂ w₁ w₀ w₁ w₂ w₃.
    let (w1, w2, w3) = (-1.17767998417887, 0.235573213359357, 0.784513610477560);
    let w0 = 1.0 - 2.0 * (w1 + w2 + w3);
    let (d, k) = composed_verlet(&[w3, w2, w1, w0, w1, w2, w3]);
    assert_eq!(order(&d, &k), 6);
    // Omelyan, Mryglod & Folk, Comput. Phys. Commun. 146 (2002) 188, PEFRL
    // (position-extended Forest–Ruth-like): drifts ξ, χ, 1 − 2(χ + ξ), χ, ξ
    // and kicks (1 − 2λ)/2, λ, λ, (1 − 2λ)/2; order 4.
    let (xi, lambda, chi) = (
        0.1786178958448091,
        -0.2123418310626054,
        -0.06626458266981849,
    );
    let half = (1.0 - 2.0 * lambda) / 2.0;
    assert_eq!(
        order(
            &[xi, chi, 1.0 - 2.0 * (chi + xi), chi, xi],
            &[half, lambda, lambda, half, 0.0]
        ),
        4
    );
    // Inconsistent drifts: no order.
    assert_eq!(order(&[0.5, 0.4], &[1.0, 0.0]), 0);
}

#[test]
fn built_in_methods_declare_the_order_their_trees_give() {
    let mut checked = Vec::new();
    for method in Method::builtin() {
        let info = method.info();
        let (found, embedded) = match &method {
            Method::ForwardEuler => (explicit(&FORWARD_EULER).order(), None),
            Method::Rk3 => (explicit(&RK3).order(), None),
            Method::Rk4 => (explicit(&RK4).order(), None),
            Method::Dopri5 => {
                let e = DOPRI5.embedded.unwrap();
                (
                    explicit(&DOPRI5).order(),
                    Some((explicit(&DOPRI5).order_of_weights(&e.b), e.order)),
                )
            }
            Method::Bs3 => {
                let e = BS3.embedded.unwrap();
                (
                    explicit(&BS3).order(),
                    Some((explicit(&BS3).order_of_weights(&e.b), e.order)),
                )
            }
            Method::Tableau(t) => (
                tableau(&(t.a.clone(), t.b.clone(), t.c.clone())).order(),
                None,
            ),
            Method::Splitting(s) => (splitting_order(&s.drift, &s.kick).unwrap(), None),
            // Kick then drift: the splitting drift = (0, 1), kick = (1, 0).
            Method::SymplecticEuler => (splitting_order(&[0.0, 1.0], &[1.0, 0.0]).unwrap(), None),
            _ => continue,
        };
        assert_eq!(info.order, Some(found), "{}", info.name);
        if let Some((found, declared)) = embedded {
            assert_eq!(declared, found, "{}: embedded", info.name);
            assert_eq!(method.embedded_order(), Some(found), "{}", info.name);
        }
        checked.push(info.name);
    }
    assert_eq!(checked.len(), 18, "{checked:?}");
}

#[test]
fn a_vector_of_the_wrong_length_is_refused_by_name() {
    // Two stages: c, b, b̄ and a splitting's kick must have two entries too.
    let a = [[0.0, 0.0], [1.0, 0.0]];
    let err = |r: Result<String, steplab::method::trees::TableauError>| r.unwrap_err().to_string();
    let e = err(ButcherTableau::new(&a, &[0.5, 0.5], &[0.0, 1.0, 0.5]).map(|_| String::new()));
    assert!(e.contains("c has 3 entries, expected 2"), "{e}");
    let e = err(
        steplab::method::trees::NystromTableau::new(&[0.0, 1.0], &a, &[0.5], &[0.5, 0.5])
            .map(|_| String::new()),
    );
    assert!(e.contains("has 1 entries, expected 2"), "{e}");
    let e = err(splitting_order(&[0.5, 0.5], &[1.0]).map(|o| o.to_string()));
    assert!(e.contains("kick has 1 entries, expected 2"), "{e}");
    // The right lengths are accepted.
    assert!(ButcherTableau::new(&a, &[0.5, 0.5], &[0.0, 1.0]).is_ok());
    assert_eq!(splitting_order(&[0.5, 0.5], &[1.0, 0.0]).unwrap(), 2);
}
